// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Template helpers shared by the library's headers.
#pragma once

namespace ergohand::detail {

/// `NonDeduced_t<T>` is T, but keeps a parameter out of template argument deduction: once
/// another argument has fixed Scalar, Eigen expressions, maps and blocks convert to the
/// parameter (e.g. to a `Vector3<Scalar>` or an `Eigen::Ref<const SampleVector<Scalar>>`).
template <typename T>
struct NonDeduced {
  using type = T;
};
template <typename T>
using NonDeduced_t = typename NonDeduced<T>::type;

}  // namespace ergohand::detail
