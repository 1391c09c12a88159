// SPDX-License-Identifier: BSD-3-Clause
// Tests of handover_target.hpp (docs/handover.md): Eq. (1) against a case worked out by hand,
// the approach and retreat conventions, re-orthonormalisation, HandoverTargeter, the object's pose
// in the hand (task.hpp) and every bad input with its message.
#include <ergohand/handover_target.hpp>
#include "helpers/approx.hpp"
#include "helpers/errors.hpp"

#include <catch2/catch.hpp>

#include <limits>
#include <string>

using namespace ergohand;
using Catch::Matchers::Contains;
using ergohand::test::error_of;
using ergohand::test::IsApprox;

namespace {

template <typename S>
Isometry3<S> make_pose(const Matrix3<S>& R, const Vector3<S>& p) {
  Isometry3<S> T = Isometry3<S>::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

template <typename S>
Matrix3<S> rot(S angle_deg, const Vector3<S>& axis) {
  return Eigen::AngleAxis<S>(deg_to_rad(angle_deg), axis).toRotationMatrix();
}

/// The hand-computed scene (numbers in the test below).
template <typename S>
HandoverScene<S> hand_scene() {
  HandoverScene<S> s;
  s.R_T_B = make_pose<S>(rot<S>(S(180), Vector3<S>::UnitZ()), Vector3<S>(S(1), S(0), S(0)));
  s.H_T_obj = make_pose<S>(Matrix3<S>::Identity(), Vector3<S>(S(0), S(0.03), S(-0.08)));
  s.obj_T_G = make_pose<S>(rot<S>(S(-90), Vector3<S>::UnitY()), Vector3<S>(S(0), S(0), S(0.01)));
  s.approach_distance = S(0.10);
  s.retreat_distance = S(0.15);
  return s;
}

template <typename S>
Isometry3<S> hand_pose_in_b() {
  return make_pose<S>(rot<S>(S(90), Vector3<S>::UnitZ()), Vector3<S>(S(0.3), S(-0.2), S(0.1)));
}

template <typename S>
void require_proper(const Isometry3<S>& T, double tol) {
  const Matrix3<S> R = T.linear();
  CHECK_THAT((R.transpose() * R).eval(), IsApprox(Matrix3<S>::Identity(), tol));
  CHECK(R.determinant() == Approx(1.0).margin(tol));
  const Eigen::Matrix<S, 1, 4> bottom = T.matrix().row(3);
  CHECK(bottom(0) == S(0));
  CHECK(bottom(1) == S(0));
  CHECK(bottom(2) == S(0));
  CHECK(bottom(3) == S(1));
}

std::string message_of(const HandoverScened& s, const Isometry3d& B_T_H = Isometry3d::Identity()) {
  const auto e = error_of([&] { (void)handover_target(s, B_T_H); });
  return e ? e->what() : std::string("(no error)");
}

}  // namespace

TEMPLATE_TEST_CASE("handover_target: Eq. (1) against a case worked out by hand",
                   "[handover][target]", float, double) {
  using S = TestType;
  const double tol = std::is_same_v<S, float> ? 1e-5 : 1e-12;
  // The robot faces the person: R_T_B = (RotZ(180°), (1, 0, 0)), so R_p = (1 − x_B, −y_B, z_B).
  // The hand: B_T_H = (RotZ(90°), (0.3, −0.2, 0.1)): H's x is B's +y, H's y is B's −x.
  // H_p_obj = (0, 0.03, −0.08) → in B: RotZ(90°)·H_p_obj = (−0.03, 0, −0.08),
  //   B_p_obj = (0.27, −0.2, 0.02).
  // obj_T_G = (RotY(−90°), (0, 0, 0.01)), obj aligned with H: obj_p_G in B is (0, 0, 0.01),
  //   so B_p_G = (0.27, −0.2, 0.03) and R_p_G = (0.73, 0.2, 0.03).
  // Axes of G: RotY(−90°) takes z to (−1, 0, 0), x to (0, 0, 1), y to (0, 1, 0);
  //   RotZ(90°) then gives z (0, −1, 0), x (0, 0, 1), y (−1, 0, 0) in B;
  //   RotZ(180°) gives z_G = (0, 1, 0), x_G = (0, 0, 1), y_G = (1, 0, 0) in R: the gripper
  //   approaches along R's +y, fingers closing along R's x.
  // Approach (0.10 m): R_p_G − 0.10·z_G = (0.73, 0.10, 0.03); retreat (0.15 m): (0.73, 0.05, 0.03).
  const HandoverTarget<S> t = handover_target(hand_scene<S>(), hand_pose_in_b<S>());
  CHECK_THAT(t.grasp.translation(), IsApprox(Vector3<S>(S(0.73), S(0.2), S(0.03)), tol));
  CHECK_THAT(t.grasp.linear().col(0).eval(), IsApprox(Vector3<S>(S(0), S(0), S(1)), tol));
  CHECK_THAT(t.grasp.linear().col(1).eval(), IsApprox(Vector3<S>(S(1), S(0), S(0)), tol));
  CHECK_THAT(t.grasp.linear().col(2).eval(), IsApprox(Vector3<S>(S(0), S(1), S(0)), tol));
  CHECK_THAT(t.R_T_obj.translation(), IsApprox(Vector3<S>(S(0.73), S(0.2), S(0.02)), tol));
  CHECK_THAT(t.approach.translation(), IsApprox(Vector3<S>(S(0.73), S(0.10), S(0.03)), tol));
  CHECK_THAT(t.retreat.translation(), IsApprox(Vector3<S>(S(0.73), S(0.05), S(0.03)), tol));
  CHECK_THAT(t.approach.linear().eval(), IsApprox(t.grasp.linear().eval(), tol));
  CHECK_THAT(t.retreat.linear().eval(), IsApprox(t.grasp.linear().eval(), tol));
  require_proper(t.grasp, tol);
  require_proper(t.approach, tol);
  require_proper(t.retreat, tol);
}

TEST_CASE("handover_target: the approach and retreat lie behind the target along G's -z",
          "[handover][target][conventions]") {
  HandoverScened s = hand_scene<double>();
  s.R_T_B = make_pose<double>(rot<double>(37.0, Vector3d(1, 2, 3).normalized()),
                              Vector3d(0.9, -0.4, 0.2));
  s.approach_distance = 0.12;
  s.retreat_distance = 0.07;
  const HandoverTargetd t = handover_target(s, hand_pose_in_b<double>());
  const Vector3d z_G = t.grasp.linear().col(2);
  // Going from the approach pose to the target moves along +z_G (towards the object).
  CHECK_THAT((t.grasp.translation() - t.approach.translation()).eval(),
             IsApprox((0.12 * z_G).eval(), 1e-12));
  CHECK_THAT((t.grasp.translation() - t.retreat.translation()).eval(),
             IsApprox((0.07 * z_G).eval(), 1e-12));
  // In the target's own frame, the approach pose is at (0, 0, −d).
  CHECK_THAT((t.grasp.inverse() * t.approach).translation(),
             IsApprox(Vector3d(0, 0, -0.12), 1e-12));
  // The object lies ahead of the approach pose: its z in the approach frame grows.
  CHECK((t.approach.inverse() * t.R_T_obj).translation().z() >
        (t.grasp.inverse() * t.R_T_obj).translation().z());
  // The whole chain equals the plain product of the four transforms.
  const Isometry3d product = s.R_T_B * hand_pose_in_b<double>() * s.H_T_obj * s.obj_T_G;
  CHECK_THAT(t.grasp.matrix(), IsApprox(product.matrix(), 1e-12));
  // Zero back-off: approach and retreat equal the target.
  s.approach_distance = 0.0;
  s.retreat_distance = 0.0;
  const HandoverTargetd t0 = handover_target(s, hand_pose_in_b<double>());
  CHECK_THAT(t0.approach.matrix(), IsApprox(t0.grasp.matrix(), 0.0));
  CHECK_THAT(t0.retreat.matrix(), IsApprox(t0.grasp.matrix(), 0.0));
}

TEST_CASE("handover_target: slightly non-orthonormal inputs give a proper transform",
          "[handover][target]") {
  const HandoverScened exact = hand_scene<double>();
  HandoverScened s = exact;
  // Rotation blocks off by up to 3e-4 (within the 1e-3 tolerance): a rounded calibration.
  s.R_T_B.matrix()(0, 1) += 3e-4;
  s.H_T_obj.matrix().topLeftCorner<3, 3>() *= 1.0002;
  s.obj_T_G.matrix()(2, 0) -= 2e-4;
  Isometry3d B_T_H = hand_pose_in_b<double>();
  B_T_H.matrix()(1, 1) += 1e-4;
  const HandoverTargetd t = handover_target(s, B_T_H);
  require_proper(t.grasp, 1e-14);
  require_proper(t.approach, 1e-14);
  require_proper(t.retreat, 1e-14);
  require_proper(t.R_T_obj, 1e-14);
  const HandoverTargetd ref = handover_target(exact, hand_pose_in_b<double>());
  CHECK_THAT(t.grasp.matrix(), IsApprox(ref.grasp.matrix(), 1e-3));
  // orthonormalised() keeps the translation and returns a rotation that is close.
  Isometry3d M = exact.R_T_B;
  M.matrix()(0, 0) += 5e-4;
  const Isometry3d O = orthonormalised(M);
  require_proper(O, 1e-14);
  CHECK_THAT(O.translation(), IsApprox(M.translation(), 0.0));
  CHECK_THAT(O.linear().eval(), IsApprox(exact.R_T_B.linear().eval(), 5e-4));
}

TEST_CASE("HandoverTargeter: Eq. (1) to the last bit, the scene's part done once",
          "[handover][target]") {
  // A scene off orthonormal (within the tolerance), so that every orthonormalisation matters.
  HandoverScened s = hand_scene<double>();
  s.R_T_B.matrix()(0, 1) += 3e-4;
  s.H_T_obj.matrix().topLeftCorner<3, 3>() *= 1.0002;
  s.obj_T_G.matrix()(2, 0) -= 2e-4;
  const HandoverTargeter<double> targeter(s);
  for (int k = 0; k < 20; ++k) {
    Isometry3d B_T_H = make_pose<double>(rot<double>(10.0 * k, Vector3d(1, k, 2).normalized()),
                                         Vector3d(0.3, -0.2 + 0.01 * k, 0.1));
    B_T_H.matrix()(1, 1) += 1e-5 * k;
    INFO("hand pose " << k);
    // Eq. (1) written out, every factor orthonormalised, as handover_target() documents it.
    const Isometry3d R_T_obj = orthonormalised(
        Isometry3d(orthonormalised(s.R_T_B) * orthonormalised(B_T_H) * orthonormalised(s.H_T_obj)));
    const Isometry3d grasp = orthonormalised(Isometry3d(R_T_obj * orthonormalised(s.obj_T_G)));
    const HandoverTargetd t = targeter(B_T_H);
    CHECK(t.R_T_obj.matrix() == R_T_obj.matrix());
    CHECK(t.grasp.matrix() == grasp.matrix());
    CHECK(t.approach.matrix() == backed_off(grasp, s.approach_distance).matrix());
    CHECK(t.retreat.matrix() == backed_off(grasp, s.retreat_distance).matrix());
    CHECK(handover_target(s, B_T_H).grasp.matrix() == grasp.matrix());
  }
  // The scene is checked when the targeter is made, the hand pose at every call.
  HandoverScened bad = hand_scene<double>();
  bad.obj_T_G.matrix().col(0) *= -1.0;
  const auto e = error_of([&] { (void)HandoverTargeter<double>(bad); });
  REQUIRE(e);
  CHECK(std::string(e->what()) ==
        "scene.obj_T_G.rotation: not a proper rotation: its determinant is negative");
  Isometry3d far = hand_pose_in_b<double>();
  far.translation() = Vector3d(3.5, 0, 0);
  const auto f = error_of([&] { (void)targeter(far); });
  REQUIRE(f);
  CHECK(std::string(f->what()) ==
        "hand_pose.position: distance 3.5 m is outside the plausible range [0, 3] m");
}

TEST_CASE("handover_target: bad scenes and hand poses are refused with the field and reason",
          "[handover][target][error]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Isometry3d B_T_H = hand_pose_in_b<double>();
  SECTION("valid") { CHECK(message_of(hand_scene<double>(), B_T_H) == "(no error)"); }
  SECTION("NaN in R_T_B") {
    HandoverScened s = hand_scene<double>();
    s.R_T_B.matrix()(1, 3) = nan;
    CHECK(message_of(s, B_T_H) == "scene.R_T_B: must be finite");
  }
  SECTION("a scaled rotation") {
    HandoverScened s = hand_scene<double>();
    s.H_T_obj.matrix().topLeftCorner<3, 3>() *= 1.01;
    CHECK_THAT(message_of(s, B_T_H),
               Contains("scene.H_T_obj.rotation: not a rotation: max |RᵀR − I| is 0.0201") &&
                   Contains("(tolerance 0.001)"));
  }
  SECTION("a reflection") {
    HandoverScened s = hand_scene<double>();
    s.obj_T_G.matrix().col(0) *= -1.0;
    CHECK(message_of(s, B_T_H) ==
          "scene.obj_T_G.rotation: not a proper rotation: its determinant is negative");
  }
  SECTION("a bottom row that is not 0 0 0 1") {
    HandoverScened s = hand_scene<double>();
    s.R_T_B.matrix()(3, 0) = 0.5;
    CHECK(message_of(s, B_T_H) ==
          "scene.R_T_B: the bottom row of the homogeneous matrix is not 0 0 0 1");
  }
  SECTION("implausible distances") {
    HandoverScened s = hand_scene<double>();
    s.R_T_B.translation() = Vector3d(12, 0, 0);
    CHECK(message_of(s, B_T_H) ==
          "scene.R_T_B.position: distance 12 m is outside the plausible range [0, 10] m");
    s = hand_scene<double>();
    s.H_T_obj.translation() = Vector3d(0, 0, -1.5);
    CHECK(message_of(s, B_T_H) ==
          "scene.H_T_obj.position: distance 1.5 m is outside the plausible range [0, 1] m");
    s = hand_scene<double>();
    s.obj_T_G.translation() = Vector3d(0.6, 0, 0);
    CHECK(message_of(s, B_T_H) ==
          "scene.obj_T_G.position: distance 0.6 m is outside the plausible range [0, 0.5] m");
  }
  SECTION("back-off distances") {
    HandoverScened s = hand_scene<double>();
    s.approach_distance = -0.01;
    CHECK(message_of(s, B_T_H) ==
          "scene.approach_distance: -0.01 m is outside the plausible range [0, 0.5] m");
    s.approach_distance = nan;
    CHECK(message_of(s, B_T_H) == "scene.approach_distance: must be finite");
    s = hand_scene<double>();
    s.retreat_distance = 0.6;
    CHECK(message_of(s, B_T_H) ==
          "scene.retreat_distance: 0.6 m is outside the plausible range [0, 0.5] m");
  }
  SECTION("the hand pose") {
    Isometry3d H = B_T_H;
    H.matrix()(0, 0) = nan;
    CHECK(message_of(hand_scene<double>(), H) == "hand_pose: must be finite");
    H = B_T_H;
    H.translation() = Vector3d(3.5, 0, 0);
    CHECK(message_of(hand_scene<double>(), H) ==
          "hand_pose.position: distance 3.5 m is outside the plausible range [0, 3] m");
  }
}

TEST_CASE("object_pose_in_hand: the task's position and orientation, validated",
          "[handover][task]") {
  Taskd task;
  task.region = box_region(Vector3d(-1, -1, -1), Vector3d(1, 1, 1));
  task.object_in_hand = Vector3d(0, 0.03, -0.08);
  CHECK(validate(task).ok());
  // The default orientation: obj aligned with H.
  CHECK_THAT(
      object_pose_in_hand(task).matrix(),
      IsApprox(make_pose<double>(Matrix3<double>::Identity(), task.object_in_hand).matrix(), 0.0));
  // A quaternion 5e-4 off unit is accepted and normalised.
  task.object_orientation_in_hand = Eigen::Quaterniond(0.0, 0.0, 0.0, 1.0005);
  CHECK(validate(task).ok());
  const Isometry3d T = object_pose_in_hand(task);
  CHECK_THAT(T.linear().eval(), IsApprox(rot<double>(180.0, Vector3d::UnitZ()), 1e-12));
  CHECK_THAT(T.translation(), IsApprox(task.object_in_hand, 0.0));
  require_proper(T, 1e-14);

  task.object_orientation_in_hand = Eigen::Quaterniond(1.01, 0.0, 0.0, 0.0);
  Validation v = validate(task);
  CHECK(v.field == "task.object_in_hand.orientation");
  CHECK(v.reason == "not a unit quaternion (norm 1.01, tolerance 0.001)");
  task.object_orientation_in_hand =
      Eigen::Quaterniond(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, 0.0);
  v = validate(task);
  CHECK(v.field == "task.object_in_hand.orientation");
  CHECK(v.reason == "must be finite");
}
