// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Fixtures shared by several test files: a measured arm, tolerances per Scalar, random
/// joint vectors and postures written in degrees.
#pragma once

#include <ergohand/anthropometry.hpp>
#include <ergohand/types.hpp>

#include <random>
#include <type_traits>

namespace ergohand::test {

/// Tolerance for a quantity computed once in Scalar S (no differencing): `float_tol` for
/// float, `double_tol` for double.
template <typename S>
constexpr double tol(double float_tol = 2e-6, double double_tol = 1e-14) {
  return std::is_same<S, float>::value ? float_tol : double_tol;
}

/// A valid right arm with every vector component non-zero [m], carrying angle `gamma` [rad].
template <typename S>
Anthropometry<S> measured_right_arm(S gamma = S(0)) {
  Anthropometry<S> a;
  a.shoulder_from_l5 = Vector3<S>(S(0.031), S(-0.198), S(0.452));
  a.elbow_from_shoulder = Vector3<S>(S(0.018), S(0.012), S(-0.301));
  a.wrist_from_elbow = Vector3<S>(S(0.042), S(-0.027), S(-0.248));
  a.hand_length = S(0.19);
  a.carrying_angle = gamma;
  return a;
}

/// A joint vector with every entry uniform in [lo, hi).
template <typename S>
JointVector<S> random_vector(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  JointVector<S> v;
  for (int i = 0; i < kNumJoints; ++i) v(i) = S(u(rng));
  return v;
}

/// A posture given in degrees (q1 … q8, docs/model.md §2), in radians.
template <typename S = double>
JointVector<S> deg(double a, double b, double c, double d, double e, double f, double g, double h) {
  JointVectord v;
  v << a, b, c, d, e, f, g, h;
  return deg_to_rad(v).cast<S>();
}

}  // namespace ergohand::test
