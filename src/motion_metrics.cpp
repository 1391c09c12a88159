// SPDX-License-Identifier: BSD-3-Clause
// compute_motion_metrics<double>, instantiated once for projects that define
// ERGOHAND_SEPARATE_COMPILATION (CMake: ergohand::compiled; docs/performance.md, "Separate
// compilation"). Header-only users do not need this file.
#include <ergohand/motion_metrics.hpp>

namespace ergohand {

template MotionMetrics<double> compute_motion_metrics<double>(
    const ConstSamplesRef<double>&, const Eigen::Ref<const JointSamples<double>>&,
    const Eigen::Ref<const JointSamples<double>>&, const MotionMetricsOptions<double>&);

}  // namespace ergohand
