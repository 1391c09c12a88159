// SPDX-License-Identifier: BSD-3-Clause
// Tests of types.hpp: joint names, unit helpers, all_finite, scaled_norm, Error and Validation.
#include <ergohand/detail/assert.hpp>
#include <ergohand/types.hpp>
#include "helpers/approx.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <type_traits>

using namespace ergohand;
using Catch::Matchers::Contains;
using ergohand::test::IsApprox;

TEST_CASE("joint_name names every joint in docs/model.md §2 order and 'unknown' out of range",
          "[types]") {
  const char* expected[kNumJoints] = {
      "trunk_flexion", "shoulder_abduction", "shoulder_flexion", "shoulder_internal_rotation",
      "elbow_flexion", "forearm_pronation",  "wrist_flexion",    "wrist_deviation"};
  STATIC_REQUIRE(kNumJoints == 8);
  for (int i = 0; i < kNumJoints; ++i) {
    CAPTURE(i);
    CHECK(std::string(joint_name(i)) == expected[i]);
    CHECK(std::string(joint_name(static_cast<Joint>(i))) == expected[i]);
    CHECK(index(static_cast<Joint>(i)) == i);
  }
  CHECK(std::string(joint_name(-1)) == "unknown");
  CHECK(std::string(joint_name(kNumJoints)) == "unknown");
  CHECK(std::string(joint_name(1000)) == "unknown");
  // The enum is the joint order of docs/model.md §2.
  CHECK(index(Joint::TrunkFlexion) == 0);
  CHECK(index(Joint::ShoulderAbduction) == 1);
  CHECK(index(Joint::ShoulderFlexion) == 2);
  CHECK(index(Joint::ShoulderInternalRotation) == 3);
  CHECK(index(Joint::ElbowFlexion) == 4);
  CHECK(index(Joint::ForearmPronation) == 5);
  CHECK(index(Joint::WristFlexion) == 6);
  CHECK(index(Joint::WristDeviation) == 7);
  // Usable in constant expressions.
  static_assert(joint_name(4)[0] == 'e', "joint_name is constexpr");
}

TEST_CASE("to_string of sides and axes, segment joint counts", "[types]") {
  CHECK(std::string(to_string(Side::Right)) == "right");
  CHECK(std::string(to_string(Side::Left)) == "left");
  CHECK(std::string(to_string(Axis::X)) == "x");
  CHECK(std::string(to_string(Axis::Y)) == "y");
  CHECK(std::string(to_string(Axis::Z)) == "z");
  CHECK(joints_moving(Segment::Trunk) == 1);
  CHECK(joints_moving(Segment::UpperArm) == 4);
  CHECK(joints_moving(Segment::Forearm) == 6);
  CHECK(joints_moving(Segment::Hand) == 8);
}

TEMPLATE_TEST_CASE("deg_to_rad and rad_to_deg on scalars", "[types][units]", float, double) {
  using S = TestType;
  const double tol = std::is_same<S, float>::value ? 1e-6 : 1e-15;
  CHECK(kPi<S> == S(3.14159265358979323846264338327950288L));
  CHECK(deg_to_rad(S(0)) == S(0));
  CHECK(deg_to_rad(S(180)) == Approx(kPi<S>).epsilon(tol));
  CHECK(deg_to_rad(S(90)) == Approx(kPi<S> / S(2)).epsilon(tol));
  CHECK(deg_to_rad(S(-45)) == Approx(-kPi<S> / S(4)).epsilon(tol));
  CHECK(rad_to_deg(kPi<S>) == Approx(S(180)).epsilon(tol));
  CHECK(rad_to_deg(S(1)) == Approx(S(57.29577951308232)).epsilon(tol));
  CHECK(std::is_same<decltype(deg_to_rad(S(1))), S>::value);
  CHECK(std::is_same<decltype(rad_to_deg(S(1))), S>::value);
  static_assert(deg_to_rad(S(0)) == S(0), "constexpr");
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> u(-720, 720);
  for (int k = 0; k < 100; ++k) {
    const S d = S(u(rng));
    CHECK(rad_to_deg(deg_to_rad(d)) == Approx(d).epsilon(tol).margin(tol));
  }
}

TEMPLATE_TEST_CASE("deg_to_rad and rad_to_deg on vectors", "[types][units]", float, double) {
  using S = TestType;
  const double tol = std::is_same<S, float>::value ? 1e-5 : 1e-13;
  JointVector<S> deg;
  deg << S(0), S(90), S(-90), S(180), S(45), S(-30), S(360), S(1);
  const JointVector<S> rad = deg_to_rad(deg);
  for (int i = 0; i < kNumJoints; ++i) CHECK(rad(i) == Approx(deg_to_rad(deg(i))).margin(tol));
  CHECK(rad(1) == Approx(kPi<S> / S(2)).margin(tol));
  CHECK_THAT(rad_to_deg(rad), IsApprox(deg, 1e3 * tol));
  // Works on any Eigen expression and keeps the size.
  const Vector3<S> v = deg_to_rad(Vector3<S>(S(180), S(0), S(-180)));
  CHECK_THAT(v, IsApprox(Vector3<S>(kPi<S>, S(0), -kPi<S>), tol));
  const auto m = rad_to_deg((Matrix3<S>::Identity() * kPi<S>).eval());
  CHECK_THAT(m, IsApprox((Matrix3<S>::Identity() * S(180)).eval(), 1e3 * tol));
}

