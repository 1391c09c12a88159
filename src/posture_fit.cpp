// SPDX-License-Identifier: BSD-3-Clause
// fit_posture<double>, instantiated once for projects that define
// ERGOHAND_SEPARATE_COMPILATION (CMake: ergohand::compiled; docs/performance.md, "Separate
// compilation"). Header-only users do not need this file.
#include <ergohand/posture_fit.hpp>

namespace ergohand {

template PostureFit<double> fit_posture<double>(const ArmModel<double>&,
                                                const PostureMeasurement<double>&,
                                                const detail::NonDeduced_t<JointVector<double>>&,
                                                const detail::NonDeduced_t<JointVector<double>>&,
                                                const PostureFitOptions<double>&) noexcept;

}  // namespace ergohand
