// SPDX-License-Identifier: BSD-3-Clause
// Tests of task.hpp: the polytope task region, boxes in B and in the robot frame, axis parsing
// and validate(Task).
#include <ergohand/task.hpp>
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
using ergohand::test::tol;

namespace {

template <typename S>
Vector3<S> random_point(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return Vector3<S>(S(u(rng)), S(u(rng)), S(u(rng)));
}

template <typename S>
Isometry3<S> random_transform(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Quaternion<S> r(S(n(rng)), S(n(rng)), S(n(rng)), S(n(rng)));
  r.normalize();
  Isometry3<S> T = Isometry3<S>::Identity();
  T.linear() = r.toRotationMatrix();
  T.translation() = random_point<S>(rng, -1, 1);
  return T;
}

}  // namespace

TEMPLATE_TEST_CASE("add_halfspace normalises rows: margins are distances in metres",
                   "[task][region]", float, double) {
  using S = TestType;
  TaskRegion<S> r;
  CHECK(r.empty());
  CHECK(r.size() == 0);
  CHECK(r.contains(Vector3<S>(S(100), S(-3), S(7))));   // no face: everything is inside
  r.add_halfspace(Vector3<S>(S(0), S(0), S(4)), S(2));  // 4 z ≤ 2  ⇔  z ≤ 0.5
  CHECK_FALSE(r.empty());
  CHECK(r.size() == 1);
  CHECK_THAT(r.normal(0), IsApprox(Vector3<S>::UnitZ(), tol<S>()));
  CHECK(r.offset(0) == Approx(0.5).margin(tol<S>()));
  CHECK(r.margin(0, Vector3<S>(S(1), S(2), S(0.2))) == Approx(0.3).margin(tol<S>()));
  CHECK(r.margin(0, Vector3<S>(S(0), S(0), S(0.7))) == Approx(-0.2).margin(tol<S>()));

  r.add_halfspace(Vector3<S>(S(3), S(4), S(0)), S(10));  // (0.6, 0.8, 0)·x ≤ 2
  CHECK_THAT(r.normal(1), IsApprox(Vector3<S>(S(0.6), S(0.8), S(0)), tol<S>()));
  CHECK(r.offset(1) == Approx(2.0).margin(tol<S>()));
  std::mt19937 rng(1);
  for (int k = 0; k < 100; ++k) {
    const Vector3<S> x = random_point<S>(rng, -3, 3);
    // The margin is the signed Euclidean distance to the face's plane.
    const S d = S(2) - Vector3<S>(S(0.6), S(0.8), S(0)).dot(x);
    CHECK(r.margin(1, x) == Approx(d).margin(10 * tol<S>()));
    CHECK(r.normal(1).norm() == Approx(1.0).margin(tol<S>()));
    CHECK(r.contains(x) == (r.margin(0, x) >= S(0) && r.margin(1, x) >= S(0)));
  }
  // Tolerance of contains.
  const Vector3<S> just_out(S(0), S(0), S(0.501));
  CHECK_FALSE(r.contains(just_out));
  CHECK(r.contains(just_out, S(0.01)));
  CHECK(r.contains(Vector3<S>(S(0), S(0), S(0.5))));  // on the face is inside
}

TEMPLATE_TEST_CASE("add_halfspace rejects zero or non-finite data and a full region",
                   "[task][region][error]", float, double) {
  using S = TestType;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  SECTION("zero normal") {
    TaskRegion<S> r;
    r.add_halfspace(Vector3<S>::UnitX(), S(1));
    const auto e = error_of([&] { r.add_halfspace(Vector3<S>::Zero(), S(1)); });
    REQUIRE(e);
    CHECK(e->field() == "task.region.halfspaces[1]");
    CHECK(e->reason() == "normal vector is zero");
    CHECK(r.size() == 1);  // nothing was added
  }
  SECTION("non-finite normal or offset") {
    TaskRegion<S> r;
    for (int k = 0; k < 3; ++k) {
      Vector3<S> n = Vector3<S>::UnitZ();
      n(k) = nan;
      CHECK_THROWS_WITH(r.add_halfspace(n, S(0)), "task.region.halfspaces[0]: must be finite");
      n(k) = inf;
      CHECK_THROWS_WITH(r.add_halfspace(n, S(0)), "task.region.halfspaces[0]: must be finite");
    }
    CHECK_THROWS_WITH(r.add_halfspace(Vector3<S>::UnitZ(), nan),
                      "task.region.halfspaces[0]: must be finite");
    CHECK_THROWS_WITH(r.add_halfspace(Vector3<S>::UnitZ(), -inf),
                      "task.region.halfspaces[0]: must be finite");
    CHECK(r.empty());
  }
  SECTION("more than kMaxFaces halfspaces") {
    STATIC_REQUIRE(TaskRegion<S>::kMaxFaces == 16);
    TaskRegion<S> r;
    for (int i = 0; i < TaskRegion<S>::kMaxFaces; ++i)
      REQUIRE_NOTHROW(r.add_halfspace(Vector3<S>::UnitX(), S(i)));
    CHECK(r.size() == TaskRegion<S>::kMaxFaces);
    const auto e = error_of([&] { r.add_halfspace(Vector3<S>::UnitY(), S(1)); });
    REQUIRE(e);
    CHECK(e->field() == "task.region.halfspaces[16]");
    CHECK(e->reason() == "a region holds at most 16 halfspaces");
    CHECK(r.size() == TaskRegion<S>::kMaxFaces);
  }
}