TEMPLATE_TEST_CASE("all_finite detects NaN and infinities anywhere", "[types]", float, double) {
  using S = TestType;
  Matrix3<S> m = Matrix3<S>::Constant(S(1.5));
  CHECK(all_finite(m));
  CHECK(all_finite(JointVector<S>::Zero()));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      for (S bad : {std::numeric_limits<S>::quiet_NaN(), std::numeric_limits<S>::infinity(),
                    -std::numeric_limits<S>::infinity()}) {
        Matrix3<S> b = m;
        b(r, c) = bad;
        CAPTURE(r, c, bad);
        CHECK_FALSE(all_finite(b));
      }
  // Largest finite values are finite.
  CHECK(all_finite(Vector3<S>::Constant(std::numeric_limits<S>::max())));
  // Works on expressions and blocks.
  Matrix3<S> b = m;
  b(2, 2) = std::numeric_limits<S>::quiet_NaN();
  CHECK(all_finite(b.template topLeftCorner<2, 2>()));
  CHECK_FALSE(all_finite(b.col(2)));
  CHECK_FALSE(all_finite(b.array() * S(2)));
}

TEMPLATE_TEST_CASE("scaled_norm is the norm, without overflow or underflow", "[types]", float,
                   double) {
  using S = TestType;
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 200; ++k) {
    const Vector3<S> v(S(u(rng)), S(u(rng)), S(u(rng)));
    CHECK(scaled_norm(v) == Approx(v.norm()).epsilon(4 * std::numeric_limits<S>::epsilon()));
  }
  CHECK(scaled_norm(Vector3<S>(Vector3<S>::Zero())) == S(0));
  const S huge = std::numeric_limits<S>::max() / S(4), tiny = std::numeric_limits<S>::denorm_min();
  CHECK(Vector3<S>(huge, huge, S(0)).norm() == std::numeric_limits<S>::infinity());  // overflows
  CHECK(scaled_norm(Vector3<S>(huge, huge, S(0))) == Approx(huge * std::sqrt(S(2))));
  CHECK(Vector3<S>(tiny, S(0), S(0)).norm() == S(0));  // underflows
  CHECK(scaled_norm(Vector3<S>(S(0), -tiny, S(0))) == tiny);
}

TEST_CASE("Error keeps field and reason and formats what() as 'field: reason'", "[types][error]") {
  const Error e("impairment.diagonal[6]", "joint 7 (wrist_flexion): 2 is outside [0, 1]");
  CHECK(e.field() == "impairment.diagonal[6]");
  CHECK(e.reason() == "joint 7 (wrist_flexion): 2 is outside [0, 1]");
  CHECK(std::string(e.what()) ==
        "impairment.diagonal[6]: joint 7 (wrist_flexion): 2 is outside [0, 1]");
  STATIC_REQUIRE(std::is_base_of<std::invalid_argument, Error>::value);
  // Catchable as std::invalid_argument with the same message.
  try {
    throw Error("a.b", "c");
  } catch (const std::invalid_argument& ia) {
    CHECK(std::string(ia.what()) == "a.b: c");
  }
  // Copies keep everything.
  const Error copy = e;
  CHECK(copy.field() == e.field());
  CHECK(copy.reason() == e.reason());
  CHECK(std::strcmp(copy.what(), e.what()) == 0);
}

TEST_CASE("Validation: ok, message and throw_if_invalid", "[types][error]") {
  SECTION("empty field means valid") {
    const Validation v{};
    CHECK(v.ok());
    CHECK(static_cast<bool>(v));
    CHECK_NOTHROW(v.throw_if_invalid());
  }
  SECTION("a field means invalid, message and Error agree") {
    const Validation v{"task.d_safe", "must be finite and non-negative"};
    CHECK_FALSE(v.ok());
    CHECK_FALSE(static_cast<bool>(v));
    CHECK(v.message() == "task.d_safe: must be finite and non-negative");
    CHECK_THROWS_AS(v.throw_if_invalid(), Error);
    CHECK_THROWS_WITH(v.throw_if_invalid(), "task.d_safe: must be finite and non-negative");
    try {
      v.throw_if_invalid();
      FAIL("throw_if_invalid did not throw");
    } catch (const Error& e) {
      CHECK(e.field() == v.field);
      CHECK(e.reason() == v.reason);
    }
  }
  SECTION("a field with an empty reason is still invalid") {
    const Validation v{"x", ""};
    CHECK_FALSE(v.ok());
    CHECK_THROWS_WITH(v.throw_if_invalid(), Contains("x: "));
  }
}

TEST_CASE("ERGOHAND_ASSERT is off under NDEBUG (Release) and on without it", "[types][asserts]") {
  int evaluated = 0;
#if defined(NDEBUG) && !defined(ERGOHAND_ENABLE_ASSERTS)
  STATIC_REQUIRE(ERGOHAND_ASSERTS_ENABLED == 0);
  // Neither evaluated nor checked: a false condition does not abort.
  ERGOHAND_ASSERT((++evaluated, false), "never checked in Release");
  CHECK(evaluated == 0);
#else
  STATIC_REQUIRE(ERGOHAND_ASSERTS_ENABLED == 1);
  ERGOHAND_ASSERT((++evaluated, true), "checked without NDEBUG");
  CHECK(evaluated == 1);
#endif
}
