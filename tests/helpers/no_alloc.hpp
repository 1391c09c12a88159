// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The two allocation detectors of the test_no_alloc executable. Include this header FIRST
/// in each of its translation units, before any Eigen or ergohand header: it redirects
/// `eigen_assert` so that Eigen's EIGEN_RUNTIME_NO_MALLOC hook (set for the whole target)
/// also fires in Release builds, where NDEBUG disables the default assert. Every translation
/// unit of the executable must see the same `eigen_assert`.
///  * Eigen: a failed malloc check counts one violation;
///  * C++ heap: the replaced global operator new (helpers/counting_new.hpp, included in one
///    translation unit of each executable) counts every call.
/// NLopt's own C mallocs (one SLSQP work array per run) are outside ergohand's code and are
/// not counted; see docs/optimisation.md.
#pragma once

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "helpers/no_alloc.hpp needs EIGEN_RUNTIME_NO_MALLOC (set on the test_no_alloc target)"
#endif

#include <atomic>
#include <utility>

namespace no_alloc {
inline std::atomic<int> eigen_violations{0};
inline std::atomic<long> new_calls{0};
inline void eigen_assert_failed() noexcept { ++eigen_violations; }
}  // namespace no_alloc

#define eigen_assert(x)                          \
  do {                                           \
    if (!(x)) ::no_alloc::eigen_assert_failed(); \
  } while (false)

#include <Eigen/Core>

namespace no_alloc {

/// Runs f with both detectors armed; returns {Eigen violations, operator new calls}.
template <typename F>
std::pair<int, long> allocations_during(F&& f) {
  eigen_violations = 0;
  const long before = new_calls;
  Eigen::internal::set_is_malloc_allowed(false);
  f();
  Eigen::internal::set_is_malloc_allowed(true);
  return {eigen_violations.load(), new_calls - before};
}

}  // namespace no_alloc