TEMPLATE_TEST_CASE("box_region: contains and margins", "[task][region]", float, double) {
  using S = TestType;
  const Vector3<S> lo(S(0.3), S(-0.45), S(-0.1)), hi(S(0.7), S(0.05), S(0.4));
  const TaskRegion<S> r = box_region(lo, hi);
  REQUIRE(r.size() == 6);
  const Vector3<S> c = (lo + hi) / S(2);
  CHECK(r.contains(c));
  // Margins at the centre are the half-widths of the box.
  const Vector3<S> half = (hi - lo) / S(2);
  int faces_per_axis[3] = {0, 0, 0};
  for (int i = 0; i < 6; ++i) {
    Eigen::Index axis = 0;
    r.normal(i).cwiseAbs().maxCoeff(&axis);
    CHECK(std::abs(r.normal(i)(axis)) == S(1));  // axis-aligned unit normals
    ++faces_per_axis[axis];
    CHECK(r.margin(i, c) == Approx(half(axis)).margin(tol<S>()));
  }
  CHECK(faces_per_axis[0] == 2);
  CHECK(faces_per_axis[1] == 2);
  CHECK(faces_per_axis[2] == 2);
  std::mt19937 rng(2);
  for (int k = 0; k < 500; ++k) {
    const Vector3<S> x = random_point<S>(rng, -1, 1);
    const bool inside = (x.array() >= lo.array()).all() && (x.array() <= hi.array()).all();
    CHECK(r.contains(x) == inside);
    // The smallest margin is the distance to the nearest face (signed).
    S m = std::numeric_limits<S>::max();
    for (int i = 0; i < r.size(); ++i) m = std::min(m, r.margin(i, x));
    const S expected = std::min((x - lo).minCoeff(), (hi - x).minCoeff());
    CHECK(m == Approx(expected).margin(tol<S>()));
  }
  // A degenerate (flat) box is allowed: y_obj = y_task as a region.
  const TaskRegion<S> flat =
      box_region(Vector3<S>(S(0), S(0.1), S(0)), Vector3<S>(S(1), S(0.1), S(1)));
  CHECK(flat.contains(Vector3<S>(S(0.5), S(0.1), S(0.5))));
  CHECK_FALSE(flat.contains(Vector3<S>(S(0.5), S(0.11), S(0.5))));
}

TEMPLATE_TEST_CASE("box_region names the axis when min > max", "[task][region][error]", float,
                   double) {
  using S = TestType;
  const char* axes[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    CAPTURE(k);
    Vector3<S> lo = Vector3<S>::Zero(), hi = Vector3<S>::Ones();
    lo(k) = S(2);
    const auto e = error_of([&] { (void)box_region(lo, hi); });
    REQUIRE(e);
    CHECK(e->field() == "task.region.box_min[" + std::to_string(k) + "]");
    CHECK_THAT(e->reason(), Contains("the region is empty"));
    CHECK_THAT(e->reason(), Contains(std::string(axes[k]) + " min 2 m exceeds max 1 m"));
  }
  CHECK_THROWS_WITH(box_region(Vector3<S>(S(0), S(0), S(0.5)), Vector3<S>(S(1), S(1), S(0.25))),
                    "task.region.box_min[2]: the region is empty: z min 0.5 m exceeds max 0.25 m");
  Vector3<S> bad = Vector3<S>::Zero();
  bad(1) = std::numeric_limits<S>::quiet_NaN();
  CHECK_THROWS_WITH(box_region(bad, Vector3<S>::Ones().eval()),
                    "task.region.box_min: must be finite");
  CHECK_THROWS_WITH(box_region(Vector3<S>::Zero().eval(), bad),
                    "task.region.box_max: must be finite");
}

