// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Exact angular velocity, acceleration and jerk of R(t) = exp([φ(t)]×)·R_ref from φ and its
/// first three time derivatives, by truncated Taylor arithmetic (jets of order 3) through the
/// unit-quaternion exponential (docs/trajectory.md §2).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>

namespace ergohand::detail {

/// q or −q (the same rotation), whichever is nearer `ref` (q·ref ≥ 0): the shorter rotation
/// between the two, and sign-continuous samples along a path.
template <typename Scalar>
[[nodiscard]] Eigen::Quaternion<Scalar> nearest_sign(
    const Eigen::Quaternion<Scalar>& q, const Eigen::Quaternion<Scalar>& ref) noexcept {
  return q.dot(ref) < Scalar(0) ? Eigen::Quaternion<Scalar>(-q.coeffs()) : q;
}

/// f(t0 + h) = c[0] + c[1] h + c[2] h² + c[3] h³ + O(h⁴).
template <typename Scalar>
struct Jet {
  std::array<Scalar, 4> c{};

  static Jet constant(Scalar x) noexcept { return {{x, Scalar(0), Scalar(0), Scalar(0)}}; }
  /// From a value and its first three derivatives.
  static Jet from_derivatives(Scalar f, Scalar df, Scalar ddf, Scalar dddf) noexcept {
    return {{f, df, ddf / Scalar(2), dddf / Scalar(6)}};
  }
  friend Jet operator+(const Jet& a, const Jet& b) noexcept {
    return {{a.c[0] + b.c[0], a.c[1] + b.c[1], a.c[2] + b.c[2], a.c[3] + b.c[3]}};
  }
  friend Jet operator-(const Jet& a, const Jet& b) noexcept {
    return {{a.c[0] - b.c[0], a.c[1] - b.c[1], a.c[2] - b.c[2], a.c[3] - b.c[3]}};
  }
  friend Jet operator*(const Jet& a, const Jet& b) noexcept {
    return {{a.c[0] * b.c[0], a.c[0] * b.c[1] + a.c[1] * b.c[0],
             a.c[0] * b.c[2] + a.c[1] * b.c[1] + a.c[2] * b.c[0],
             a.c[0] * b.c[3] + a.c[1] * b.c[2] + a.c[2] * b.c[1] + a.c[3] * b.c[0]}};
  }
  friend Jet operator*(Scalar s, const Jet& a) noexcept {
    return {{s * a.c[0], s * a.c[1], s * a.c[2], s * a.c[3]}};
  }
  friend Jet operator/(const Jet& a, const Jet& b) noexcept {
    Jet q;
    q.c[0] = a.c[0] / b.c[0];
    q.c[1] = (a.c[1] - q.c[0] * b.c[1]) / b.c[0];
    q.c[2] = (a.c[2] - q.c[0] * b.c[2] - q.c[1] * b.c[1]) / b.c[0];
    q.c[3] = (a.c[3] - q.c[0] * b.c[3] - q.c[1] * b.c[2] - q.c[2] * b.c[1]) / b.c[0];
    return q;
  }
  /// The time derivative, exact to order 2.
  [[nodiscard]] Jet derivative() const noexcept {
    return {{c[1], Scalar(2) * c[2], Scalar(3) * c[3], Scalar(0)}};
  }
};

/// √x for x.c[0] > 0 (from s² = x).
template <typename Scalar>
[[nodiscard]] Jet<Scalar> sqrt(const Jet<Scalar>& x) noexcept {
  using std::sqrt;
  Jet<Scalar> s;
  s.c[0] = sqrt(x.c[0]);
  const Scalar d = Scalar(2) * s.c[0];
  s.c[1] = x.c[1] / d;
  s.c[2] = (x.c[2] - s.c[1] * s.c[1]) / d;
  s.c[3] = (x.c[3] - Scalar(2) * s.c[1] * s.c[2]) / d;
  return s;
}

/// sin and cos of a jet: sin(x0 + y) = sin x0 cos y + cos x0 sin y with y = x − x0.
template <typename Scalar>
void sin_cos(const Jet<Scalar>& x, Jet<Scalar>& s, Jet<Scalar>& co) noexcept {
  using std::cos;
  using std::sin;
  const Scalar y1 = x.c[1], y2 = x.c[2], y3 = x.c[3];
  const Jet<Scalar> sy{{Scalar(0), y1, y2, y3 - y1 * y1 * y1 / Scalar(6)}};
  const Jet<Scalar> cy{{Scalar(1), Scalar(0), -y1 * y1 / Scalar(2), -y1 * y2}};
  const Scalar s0 = sin(x.c[0]), c0 = cos(x.c[0]);
  s = s0 * cy + c0 * sy;
  co = c0 * cy - s0 * sy;
}

/// A quaternion whose four components are jets.
template <typename Scalar>
struct QuatJet {
  Jet<Scalar> w, x, y, z;
  friend QuatJet operator*(const QuatJet& a, const QuatJet& b) noexcept {
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
  }
  [[nodiscard]] QuatJet conjugate() const noexcept {
    const Jet<Scalar> zero{};
    return {w, zero - x, zero - y, zero - z};
  }
  [[nodiscard]] QuatJet derivative() const noexcept {
    return {w.derivative(), x.derivative(), y.derivative(), z.derivative()};
  }
};

/// exp of the rotation vector φ (a jet per component) as a unit quaternion, with the even
/// functions cos(θ/2) and sin(θ/2)/θ written in x = θ² so that θ → 0 is exact.
template <typename Scalar>
[[nodiscard]] QuatJet<Scalar> quat_exp(const std::array<Jet<Scalar>, 3>& phi) noexcept {
  const Jet<Scalar> x = phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2];
  Jet<Scalar> w, s;
  if (x.c[0] > Scalar(1e-6)) {
    const Jet<Scalar> theta = sqrt(x);
    Jet<Scalar> sh, ch;
    sin_cos(Scalar(0.5) * theta, sh, ch);
    w = ch;
    s = sh / theta;
  } else {
    // Taylor series in x; the first omitted terms are O(x⁴) ≈ 1e-24.
    const Jet<Scalar> one = Jet<Scalar>::constant(Scalar(1));
    w = one + x * (Jet<Scalar>::constant(Scalar(-1) / Scalar(8)) +
                   x * (Jet<Scalar>::constant(Scalar(1) / Scalar(384)) +
                        x * Jet<Scalar>::constant(Scalar(-1) / Scalar(46080))));
    s = Jet<Scalar>::constant(Scalar(0.5)) +
        x * (Jet<Scalar>::constant(Scalar(-1) / Scalar(48)) +
             x * (Jet<Scalar>::constant(Scalar(1) / Scalar(3840)) +
                  x * Jet<Scalar>::constant(Scalar(-1) / Scalar(645120))));
  }
  return {w, s * phi[0], s * phi[1], s * phi[2]};
}

