// SPDX-License-Identifier: BSD-3-Clause
// examples/xsens/pose.hpp on its own: its functions are defined by what it includes, so a
// translation unit that includes only pose.hpp compiles, links and maps a pose.
#include "helpers/xsens_data.hpp"  // only for its exit-code guard (no data needed)
#include "pose.hpp"

#include <catch2/catch.hpp>

using namespace ergohand;
using namespace ergohand::xsens;

TEST_CASE("pose.hpp alone declares and defines the mapping") {
  // MVN's identity pose: every segment frame equals G, the arms stretched sideways.
  MvnPose pose;
  std::array<Vector3d, kSegmentCount> origin{};
  for (int id = 1; id <= kSegmentCount; ++id) {
    const auto k = static_cast<std::size_t>(id - 1);
    pose.orientation[k] = Eigen::Quaterniond::Identity();
    origin[k] = Vector3d(0, 0, 0.1 * id);
  }
  // A plausible right arm: shoulder 0.45 m above L5, upper arm 0.28 m, forearm 0.26 m.
  const auto at = [&](SegmentId s, const Vector3d& p) { origin[segment_index(s)] = p; };
  at(SegmentId::L5, {0, 0, 1.0});
  at(SegmentId::RightUpperArm, {0, -0.18, 1.45});
  at(SegmentId::RightForeArm, {0, -0.46, 1.45});
  at(SegmentId::RightHand, {0, -0.72, 1.45});
  pose.position = origin;

  const Isometry3d B = body_frame(pose, FrameConvention::V4);
  CHECK(B.translation().isApprox(origin[segment_index(SegmentId::L5)]));
  const Matrix3<double> A = anatomical_frame(pose, SegmentId::Pelvis, FrameConvention::V4);
  CHECK((A.transpose() * A).isIdentity(1e-12));
  const Vector3d shoulder =
      joint_angles_deg(pose, JointId::RightShoulder, EulerOrder::XZY, FrameConvention::V4);
  CHECK(std::abs(shoulder.x()) == Approx(90.0).margin(1e-9));  // the T-pose: abducted

  MvnCalibration c;
  c.anthropometry = segment_vectors(origin, 0.18, Side::Right);
  CHECK(c.anthropometry.elbow_from_shoulder.norm() == Approx(0.28).margin(1e-12));
  PoseMapper mapper(c, Mapping::Euler);
  const MappedPose m = mapper.map(pose);
  CHECK(rad_to_deg(m.q(1)) == Approx(90.0).margin(1e-6));  // q2, shoulder abduction
  CHECK(std::isfinite(m.arm_residual));
  CHECK(std::isfinite(m.trunk_residual));
}
