// SPDX-License-Identifier: BSD-3-Clause
// 05: the metrics of a recorded handover, read from CSV.
//
// The CSV has the header `t,q1_deg,...,q8_deg` (the format of `ergohand metrics`,
// docs/cli.md): time in s, joint angles in degrees in the order of docs/model.md §2. Without
// an argument the program reads data/reach.csv next to this file (a synthetic 1 s reach).
// The metrics and their definitions: docs/metrics.md.
#include <ergohand/motion_metrics.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace ergohand;

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : ERGOHAND_BASICS_DATA_DIR "/reach.csv";
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) {
    std::fprintf(stderr, "cannot read %s\n", path.c_str());
    return 1;
  }
  // One row per sample: t, then 8 angles [deg].
  std::vector<double> values;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) values.push_back(std::stod(cell));
  }
  const auto n = static_cast<Eigen::Index>(values.size() / (kNumJoints + 1));
  SampleVector<double> t(n);
  JointSamplesd q(n, kNumJoints);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double* r = &values[static_cast<std::size_t>(k * (kNumJoints + 1))];
    t(k) = r[0];
    for (int i = 0; i < kNumJoints; ++i) q(k, i) = deg_to_rad(r[i + 1]);
  }

  // Wrist blocked (the paper's subjects); q̇ and q⃛ come from q after a 6 Hz zero-phase
  // Butterworth low-pass. compute_motion_metrics throws ergohand::Error naming the field
  // when the data cannot be used (too short, not uniform, no movement).
  MotionMetricsOptions<double> options;
  options.impairment = impairment_wrist_blocked();
  options.filter.kind = FilterKind::Butterworth;
  options.filter.cutoff_hz = 6.0;
  const JointSamplesd no_velocities(0, kNumJoints);
  try {
    const MotionMetrics<double> m = compute_motion_metrics<double>(t, q, no_velocities, options);
    std::printf("%s: %lld samples at %.0f Hz, filter %s\n", path.c_str(),
                static_cast<long long>(m.samples), 1.0 / m.sample_period, m.filter.c_str());
    std::printf("  onset at %.2f s, task duration T_f %.2f s\n", m.onset_time, m.task_duration);
    std::printf("  mean compensation cost %.4f rad^2 (max %.4f)\n", m.psi_mean, m.psi_max);
    std::printf("  jerk integral %.3g rad^2/s^5\n", m.jerk.total);
    std::printf("  SPARC %.3f, LDLJ %.3f\n", m.sparc, m.ldlj);
    std::printf("  largest excursion of the blocked joints %.2f deg\n",
                rad_to_deg(m.blocked_excursion_max));
  } catch (const Error& e) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), e.what());
    return 1;
  }
  return 0;
}
