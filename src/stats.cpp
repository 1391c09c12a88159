// SPDX-License-Identifier: BSD-3-Clause
// The statistics' distributions and eigenvalues (Boost.Math, Eigen), compiled once for
// projects that define ERGOHAND_SEPARATE_COMPILATION (CMake: ergohand::stats_compiled;
// docs/performance.md, "Separate compilation"). Header-only users do not need this file.
#define ERGOHAND_STATS_DEFINE_DISTRIBUTIONS
#include <ergohand/stats/detail/distributions.hpp>
