// SPDX-License-Identifier: BSD-3-Clause
// The Xsens adapter (examples/xsens): MVNX reader, MVN's joint-angle recipe, body frame,
// segment vectors and the euler/fit mappings — on synthetic data, and on the two real
// recordings in ERGOHAND_XSENS_DATA_DIR (skipped when it is absent).
#include "helpers/approx.hpp"
#include "helpers/errors.hpp"
#include "helpers/fixtures.hpp"
#include "helpers/xsens_data.hpp"
#include "mvnx.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <memory>
#include <sstream>

using namespace ergohand;
using namespace ergohand::xsens;
using ergohand::test::deg;
using ergohand::test::error_of;
using ergohand::test::IsApprox;

namespace {

/// The recording, or nullptr (and the test case reported as skipped) when it is absent.
const MvnxFile* recording(const std::string& name) {
  static std::map<std::string, std::unique_ptr<MvnxFile>> cache;
  auto it = cache.find(name);
  if (it != cache.end()) {
    if (!it->second) (void)ergohand::test::xsens_data_file(name);  // marks this case skipped
    return it->second.get();
  }
  const std::string path = ergohand::test::xsens_data_file(name);
  std::unique_ptr<MvnxFile> file;
  if (!path.empty()) file = std::make_unique<MvnxFile>(read_mvnx(path));
  return cache.emplace(name, std::move(file)).first->second.get();
}

Matrix3<double> ry(double deg) {
  return Eigen::AngleAxisd(deg_to_rad(deg), Vector3d::UnitY()).toRotationMatrix();
}
Matrix3<double> rz(double deg) {
  return Eigen::AngleAxisd(deg_to_rad(deg), Vector3d::UnitZ()).toRotationMatrix();
}

/// Anatomical frame of `s` in G → the segment quaternion MVN would send.
void set_anatomical(MvnPose& pose, SegmentId s, const Matrix3<double>& G_R_A) {
  pose.orientation[segment_index(s)] = Eigen::Quaterniond(Matrix3<double>(
      G_R_A * xsens::detail::anatomical_constant(s, FrameConvention::V4).transpose()));
}

/// Every segment in MVN's zero pose (anatomical frames aligned with B = G), palms forward.
MvnPose zero_pose() {
  MvnPose pose;
  for (int id = 1; id <= kSegmentCount; ++id)
    set_anatomical(pose, static_cast<SegmentId>(id), xsens::detail::anatomical_in_b());
  for (auto& p : pose.position) p.setZero();
  return pose;
}

/// An MvnPose generated from the model itself: positions from forward kinematics, segment
/// orientations from the model's segment frames turned into MVN's anatomical frames.
MvnPose pose_from_model(const ArmModeld& model, const JointVectord& q) {
  ArmFrames<double> f;
  forward_kinematics(model, q, f);
  const ArmSegments arm = arm_segments(model.side);
  const Matrix3<double> C = xsens::detail::anatomical_in_b();
  // Forearm and hand at the model's zero are pronated to palms-to-thighs: MVN elbow y = +90°.
  const Matrix3<double> P = ry(xsens::detail::reported_signs(arm.forearm).y() * 90.0);
  MvnPose pose = zero_pose();
  set_anatomical(pose, SegmentId::T8, f.segment_rotation[0] * C);
  set_anatomical(pose, arm.upper_arm, f.segment_rotation[1] * C);
  set_anatomical(pose, arm.forearm, f.segment_rotation[2] * C * P);
  set_anatomical(pose, arm.hand, f.segment_rotation[3] * C * P);
  pose.position[segment_index(arm.upper_arm)] = landmark(f, Landmark::Shoulder);
  pose.position[segment_index(arm.forearm)] = landmark(f, Landmark::Elbow);
  pose.position[segment_index(arm.hand)] = landmark(f, Landmark::Wrist);
  return pose;
}

/// A small, valid MVNX v4 document: 23 segments with the connector points, the 22 joints,
/// an identity frame and two normal frames. `drop` removes the first line containing it.
std::string synthetic_mvnx(const std::string& drop = "", const std::string& replace_with = "") {
  std::ostringstream os;
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
     << "<mvnx xmlns=\"http://www.xsens.com/mvn/mvnx\" version=\"4\">\n"
     << "<subject label=\"s\" frameRate=\"60\" segmentCount=\"23\" configuration=\"FullBody\">\n"
     << "<segments>\n";
  for (int id = 1; id <= kSegmentCount; ++id) {
    const SegmentId s = static_cast<SegmentId>(id);
    os << "<segment label=\"" << segment_name(s) << "\" id=\"" << id << "\"><points>\n";
    for (int j = 0; j < kJointCount; ++j) {
      const JointId jid = static_cast<JointId>(j);
      const JointSegments js = joint_segments(jid);
      if (js.parent == s)  // a 0.1 m step along −y (right arm), +y (left arm), else +z
        os << "<point label=\"" << joint_label(jid) << "\"><pos_b>0 "
           << (xsens::detail::is_right_arm(js.child)  ? "-0.1 0"
               : xsens::detail::is_left_arm(js.child) ? "0.1 0"
                                                      : "0 0.1")
           << "</pos_b></point>\n";
      if (js.child == s)
        os << "<point label=\"" << joint_label(jid) << "\"><pos_b>0 0 0</pos_b></point>\n";
    }
    if (s == SegmentId::RightHand)
      os << "<point label=\"pRightTopOfHand\"><pos_b>0 -0.15 0</pos_b></point>\n";
    if (s == SegmentId::LeftHand)
      os << "<point label=\"pLeftTopOfHand\"><pos_b>0 0.15 0</pos_b></point>\n";
    os << "</points></segment>\n";
  }
  os << "</segments>\n<joints>\n";
  for (int j = 0; j < kJointCount; ++j) {
    const JointId jid = static_cast<JointId>(j);
    const JointSegments js = joint_segments(jid);
    os << "<joint label=\"" << joint_label(jid) << "\"><connector1>" << segment_name(js.parent)
       << "/" << joint_label(jid) << "</connector1><connector2>" << segment_name(js.child) << "/"
       << joint_label(jid) << "</connector2></joint>\n";
  }
  os << "</joints>\n<frames segmentCount=\"23\" sensorCount=\"0\" jointCount=\"22\">\n";
  const auto numbers = [&](const char* tag, int n, const char* value) {
    os << "<" << tag << ">";
    for (int i = 0; i < n; ++i) os << (i ? " " : "") << value;
    os << "</" << tag << ">\n";
  };
  const auto quaternions = [&] {
    os << "<orientation>";
    for (int i = 0; i < kSegmentCount; ++i) os << (i ? " " : "") << "1 0 0 0";
    os << "</orientation>\n";
  };
  os << "<frame time=\"0\" tc=\"00:00:00:00\" ms=\"0\" type=\"identity\">\n";
  quaternions();
  numbers("position", 3 * kSegmentCount, "0");
  os << "</frame>\n";
  for (int k = 0; k < 2; ++k) {
    os << "<frame time=\"" << 17 * k << "\" index=\"" << k << "\" type=\"normal\">\n";
    quaternions();
    numbers("position", 3 * kSegmentCount, "0.5");
    numbers("jointAngle", 3 * kJointCount, "1.5");
    os << "</frame>\n";
  }
  os << "</frames>\n</subject>\n</mvnx>\n";
  std::string text = os.str();
  if (!drop.empty()) {
    const std::size_t at = text.find(drop);
    REQUIRE(at != std::string::npos);
    const std::size_t begin = text.rfind('\n', at) + 1, end = text.find('\n', at);
    text.replace(begin, end - begin, replace_with);
  }
  return text;
}

/// `text` with the line holding the n-th (0-based) occurrence of `needle` replaced.
std::string replace_line(std::string text, const std::string& needle, int n,
                         const std::string& replacement = "") {
  std::size_t at = text.find(needle);
  for (int k = 0; k < n && at != std::string::npos; ++k) at = text.find(needle, at + 1);
  REQUIRE(at != std::string::npos);
  const std::size_t begin = text.rfind('\n', at) + 1, end = text.find('\n', at);
  text.replace(begin, end - begin, replacement);
  return text;
}

/// `text` with every `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size())
    text.replace(at, from.size(), to);
  return text;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Synthetic data: conventions, the reader, errors.

TEST_CASE("MVN's recipe pins the physical meaning of each angle", "[xsens][conventions]") {
  const Matrix3<double> C = xsens::detail::anatomical_in_b();
  MvnPose pose = zero_pose();
  // Rotations in B. Forward flexion of the right arm is a rotation about −y_B (the anatomical
  // Z axis, to the right): z > 0.
  const auto about_b = [](const Vector3d& axis, double d) {
    return Eigen::AngleAxisd(deg_to_rad(d), axis).toRotationMatrix();
  };
  set_anatomical(pose, SegmentId::RightUpperArm, about_b(-Vector3d::UnitY(), 40) * C);
  Vector3d a = joint_angles_deg(pose, JointId::RightShoulder, EulerOrder::XZY, FrameConvention::V4);
  CHECK_THAT(a, IsApprox(Vector3d(0, 0, 40), 1e-9));
  // Abduction of the right arm (sideways, towards −y_B) is a rotation about −x_B: x > 0.
  set_anatomical(pose, SegmentId::RightUpperArm, about_b(-Vector3d::UnitX(), 30) * C);
  a = joint_angles_deg(pose, JointId::RightShoulder, EulerOrder::XZY, FrameConvention::V4);
  CHECK_THAT(a, IsApprox(Vector3d(30, 0, 0), 1e-9));
  // The left arm abducts towards +y_B (about +x_B): also x > 0, by the left-arm signs.
  set_anatomical(pose, SegmentId::LeftUpperArm, about_b(Vector3d::UnitX(), 30) * C);
  a = joint_angles_deg(pose, JointId::LeftShoulder, EulerOrder::XZY, FrameConvention::V4);
  CHECK_THAT(a, IsApprox(Vector3d(30, 0, 0), 1e-9));
  // Trunk bending forward (about +y_B: the up axis tips forward) is jL5S1 z > 0 (trunk
  // signs +, +, −).
  set_anatomical(pose, SegmentId::L5, about_b(Vector3d::UnitY(), 20) * C);
  a = joint_angles_deg(pose, JointId::L5S1, EulerOrder::ZXY, FrameConvention::V4);
  CHECK_THAT(a, IsApprox(Vector3d(0, 0, 20), 1e-9));
  const JointVectord q = euler_mapping(pose, Side::Right, FrameConvention::V4);
  CHECK(q(0) == Approx(0.0).margin(1e-12));  // T8 did not move: the euler q1 follows T8
  set_anatomical(pose, SegmentId::T8, about_b(Vector3d::UnitY(), 25) * C);
  CHECK(rad_to_deg(euler_mapping(pose, Side::Right, FrameConvention::V4)(0)) ==
        Approx(25.0).margin(1e-9));
}

TEST_CASE("body frame: origin at jL5S1, z up, x the pelvis heading", "[xsens][frames]") {
  MvnPose pose = zero_pose();
  const Matrix3<double> C = xsens::detail::anatomical_in_b();
  // Pelvis turned 30° to the left and tilted forward 15°; L5 somewhere in the room.
  set_anatomical(
      pose, SegmentId::Pelvis,
      rz(30) * Eigen::AngleAxisd(deg_to_rad(15.0), Vector3d::UnitY()).toRotationMatrix() * C);
  pose.position[segment_index(SegmentId::L5)] = Vector3d(1.0, 2.0, 1.1);
  const Isometry3d G_T_B = body_frame(pose, FrameConvention::V4);
  CHECK_THAT(G_T_B.translation(), IsApprox(Vector3d(1.0, 2.0, 1.1), 0.0));
  CHECK_THAT(Vector3d(G_T_B.linear().col(2)), IsApprox(Vector3d::UnitZ(), 1e-15));
  CHECK_THAT(Vector3d(G_T_B.linear().col(0)),
             IsApprox(Vector3d(std::cos(deg_to_rad(30.0)), std::sin(deg_to_rad(30.0)), 0), 1e-12));
  CHECK(G_T_B.linear().determinant() == Approx(1.0));
  CHECK((G_T_B.linear().transpose() * G_T_B.linear()).isIdentity(1e-12));
}

TEST_CASE("segment vectors turn the T-pose into the N-pose", "[xsens][segments]") {
  std::array<Vector3d, kSegmentCount> o;
  o.fill(Vector3d::Zero());
  o[segment_index(SegmentId::L5)] = {0, 0, 0.1};
  o[segment_index(SegmentId::RightUpperArm)] = {0.01, -0.17, 0.45};
  o[segment_index(SegmentId::RightForeArm)] = {0.01, -0.45, 0.45};  // upper arm 0.28 along −y
  o[segment_index(SegmentId::RightHand)] = {0.03, -0.68, 0.46};     // forearm, a bit off-axis
  const Anthropometryd a = segment_vectors(o, 0.17, Side::Right, deg_to_rad(12.0));
  CHECK_THAT(a.shoulder_from_l5, IsApprox(Vector3d(0.01, -0.17, 0.35), 1e-15));
  CHECK_THAT(a.elbow_from_shoulder, IsApprox(Vector3d(0, 0, -0.28), 1e-15));
  // Lowering the arm about the forward axis turns the T-pose (palms down) into the N-pose
  // (palms to the thighs): forward stays forward, the T-pose's up becomes lateral (−y).
  CHECK_THAT(a.wrist_from_elbow, IsApprox(Vector3d(0.02, -0.01, -0.23), 1e-15));
  CHECK(a.hand_length == 0.17);
  CHECK(a.carrying_angle == deg_to_rad(12.0));
  // Mirror image for the left arm.
  std::array<Vector3d, kSegmentCount> m = o;
  for (auto& p : m) p.y() = -p.y();
  m[segment_index(SegmentId::LeftUpperArm)] = m[segment_index(SegmentId::RightUpperArm)];
  m[segment_index(SegmentId::LeftForeArm)] = m[segment_index(SegmentId::RightForeArm)];
  m[segment_index(SegmentId::LeftHand)] = m[segment_index(SegmentId::RightHand)];
  const Anthropometryd l = segment_vectors(m, 0.17, Side::Left, deg_to_rad(12.0));
  CHECK_THAT(l.shoulder_from_l5, IsApprox(a.mirrored().shoulder_from_l5, 1e-15));
  CHECK_THAT(l.elbow_from_shoulder, IsApprox(a.mirrored().elbow_from_shoulder, 1e-15));
  CHECK_THAT(l.wrist_from_elbow, IsApprox(a.mirrored().wrist_from_elbow, 1e-15));
  // A shoulder on the wrong side is rejected by Anthropometry's own validation.
  std::array<Vector3d, kSegmentCount> wrong = o;
  wrong[segment_index(SegmentId::LeftUpperArm)] = o[segment_index(SegmentId::RightUpperArm)];
  wrong[segment_index(SegmentId::LeftForeArm)] = o[segment_index(SegmentId::RightForeArm)];
  wrong[segment_index(SegmentId::LeftHand)] = o[segment_index(SegmentId::RightHand)];
  const auto e = error_of([&] { (void)segment_vectors(wrong, 0.17, Side::Left); });
  REQUIRE(e);
  CHECK(e->field() == "shoulder_from_l5");
}

TEST_CASE("euler mapping inverts poses generated by the model, both sides", "[xsens][mapping]") {
  for (const Side side : {Side::Right, Side::Left}) {
    const ArmModeld model = make_arm_model(from_stature(1.72, side, deg_to_rad(18.0)), side);
    for (const JointVectord& q :
         {deg(10, 20, 30, 10, 60, -20, 15, 5), deg(-5, 5, 80, -20, 100, 40, -30, -10),
          deg(25, 45, -20, 30, 30, 10, 40, 12), deg(0, 0, 0, 0, 90, 0, 0, 0)}) {
      const MvnPose pose = pose_from_model(model, q);
      double valgus = 0;
      const JointVectord qe = euler_mapping(pose, side, FrameConvention::V4, &valgus);
      INFO("side " << to_string(side) << ", q [deg] " << rad_to_deg(q).transpose());
      CHECK_THAT(qe, IsApprox(q, 1e-9));
      CHECK(valgus == Approx(deg_to_rad(18.0)).margin(1e-9));  // MVN's x is the model's γ
      MvnCalibration c{side, FrameConvention::V4, model.anthropometry};
      for (const Mapping mapping : {Mapping::Euler, Mapping::Fit}) {
        PoseMapper mapper(c, mapping);
        const MappedPose mp = mapper.map(pose);
        CHECK(mp.arm_residual < 1e-9);
        CHECK(mp.trunk_residual < 1e-9);
        CHECK_THAT(mp.q, IsApprox(q, 1e-6));
      }
    }
  }
}

TEST_CASE("the MVNX reader reads a synthetic v4 document", "[xsens][mvnx]") {
  const MvnxFile f = parse_mvnx(synthetic_mvnx());
  CHECK(f.version == 4);
  CHECK(f.convention() == FrameConvention::V4);
  CHECK(f.frame_rate_hz == 60.0);
  CHECK(f.configuration == "FullBody");
  CHECK(f.frames.size() == 3);
  CHECK(f.frames_of_type("normal") == std::vector<std::size_t>{1, 2});
  CHECK(f.frames_of_type("tpose").empty());
  REQUIRE(f.first_frame("identity"));
  CHECK(f.frames[2].time_s == Approx(0.017));
  CHECK(f.frames[2].index == 1);
  CHECK(f.frames[0].index == -1);
  REQUIRE(f.frames[1].joint_angle);
  CHECK((*f.frames[1].joint_angle)[21] == Vector3d(1.5, 1.5, 1.5));
  CHECK_FALSE(f.frames[1].joint_angle_xzy);
  CHECK(f.frames[1].pose.p(SegmentId::Head) == Vector3d(0.5, 0.5, 0.5));
  CHECK(f.joints.size() == static_cast<std::size_t>(kJointCount));
  const auto o = identity_origins(f);
  CHECK_THAT(o[segment_index(SegmentId::RightHand)], IsApprox(Vector3d(0, -0.4, 0.4), 1e-15));
  CHECK_THAT(o[segment_index(SegmentId::LeftToe)], IsApprox(Vector3d(0, 0, 0.4), 1e-15));
  CHECK(hand_length(f, Side::Left) == Approx(0.15));
}

TEST_CASE("malformed MVNX documents name what is missing", "[xsens][mvnx][errors]") {
  const auto rejected = [](const std::string& text, const std::string& field,
                           const std::string& reason_part) {
    INFO("expected " << field << ": " << reason_part);
    const auto e = error_of([&] { (void)parse_mvnx(text); });
    REQUIRE(e);
    INFO(e->what());
    CHECK(e->field() == field);
    CHECK(e->reason().find(reason_part) != std::string::npos);
  };
  rejected("this is not XML", "mvnx", "not an XML document");
  rejected("", "mvnx", "not an XML document");
  rejected("<mvnx version=\"4\"><subject", "mvnx", "not an XML document");
  rejected("<?xml version=\"1.0\"?><html/>", "mvnx", "missing root element <mvnx>");
  rejected(synthetic_mvnx("<mvnx ", "<mvnx>"), "mvnx", "missing attribute 'version'");
  rejected(synthetic_mvnx("<mvnx ", "<mvnx version=\"2\">"), "mvnx@version", "not supported");
  // A newer format is refused rather than read as version 4.
  rejected(replaced(synthetic_mvnx(), "version=\"4\"", "version=\"5\""), "mvnx@version",
           "version 5 is not supported (3 or 4)");
  CHECK(parse_mvnx(replaced(synthetic_mvnx(), "version=\"4\"", "version=\"4.1\"")).version == 4);
  rejected(synthetic_mvnx("<subject ", "<subject>"), "mvnx.subject",
           "missing attribute 'frameRate'");
  rejected(replaced(replaced(synthetic_mvnx(), "<segments>", "<segmentz>"), "</segments>",
                    "</segmentz>"),
           "mvnx.subject", "missing element <segments>");
  rejected(replaced(synthetic_mvnx(), "\"RightForeArm\"", "\"RightFoeArm\""),
           "mvnx.subject.segments", "missing segment 'RightForeArm'");
  rejected(synthetic_mvnx("<point label=\"pRightTopOfHand\">",
                          "<point label=\"pRightTopOfHand\"><pos_b>0 -0.15</pos_b></point>"),
           "mvnx.subject.segments.segment[RightHand].points.point[pRightTopOfHand].pos_b",
           "expected 3 numbers, found 2");
  rejected(synthetic_mvnx("<frames ", "<frames>"), "mvnx.subject.frames",
           "missing attribute 'segmentCount'");
  rejected(replace_line(synthetic_mvnx(), "<orientation>", 2), "mvnx.subject.frames.frame[2]",
           "missing element <orientation>");
  rejected(synthetic_mvnx("<frame time=\"0\" index", "<frame index=\"0\" type=\"normal\">"),
           "mvnx.subject.frames.frame[1]", "missing attribute 'time'");
  rejected(synthetic_mvnx("<position>0.5", "<position>0.5 0.5</position>"),
           "mvnx.subject.frames.frame[1].position", "expected 69 numbers, found 2");
  rejected(synthetic_mvnx("<jointAngle>", "<jointAngle>1 2 x</jointAngle>"),
           "mvnx.subject.frames.frame[1].jointAngle", "number 3 ('x') is not a finite number");
  rejected(replace_line(synthetic_mvnx(), "<orientation>", 1, "<orientation>0 0 0 0</orientation>"),
           "mvnx.subject.frames.frame[1].orientation", "expected 92 numbers, found 4");
  rejected(replaced(synthetic_mvnx(), "index=\"0\"", "index=\"1e300\""),
           "mvnx.subject.frames.frame[1]@index", "must be an integer");
  rejected(replaced(synthetic_mvnx(), "frameRate=\"60\"", "frameRate=\"-60\""),
           "mvnx.subject@frameRate", "must be positive");
  rejected(replaced(synthetic_mvnx(), "segmentCount=\"23\" sensorCount",
                    "segmentCount=\"63\" sensorCount"),
           "mvnx.subject.frames@segmentCount", "23-segment");
  // No normal frame at all.
  std::string text = synthetic_mvnx();
  for (std::size_t at; (at = text.find("type=\"normal\"")) != std::string::npos;)
    text.replace(at, 13, "type=\"tpose\"");
  rejected(text, "mvnx.subject.frames", "no <frame type=\"normal\">");
  // A connector that names no point.
  const MvnxFile f = parse_mvnx(synthetic_mvnx("<connector1>RightUpperArm/jRightElbow",
                                               "<joint label=\"jRightElbow\"><connector1>"
                                               "RightUpperArm/nowhere</connector1><connector2>"
                                               "RightForeArm/jRightElbow</connector2></joint>"));
  const auto e = error_of([&] { (void)identity_origins(f); });
  REQUIRE(e);
  CHECK(e->field() == "mvnx.subject.joints.joint[jRightElbow].connector1");
  CHECK(e->reason() == "segment RightUpperArm has no point 'nowhere'");
  const auto missing = error_of([&] { (void)read_mvnx("/nonexistent/file.mvnx"); });
  REQUIRE(missing);
  CHECK(missing->field() == "file");
}

// ---------------------------------------------------------------------------------------------
// Real recordings.

TEST_CASE("the recipe reproduces MVN's own joint angles on every frame of test_mocap.mvnx",
          "[xsens][data]") {
  const MvnxFile* f = recording("test_mocap.mvnx");
  if (!f) return;
  REQUIRE(f->version == 4);
  double worst = 0;
  std::size_t frames = 0;
  for (const MvnxFrame& fr : f->frames) {
    if (fr.type != "normal") continue;
    ++frames;
    REQUIRE(fr.joint_angle);
    REQUIRE(fr.joint_angle_xzy);
    for (const JointId j :
         {JointId::RightShoulder, JointId::RightElbow, JointId::RightWrist, JointId::L5S1}) {
      const Vector3d zxy = joint_angles_deg(fr.pose, j, EulerOrder::ZXY, f->convention());
      const Vector3d xzy = joint_angles_deg(fr.pose, j, EulerOrder::XZY, f->convention());
      INFO(joint_label(j) << " at t = " << fr.time_s << " s");
      CHECK_THAT(zxy, IsApprox((*fr.joint_angle)[joint_index(j)], 1e-3));
      CHECK_THAT(xzy, IsApprox((*fr.joint_angle_xzy)[joint_index(j)], 1e-3));
      worst = std::max({worst, test::max_abs_diff(zxy, (*fr.joint_angle)[joint_index(j)]),
                        test::max_abs_diff(xzy, (*fr.joint_angle_xzy)[joint_index(j)])});
    }
  }
  CHECK(frames == 112);
  WARN("recipe vs MVN, worst component over " << frames << " frames: " << worst << " deg");
  // The left arm's constants and signs, on the same frames (its posture is not a useful one).
  double worst_left = 0;
  for (const std::size_t i : f->frames_of_type("normal"))
    for (const JointId j : {JointId::LeftShoulder, JointId::LeftElbow, JointId::LeftWrist})
      for (const EulerOrder order : {EulerOrder::ZXY, EulerOrder::XZY}) {
        const MvnxFrame& fr = f->frames[i];
        const auto& stored = order == EulerOrder::ZXY ? *fr.joint_angle : *fr.joint_angle_xzy;
        worst_left = std::max(
            worst_left, test::max_abs_diff(joint_angles_deg(fr.pose, j, order, f->convention()),
                                           stored[joint_index(j)]));
      }
  CHECK(worst_left < 1e-3);
  WARN("recipe vs MVN, left arm, worst component: " << worst_left << " deg");
  // The stored values the recipe is compared with, at frame 0 (docs/xsens.md, "MVN's joint angles,
  // recomputed").
  const MvnxFrame& first = f->frames[f->frames_of_type("normal").front()];
  CHECK_THAT((*first.joint_angle)[joint_index(JointId::RightElbow)],
             IsApprox(Vector3d(26.179, 79.773, 32.081), 1e-3));
  CHECK_THAT((*first.joint_angle_xzy)[joint_index(JointId::RightShoulder)],
             IsApprox(Vector3d(21.718, -1.283, 20.924), 1e-3));
}

TEST_CASE("segment lengths of the recordings are those of docs/xsens.md", "[xsens][data]") {
  const MvnxFile* v4 = recording("test_mocap.mvnx");
  const MvnxFile* v3 = recording("Meri-020.mvnx");
  if (!v4 || !v3) return;
  const Anthropometryd a = calibrate(*v4, Side::Right).anthropometry;
  CHECK(a.elbow_from_shoulder.norm() == Approx(0.2637).margin(1e-4));
  CHECK(a.wrist_from_elbow.norm() == Approx(0.2177).margin(1e-4));
  CHECK(a.hand_length == Approx(0.1638).margin(1e-4));
  CHECK_THAT(a.shoulder_from_l5, IsApprox(Vector3d(0.0004, -0.1665, 0.3291), 1e-4));
  CHECK(a.elbow_from_shoulder.z() < -0.26);  // hanging in the N-pose
  const Anthropometryd b = calibrate(*v3, Side::Right).anthropometry;
  CHECK(b.elbow_from_shoulder.norm() == Approx(0.2808).margin(1e-4));
  CHECK(b.wrist_from_elbow.norm() == Approx(0.2302).margin(1e-4));
  CHECK(b.hand_length == Approx(0.1721).margin(1e-4));
  CHECK_THAT(b.shoulder_from_l5, IsApprox(Vector3d(0.0001, -0.1526, 0.3528), 1e-4));
  // The accumulated <points> are MVN's identity pose: they reproduce the identity frame.
  const MvnxFrame* identity = v4->first_frame("identity");
  REQUIRE(identity);
  const auto o = identity_origins(*v4);
  const Vector3d pelvis = identity->pose.p(SegmentId::Pelvis);
  for (int id = 1; id <= kSegmentCount; ++id) {
    INFO(segment_name(static_cast<SegmentId>(id)));
    CHECK_THAT(Vector3d(o[static_cast<std::size_t>(id - 1)] + pelvis),
               IsApprox(identity->pose.position[static_cast<std::size_t>(id - 1)], 2e-6));
  }
}

TEST_CASE("euler and fit mappings reproduce the measured arm of test_mocap.mvnx", "[xsens][data]") {
  const MvnxFile* f = recording("test_mocap.mvnx");
  if (!f) return;
  const MvnCalibration with_gamma = calibrate(*f, Side::Right);
  const MvnCalibration without_gamma = calibrate(*f, Side::Right, false);
  CHECK(rad_to_deg(with_gamma.anthropometry.carrying_angle) == Approx(26.1).margin(0.5));
  PoseMapper euler(with_gamma, Mapping::Euler), fit(with_gamma, Mapping::Fit);
  PoseMapper paper(without_gamma, Mapping::Euler);
  double worst_euler = 0, worst_fit = 0, worst_paper = 0, worst_trunk = 0, worst_dq = 0;
  double worst_t8_parent = 0;
  for (const MvnxFrame& fr : f->frames) {
    if (fr.type != "normal") continue;
    INFO("t = " << fr.time_s << " s");
    const MappedPose e = euler.map(fr.pose);
    const MappedPose g = fit.map(fr.pose);
    const MappedPose p = paper.map(fr.pose);
    CHECK(e.arm_residual <= 0.01);
    CHECK(g.arm_residual <= 0.001);
    CHECK(rad_to_deg((g.q - e.q).cwiseAbs().maxCoeff()) <= 3.0);
    CHECK(e.trunk_residual <= 0.05);
    CHECK(g.trunk_residual <= 0.05);
    CHECK(g.q_euler == e.q);
    // The residual is what the mapper says it is: the largest of the three point misses.
    double largest = 0;
    for (std::size_t k = 0; k < 3; ++k)
      largest = std::max(largest, (e.measured[k] - e.modelled[k]).norm());
    CHECK(e.arm_residual == Approx(largest).epsilon(1e-12));
    CHECK(e.trunk_residual ==
          Approx((e.measured_shoulder_from_l5 - e.modelled_shoulder_from_l5).norm()));
    worst_euler = std::max(worst_euler, e.arm_residual);
    worst_fit = std::max(worst_fit, g.arm_residual);
    worst_paper = std::max(worst_paper, p.arm_residual);
    worst_trunk = std::max(worst_trunk, e.trunk_residual);
    worst_dq = std::max(worst_dq, rad_to_deg((g.q - e.q).cwiseAbs().maxCoeff()));
    // With T8 itself as the shoulder's parent the arm inherits T8's sideways lean.
    ArmFrames<double> frames;
    const JointVectord q8 =
        euler_mapping(fr.pose, Side::Right, f->convention(), nullptr, ShoulderParent::T8);
    forward_kinematics(euler.model(), q8, frames);
    const Vector3d wrist = landmark(frames, Landmark::Wrist) - landmark(frames, Landmark::Shoulder);
    worst_t8_parent = std::max(worst_t8_parent, (wrist - e.measured[1]).norm());
  }
  // Without γ the model's forearm stays in the upper arm's plane: about 10 cm off.
  CHECK(worst_paper > 0.08);
  CHECK(worst_paper < 0.15);
  CHECK(worst_t8_parent > worst_euler);
  WARN("test_mocap.mvnx, worst over 112 frames: euler "
       << worst_euler * 1e3 << " mm, fit " << worst_fit * 1e3 << " mm, euler without gamma "
       << worst_paper * 1e3 << " mm, trunk " << worst_trunk * 1e3 << " mm, fit - euler " << worst_dq
       << " deg, euler with T8 as shoulder parent (wrist) " << worst_t8_parent * 1e3 << " mm");
}

TEST_CASE("Meri-020.mvnx (MVNX v3) parses and maps", "[xsens][data]") {
  const MvnxFile* f = recording("Meri-020.mvnx");
  if (!f) return;
  CHECK(f->version == 3);
  CHECK(f->convention() == FrameConvention::V3);
  CHECK(f->frame_rate_hz == 240.0);
  CHECK(f->frames_of_type("normal").size() == 4);
  CHECK(f->frames_of_type("npose").size() == 1);
  CHECK(f->frames_of_type("tpose").size() == 1);
  CHECK(f->segment(SegmentId::T8).point("jRightC7Shoulder") != nullptr);
  PoseMapper euler(calibrate(*f, Side::Right), Mapping::Euler);
  for (const std::size_t i : f->frames_of_type("normal")) {
    const MvnxFrame& fr = f->frames[i];
    REQUIRE(fr.joint_angle);
    for (const JointId j :
         {JointId::L5S1, JointId::RightShoulder, JointId::RightElbow, JointId::RightWrist})
      CHECK_THAT(joint_angles_deg(fr.pose, j, EulerOrder::ZXY, f->convention()),
                 IsApprox((*fr.joint_angle)[joint_index(j)], 1e-3));
    const MappedPose m = euler.map(fr.pose);
    CHECK(m.arm_residual <= 0.01);
    CHECK(m.trunk_residual <= 0.05);
  }
}
