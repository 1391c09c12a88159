// SPDX-License-Identifier: BSD-3-Clause
// Tests of range_of_motion.hpp: the two named tables (docs/model.md §8), validation messages and
// the impaired bounds (docs/model.md §9).
#include <ergohand/range_of_motion.hpp>
#include "helpers/approx.hpp"
#include "helpers/errors.hpp"
#include "helpers/fixtures.hpp"

#include <catch2/catch.hpp>

#include <limits>
#include <random>
#include <string>
#include <type_traits>

using namespace ergohand;
using Catch::Matchers::Contains;
using ergohand::test::error_of;
using ergohand::test::IsApprox;
using ergohand::test::random_vector;

namespace {

template <typename S>
JointVector<S> vec(std::initializer_list<double> v) {
  JointVector<S> d;
  int i = 0;
  for (double x : v) d(i++) = S(x);
  return d;
}

template <typename S>
double deg_tol() {
  return std::is_same<S, float>::value ? 1e-4 : 1e-11;
}

}  // namespace

TEMPLATE_TEST_CASE("NASA-STD-3000 table in degrees (docs/model.md §8)", "[range_of_motion]", float,
                   double) {
  using S = TestType;
  const RangeOfMotion<S> r = rom_nasa_std_3000<S>();
  // q1 trunk (AAOS) [−25, 80], q2 [−adduction 48, abduction 134], q3 [−extension 61,
  // flexion 188], q4 [−external 34, internal 97], q5 [0, 142], q6 [−supination 113,
  // pronation 77], q7 [−extension 99, flexion 90], q8 [−ulnar 47, radial 27].
  CHECK_THAT(rad_to_deg(r.lower),
             IsApprox(vec<S>({-25, -48, -61, -34, 0, -113, -99, -47}), deg_tol<S>()));
  CHECK_THAT(rad_to_deg(r.upper),
             IsApprox(vec<S>({80, 134, 188, 97, 142, 77, 90, 27}), deg_tol<S>()));
  CHECK(std::string(r.source) ==
        "NASA-STD-3000 (as commonly reproduced, unchecked against the primary document; trunk: "
        "AAOS)");
  CHECK(validate(r).ok());
  CHECK(r.lower(index(Joint::ElbowFlexion)) == S(0));
}

TEMPLATE_TEST_CASE("AAOS table in degrees (docs/model.md §8)", "[range_of_motion]", float, double) {
  using S = TestType;
  const RangeOfMotion<S> r = rom_aaos<S>();
  // q2 adduction limited by the trunk to −30°; q4 [−external 90, internal 70];
  // q6 [−80, 80]; q7 [−70, 80]; q8 [−ulnar 30, radial 20].
  CHECK_THAT(rad_to_deg(r.lower),
             IsApprox(vec<S>({-25, -30, -60, -90, 0, -80, -70, -30}), deg_tol<S>()));
  CHECK_THAT(rad_to_deg(r.upper),
             IsApprox(vec<S>({80, 180, 180, 70, 150, 80, 80, 20}), deg_tol<S>()));
  CHECK(std::string(r.source) == "AAOS (Norkin & White, Table A.1; adduction -30 deg)");
  CHECK(validate(r).ok());
  // Same thoracolumbar range in both tables.
  CHECK(r.lower(0) == rom_nasa_std_3000<S>().lower(0));
  CHECK(r.upper(0) == rom_nasa_std_3000<S>().upper(0));
}

TEST_CASE("RangeOfMotion defaults and cast", "[range_of_motion]") {
  const RangeOfMotiond d;
  CHECK_THAT(d.lower, IsApprox(JointVectord::Constant(-kPi<double>).eval(), 0.0));
  CHECK_THAT(d.upper, IsApprox(JointVectord::Constant(kPi<double>).eval(), 0.0));
  CHECK(std::string(d.source) == "custom");
  const RangeOfMotion<float> f = rom_aaos().cast<float>();
  CHECK_THAT(f.upper, IsApprox(rom_aaos<float>().upper, 1e-6));
  CHECK(std::string(f.source) == rom_aaos().source);
}

TEMPLATE_TEST_CASE("make_range_of_motion_deg converts and validates", "[range_of_motion]", float,
                   double) {
  using S = TestType;
  const JointVector<S> lo = vec<S>({-10, -20, -30, -40, 0, -60, -70, -80});
  const JointVector<S> hi = vec<S>({10, 20, 30, 40, 150, 60, 70, 80});
  const RangeOfMotion<S> r = make_range_of_motion_deg(lo, hi, "test table");
  CHECK_THAT(r.lower, IsApprox(deg_to_rad(lo), 0.0));
  CHECK_THAT(r.upper, IsApprox(deg_to_rad(hi), 0.0));
  CHECK(std::string(r.source) == "test table");
  CHECK(std::string(make_range_of_motion_deg(lo, hi).source) == "custom");
  // Equal bounds are a valid (pinned) joint.
  CHECK_NOTHROW(make_range_of_motion_deg(lo, lo));
}

