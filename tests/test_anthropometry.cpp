// SPDX-License-Identifier: BSD-3-Clause
// Tests of anthropometry.hpp: stature ratios, mirroring, presets, cast and validation.
#include <ergohand/anthropometry.hpp>
#include "helpers/approx.hpp"
#include "helpers/errors.hpp"
#include "helpers/fixtures.hpp"

#include <catch2/catch.hpp>

#include <limits>
#include <random>
#include <type_traits>

using namespace ergohand;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using ergohand::test::error_of;
using ergohand::test::IsApprox;

namespace {

template <typename S>
double tol() {
  return std::is_same<S, float>::value ? 1e-6 : 1e-14;
}

/// The shared measured right arm (helpers/fixtures.hpp) with a carrying angle of 12°.
Anthropometryd measured_right_arm() { return test::measured_right_arm(deg_to_rad(12.0)); }

}  // namespace

TEMPLATE_TEST_CASE("from_stature uses the Drillis & Contini ratios of docs/model.md §7",
                   "[anthropometry]", float, double) {
  using S = TestType;
  for (double H : {1.58, 1.70, 1.83, 2.0}) {
    CAPTURE(H);
    const Anthropometry<S> a = from_stature(S(H), Side::Right);
    const double t = tol<S>();
    CHECK_THAT(a.shoulder_from_l5, IsApprox(Vector3<S>(S(0), S(-0.1295 * H), S(0.26 * H)), t));
    CHECK_THAT(a.elbow_from_shoulder, IsApprox(Vector3<S>(S(0), S(0), S(-0.186 * H)), t));
    CHECK_THAT(a.wrist_from_elbow, IsApprox(Vector3<S>(S(0), S(0), S(-0.146 * H)), t));
    CHECK(a.hand_length == Approx(0.108 * H).margin(t));
    CHECK(a.carrying_angle == S(0));
    CHECK(validate(a, Side::Right).ok());
  }
  CHECK(StatureRatios::kUpperArm == 0.186);
  CHECK(StatureRatios::kForearm == 0.146);
  CHECK(StatureRatios::kHand == 0.108);
  CHECK(StatureRatios::kBiacromialWidth == 0.259);
  CHECK(StatureRatios::kL5ToShoulderHeight == 0.26);
  // The carrying angle is passed through.
  const Anthropometry<S> g = from_stature(S(1.75), Side::Right, deg_to_rad(S(15)));
  CHECK(g.carrying_angle == deg_to_rad(S(15)));
}

TEMPLATE_TEST_CASE("the left arm from stature is the mirror image of the right one",
                   "[anthropometry]", float, double) {
  using S = TestType;
  const Anthropometry<S> r = from_stature(S(1.83), Side::Right, S(0.2));
  const Anthropometry<S> l = from_stature(S(1.83), Side::Left, S(0.2));
  const Vector3<S> m(S(1), S(-1), S(1));
  CHECK_THAT(l.shoulder_from_l5, IsApprox(r.shoulder_from_l5.cwiseProduct(m).eval(), 0.0));
  CHECK_THAT(l.elbow_from_shoulder, IsApprox(r.elbow_from_shoulder.cwiseProduct(m).eval(), 0.0));
  CHECK_THAT(l.wrist_from_elbow, IsApprox(r.wrist_from_elbow.cwiseProduct(m).eval(), 0.0));
  CHECK(l.hand_length == r.hand_length);
  CHECK(l.carrying_angle == r.carrying_angle);  // γ is anatomical, not mirrored
  CHECK(l.shoulder_from_l5.y() > S(0));
  CHECK(r.shoulder_from_l5.y() < S(0));
  CHECK(validate(l, Side::Left).ok());
  CHECK_FALSE(validate(l, Side::Right).ok());
  CHECK_FALSE(validate(r, Side::Left).ok());
}

