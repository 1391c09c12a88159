// SPDX-License-Identifier: BSD-3-Clause
// 06: joint angles q from an Xsens MVN recording (MVNX v3 or v4).
//
// The recording gives the person's segment lengths (from its identity pose) and, per frame,
// every segment's orientation and position. The adapter in examples/xsens calibrates the
// model from the file and maps each frame to the model's q (docs/xsens.md).
//
// Usage: 06_read_mvnx FILE.mvnx. Without a file the program says so and exits with code 77
// (the test suite reports it as skipped).
#include "mvnx.hpp"  // examples/xsens

#include <cstdio>

using namespace ergohand;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::printf("no MVNX file given: usage %s FILE.mvnx\n", argv[0]);
    return 77;
  }
  try {
    const xsens::MvnxFile file = xsens::read_mvnx(argv[1]);
    const xsens::MvnCalibration calibration = xsens::calibrate(file, Side::Right);
    const Anthropometryd& a = calibration.anthropometry;
    std::printf("%s: MVNX v%d, %.0f Hz, %zu frames\n", argv[1], file.version, file.frame_rate_hz,
                file.frames.size());
    std::printf("  upper arm %.3f m, forearm %.3f m, hand %.3f m, carrying angle %.1f deg\n",
                a.elbow_from_shoulder.norm(), a.wrist_from_elbow.norm(), a.hand_length,
                rad_to_deg(a.carrying_angle));

    // Euler: MVN's own joint angles, re-expressed in the model's joints. Fit: the posture
    // whose forward kinematics best matches the measured elbow, wrist and hand points.
    xsens::PoseMapper mapper(calibration, xsens::Mapping::Fit);
    const std::vector<std::size_t> normal = file.frames_of_type("normal");
    const std::size_t step = normal.size() > 5 ? normal.size() / 5 : 1;
    std::printf("  %7s", "t [s]");
    for (int i = 1; i <= kNumJoints; ++i) std::printf("  q%d[deg]", i);
    std::printf("\n");
    for (std::size_t k = 0; k < normal.size(); k += step) {
      const xsens::MvnxFrame& f = file.frames[normal[k]];
      const JointVectord q_deg = rad_to_deg(mapper.map(f.pose).q);
      std::printf("  %7.2f", f.time_s);
      for (int i = 0; i < kNumJoints; ++i) std::printf(" %8.1f", q_deg(i));
      std::printf("\n");
    }
  } catch (const Error& e) {  // unreadable file, missing segment points, ...
    std::fprintf(stderr, "%s: %s\n", argv[1], e.what());
    return 1;
  }
  return 0;
}