TEMPLATE_TEST_CASE("validate(RangeOfMotion) names the joint", "[range_of_motion][error]", float,
                   double) {
  using S = TestType;
  SECTION("lower > upper") {
    RangeOfMotion<S> r = rom_aaos<S>();
    r.lower(4) = S(2.1);
    r.upper(4) = S(1.9);
    const Validation v = validate(r);
    CHECK(v.field == "range_of_motion[4]");
    CHECK(v.reason == "joint 5 (elbow_flexion): lower bound 2.1 rad exceeds upper bound 1.9 rad");
    // Custom field prefix.
    CHECK(validate(r, "subject.rom").field == "subject.rom[4]");
    // Through the factory, in degrees.
    JointVector<S> lo = rad_to_deg(rom_aaos<S>().lower), hi = rad_to_deg(rom_aaos<S>().upper);
    lo(4) = S(120);
    hi(4) = S(90);
    const auto e = error_of([&] { (void)make_range_of_motion_deg(lo, hi); });
    REQUIRE(e);
    CHECK(e->field() == "range_of_motion[4]");
    CHECK_THAT(e->reason(), Contains("joint 5 (elbow_flexion): lower bound 2.09"));
    CHECK_THAT(e->reason(), Contains("rad exceeds upper bound 1.57"));
  }
  SECTION("every joint is named") {
    for (int i = 0; i < kNumJoints; ++i) {
      RangeOfMotion<S> r = rom_nasa_std_3000<S>();
      std::swap(r.lower(i), r.upper(i));
      if (i == 4) r.upper(i) = S(-0.5);  // elbow lower is 0: make the swap actually invalid
      CAPTURE(i);
      const Validation v = validate(r);
      CHECK(v.field == "range_of_motion[" + std::to_string(i) + "]");
      CHECK_THAT(v.reason, Contains("joint " + std::to_string(i + 1) + " (" + joint_name(i) +
                                    "): lower bound"));
    }
  }
  SECTION("non-finite bounds") {
    for (S bad : {std::numeric_limits<S>::quiet_NaN(), std::numeric_limits<S>::infinity(),
                  -std::numeric_limits<S>::infinity()}) {
      for (bool upper : {false, true}) {
        CAPTURE(bad, upper);
        RangeOfMotion<S> r = rom_aaos<S>();
        (upper ? r.upper : r.lower)(6) = bad;
        const Validation v = validate(r);
        CHECK(v.field == "range_of_motion[6]");
        CHECK(v.reason == "joint 7 (wrist_flexion): bounds must be finite");
      }
    }
    JointVector<S> lo = JointVector<S>::Zero(), hi = JointVector<S>::Ones();
    hi(0) = std::numeric_limits<S>::quiet_NaN();
    CHECK_THROWS_WITH(make_range_of_motion_deg(lo, hi),
                      "range_of_motion[0]: joint 1 (trunk_flexion): bounds must be finite");
  }
}

TEMPLATE_TEST_CASE("impaired_bounds: W = 0 is the healthy table", "[range_of_motion][impaired]",
                   float, double) {
  using S = TestType;
  std::mt19937 rng(21);
  const S zeta = deg_to_rad(S(5));
  for (const RangeOfMotion<S>& table : {rom_nasa_std_3000<S>(), rom_aaos<S>()})
    for (int k = 0; k < 20; ++k) {
      const JointVector<S> qm = random_vector<S>(rng, -3, 3);
      const RangeOfMotion<S> r = impaired_bounds(table, impairment_none<S>(), qm, zeta);
      CHECK_THAT(r.lower, IsApprox(table.lower, 0.0));
      CHECK_THAT(r.upper, IsApprox(table.upper, 0.0));
      CHECK(std::string(r.source) == "impaired");
    }
}