TEMPLATE_TEST_CASE("box_region_in_robot_frame: x_B inside iff R_T_B x_B is in the robot box",
                   "[task][region]", float, double) {
  using S = TestType;
  std::mt19937 rng(3);
  const Vector3<S> R_lo(S(0.3), S(-0.4), S(0.1)), R_hi(S(0.8), S(0.3), S(0.7));
  for (int t = 0; t < 20; ++t) {
    const Isometry3<S> R_T_B = random_transform<S>(rng);
    const TaskRegion<S> r = box_region_in_robot_frame(R_T_B, R_lo, R_hi);
    REQUIRE(r.size() == 6);
    const Isometry3<S> B_T_R = R_T_B.inverse();
    int inside_count = 0;
    for (int k = 0; k < 200; ++k) {
      // Sample in R around the box so that both outcomes occur, then express in B.
      const Vector3<S> x_R = random_point<S>(rng, -0.2, 1.0);
      const Vector3<S> x_B = B_T_R * x_R;
      const Vector3<S> y = R_T_B * x_B;
      const bool in_robot_box =
          (y.array() >= R_lo.array()).all() && (y.array() <= R_hi.array()).all();
      // Points within rounding distance of a face may go either way.
      const S to_face =
          std::min((y - R_lo).cwiseAbs().minCoeff(), (R_hi - y).cwiseAbs().minCoeff());
      if (to_face < S(1e-4)) continue;
      CAPTURE(t, k);
      CHECK(r.contains(x_B) == in_robot_box);
      inside_count += in_robot_box ? 1 : 0;
      // Rows stay normalised, so margins are distances in metres in B as well as in R.
      S m = std::numeric_limits<S>::max();
      for (int i = 0; i < r.size(); ++i) m = std::min(m, r.margin(i, x_B));
      const S expected = std::min((y - R_lo).minCoeff(), (R_hi - y).minCoeff());
      CHECK(m == Approx(expected).margin(1e3 * tol<S>()));
    }
    CHECK(inside_count > 5);
    CHECK(inside_count < 195);
    for (int i = 0; i < r.size(); ++i)
      CHECK(r.normal(i).norm() == Approx(1.0).margin(10 * tol<S>()));
  }
  // Identity calibration: the same as box_region.
  const TaskRegion<S> id = box_region_in_robot_frame(Isometry3<S>::Identity(), R_lo, R_hi);
  const TaskRegion<S> b = box_region(R_lo, R_hi);
  for (int i = 0; i < 6; ++i) {
    CHECK_THAT(id.normal(i), IsApprox(b.normal(i), 0.0));
    CHECK(id.offset(i) == b.offset(i));
  }
  // Errors: a non-finite calibration, an empty box.
  Isometry3<S> bad = Isometry3<S>::Identity();
  bad.translation().x() = std::numeric_limits<S>::quiet_NaN();
  CHECK_THROWS_WITH(box_region_in_robot_frame(bad, R_lo, R_hi),
                    "task.region.R_T_B: must be finite");
  CHECK_THROWS_WITH(box_region_in_robot_frame(Isometry3<S>::Identity(), R_hi, R_lo),
                    Contains("the region is empty: x min 0.8 m exceeds max 0.3 m"));
}

TEST_CASE("parse_axis accepts x, y, z and names the field otherwise", "[task]") {
  CHECK(parse_axis("x") == Axis::X);
  CHECK(parse_axis("y") == Axis::Y);
  CHECK(parse_axis("z") == Axis::Z);
  for (Axis a : {Axis::X, Axis::Y, Axis::Z}) CHECK(parse_axis(to_string(a)) == a);
  auto e = error_of([] { (void)parse_axis("w"); });
  REQUIRE(e);
  CHECK(e->field() == "task.equality.axis");
  CHECK(e->reason() == "unknown axis 'w' (expected x, y or z)");
  for (const char* bad : {"", "X", "xy", " y"}) {
    CAPTURE(bad);
    CHECK_THROWS_WITH(parse_axis(bad), Contains("unknown axis"));
  }
  e = error_of([] { (void)parse_axis("q", "config.task.axis"); });
  REQUIRE(e);
  CHECK(e->field() == "config.task.axis");
  CHECK(std::string(e->what()) == "config.task.axis: unknown axis 'q' (expected x, y or z)");
}