TEST_CASE("mirrored flips every y component and nothing else, and is an involution",
          "[anthropometry]") {
  const Anthropometryd a = measured_right_arm();
  const Anthropometryd m = a.mirrored();
  CHECK_THAT(m.shoulder_from_l5, IsApprox(Vector3d(0.031, 0.198, 0.452), 0.0));
  CHECK_THAT(m.elbow_from_shoulder, IsApprox(Vector3d(0.018, -0.012, -0.301), 0.0));
  CHECK_THAT(m.wrist_from_elbow, IsApprox(Vector3d(0.042, 0.027, -0.248), 0.0));
  CHECK(m.hand_length == a.hand_length);
  CHECK(m.carrying_angle == a.carrying_angle);
  const Anthropometryd back = m.mirrored();
  CHECK_THAT(back.shoulder_from_l5, IsApprox(a.shoulder_from_l5, 0.0));
  CHECK_THAT(back.elbow_from_shoulder, IsApprox(a.elbow_from_shoulder, 0.0));
  CHECK_THAT(back.wrist_from_elbow, IsApprox(a.wrist_from_elbow, 0.0));
  CHECK(validate(a, Side::Right).ok());
  CHECK(validate(m, Side::Left).ok());
}

TEMPLATE_TEST_CASE("presets are the paper's subjects, 1.83 m and 1.58 m", "[anthropometry]", float,
                   double) {
  using S = TestType;
  for (Side side : {Side::Right, Side::Left}) {
    CAPTURE(to_string(side));
    const Anthropometry<S> tall = paper_subject_183<S>(side);
    const Anthropometry<S> small = paper_subject_158<S>(side);
    const Anthropometry<S> tall_ref = from_stature(S(1.83), side);
    const Anthropometry<S> small_ref = from_stature(S(1.58), side);
    CHECK_THAT(tall.shoulder_from_l5, IsApprox(tall_ref.shoulder_from_l5, 0.0));
    CHECK_THAT(tall.elbow_from_shoulder, IsApprox(tall_ref.elbow_from_shoulder, 0.0));
    CHECK_THAT(tall.wrist_from_elbow, IsApprox(tall_ref.wrist_from_elbow, 0.0));
    CHECK_THAT(small.shoulder_from_l5, IsApprox(small_ref.shoulder_from_l5, 0.0));
    CHECK_THAT(small.elbow_from_shoulder, IsApprox(small_ref.elbow_from_shoulder, 0.0));
    CHECK_THAT(small.wrist_from_elbow, IsApprox(small_ref.wrist_from_elbow, 0.0));
    // Absolute values, so a wrong stature in the preset is caught.
    CHECK(tall.elbow_from_shoulder.norm() == Approx(0.186 * 1.83).margin(tol<S>()));
    CHECK(small.elbow_from_shoulder.norm() == Approx(0.186 * 1.58).margin(tol<S>()));
    CHECK(tall.wrist_from_elbow.norm() == Approx(0.146 * 1.83).margin(tol<S>()));
    CHECK(small.hand_length == Approx(0.108 * 1.58).margin(tol<S>()));
    CHECK(tall.carrying_angle == S(0));
    CHECK(validate(tall, side).ok());
    CHECK(validate(small, side).ok());
  }
  // Default side is the right arm.
  CHECK(paper_subject_183().shoulder_from_l5.y() < 0.0);
  CHECK(paper_subject_158().shoulder_from_l5.y() < 0.0);
}

TEST_CASE("cast<float> converts every field", "[anthropometry]") {
  const Anthropometryd a = measured_right_arm();
  const Anthropometry<float> f = a.cast<float>();
  STATIC_REQUIRE(std::is_same<decltype(f.shoulder_from_l5), Vector3<float>>::value);
  CHECK_THAT(f.shoulder_from_l5, IsApprox(a.shoulder_from_l5.cast<float>(), 0.0));
  CHECK_THAT(f.elbow_from_shoulder, IsApprox(a.elbow_from_shoulder.cast<float>(), 0.0));
  CHECK_THAT(f.wrist_from_elbow, IsApprox(a.wrist_from_elbow.cast<float>(), 0.0));
  CHECK(f.hand_length == static_cast<float>(a.hand_length));
  CHECK(f.carrying_angle == static_cast<float>(a.carrying_angle));
  const Anthropometryd back = f.cast<double>();
  CHECK_THAT(back.wrist_from_elbow, IsApprox(a.wrist_from_elbow, 1e-7));
  CHECK(back.carrying_angle == Approx(a.carrying_angle).epsilon(1e-7));
}

