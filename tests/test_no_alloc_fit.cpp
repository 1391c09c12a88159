// SPDX-License-Identifier: BSD-3-Clause
// The hot paths allocate nothing, part 2 of test_no_alloc (see test_no_alloc.cpp and
// helpers/no_alloc.hpp): the posture fit, and the Xsens adapter's live path (the stream
// reassembler and the pose mapping).
#include "helpers/no_alloc.hpp"
// helpers/no_alloc.hpp must come first: it redirects eigen_assert.
#include <ergohand/anthropometry.hpp>
#include <ergohand/arm_model.hpp>
#include <ergohand/costs.hpp>
#include <ergohand/posture_fit.hpp>
#include "../examples/xsens/mapping.hpp"
#include "../examples/xsens/protocol_writer.hpp"
#include "../examples/xsens/reassembler.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

using namespace ergohand;

TEST_CASE("the MVN stream reassembler does not allocate for whole-datagram samples", "[no_alloc]") {
  // The live path of `ergohand listen`: one 23-segment pose per datagram, 240 times a second.
  std::vector<std::vector<std::vector<std::uint8_t>>> samples;
  for (std::uint32_t k = 0; k < 4; ++k) {
    xsens::Message m;
    m.header.sample_counter = k;
    for (int id = 1; id <= xsens::kSegmentCount; ++id)
      m.poses.push_back({id, Eigen::Vector3d(0, 0.01 * id, 1), Eigen::Quaterniond::Identity()});
    samples.push_back(xsens::encode_message(m));
    REQUIRE(samples.back().size() == 1);
  }
  xsens::Reassembler r;
  REQUIRE(r.push(samples[0][0]) != nullptr);  // the item lists grow once
  REQUIRE(r.push(samples[1][0]) != nullptr);
  const auto [eigen, news] = no_alloc::allocations_during([&] {
    for (std::size_t k = 2; k < samples.size(); ++k) CHECK(r.push(samples[k][0]) != nullptr);
  });
  CHECK(eigen == 0);
  CHECK(news == 0);
}

TEMPLATE_TEST_CASE("the posture fit does not allocate", "[no_alloc]", float, double) {
  using S = TestType;
  for (const Side side : {Side::Right, Side::Left}) {
    const ArmModel<S> model = make_arm_model(from_stature(S(1.7), side, S(0.3)), side);
    JointVector<S> q = nominal_posture<S>();
    q(2) = S(0.4);
    PostureMeasurement<S> m = posture_points(model, q);
    const PostureFitOptions<S> options;
    PostureFit<S> fit;
    const auto [eigen, news] = no_alloc::allocations_during([&] {
      for (int k = 0; k < 10; ++k) {
        m.wrist_from_shoulder.x() += S(0.002);  // a moving, slightly inconsistent measurement
        fit = fit_posture(model, m, q, fit.q, options);
      }
    });
    CHECK(eigen == 0);
    CHECK(news == 0);
    CHECK(fit.status != PostureFitStatus::InvalidInput);
  }
}

TEST_CASE("the Xsens pose mapping does not allocate", "[no_alloc]") {
  // A pose whose every segment sits in MVN's zero pose, arm lifted a little on each frame.
  xsens::MvnPose pose;
  for (int id = 1; id <= xsens::kSegmentCount; ++id) {
    const auto s = static_cast<xsens::SegmentId>(id);
    pose.orientation[xsens::segment_index(s)] = Eigen::Quaterniond(Matrix3<double>(
        xsens::detail::anatomical_in_b() *
        xsens::detail::anatomical_constant(s, xsens::FrameConvention::V4).transpose()));
  }
  for (auto& p : pose.position) p.setZero();
  xsens::MvnCalibration c;
  c.anthropometry = from_stature(1.75, Side::Right, 0.3);
  for (const xsens::Mapping mapping : {xsens::Mapping::Euler, xsens::Mapping::Fit}) {
    xsens::PoseMapper mapper(c, mapping);
    xsens::MappedPose out;
    const auto [eigen, news] = no_alloc::allocations_during([&] {
      for (int k = 0; k < 10; ++k) {
        pose.orientation[xsens::segment_index(xsens::SegmentId::RightUpperArm)] *=
            Eigen::Quaterniond(Eigen::AngleAxisd(0.02, Vector3d::UnitY()));
        out = mapper.map(pose);
      }
    });
    CHECK(eigen == 0);
    CHECK(news == 0);
    CHECK(std::isfinite(out.arm_residual));
  }
}