TEMPLATE_TEST_CASE("validate(Task) names the offending field", "[task][error]", float, double) {
  using S = TestType;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  Task<S> good;
  good.region = box_region(Vector3<S>(S(0.2), S(-0.5), S(0)), Vector3<S>(S(0.8), S(0.1), S(0.5)));
  good.equality = CoordinateEquality<S>{Axis::Y, S(-0.2)};
  good.object_in_hand = Vector3<S>(S(0), S(0.03), S(-0.08));
  REQUIRE(validate(good).ok());
  // The defaults are the paper's distances.
  CHECK(Task<S>{}.d_safe == S(0.20));
  CHECK(Task<S>{}.d_elbow == S(0.25));
  CHECK_FALSE(Task<S>{}.equality.has_value());

  SECTION("empty region") {
    const Validation v = validate(Task<S>{});
    CHECK(v.field == "task.region");
    CHECK(v.reason == "the region is empty (no halfspace given)");
  }
  SECTION("negative or non-finite d_safe") {
    for (S bad : {S(-0.01), nan, std::numeric_limits<S>::infinity()}) {
      Task<S> t = good;
      t.d_safe = bad;
      const Validation v = validate(t);
      CHECK(v.field == "task.d_safe");
      CHECK(v.reason == "must be finite and non-negative");
    }
    Task<S> t = good;
    t.d_safe = S(0);
    CHECK(validate(t).ok());
  }
  SECTION("negative or non-finite d_elbow") {
    for (S bad : {S(-1), nan}) {
      Task<S> t = good;
      t.d_elbow = bad;
      const Validation v = validate(t);
      CHECK(v.field == "task.d_elbow");
      CHECK(v.reason == "must be finite and non-negative");
    }
  }
  SECTION("NaN object_in_hand") {
    for (int k = 0; k < 3; ++k) {
      Task<S> t = good;
      t.object_in_hand(k) = nan;
      const Validation v = validate(t);
      CHECK(v.field == "task.object_in_hand");
      CHECK(v.reason == "must be finite");
    }
  }
  SECTION("NaN equality value") {
    Task<S> t = good;
    t.equality->value = nan;
    const Validation v = validate(t);
    CHECK(v.field == "task.equality.value");
    CHECK(v.reason == "must be finite");
    CHECK_THROWS_WITH(v.throw_if_invalid(), "task.equality.value: must be finite");
    t.equality.reset();  // no equality: nothing to check
    CHECK(validate(t).ok());
  }
  SECTION("implausible sizes: distances over 2 m, faces or the equality over 10 m from B") {
    Task<S> t = good;
    t.d_safe = S(2.5);
    Validation v = validate(t);
    CHECK(v.field == "task.d_safe");
    CHECK(v.reason == "2.5 m is outside the plausible range [0, 2] m");
    t.d_safe = S(2);  // inclusive
    CHECK(validate(t).ok());
    t = good;
    t.d_elbow = S(1e9);
    v = validate(t);
    CHECK(v.field == "task.d_elbow");
    CHECK(v.reason == "1e+09 m is outside the plausible range [0, 2] m");
    t = good;
    t.equality->value = S(-20);
    v = validate(t);
    CHECK(v.field == "task.equality.value");
    CHECK(v.reason == "-20 m is outside the plausible range [-10, 10] m");
    t = good;
    t.object_in_hand = Vector3<S>(S(0), S(0), S(-1.5));
    v = validate(t);
    CHECK(v.field == "task.object_in_hand");
    CHECK(v.reason == "length 1.5 m is outside the plausible range [0, 1] m");
    // The edges of the quick test (squared norm below 0.99 m^2) agree with the full one.
    t = good;
    t.object_in_hand = Vector3<S>(S(0), S(0), S(-0.999));
    CHECK(validate(t).ok());
    t.object_in_hand = Vector3<S>(S(0), S(0), S(-1.000001));
    CHECK(validate(t).field == "task.object_in_hand");
    t.object_in_hand = Vector3<S>(S(0), S(1e30), S(0));  // its square overflows a float
    CHECK(validate(t).reason == "length 1e+30 m is outside the plausible range [0, 1] m");
    t = good;
    t.region.add_halfspace(Vector3<S>(S(0), S(0), S(2)), S(40));  // z ≤ 20 m: face 6
    v = validate(t);
    CHECK(v.field == "task.region.halfspaces[6]");
    CHECK(v.reason == "offset 20 m is outside the plausible range [-10, 10] m");
    t = good;
    t.region.add_halfspace(Vector3<S>(S(1), S(0), S(0)), S(1e30));
    CHECK(validate(t).field == "task.region.halfspaces[6]");
  }
}