TEST_CASE("validate(Anthropometry) names the field and the reason", "[anthropometry][error]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Anthropometryd good = measured_right_arm();
  REQUIRE(validate(good, Side::Right).ok());
  REQUIRE(validate(good.mirrored(), Side::Left).ok());

  SECTION("non-finite segment vectors") {
    struct Case {
      Vector3d Anthropometryd::*member;
      const char* field;
    };
    for (const Case c : {Case{&Anthropometryd::shoulder_from_l5, "shoulder_from_l5"},
                         Case{&Anthropometryd::elbow_from_shoulder, "elbow_from_shoulder"},
                         Case{&Anthropometryd::wrist_from_elbow, "wrist_from_elbow"}})
      for (int k = 0; k < 3; ++k)
        for (double bad : {nan, inf, -inf}) {
          Anthropometryd a = good;
          (a.*c.member)(k) = bad;
          CAPTURE(c.field, k, bad);
          const Validation v = validate(a, Side::Right);
          CHECK(v.field == c.field);
          CHECK(v.reason == "must be finite");
        }
  }
  SECTION("zero-length segment vectors") {
    Anthropometryd a = good;
    a.elbow_from_shoulder.setZero();
    Validation v = validate(a, Side::Right);
    CHECK(v.field == "elbow_from_shoulder");
    CHECK(v.reason == "length must be positive");
    a = good;
    a.wrist_from_elbow.setZero();
    v = validate(a, Side::Right);
    CHECK(v.field == "wrist_from_elbow");
    CHECK(v.reason == "length must be positive");
    a = good;
    a.shoulder_from_l5.setZero();
    v = validate(a, Side::Right);
    CHECK(v.field == "shoulder_from_l5");
    CHECK(v.reason == "length must be positive");
    // A default-constructed Anthropometry is invalid (all zero), first field first.
    CHECK(validate(Anthropometryd{}, Side::Right).field == "shoulder_from_l5");
  }
  SECTION("shoulder on the wrong side for the arm") {
    Validation v = validate(good, Side::Left);
    CHECK(v.field == "shoulder_from_l5");
    CHECK_THAT(v.reason, Contains("wrong side for a left arm"));
    CHECK_THAT(v.reason, Contains("y = -0.198 m"));
    v = validate(good.mirrored(), Side::Right);
    CHECK(v.field == "shoulder_from_l5");
    CHECK_THAT(v.reason, Contains("wrong side for a right arm"));
    CHECK_THAT(v.reason, Contains("right: y < 0, left: y > 0"));
    // A shoulder exactly on the midline belongs to neither side.
    Anthropometryd mid = good;
    mid.shoulder_from_l5.y() = 0.0;
    CHECK(validate(mid, Side::Right).field == "shoulder_from_l5");
    CHECK(validate(mid, Side::Left).field == "shoulder_from_l5");
  }
  SECTION("hand length") {
    for (double bad : {-0.01, nan, inf}) {
      Anthropometryd a = good;
      a.hand_length = bad;
      CAPTURE(bad);
      const Validation v = validate(a, Side::Right);
      CHECK(v.field == "hand_length");
      CHECK(v.reason == "must be finite and non-negative");
    }
    Anthropometryd a = good;
    a.hand_length = 0.0;  // informative only: zero is allowed
    CHECK(validate(a, Side::Right).ok());
  }
  SECTION("carrying angle must lie in [-30, 30] deg, reported in rad") {
    for (double deg : {30.5, -30.5, 45.0, 60.0, -90.0}) {
      Anthropometryd a = good;
      a.carrying_angle = deg_to_rad(deg);
      CAPTURE(deg);
      const Validation v = validate(a, Side::Right);
      CHECK(v.field == "carrying_angle");
      CHECK_THAT(v.reason, Contains("rad is outside the plausible range [-0.523599, 0.523599] rad "
                                    "(|carrying_angle| <= 30 deg)"));
    }
    Anthropometryd a = good;
    a.carrying_angle = nan;
    CHECK(validate(a, Side::Right).field == "carrying_angle");
    a.carrying_angle = deg_to_rad(30.0);
    CHECK(validate(a, Side::Right).ok());
    a.carrying_angle = deg_to_rad(-30.0);
    CHECK(validate(a, Side::Right).ok());
    a.carrying_angle = deg_to_rad(60.0);
    CHECK_THAT(validate(a, Side::Right).reason, StartsWith("1.0472 rad is outside"));
  }
  SECTION("segment vectors longer than 1 m are not a person (a 1000 km arm)") {
    struct Case {
      Vector3d Anthropometryd::*member;
      const char* field;
    };
    for (const Case c : {Case{&Anthropometryd::shoulder_from_l5, "shoulder_from_l5"},
                         Case{&Anthropometryd::elbow_from_shoulder, "elbow_from_shoulder"},
                         Case{&Anthropometryd::wrist_from_elbow, "wrist_from_elbow"}}) {
      Anthropometryd a = good;
      (a.*c.member) *= 1e6 / (a.*c.member).norm();
      CAPTURE(c.field);
      const Validation v = validate(a, Side::Right);
      CHECK(v.field == c.field);
      CHECK(v.reason == "length 1e+06 m exceeds the plausible 1 m");
      (a.*c.member) *= 1.0 / 1e6;  // exactly 1 m is still plausible
      CHECK(validate(a, Side::Right).ok());
    }
    Anthropometryd a = good;
    a.elbow_from_shoulder = {0.0, 0.0, -1e200};
    CHECK(validate(a, Side::Right).reason == "length 1e+200 m exceeds the plausible 1 m");
  }
  SECTION("lengths at the edges of the quick test (squared norms in (0, 0.99) m^2) agree") {
    Anthropometryd a = good;
    a.wrist_from_elbow = {0.0, 0.0, -1e-200};  // its square underflows to 0: still positive
    CHECK(validate(a, Side::Right).ok());
    a.wrist_from_elbow = {0.0, 0.0, -0.999};  // above the quick test's bound, below 1 m
    CHECK(validate(a, Side::Right).ok());
    a.wrist_from_elbow = {0.0, 0.0, -1.0 - 1e-12};
    CHECK(validate(a, Side::Right).field == "wrist_from_elbow");
    a.wrist_from_elbow = {0.0, std::numeric_limits<double>::infinity(), -0.2};
    CHECK(validate(a, Side::Right).reason == "must be finite");
  }
  SECTION("hand length above 0.5 m") {
    Anthropometryd a = good;
    a.hand_length = 0.7;
    const Validation v = validate(a, Side::Right);
    CHECK(v.field == "hand_length");
    CHECK(v.reason == "0.7 m is outside the plausible range [0, 0.5] m");
    a.hand_length = 0.5;
    CHECK(validate(a, Side::Right).ok());
  }
}