TEMPLATE_TEST_CASE("impaired_bounds: W = 1 is exactly q_m +- zeta", "[range_of_motion][impaired]",
                   float, double) {
  using S = TestType;
  const RangeOfMotion<S> table = rom_nasa_std_3000<S>();
  const S zeta = deg_to_rad(S(5));
  SECTION("the paper's wrist-blocked case, q_m beyond the healthy maximum") {
    const Impairment<S> W = impairment_wrist_blocked<S>();
    JointVector<S> qm = vec<S>({0.1, 0.2, 0.3, 0.1, 1.5, 0.4, 0, 0});
    qm(6) = deg_to_rad(S(120));  // wrist flexion past the table's 90° (measurement noise)
    qm(7) = deg_to_rad(S(-60));  // ulnar deviation past the table's −47°
    const RangeOfMotion<S> r = impaired_bounds(table, W, qm, zeta);
    for (int i = 0; i < 6; ++i) {
      CHECK(r.lower(i) == table.lower(i));
      CHECK(r.upper(i) == table.upper(i));
    }
    CHECK(r.lower(6) == qm(6) - zeta);
    CHECK(r.upper(6) == qm(6) + zeta);
    CHECK(r.lower(7) == qm(7) - zeta);
    CHECK(r.upper(7) == qm(7) + zeta);
    CHECK(r.lower(6) > table.upper(6));  // really outside the healthy table
    CHECK(r.upper(7) < table.lower(7));
    CHECK(validate(r).ok());
  }
  SECTION("every joint blocked, random measured postures anywhere") {
    std::mt19937 rng(22);
    const Impairment<S> all{JointVector<S>::Ones()};
    for (int k = 0; k < 500; ++k) {
      const JointVector<S> qm = random_vector<S>(rng, -3.5, 3.5);
      const S z = k % 5 == 0 ? S(0) : S(std::uniform_real_distribution<double>(0, 0.3)(rng));
      const RangeOfMotion<S> r = impaired_bounds(table, all, qm, z);
      for (int i = 0; i < kNumJoints; ++i) {
        CAPTURE(k, i, qm(i), z);
        CHECK(r.lower(i) == qm(i) - z);
        CHECK(r.upper(i) == qm(i) + z);
      }
    }
  }
}

TEMPLATE_TEST_CASE("impaired_bounds: intermediate W interpolates per docs/model.md §9",
                   "[range_of_motion][impaired]", float, double) {
  using S = TestType;
  const RangeOfMotion<S> table = rom_aaos<S>();
  const double t = std::is_same<S, float>::value ? 2e-6 : 1e-14;
  SECTION("a hand-computed case") {
    const Impairment<S> W = make_impairment(vec<S>({0, 0, 0, 0, 0.5, 0, 0.25, 0}));
    JointVector<S> qm = JointVector<S>::Zero();
    qm(4) = deg_to_rad(S(90));
    qm(6) = deg_to_rad(S(40));
    const S zeta = deg_to_rad(S(5));
    const RangeOfMotion<S> r = impaired_bounds(table, W, qm, zeta);
    // Elbow, w = 0.5: lower = 0 + 0.5 (85° − 0) = 42.5°, upper = 150 − 0.5 (150 − 95) = 122.5°.
    CHECK(double(rad_to_deg(r.lower(4))) == Approx(42.5).margin(1e4 * t));
    CHECK(double(rad_to_deg(r.upper(4))) == Approx(122.5).margin(1e4 * t));
    // Wrist, w = 0.25: lower = −70 + 0.25 (35 + 70) = −43.75°, upper = 80 − 0.25 (80 − 45)
    // = 71.25°.
    CHECK(double(rad_to_deg(r.lower(6))) == Approx(-43.75).margin(1e4 * t));
    CHECK(double(rad_to_deg(r.upper(6))) == Approx(71.25).margin(1e4 * t));
  }
  SECTION("random W, q_m and zeta against the formula") {
    std::mt19937 rng(23);
    for (int k = 0; k < 200; ++k) {
      const Impairment<S> W{random_vector<S>(rng, 0, 1)};
      const JointVector<S> qm = random_vector<S>(rng, -3, 3);
      const S zeta = S(std::uniform_real_distribution<double>(0, 0.3)(rng));
      const RangeOfMotion<S> r = impaired_bounds(table, W, qm, zeta);
      for (int i = 0; i < kNumJoints; ++i) {
        const double w = double(W.w(i)), lo = double(table.lower(i)), hi = double(table.upper(i));
        const double m = double(qm(i)), z = double(zeta);
        CHECK(double(r.lower(i)) == Approx(lo + w * ((m - z) - lo)).margin(10 * t));
        CHECK(double(r.upper(i)) == Approx(hi - w * (hi - (m + z))).margin(10 * t));
      }
    }
  }
}

TEMPLATE_TEST_CASE("impaired_bounds: lower <= upper always holds", "[range_of_motion][impaired]",
                   float, double) {
  using S = TestType;
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> u01(0, 1), qdeg(-200, 200), zdeg(0, 20);
  for (const RangeOfMotion<S>& table : {rom_nasa_std_3000<S>(), rom_aaos<S>()})
    for (int k = 0; k < 2000; ++k) {
      Impairment<S> W;
      JointVector<S> qm;
      for (int i = 0; i < kNumJoints; ++i) {
        const int kind = (k + i) % 4;  // exact 0 and 1 as well as values in between
        W.w(i) = kind == 0 ? S(0) : kind == 1 ? S(1) : S(u01(rng));
        qm(i) = deg_to_rad(S(qdeg(rng)));
      }
      const S zeta = k % 3 == 0 ? S(0) : deg_to_rad(S(zdeg(rng)));
      const RangeOfMotion<S> r = impaired_bounds(table, W, qm, zeta);
      CAPTURE(k);
      CHECK((r.lower.array() <= r.upper.array()).all());
      CHECK(validate(r).ok());
    }
}