/// Orientation q(φ)·q_ref and the world-frame angular velocity ω, acceleration ω̇ and jerk ω̈ of
/// R(t) = exp([φ(t)]×) R_ref, from φ and its derivatives (columns 0…3 of `phi`). ω = 2 q̇ q̄,
/// exact because the jets carry the derivatives through the exponential.
template <typename Scalar>
void rotation_derivatives(const Eigen::Matrix<Scalar, 3, 4>& phi,
                          const Eigen::Quaternion<Scalar>& q_ref, Eigen::Quaternion<Scalar>& q,
                          Eigen::Matrix<Scalar, 3, 1>& omega, Eigen::Matrix<Scalar, 3, 1>& alpha,
                          Eigen::Matrix<Scalar, 3, 1>& zeta) noexcept {
  std::array<Jet<Scalar>, 3> f;
  for (int i = 0; i < 3; ++i)
    f[static_cast<std::size_t>(i)] =
        Jet<Scalar>::from_derivatives(phi(i, 0), phi(i, 1), phi(i, 2), phi(i, 3));
  const QuatJet<Scalar> e = quat_exp(f);
  const QuatJet<Scalar> w = e.derivative() * e.conjugate();  // ω/2 as a jet to order 2
  const Eigen::Quaternion<Scalar> qe(e.w.c[0], e.x.c[0], e.y.c[0], e.z.c[0]);
  q = qe * q_ref;  // unit to rounding; exactly q_ref at φ = 0
  omega = Scalar(2) * Eigen::Matrix<Scalar, 3, 1>(w.x.c[0], w.y.c[0], w.z.c[0]);
  alpha = Scalar(2) * Eigen::Matrix<Scalar, 3, 1>(w.x.c[1], w.y.c[1], w.z.c[1]);
  zeta = Scalar(4) * Eigen::Matrix<Scalar, 3, 1>(w.x.c[2], w.y.c[2], w.z.c[2]);
}

}  // namespace ergohand::detail