TEST_CASE("from_stature rejects implausible statures and carrying angles",
          "[anthropometry][error]") {
  for (double H : {0.0, -1.7, 0.49, 2.51, 2.8, 3.5, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()}) {
    CAPTURE(H);
    const auto e = error_of([&] { (void)from_stature(H); });
    REQUIRE(e);
    CHECK(e->field() == "stature");
    CHECK_THAT(e->reason(), Contains("m is outside the plausible range [0.5, 2.5] m"));
  }
  CHECK_THROWS_WITH(from_stature(3.5), Contains("stature: 3.5 m is outside"));
  CHECK_THROWS_WITH(from_stature(0.3f, Side::Left), Contains("stature"));
  CHECK_NOTHROW(from_stature(0.5));
  CHECK_NOTHROW(from_stature(2.5, Side::Left));

  const auto e = error_of([] { (void)from_stature(1.83, Side::Right, deg_to_rad(45.0)); });
  REQUIRE(e);
  CHECK(e->field() == "carrying_angle");
  CHECK_THAT(e->reason(), Contains("0.785398 rad is outside the plausible range"));
  CHECK_THROWS_WITH(from_stature(1.83, Side::Left, deg_to_rad(50.0)),
                    Contains("carrying_angle: 0.872665 rad is outside"));
  CHECK_NOTHROW(from_stature(1.83, Side::Left, deg_to_rad(26.0)));
}

TEST_CASE("validate accepts random plausible arms of either side", "[anthropometry]") {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> u(-0.05, 0.05), len(0.2, 0.4), g(-0.52, 0.52);
  for (int k = 0; k < 200; ++k) {
    Anthropometryd a;
    a.shoulder_from_l5 = {u(rng), -len(rng) / 2, len(rng) + 0.2};
    a.elbow_from_shoulder = {u(rng), u(rng), -len(rng)};
    a.wrist_from_elbow = {u(rng), u(rng), -len(rng)};
    a.hand_length = len(rng) / 2;
    a.carrying_angle = g(rng);
    CHECK(validate(a, Side::Right).ok());
    CHECK(validate(a.mirrored(), Side::Left).ok());
    CHECK_FALSE(validate(a, Side::Left).ok());
  }
}
