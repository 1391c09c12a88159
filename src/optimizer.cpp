// SPDX-License-Identifier: BSD-3-Clause
// HandoverOptimizer's members, compiled once for projects that define
// ERGOHAND_SEPARATE_COMPILATION (CMake: ergohand::optimizer_compiled; docs/performance.md,
// "Separate compilation"). Header-only users do not need this file.
#if !defined(ERGOHAND_SEPARATE_COMPILATION)
#error "src/optimizer.cpp is compiled with ERGOHAND_SEPARATE_COMPILATION defined"
#endif
#include <ergohand/detail/optimizer_engine.hpp>
