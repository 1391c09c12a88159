// SPDX-License-Identifier: BSD-3-Clause
// Tests of arm_model.hpp: the anatomical checks of docs/model.md §2–§3 on both arms, FK at q = 0,
// the carrying angle, left/right mirroring, proper segment rotations, and every Jacobian
// against central finite differences in float and double.
#include <ergohand/arm_model.hpp>
#include "helpers/approx.hpp"
#include "helpers/errors.hpp"
#include "helpers/finite_difference.hpp"
#include "helpers/fixtures.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <type_traits>

using namespace ergohand;
using Catch::Matchers::Contains;
using Eigen::Matrix3d;
using ergohand::test::error_of;
using ergohand::test::IsApprox;
using ergohand::test::max_abs_diff;
using ergohand::test::measured_right_arm;

namespace {

constexpr Segment kSegments[] = {Segment::Trunk, Segment::UpperArm, Segment::Forearm,
                                 Segment::Hand};
constexpr Side kSides[] = {Side::Right, Side::Left};

/// Tolerance for quantities computed once in Scalar (no differencing).
template <typename S>
double tol() {
  return std::is_same<S, float>::value ? 2e-6 : 1e-13;
}

template <typename S>
ArmFrames<S> fk(const ArmModel<S>& m, const JointVector<S>& q) {
  ArmFrames<S> f;
  forward_kinematics(m, q, f);
  return f;
}

/// M = diag(1, −1, 1): the reflection through B's xz-plane.
template <typename S>
Matrix3<S> mirror() {
  return Vector3<S>(S(1), S(-1), S(1)).asDiagonal();
}

/// +1 towards the person's left, seen from the arm: the medial (towards the body) y sign.
double medial(Side side) { return side == Side::Right ? 1.0 : -1.0; }

/// Palm direction in the hand frame: +y for a right hand, −y for a left hand.
template <typename S>
Vector3<S> palm_in_hand(Side side) {
  return Vector3<S>(S(0), S(medial(side)), S(0));
}

template <typename S>
Vector3<S> unit(const Vector3<S>& v) {
  return v.normalized();
}

template <typename S>
Matrix3<S> rot_y(double deg) {
  return Eigen::AngleAxis<S>(S(deg_to_rad(deg)), Vector3<S>::UnitY()).toRotationMatrix();
}

template <typename S>
Matrix3<S> rot_x(double rad) {
  return Eigen::AngleAxis<S>(S(rad), Vector3<S>::UnitX()).toRotationMatrix();
}

template <typename S>
Anthropometry<S> for_side(const Anthropometry<S>& right, Side side) {
  return side == Side::Right ? right : right.mirrored();
}

template <typename S>
JointVector<S> random_posture(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  JointVector<S> q;
  for (int i = 0; i < kNumJoints; ++i) q(i) = S(u(rng));
  return q;
}

template <typename S>
JointVector<S> posture_deg(std::initializer_list<std::pair<Joint, double>> entries) {
  JointVector<S> q = JointVector<S>::Zero();
  for (const auto& e : entries) q(index(e.first)) = S(deg_to_rad(e.second));
  return q;
}

template <typename S>
Vector3<S> vee(const Matrix3<S>& W) {
  return Vector3<S>(W(2, 1), W(0, 2), W(1, 0));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Anatomical checks (docs/model.md §2–§3), right arm and the mirrored left arm.

TEST_CASE("anatomical checks of docs/model.md §3 hold on both arms", "[arm_model][anatomy]") {
  using S = double;
  const double t = 1e-12;
  for (Side side : kSides) {
    CAPTURE(to_string(side));
    const Anthropometryd a = from_stature(1.83, side);
    const ArmModeld m = make_arm_model(a, side);
    const double med = medial(side), lat = -med;
    const double l_up = 0.186 * 1.83, l_fore = 0.146 * 1.83;

    SECTION("q = 0: the arm hangs along -z, palm towards the thigh, thumb forward") {
      const auto f = fk(m, JointVectord::Zero().eval());
      const Vector3d sh = landmark(f, Landmark::Shoulder), el = landmark(f, Landmark::Elbow),
                     wr = landmark(f, Landmark::Wrist);
      CHECK_THAT(landmark(f, Landmark::L5S1), IsApprox(Vector3d::Zero(), 0.0));
      CHECK_THAT(sh, IsApprox(a.shoulder_from_l5, t));
      CHECK_THAT((el - sh).eval(), IsApprox(Vector3d(0, 0, -l_up), t));
      CHECK_THAT((wr - el).eval(), IsApprox(Vector3d(0, 0, -l_fore), t));
      const Matrix3d R_H = f.segment_rotation[3];
      CHECK_THAT((R_H * palm_in_hand<S>(side)).eval(), IsApprox(Vector3d(0, med, 0), t));
      CHECK_THAT(R_H.col(0), IsApprox(Vector3d::UnitX(), t));                      // thumb forward
      CHECK_THAT((-R_H.col(2)).eval(), IsApprox((-Vector3d::UnitZ()).eval(), t));  // fingers down
    }
    SECTION("q3 = 90 deg: the upper arm points forward (+x)") {
      const auto f = fk(m, posture_deg<S>({{Joint::ShoulderFlexion, 90}}));
      const Vector3d up = landmark(f, Landmark::Elbow) - landmark(f, Landmark::Shoulder);
      CHECK_THAT(up, IsApprox(Vector3d(l_up, 0, 0), t));
      const Vector3d fore = landmark(f, Landmark::Wrist) - landmark(f, Landmark::Elbow);
      CHECK_THAT(fore, IsApprox(Vector3d(l_fore, 0, 0), t));
      CHECK_THAT(landmark(f, Landmark::Shoulder), IsApprox(a.shoulder_from_l5, t));
    }
    SECTION("q3 = -30 deg (extension): the upper arm swings backwards") {
      const auto f = fk(m, posture_deg<S>({{Joint::ShoulderFlexion, -30}}));
      const Vector3d up = landmark(f, Landmark::Elbow) - landmark(f, Landmark::Shoulder);
      CHECK_THAT(up, IsApprox(Vector3d(-l_up * 0.5, 0, -l_up * std::sqrt(0.75)), t));
    }
    SECTION("q2 = 90 deg: the upper arm points sideways, away from the body") {
      const auto f = fk(m, posture_deg<S>({{Joint::ShoulderAbduction, 90}}));
      const Vector3d up = landmark(f, Landmark::Elbow) - landmark(f, Landmark::Shoulder);
      CHECK_THAT(up, IsApprox(Vector3d(0, lat * l_up, 0), t));
      // Right arm: −y, left arm: +y.
      CHECK(up.y() * (side == Side::Right ? -1.0 : 1.0) > 0.9 * l_up);
    }
    SECTION("q1 = 30 deg: the shoulder moves forward and down, the trunk tilts rigidly") {
      const auto f = fk(m, posture_deg<S>({{Joint::TrunkFlexion, 30}}));
      const Vector3d sh = landmark(f, Landmark::Shoulder);
      const double h = a.shoulder_from_l5.z();
      CHECK(sh.x() > 0.1);
      CHECK(sh.z() < h - 0.01);
      CHECK_THAT(sh, IsApprox(Vector3d(h * 0.5, a.shoulder_from_l5.y(), h * std::sqrt(0.75)), t));
      CHECK_THAT(landmark(f, Landmark::L5S1), IsApprox(Vector3d::Zero(), 0.0));
      for (Segment s : kSegments)
        CHECK_THAT(f.segment_rotation[static_cast<std::size_t>(s)], IsApprox(rot_y<S>(30), t));
      const Vector3d up = landmark(f, Landmark::Elbow) - sh;
      CHECK_THAT(up, IsApprox((rot_y<S>(30) * Vector3d(0, 0, -l_up)).eval(), t));
    }
    SECTION("q5 = 90 deg: the forearm points forward, thumb up, palm medial") {
      const auto f = fk(m, posture_deg<S>({{Joint::ElbowFlexion, 90}}));
      const Vector3d fore = landmark(f, Landmark::Wrist) - landmark(f, Landmark::Elbow);
      CHECK_THAT(fore, IsApprox(Vector3d(l_fore, 0, 0), t));
      const Matrix3d R_H = f.segment_rotation[3];
      CHECK_THAT(R_H.col(0), IsApprox(Vector3d::UnitZ(), t));  // thumb up
      CHECK_THAT((R_H * palm_in_hand<S>(side)).eval(), IsApprox(Vector3d(0, med, 0), t));
      CHECK_THAT((-R_H.col(2)).eval(), IsApprox(Vector3d::UnitX(), t));  // fingers forward
      // The upper arm does not move.
      CHECK_THAT(f.segment_rotation[1], IsApprox(Matrix3d::Identity(), t));
    }
    SECTION("q5 = 90 deg, then q4 = 45 deg: the forearm swings towards the belly") {
      const auto f =
          fk(m, posture_deg<S>({{Joint::ElbowFlexion, 90}, {Joint::ShoulderInternalRotation, 45}}));
      const Vector3d fore = unit<S>(landmark(f, Landmark::Wrist) - landmark(f, Landmark::Elbow));
      const double c = std::sqrt(0.5);
      CHECK_THAT(fore, IsApprox(Vector3d(c, med * c, 0), t));
      // Right arm: towards +y, left arm: towards −y.
      CHECK(fore.y() * (side == Side::Right ? 1.0 : -1.0) > 0.7);
      // The elbow stays put: internal rotation is about the upper arm's long axis.
      CHECK_THAT(landmark(f, Landmark::Elbow),
                 IsApprox(landmark(fk(m, JointVectord::Zero().eval()), Landmark::Elbow), t));
    }
    SECTION("q6 = 90 deg at q5 = 90 deg turns the palm down, thumb medial") {
      const auto f =
          fk(m, posture_deg<S>({{Joint::ElbowFlexion, 90}, {Joint::ForearmPronation, 90}}));
      const Matrix3d R_H = f.segment_rotation[3];
      CHECK_THAT((R_H * palm_in_hand<S>(side)).eval(), IsApprox(Vector3d(0, 0, -1), t));
      CHECK_THAT(R_H.col(0), IsApprox(Vector3d(0, med, 0), t));
      CHECK_THAT((-R_H.col(2)).eval(), IsApprox(Vector3d::UnitX(), t));
      // Pronation turns the forearm about its own axis: the wrist does not move.
      const Vector3d fore = landmark(f, Landmark::Wrist) - landmark(f, Landmark::Elbow);
      CHECK_THAT(fore, IsApprox(Vector3d(l_fore, 0, 0), t));
      // Supination turns it up.
      const auto g =
          fk(m, posture_deg<S>({{Joint::ElbowFlexion, 90}, {Joint::ForearmPronation, -90}}));
      CHECK_THAT((g.segment_rotation[3] * palm_in_hand<S>(side)).eval(),
                 IsApprox(Vector3d(0, 0, 1), t));
    }
    SECTION("q7 > 0 moves the fingers towards the palm (palmar flexion)") {
      for (double deg : {10.0, 30.0, 60.0}) {
        CAPTURE(deg);
        const double r = deg_to_rad(deg);
        const auto f = fk(m, posture_deg<S>({{Joint::WristFlexion, deg}}));
        const Vector3d fingers = -f.segment_rotation[3].col(2);
        CHECK_THAT(fingers, IsApprox(Vector3d(0, med * std::sin(r), -std::cos(r)), t));
        CHECK_THAT(landmark(f, Landmark::Wrist),
                   IsApprox(landmark(fk(m, JointVectord::Zero().eval()), Landmark::Wrist), t));
        // Also with the elbow at 90 deg: fingers from forward towards the (medial) palm.
        const auto g =
            fk(m, posture_deg<S>({{Joint::ElbowFlexion, 90}, {Joint::WristFlexion, deg}}));
        CHECK_THAT((-g.segment_rotation[3].col(2)).eval(),
                   IsApprox(Vector3d(std::cos(r), med * std::sin(r), 0), t));
      }
    }
    SECTION("q8 > 0 moves the fingers towards the thumb (radial deviation)") {
      for (double deg : {10.0, 25.0}) {
        CAPTURE(deg);
        const double r = deg_to_rad(deg);
        const auto f = fk(m, posture_deg<S>({{Joint::WristDeviation, deg}}));
        CHECK_THAT((-f.segment_rotation[3].col(2)).eval(),
                   IsApprox(Vector3d(std::sin(r), 0, -std::cos(r)), t));
        const auto g =
            fk(m, posture_deg<S>({{Joint::ElbowFlexion, 90}, {Joint::WristDeviation, deg}}));
        CHECK_THAT((-g.segment_rotation[3].col(2)).eval(),
                   IsApprox(Vector3d(std::cos(r), 0, std::sin(r)), t));  // thumb is up there
      }
    }
  }
}

TEST_CASE("wrist signs hold in every posture: d fingers/dq7 = palm, d fingers/dq8 = thumb",
          "[arm_model][anatomy]") {
  std::mt19937 rng(31337);
  for (Side side : kSides) {
    CAPTURE(to_string(side));
    const ArmModeld m = make_arm_model(for_side(measured_right_arm(0.2), side), side);
    for (int k = 0; k < 20; ++k) {
      JointVectord q = random_posture<double>(rng);
      q(7) = deg_to_rad(std::uniform_real_distribution<double>(-47, 27)(rng));  // ulnar..radial
      const auto fingers = [&](const JointVectord& x) -> Vector3d {
        return -fk(m, x).segment_rotation[3].col(2);
      };
      const Matrix3d R_H = fk(m, q).segment_rotation[3];
      const Vector3d thumb = R_H.col(0), palm = R_H * palm_in_hand<double>(side);
      const auto J = ergohand::test::numeric_jacobian<3>(fingers, q);
      // Deviation is the last joint: fingers rotate exactly towards the thumb.
      CHECK_THAT(J.col(7).eval(), IsApprox(thumb, 1e-7));
      // Flexion towards the palm: the palm is the deviation axis, so the rate is cos(q8).
      CHECK(J.col(6).dot(palm) > 0.0);
      CHECK(J.col(6).dot(palm) == Approx(std::cos(q(7))).margin(1e-7));
      q(7) = 0;
      const auto J0 = ergohand::test::numeric_jacobian<3>(fingers, q);
      CHECK_THAT(
          J0.col(6).eval(),
          IsApprox((fk(m, q).segment_rotation[3] * palm_in_hand<double>(side)).eval(), 1e-7));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Zero pose, carrying angle, mirroring, rotations.

TEMPLATE_TEST_CASE("FK at q = 0 reproduces the segment vectors and aligns every frame with B",
                   "[arm_model][fk]", float, double) {
  using S = TestType;
  const double t = 4 * tol<S>();
  for (Side side : kSides) {
    CAPTURE(to_string(side));
    const Anthropometry<S> a = for_side(measured_right_arm<S>(), side);
    const ArmModel<S> m = make_arm_model(a, side);
    CHECK(m.side == side);
    CHECK(m.map == JointMap::Anatomical);
    CHECK_THAT(m.anthropometry.shoulder_from_l5, IsApprox(a.shoulder_from_l5, 0.0));
    const auto f = fk(m, JointVector<S>::Zero().eval());
    const Vector3<S> sh = landmark(f, Landmark::Shoulder), el = landmark(f, Landmark::Elbow),
                     wr = landmark(f, Landmark::Wrist);
    CHECK_THAT(sh, IsApprox(a.shoulder_from_l5, t));
    CHECK_THAT((el - sh).eval(), IsApprox(a.elbow_from_shoulder, t));
    CHECK_THAT((wr - el).eval(), IsApprox(a.wrist_from_elbow, t));
    for (JointMap map : {JointMap::Anatomical, JointMap::PaperTable}) {
      CAPTURE(to_string(map));
      const auto g = fk(make_arm_model(a, side, map), JointVector<S>::Zero().eval());
      for (Segment s : kSegments) {
        CAPTURE(static_cast<int>(s));
        CHECK_THAT(g.segment_rotation[static_cast<std::size_t>(s)],
                   IsApprox(Matrix3<S>::Identity(), t));
      }
      CHECK_THAT(landmark(g, Landmark::Shoulder), IsApprox(a.shoulder_from_l5, t));
    }
    // segment_pose: the origin is the segment's proximal joint centre.
    CHECK_THAT(segment_pose(f, Segment::Trunk).translation(), IsApprox(Vector3<S>::Zero(), 0.0));
    CHECK_THAT(segment_pose(f, Segment::UpperArm).translation(), IsApprox(sh, 0.0));
    CHECK_THAT(segment_pose(f, Segment::Forearm).translation(), IsApprox(el, 0.0));
    CHECK_THAT(segment_pose(f, Segment::Hand).translation(), IsApprox(wr, 0.0));
    CHECK_THAT(hand_pose(f).matrix(), IsApprox(segment_pose(f, Segment::Hand).matrix(), 0.0));
    // "3 cm towards the palm, 8 cm below the wrist" for the right hand.
    const Vector3<S> p = hand_pose(f) * Vector3<S>(S(0), S(0.03), S(-0.08));
    CHECK_THAT((p - wr).eval(), IsApprox(Vector3<S>(S(0), S(0.03), S(-0.08)), t));
  }
}

TEMPLATE_TEST_CASE("the carrying angle tilts the forearm laterally by exactly gamma at q = 0",
                   "[arm_model][fk]", float, double) {
  using S = TestType;
  const double t = 4 * tol<S>();
  for (Side side : kSides) {
    for (double gamma_deg : {10.0, 26.0}) {
      CAPTURE(to_string(side), gamma_deg);
      const S g = S(deg_to_rad(gamma_deg));
      const ArmModel<S> m = make_arm_model(from_stature(S(1.83), side, g), side);
      const ArmModel<S> m0 = make_arm_model(from_stature(S(1.83), side), side);
      const auto f = fk(m, JointVector<S>::Zero().eval());
      const auto f0 = fk(m0, JointVector<S>::Zero().eval());
      const Vector3<S> fore = landmark(f, Landmark::Wrist) - landmark(f, Landmark::Elbow);
      const S len = S(0.146 * 1.83);
      const S lat = S(-medial(side));  // right: −y, left: +y
      using std::cos;
      using std::sin;
      CHECK_THAT(fore, IsApprox(Vector3<S>(S(0), lat * len * sin(g), -len * cos(g)), t));
      // The angle between the straight and the tilted forearm is exactly γ.
      const Vector3<S> fore0 = landmark(f0, Landmark::Wrist) - landmark(f0, Landmark::Elbow);
      using std::acos;
      CHECK(acos(fore.normalized().dot(fore0.normalized())) == Approx(g).margin(1e3 * tol<S>()));
      // Shoulder, elbow and upper arm frame are unaffected.
      CHECK_THAT(landmark(f, Landmark::Elbow), IsApprox(landmark(f0, Landmark::Elbow), t));
      CHECK_THAT(f.segment_rotation[1], IsApprox(Matrix3<S>::Identity(), t));
      // Forearm and hand frames are tilted by γ about x (right: Rx(−γ), left: Rx(+γ)).
      const Matrix3<S> Rg = rot_x<S>(double(lat) * double(g));
      CHECK_THAT(f.segment_rotation[2], IsApprox(Rg, t));
      CHECK_THAT(f.segment_rotation[3], IsApprox(Rg, t));
      CHECK_THAT((-f.segment_rotation[2].col(2) * len).eval(), IsApprox(fore, t));
    }
  }
}

TEMPLATE_TEST_CASE("left arm results are the mirror image of the right arm's",
                   "[arm_model][mirror]", float, double) {
  using S = TestType;
  const double t = 8 * tol<S>();
  const Matrix3<S> M = mirror<S>();
  std::mt19937 rng(2024);
  for (JointMap map : {JointMap::Anatomical, JointMap::PaperTable}) {
    CAPTURE(to_string(map));
    const Anthropometry<S> right = measured_right_arm<S>(S(0.3));
    const ArmModel<S> mr = make_arm_model(right, Side::Right, map);
    const ArmModel<S> ml = make_arm_model(right.mirrored(), Side::Left, map);
    for (int k = 0; k < 25; ++k) {
      const JointVector<S> q = random_posture<S>(rng);
      const auto fr = fk(mr, q), fl = fk(ml, q);
      for (int i = 0; i <= kNumJoints; ++i)
        CHECK_THAT(fl.origin[static_cast<std::size_t>(i)],
                   IsApprox((M * fr.origin[static_cast<std::size_t>(i)]).eval(), t));
      for (int i = 0; i < kNumJoints; ++i)  // axial vectors: ω → −M ω
        CHECK_THAT(fl.axis[static_cast<std::size_t>(i)],
                   IsApprox((-M * fr.axis[static_cast<std::size_t>(i)]).eval(), t));
      for (Segment s : kSegments) {
        const auto k_s = static_cast<std::size_t>(s);
        CHECK_THAT(fl.segment_rotation[k_s],
                   IsApprox((M * fr.segment_rotation[k_s] * M).eval(), t));
        // Points fixed to a segment (local offsets mirrored too) and their Jacobians.
        const Vector3<S> s_p(S(0.05), S(-0.02), S(-0.1));
        const Vector3<S> pr = segment_point(fr, s, s_p),
                         pl = segment_point(fl, s, (M * s_p).eval());
        CHECK_THAT(pl, IsApprox((M * pr).eval(), t));
        PointJacobian<S> Jr, Jl;
        point_jacobian(fr, s, pr, Jr);
        point_jacobian(fl, s, pl, Jl);
        CHECK_THAT(Jl, IsApprox((M * Jr).eval(), t));
        FrameJacobian<S> Fr, Fl;
        frame_jacobian(fr, s, pr, Fr);
        frame_jacobian(fl, s, pl, Fl);
        CHECK_THAT(Fl.template topRows<3>().eval(),
                   IsApprox((M * Fr.template topRows<3>()).eval(), t));
        CHECK_THAT(Fl.template bottomRows<3>().eval(),
                   IsApprox((-M * Fr.template bottomRows<3>()).eval(), t));
      }
      const Isometry3<S> Hr = hand_pose(fr), Hl = hand_pose(fl);
      CHECK_THAT(Hl.translation(), IsApprox((M * Hr.translation()).eval(), t));
      CHECK_THAT(Hl.linear(), IsApprox((M * Hr.linear() * M).eval(), t));
    }
  }
}

TEMPLATE_TEST_CASE("segment frames are proper rotations, joint axes are unit vectors",
                   "[arm_model][fk]", float, double) {
  using S = TestType;
  const double t = 8 * tol<S>();
  std::mt19937 rng(5);
  for (Side side : kSides)
    for (JointMap map : {JointMap::Anatomical, JointMap::PaperTable}) {
      const ArmModel<S> m =
          make_arm_model(for_side(measured_right_arm<S>(S(0.25)), side), side, map);
      for (int k = 0; k < 25; ++k) {
        const auto f = fk(m, random_posture<S>(rng));
        for (const Matrix3<S>& R : f.segment_rotation) {
          CHECK_THAT((R.transpose() * R).eval(), IsApprox(Matrix3<S>::Identity(), t));
          CHECK(double(R.determinant()) == Approx(1.0).margin(t));
        }
        for (const Vector3<S>& w : f.axis) CHECK(double(w.norm()) == Approx(1.0).margin(t));
        CHECK(all_finite(hand_pose(f).matrix()));
      }
    }
}

TEST_CASE("segment lengths are invariant under any posture", "[arm_model][fk]") {
  std::mt19937 rng(77);
  for (Side side : kSides) {
    const Anthropometryd a = for_side(measured_right_arm(0.3), side);
    const ArmModeld m = make_arm_model(a, side);
    for (int k = 0; k < 25; ++k) {
      const auto f = fk(m, random_posture<double>(rng));
      const Vector3d sh = landmark(f, Landmark::Shoulder), el = landmark(f, Landmark::Elbow),
                     wr = landmark(f, Landmark::Wrist);
      CHECK(sh.norm() == Approx(a.shoulder_from_l5.norm()).epsilon(1e-12));
      CHECK((el - sh).norm() == Approx(a.elbow_from_shoulder.norm()).epsilon(1e-12));
      CHECK((wr - el).norm() == Approx(a.wrist_from_elbow.norm()).epsilon(1e-12));
      // The trunk only rotates about the lateral axis through L5/S1.
      CHECK(sh.y() == Approx(a.shoulder_from_l5.y()).margin(1e-12));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Jacobians against central finite differences.

TEMPLATE_TEST_CASE("point_jacobian matches central differences for points on every segment",
                   "[arm_model][jacobian]", float, double) {
  using S = TestType;
  const S tol_d = ergohand::test::derivative_tolerance<S>();
  std::mt19937 rng(123);
  std::uniform_real_distribution<double> off(-0.1, 0.1);
  for (Side side : kSides)
    for (JointMap map : {JointMap::Anatomical, JointMap::PaperTable}) {
      CAPTURE(to_string(side), to_string(map));
      const ArmModel<S> m =
          make_arm_model(for_side(measured_right_arm<S>(S(0.3)), side), side, map);
      for (int k = 0; k < 6; ++k) {
        const JointVector<S> q = random_posture<S>(rng);
        const ArmFrames<S> f = fk(m, q);
        for (Segment s : kSegments) {
          CAPTURE(k, static_cast<int>(s));
          Vector3<S> s_p(S(off(rng)), S(off(rng)), S(off(rng)));
          if (s == Segment::Trunk) s_p.z() += S(0.3);  // a point on the chest
          const auto point = [&](const JointVector<S>& x) -> Vector3<S> {
            return segment_point(fk(m, x), s, s_p);
          };
          PointJacobian<S> J;
          point_jacobian(f, s, point(q), J);
          const PointJacobian<S> Jn = ergohand::test::numeric_jacobian<3>(point, q);
          CHECK(max_abs_diff(J, Jn) <= tol_d);
          for (int j = joints_moving(s); j < kNumJoints; ++j) {
            CHECK(J.col(j).isZero(S(0)));
            CHECK(Jn.col(j).norm() <= tol_d);
          }
          // The columns of the joints that do move the segment are not all zero.
          CHECK(J.leftCols(joints_moving(s)).norm() > S(0.1));
          CHECK(J.col(joints_moving(s) - 1).norm() > S(1e-3));
        }
      }
    }
}

TEST_CASE("point_hessian matches central differences of the weighted point Jacobian",
          "[arm_model][jacobian]") {
  // H = ∂²(wᵀp)/∂q² against the central differences of Jᵀw, the analytic gradient of wᵀp.
  std::mt19937 rng(321);
  std::uniform_real_distribution<double> off(-0.1, 0.1);
  for (Side side : kSides) {
    CAPTURE(to_string(side));
    const ArmModel<double> m =
        make_arm_model(for_side(measured_right_arm<double>(0.3), side), side);
    for (int k = 0; k < 6; ++k) {
      const JointVector<double> q = random_posture<double>(rng);
      for (Segment s : kSegments) {
        CAPTURE(k, static_cast<int>(s));
        const Vector3<double> s_p(off(rng), off(rng), off(rng) + 0.2);
        const Vector3<double> w(off(rng) * 10.0, off(rng) * 10.0, off(rng) * 10.0);
        const auto gradient = [&](const JointVector<double>& x) -> JointVector<double> {
          const ArmFrames<double> f = fk(m, x);
          PointJacobian<double> J;
          point_jacobian(f, s, segment_point(f, s, s_p), J);
          return J.transpose() * w;
        };
        const ArmFrames<double> f = fk(m, q);
        PointJacobian<double> J;
        point_jacobian(f, s, segment_point(f, s, s_p), J);
        JointMatrix<double> H;
        point_hessian(f, s, J, w, H);
        const JointMatrix<double> Hn = ergohand::test::numeric_jacobian<kNumJoints>(gradient, q);
        CHECK(max_abs_diff(H, Hn) <= 1e-7);
        CHECK(H.isApprox(H.transpose()));
        CHECK(H.norm() > 1e-3);
      }
    }
  }
}

TEMPLATE_TEST_CASE("Jacobians of the elbow, wrist and object points match central differences",
                   "[arm_model][jacobian]", float, double) {
  using S = TestType;
  const S tol_d = ergohand::test::derivative_tolerance<S>();
  std::mt19937 rng(456);
  const Vector3<S> H_p_obj(S(0), S(0.03), S(-0.08));
  for (Side side : kSides) {
    CAPTURE(to_string(side));
    const ArmModel<S> m = make_arm_model(for_side(measured_right_arm<S>(S(0.45)), side), side);
    for (int k = 0; k < 10; ++k) {
      const JointVector<S> q = random_posture<S>(rng);
      const ArmFrames<S> f = fk(m, q);
      const auto elbow = [&](const JointVector<S>& x) -> Vector3<S> {
        return landmark(fk(m, x), Landmark::Elbow);
      };
      const auto wrist = [&](const JointVector<S>& x) -> Vector3<S> {
        return landmark(fk(m, x), Landmark::Wrist);
      };
      const auto shoulder = [&](const JointVector<S>& x) -> Vector3<S> {
        return landmark(fk(m, x), Landmark::Shoulder);
      };
      const auto object = [&](const JointVector<S>& x) -> Vector3<S> {
        return hand_pose(fk(m, x)) * H_p_obj;
      };
      PointJacobian<S> J;
      const PointJacobian<S> Je = ergohand::test::numeric_jacobian<3>(elbow, q);
      point_jacobian(f, Segment::UpperArm, landmark(f, Landmark::Elbow), J);
      CHECK(max_abs_diff(J, Je) <= tol_d);
      point_jacobian(f, Segment::Forearm, landmark(f, Landmark::Elbow), J);  // on both
      CHECK(max_abs_diff(J, Je) <= tol_d);
      const PointJacobian<S> Jw = ergohand::test::numeric_jacobian<3>(wrist, q);
      point_jacobian(f, Segment::Forearm, landmark(f, Landmark::Wrist), J);
      CHECK(max_abs_diff(J, Jw) <= tol_d);
      point_jacobian(f, Segment::Hand, landmark(f, Landmark::Wrist), J);
      CHECK(max_abs_diff(J, Jw) <= tol_d);
      const PointJacobian<S> Js = ergohand::test::numeric_jacobian<3>(shoulder, q);
      point_jacobian(f, Segment::Trunk, landmark(f, Landmark::Shoulder), J);
      CHECK(max_abs_diff(J, Js) <= tol_d);
      const PointJacobian<S> Jo = ergohand::test::numeric_jacobian<3>(object, q);
      point_jacobian(f, Segment::Hand, (hand_pose(f) * H_p_obj).eval(), J);
      CHECK(max_abs_diff(J, Jo) <= tol_d);
      // The object moves with the wrist joints, the elbow does not.
      CHECK(Jo.col(6).norm() > S(0.02));
      CHECK(Je.template rightCols<4>().norm() <= tol_d);
    }
  }
}

TEMPLATE_TEST_CASE("frame_jacobian matches central differences of position and rotation",
                   "[arm_model][jacobian]", float, double) {
  using S = TestType;
  const S tol_d = ergohand::test::derivative_tolerance<S>();
  const S h = ergohand::test::central_step<S>();
  std::mt19937 rng(789);
  std::uniform_real_distribution<double> off(-0.1, 0.1);
  for (Side side : kSides)
    for (JointMap map : {JointMap::Anatomical, JointMap::PaperTable}) {
      CAPTURE(to_string(side), to_string(map));
      const ArmModel<S> m =
          make_arm_model(for_side(measured_right_arm<S>(S(0.2)), side), side, map);
      for (int k = 0; k < 8; ++k) {
        const JointVector<S> q = random_posture<S>(rng);
        const ArmFrames<S> f = fk(m, q);
        // FK at q ± h e_j, shared by all segments (central differences).
        std::array<ArmFrames<S>, kNumJoints> fp, fm;
        for (int j = 0; j < kNumJoints; ++j) {
          JointVector<S> qp = q, qm = q;
          qp(j) += h;
          qm(j) -= h;
          fp[static_cast<std::size_t>(j)] = fk(m, qp);
          fm[static_cast<std::size_t>(j)] = fk(m, qm);
        }
        for (Segment s : kSegments) {
          CAPTURE(k, static_cast<int>(s));
          const auto ks = static_cast<std::size_t>(s);
          const Vector3<S> s_p(S(off(rng)), S(off(rng)), S(off(rng)));
          const Vector3<S> B_p = segment_point(f, s, s_p);
          FrameJacobian<S> J;
          frame_jacobian(f, s, B_p, J);
          PointJacobian<S> Jp;
          point_jacobian(f, s, B_p, Jp);
          CHECK_THAT(J.template topRows<3>().eval(), IsApprox(Jp, 0.0));
          const Matrix3<S>& R = f.segment_rotation[ks];
          for (int j = 0; j < kNumJoints; ++j) {
            CAPTURE(j);
            const auto kj = static_cast<std::size_t>(j);
            const Vector3<S> v =
                (segment_point(fp[kj], s, s_p) - segment_point(fm[kj], s, s_p)) / (S(2) * h);
            CHECK(max_abs_diff(v, J.template block<3, 1>(0, j).eval()) <= tol_d);
            // Angular rows: skew(ω_j) = dR/dq_j · Rᵀ.
            const Matrix3<S> dR =
                (fp[kj].segment_rotation[ks] - fm[kj].segment_rotation[ks]) / (S(2) * h);
            const Matrix3<S> W = dR * R.transpose();
            CHECK(max_abs_diff((W + W.transpose()).eval(), Matrix3<S>::Zero().eval()) <= 2 * tol_d);
            CHECK(max_abs_diff(vee<S>(W), J.template block<3, 1>(3, j).eval()) <= tol_d);
            if (j >= joints_moving(s)) CHECK(J.col(j).isZero(S(0)));
          }
        }
      }
    }
}

TEMPLATE_TEST_CASE("the hand pose's angular Jacobian matches the log of relative rotations",
                   "[arm_model][jacobian]", float, double) {
  using S = TestType;
  const S tol_d = ergohand::test::derivative_tolerance<S>();
  const S h = std::is_same<S, float>::value ? S(1e-2) : S(1e-5);
  std::mt19937 rng(1011);
  const Vector3<S> H_p_obj(S(0), S(0.03), S(-0.08));
  for (Side side : kSides) {
    const ArmModel<S> m = make_arm_model(for_side(measured_right_arm<S>(S(0.3)), side), side);
    for (int k = 0; k < 10; ++k) {
      const JointVector<S> q = random_posture<S>(rng);
      const ArmFrames<S> f = fk(m, q);
      FrameJacobian<S> J;
      frame_jacobian(f, Segment::Hand, (hand_pose(f) * H_p_obj).eval(), J);
      for (int j = 0; j < kNumJoints; ++j) {
        CAPTURE(to_string(side), k, j);
        JointVector<S> qp = q, qm = q;
        qp(j) += h;
        qm(j) -= h;
        const Matrix3<S> Rrel =
            hand_pose(fk(m, qp)).linear() * hand_pose(fk(m, qm)).linear().transpose();
        const Eigen::AngleAxis<S> aa(Rrel);
        const Vector3<S> w = aa.axis() * aa.angle() / (S(2) * h);
        CHECK(max_abs_diff(w, J.template block<3, 1>(3, j).eval()) <= tol_d);
        const Vector3<S> v =
            (hand_pose(fk(m, qp)) * H_p_obj - hand_pose(fk(m, qm)) * H_p_obj) / (S(2) * h);
        CHECK(max_abs_diff(v, J.template block<3, 1>(0, j).eval()) <= tol_d);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// cast, paper map, construction errors.

TEST_CASE("ArmModel::cast<float> gives the same FK within float tolerance", "[arm_model]") {
  std::mt19937 rng(8);
  for (Side side : kSides)
    for (JointMap map : {JointMap::Anatomical, JointMap::PaperTable}) {
      const ArmModeld md = make_arm_model(for_side(measured_right_arm(0.3), side), side, map);
      const ArmModel<float> mf = md.cast<float>();
      CHECK(mf.side == side);
      CHECK(mf.map == map);
      CHECK(mf.anthropometry.carrying_angle == 0.3f);
      for (std::size_t i = 0; i < mf.dh().size(); ++i) {
        CHECK(mf.dh()[i].a == Approx(md.dh()[i].a).margin(1e-7));
        CHECK(mf.dh()[i].alpha == Approx(md.dh()[i].alpha).margin(1e-6));
        CHECK(mf.dh()[i].sign == float(md.dh()[i].sign));
      }
      for (int k = 0; k < 25; ++k) {
        const JointVectord q = random_posture<double>(rng);
        const auto fd = fk(md, q);
        const auto ff = fk(mf, q.cast<float>().eval());
        for (std::size_t i = 0; i < fd.origin.size(); ++i)
          CHECK(max_abs_diff(ff.origin[i].cast<double>().eval(), fd.origin[i]) < 2e-6);
        for (std::size_t s = 0; s < 4; ++s)
          CHECK(max_abs_diff(ff.segment_rotation[s].cast<double>().eval(), fd.segment_rotation[s]) <
                4e-6);
      }
    }
}

TEST_CASE("PaperTable map: elbow 90 deg, all else 0, points the forearm sideways",
          "[arm_model][paper]") {
  // docs/model.md §3.3: this is why the library's default map departs from the printed table.
  for (Side side : kSides) {
    CAPTURE(to_string(side));
    const Anthropometryd a = from_stature(1.83, side);
    const JointVectord q = posture_deg<double>({{Joint::ElbowFlexion, 90}});
    const auto fp = fk(make_arm_model(a, side, JointMap::PaperTable), q);
    const Vector3d fore = landmark(fp, Landmark::Wrist) - landmark(fp, Landmark::Elbow);
    CHECK(std::abs(fore.y()) > 0.99 * fore.norm());
    CHECK(std::abs(fore.x()) < 1e-9);
    const auto fa = fk(make_arm_model(a, side, JointMap::Anatomical), q);
    const Vector3d fore_a = landmark(fa, Landmark::Wrist) - landmark(fa, Landmark::Elbow);
    CHECK(fore_a.x() > 0.99 * fore_a.norm());
    // Both maps agree for the trunk and the shoulder position.
    CHECK_THAT(landmark(fp, Landmark::Elbow), IsApprox(landmark(fa, Landmark::Elbow), 1e-12));
  }
  // With the printed signs, positive q3 is extension: the arm swings backwards.
  const auto f = fk(make_arm_model(from_stature(1.83), Side::Right, JointMap::PaperTable),
                    posture_deg<double>({{Joint::ShoulderFlexion, 30}}));
  CHECK((landmark(f, Landmark::Elbow) - landmark(f, Landmark::Shoulder)).x() < -0.1);
}

TEST_CASE("make_arm_model rejects invalid anthropometry with the field name",
          "[arm_model][error]") {
  const Anthropometryd right = measured_right_arm(0.1);
  auto e = error_of([&] { (void)make_arm_model(right, Side::Left); });
  REQUIRE(e);
  CHECK(e->field() == "shoulder_from_l5");
  CHECK_THAT(e->reason(), Contains("wrong side for a left arm"));
  e = error_of([&] { (void)make_arm_model(right.mirrored(), Side::Right); });
  REQUIRE(e);
  CHECK_THAT(e->reason(), Contains("wrong side for a right arm"));
  Anthropometryd bad = right;
  bad.wrist_from_elbow.setZero();
  e = error_of([&] { (void)make_arm_model(bad); });
  REQUIRE(e);
  CHECK(e->field() == "wrist_from_elbow");
  CHECK(e->reason() == "length must be positive");
  bad = right;
  bad.carrying_angle = deg_to_rad(50.0);
  CHECK_THROWS_WITH(make_arm_model(bad), Contains("carrying_angle: 0.872665 rad is outside"));
  CHECK_NOTHROW(make_arm_model(right));
  CHECK_NOTHROW(make_arm_model(right.mirrored(), Side::Left, JointMap::PaperTable));
}

TEST_CASE("segment corrections are exact signed permutations; FK's column picks equal R * C",
          "[arm_model][fk]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (const JointMap map : {JointMap::Anatomical, JointMap::PaperTable}) {
    for (const Side side : {Side::Right, Side::Left}) {
      Anthropometryd a = from_stature(1.70, side);
      a.carrying_angle = deg_to_rad(12.0);
      const ArmModeld m = make_arm_model(a, side, map);
      REQUIRE(m.corrections_are_permutations());
      for (const Matrix3d& C : m.segment_correction()) {
        CHECK((C.cwiseAbs() * Eigen::Vector3d::Ones()).isApprox(Eigen::Vector3d::Ones()));
        CHECK(C.cwiseAbs().maxCoeff() == 1.0);
        CHECK((C.transpose() * C - Matrix3d::Identity()).norm() == 0.0);
      }
      // The same corrections through the 3 × 3 product.
      const ArmModeld general = detail::ArmModelBuilder::with_general_corrections(m);
      REQUIRE_FALSE(general.corrections_are_permutations());
      for (int k = 0; k < 50; ++k) {
        JointVectord q;
        for (int i = 0; i < kNumJoints; ++i) q(i) = u(rng);
        ArmFrames<double> picked, multiplied;
        forward_kinematics(m, q, picked);
        forward_kinematics(general, q, multiplied);
        for (std::size_t s = 0; s < 4; ++s)
          CHECK(max_abs_diff(picked.segment_rotation[s], multiplied.segment_rotation[s]) <= 1e-15);
      }
    }
  }
}

TEST_CASE("ArmModel's derived chain can be read but not written", "[arm_model]") {
  ArmModeld m = make_arm_model(from_stature(1.75));
  // Every accessor of the derived chain returns a const reference (or a value), even on a
  // non-const model: only make_arm_model writes the chain.
  STATIC_REQUIRE(std::is_const_v<std::remove_reference_t<decltype(m.dh())>>);
  STATIC_REQUIRE(std::is_const_v<std::remove_reference_t<decltype(m.cos_alpha())>>);
  STATIC_REQUIRE(std::is_const_v<std::remove_reference_t<decltype(m.sin_alpha())>>);
  STATIC_REQUIRE(std::is_const_v<std::remove_reference_t<decltype(m.segment_correction())>>);
  STATIC_REQUIRE(std::is_const_v<std::remove_reference_t<decltype(m.correction_pick())>>);
  STATIC_REQUIRE(std::is_same_v<decltype(m.corrections_are_permutations()), bool>);
  // The accessors read what the builder derived from the inputs.
  const auto table = arm_dh_table(m.anthropometry, m.map);
  for (std::size_t i = 0; i < table.size(); ++i) {
    CHECK(m.dh()[i].a == table[i].a);
    CHECK(m.dh()[i].alpha == table[i].alpha);
    CHECK(m.cos_alpha()[i] == std::cos(table[i].alpha));
    CHECK(m.sin_alpha()[i] == std::sin(table[i].alpha));
  }
}

TEST_CASE("forward_kinematics takes a dynamic-size q of 8 entries like a fixed one",
          "[arm_model][fk]") {
  // A dynamic-size q of another length is a precondition violation, caught by ERGOHAND_ASSERT
  // in debug builds (a fixed-size one of another length does not compile).
  const ArmModeld m = make_arm_model(from_stature(1.75));
  const JointVectord q = deg_to_rad((JointVectord() << 10, 20, 30, 10, 80, -20, 15, 5).finished());
  const Eigen::VectorXd qd = q;
  ArmFrames<double> fixed, dynamic;
  forward_kinematics(m, q, fixed);
  forward_kinematics(m, qd, dynamic);
  for (std::size_t k = 0; k < fixed.origin.size(); ++k) CHECK(fixed.origin[k] == dynamic.origin[k]);
  for (std::size_t s = 0; s < 4; ++s)
    CHECK(fixed.segment_rotation[s] == dynamic.segment_rotation[s]);
}
