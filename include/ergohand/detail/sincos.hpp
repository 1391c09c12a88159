// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// sin and cos of one angle together, or of an array of angles, for forward kinematics. For
/// double it is an inline kernel for the angles a joint chain sees (|θ| ≤ 2^20, i.e. any
/// physical angle): a two-constant Cody–Waite reduction by π/2 and the minimax polynomials
/// of fdlibm's __kernel_sin/__kernel_cos on [−π/4, π/4]. It agrees with glibc's sin/cos
/// within 2 ulp of 1 (tests/test_sincos.cpp pins the error; timings in docs/model.md §6); the
/// array form runs two angles per vector register. Larger arguments, NaN and other scalar types
/// fall back to std::sin/std::cos.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace ergohand::detail {

/// Writes s = sin(θ), c = cos(θ). Real-time: yes.
template <typename Scalar>
inline void sincos(const Scalar& theta, Scalar& s, Scalar& c) noexcept {
  using std::cos;
  using std::sin;
  s = sin(theta);
  c = cos(theta);
}

namespace sincos_kernel {
// |θ| < 2^20 keeps k·kPio2Hi exact (33 + 21 bits ≤ 53) and the reduction error below 1e-25.
constexpr double kLimit = 1048576.0;
constexpr double kTwoOverPi = 6.36619772367581382433e-01;
constexpr double kPio2Hi = 1.57079632673412561417e+00;  // first 33 bits of π/2
constexpr double kPio2Lo = 6.07710050650619224932e-11;  // π/2 − kPio2Hi
constexpr double kRound = 6755399441055744.0;           // 1.5 · 2^52: rounds to an integer

/// The bits of `from` as a `To` of the same size.
template <typename To, typename From>
inline To bit_cast(const From& from) noexcept {
  static_assert(sizeof(To) == sizeof(From), "bit_cast between types of different sizes");
  To to;
  std::memcpy(&to, &from, sizeof to);
  return to;
}

/// The kernel on one lane type: D is double (U std::uint64_t) or a GCC vector of doubles
/// (U the vector of uint64 of the same size).
template <typename D, typename U>
inline void evaluate(const D& theta, D& s, D& c) noexcept {
  const D t = theta * kTwoOverPi + kRound;
  const D kd = t - kRound;  // the nearest integer k to θ / (π/2)
  const D r = (theta - kd * kPio2Hi) - kd * kPio2Lo;
  const D z = r * r;
  // fdlibm __kernel_sin / __kernel_cos coefficients (Sun Microsystems, 1993).
  const D sr =
      r + r * z *
              (-1.66666666666666324348e-01 +
               z * (8.33333333332248946124e-03 +
                    z * (-1.98412698298579493134e-04 +
                         z * (2.75573137070700676789e-06 + z * (-2.50507602534068634195e-08 +
                                                                z * 1.58969099521155010221e-10)))));
  const D cr =
      1.0 - 0.5 * z +
      z * z *
          (4.16666666666666019037e-02 +
           z * (-1.38888888888741095749e-03 +
                z * (2.48015872894767294178e-05 +
                     z * (-2.75573143513906633035e-07 +
                          z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  // The quadrant k mod 4 is in the low bits of t (its unit in the last place is 1), also for
  // negative k. Odd quadrants swap the kernels; sin is negative in quadrants 2 and 3, cos in
  // 1 and 2. Bit operations rather than branches or table look-ups, so that lanes stay
  // independent: FK angles land in any quadrant.
  const U k = bit_cast<U>(t);
  const U swap = U{} - (k & 1u);  // all ones when k is odd
  const U sr_bits = bit_cast<U>(sr), cr_bits = bit_cast<U>(cr);
  const U sin_sign = (k & 2u) << 62;
  const U cos_sign = ((k + 1u) & 2u) << 62;
  s = bit_cast<D>(((sr_bits & ~swap) | (cr_bits & swap)) ^ sin_sign);
  c = bit_cast<D>(((cr_bits & ~swap) | (sr_bits & swap)) ^ cos_sign);
}

#if defined(__GNUC__)  // GCC and Clang: two lanes per SSE2 (or NEON) register
#define ERGOHAND_SINCOS_VECTOR 1
using Double2 = double __attribute__((vector_size(16)));
using Uint2 = std::uint64_t __attribute__((vector_size(16)));
#endif
}  // namespace sincos_kernel

inline void sincos(double theta, double& s, double& c) noexcept {
  if (!(std::abs(theta) < sincos_kernel::kLimit)) {
    s = std::sin(theta);
    c = std::cos(theta);
    return;
  }
  sincos_kernel::evaluate<double, std::uint64_t>(theta, s, c);
}

/// sin and cos of N angles at once, bit for bit the results of N calls of sincos(θ_i): with
/// GCC or Clang two angles per vector register, which halves the cost for a joint chain.
/// Real-time: yes.
template <std::size_t N>
inline void sincos(const std::array<double, N>& theta, std::array<double, N>& s,
                   std::array<double, N>& c) noexcept {
#ifdef ERGOHAND_SINCOS_VECTOR
  bool in_range = true;
  for (const double t : theta) in_range = in_range && std::abs(t) < sincos_kernel::kLimit;
  if (in_range) {
    using sincos_kernel::Double2;
    std::size_t i = 0;
    for (; i + 2 <= N; i += 2) {
      Double2 t, sv, cv;
      std::memcpy(&t, &theta[i], sizeof t);
      sincos_kernel::evaluate<Double2, sincos_kernel::Uint2>(t, sv, cv);
      std::memcpy(&s[i], &sv, sizeof sv);
      std::memcpy(&c[i], &cv, sizeof cv);
    }
    for (; i < N; ++i) sincos(theta[i], s[i], c[i]);
    return;
  }
#endif
  for (std::size_t i = 0; i < N; ++i) sincos(theta[i], s[i], c[i]);
}

/// Other scalar types, element by element.
template <typename Scalar, std::size_t N>
inline void sincos(const std::array<Scalar, N>& theta, std::array<Scalar, N>& s,
                   std::array<Scalar, N>& c) noexcept {
  for (std::size_t i = 0; i < N; ++i) sincos(theta[i], s[i], c[i]);
}

}  // namespace ergohand::detail
