// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The in-silico HP-versus-RP experiment (docs/study.md): simulated prosthesis users take an
/// object presented by a human giver (HP) and by the robot at ergohand's optimum (RP); every
/// trial is recorded as an inertial suit would and scored with the library's metrics. Seeded
/// and deterministic. Needs the optimiser: link ergohand::optimizer.
#pragma once

#include <ergohand/anthropometry.hpp>
#include <ergohand/costs.hpp>
#include <ergohand/metrics.hpp>
#include <ergohand/motion_metrics.hpp>
#include <ergohand/optimizer.hpp>
#include <ergohand/problem.hpp>
#include <ergohand/study/grasp.hpp>
#include <ergohand/study/passer.hpp>
#include <ergohand/study/simulated_user.hpp>
#include <ergohand/task.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace ergohand {

/// The RP scene: the paper's (the same numbers as examples/quickstart/paper_scenario.hpp):
/// a robot on a 0.75 m table, its base 0.90 m in front of the user's L5/S1, facing the user.
struct StudyScene {
  double table_height{0.75};               ///< [m] robot base above the floor
  double user_distance{0.90};              ///< [m] robot base to the user's L5/S1, along B's x
  double l5_height_ratio{0.55};            ///< L5/S1 above the floor / stature
  Vector3d region_min{0.30, -0.50, 0.05};  ///< task box in the robot frame R [m]
  Vector3d region_max{0.80, 0.50, 0.60};   ///< task box in the robot frame R [m]
  double alpha{0.10};                      ///< α of the objective
  double d_safe{0.20};                     ///< [m]
  double d_elbow{0.25};                    ///< [m]
};

/// Everything the study varies and assumes (docs/study.md §2–§3).
struct StudyConfig {
  std::vector<double> statures{1.83, 1.58};         ///< [m] the paper's two subjects
  std::vector<double> y_tasks{0.05, -0.20, -0.45};  ///< [m] object's lateral position in B
  /// Virtual participants per stature: each has its own rest posture and prosthesis setting
  /// and does every y_task once in each condition.
  int repetitions{5};
  std::uint64_t seed{1};
  Side side{Side::Right};
  Impairmentd impairment{impairment_wrist_blocked()};
  RangeOfMotiond range_of_motion{rom_nasa_std_3000()};
  /// Mean rest posture [rad]: standing, the arm relaxed at the side, the prosthesis' wrist
  /// set at 10° extension and 5° radial deviation (the paper's measured wrist).
  JointVectord rest_posture{deg_to_rad(JointVectord(0, 5, 0, 0, 15, 0, -10, 5))};
  double rest_sigma{deg_to_rad(3.0)};        ///< [rad] per participant, healthy joints
  double prosthesis_sigma{deg_to_rad(2.0)};  ///< [rad] per participant, blocked joints
  double robot_position_sigma{0.005};        ///< [m] robot's placement error per axis
  PasserModel passer{};
  GraspOptions grasp{};
  TimingModel timing{};
  SuitNoise noise{};
  RecordingOptions recording{};
  /// Before differentiation (docs/metrics.md §8): zero-phase Butterworth, 6 Hz, order 2.
  FilterSpec<double> filter{FilterKind::Butterworth, 6.0, 2, 0, 0};
  StudyScene scene{};
  /// Of the RP optimum. The wall-time budget is 60 s, a safety net rather than a control loop's
  /// 50 ms, so that a study's results do not depend on the machine's load (the evaluation
  /// budgets bound the work, as for `ergohand solve`: docs/cli.md, "Determinism").
  SolverOptions solver = [] {
    SolverOptions o;
    o.max_time_s = 60.0;
    return o;
  }();
};

/// One simulated trial.
struct StudyTrial {
  std::string subject;    ///< virtual participant, e.g. "H183-2" (stature in cm, number)
  double stature{0};      ///< [m]
  int participant{0};     ///< 1..repetitions
  std::string condition;  ///< "HP" or "RP"
  double y_task{0};       ///< [m]
  Status rp_status{Status::Optimal};  ///< RP: the optimiser's status; HP: Optimal
  GraspStatus grasp{GraspStatus::Unreachable};
  double block_violation{0};     ///< [rad] beyond ζ
  double psi_grasp{0};           ///< Ψ of the grasp posture [rad²]
  double movement_time{0};       ///< T_m [s]
  double stabilisation_time{0};  ///< T_s [s]
  bool scored{false};            ///< the metrics below were computed
  std::string note;              ///< why not scored
  double task_duration{0};       ///< T_f [s]
  double psi_mean{0};            ///< Ψ̄ [rad²]
  double psi_interaction{0};     ///< Ψ at the end event [rad²]
  double jerk{0};                ///< J [rad²/s⁵]
  double wrist_displacement{0};  ///< blocked joints' largest excursion from onset [rad]
  bool onset_at_start{false}, onset_noise_limited{false};
};

struct StudyResult {
  std::vector<StudyTrial> trials;
  double elapsed_s{0};  ///< wall time of run_study
};

/// Checks the whole configuration; the field names the member (`statures[1]`, `passer.tilt`).
[[nodiscard]] inline Validation validate(const StudyConfig& c) {
  if (c.statures.empty()) return {"statures", "must name at least one stature"};
  for (std::size_t i = 0; i < c.statures.size(); ++i) {
    const double h = c.statures[i];
    if (!std::isfinite(h) || h < AnthropometryLimits::kMinStature ||
        h > AnthropometryLimits::kMaxStature)
      return {"statures[" + std::to_string(i) + "]", "must be in [0.5, 2.5] m"};
  }
  if (c.y_tasks.empty()) return {"y_tasks", "must name at least one y_task"};
  for (std::size_t i = 0; i < c.y_tasks.size(); ++i)
    if (!std::isfinite(c.y_tasks[i]) || std::abs(c.y_tasks[i]) > 1.0)
      return {"y_tasks[" + std::to_string(i) + "]", "must be in [-1, 1] m"};
  if (c.repetitions < 1 || c.repetitions > 1000)
    return {"repetitions", "must be a whole number in [1, 1000]"};
  if (Validation v = validate(c.impairment); !v) return v;
  if (Validation v = validate(c.range_of_motion); !v) return v;
  for (int i = 0; i < kNumJoints; ++i)
    if (!std::isfinite(c.rest_posture(i)))
      return {"rest_posture[" + std::to_string(i) + "]",
              "joint " + std::to_string(i + 1) + " (" + joint_name(i) + "): must be finite"};
  const auto sigma = [](double v, double max) { return std::isfinite(v) && v >= 0 && v <= max; };
  if (!sigma(c.rest_sigma, 0.5)) return {"rest_sigma", "must be in [0, 0.5] rad"};
  if (!sigma(c.prosthesis_sigma, 0.5)) return {"prosthesis_sigma", "must be in [0, 0.5] rad"};
  if (!sigma(c.robot_position_sigma, 0.2)) return {"robot_position_sigma", "must be in [0, 0.2] m"};
  for (const Validation& v : {validate(c.passer), validate(c.grasp), validate(c.timing),
                              validate(c.noise), validate(c.recording)})
    if (!v) return v;
  if (Validation v = validate(c.filter, c.recording.rate_hz); !v) return v;
  const StudyScene& s = c.scene;
  if (!all_finite(s.region_min) || !all_finite(s.region_max) ||
      !(s.region_min.array() < s.region_max.array()).all())
    return {"scene.region", "region_min must lie below region_max on every axis"};
  if (!std::isfinite(s.alpha) || !(s.alpha > 0) || s.alpha > ProblemLimits::kMaxAlpha)
    return {"scene.alpha", "must be in (0, 1e3]"};
  for (const auto& [v, name] :
       {std::pair{s.table_height, "scene.table_height"},
        std::pair{s.user_distance, "scene.user_distance"},
        std::pair{s.l5_height_ratio, "scene.l5_height_ratio"}, std::pair{s.d_safe, "scene.d_safe"},
        std::pair{s.d_elbow, "scene.d_elbow"}})
    if (!std::isfinite(v) || v < 0 || v > 3) return {name, "must be in [0, 3]"};
  return validate(c.solver);
}

/// The RP posture problem of one participant and task: the paper's (docs/optimisation.md §1),
/// with the participant's rest posture as q_measured (it fixes the prosthesis' angles).
[[nodiscard]] inline HandoverProblemd study_problem(const StudyConfig& c, double stature,
                                                    double y_task, const JointVectord& q_rest) {
  HandoverProblemd p;
  p.arm = make_arm_model(from_stature(stature, c.side), c.side);
  p.impairment = c.impairment;
  p.range_of_motion = c.range_of_motion;
  p.terms.q_measured = q_rest;
  p.terms.alpha = c.scene.alpha;
  p.zeta = c.grasp.zeta;
  Isometry3d R_T_B = Isometry3d::Identity();
  R_T_B.linear() = Eigen::AngleAxisd(kPi<double>, Vector3d::UnitZ()).toRotationMatrix();
  R_T_B.translation() = Vector3d(c.scene.user_distance, 0.0,
                                 c.scene.l5_height_ratio * stature - c.scene.table_height);
  p.task.region = box_region_in_robot_frame<double>(R_T_B, c.scene.region_min, c.scene.region_max);
  p.task.equality = CoordinateEquality<double>{Axis::Y, y_task};
  p.task.d_safe = c.scene.d_safe;
  p.task.d_elbow = c.scene.d_elbow;
  p.task.object_in_hand = c.grasp.object_in_hand;
  return p;
}

namespace detail {
/// An independent stream per (stature, participant, y_task, condition): results do not depend
/// on the order in which trials run.
[[nodiscard]] inline std::mt19937_64 study_rng(std::uint64_t seed, std::size_t a, std::size_t b,
                                               std::size_t c, std::size_t d) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(a),    static_cast<std::uint32_t>(b),
                    static_cast<std::uint32_t>(c),    static_cast<std::uint32_t>(d)};
  return std::mt19937_64(seq);
}
}  // namespace detail

/// Moves, records and scores one grasp (docs/study.md §2): the grasp posture, the timing, the
/// recording (returned through `recording` when given) and the library's metrics on it:
/// compute_motion_metrics (T_f, Ψ̄, J, the blocked joints' excursion) and compensation_cost_at
/// the end event. Fills the grasp and metric fields of `trial`.
/// @throws Error from grasp_posture for an invalid target
inline void simulate_trial(const StudyConfig& c, const ArmModeld& arm, const JointVectord& q_rest,
                           const GraspTarget& target, std::mt19937_64& rng, StudyTrial& trial,
                           SimulatedRecording* recording = nullptr) {
  const GraspPosture g =
      grasp_posture(arm, c.impairment, c.range_of_motion, q_rest, target, c.grasp);
  trial.grasp = g.status;
  trial.block_violation = g.block_violation;
  if (g.status == GraspStatus::Unreachable) {
    std::ostringstream os;
    os << "the object is out of reach (grasp point missed by " << g.position_error << " m)";
    trial.note = os.str();
    return;
  }
  const JointVectord q_n = nominal_posture();
  trial.psi_grasp = compensation_cost(c.impairment, g.q, q_n);
  ArmFrames<double> f;
  forward_kinematics(arm, q_rest, f);
  const double distance =
      (segment_point(f, Segment::Hand, c.grasp.object_in_hand) - target.object_position).norm();
  std::normal_distribution<double> z(0.0, c.timing.time_log_sigma);
  trial.movement_time = fitts_movement_time(c.timing, distance) * std::exp(z(rng));
  trial.stabilisation_time =
      stabilisation_time(c.timing, trial.psi_grasp, g.block_violation) * std::exp(z(rng));
  const SimulatedRecording r = simulate_recording(
      q_rest, g.q, trial.movement_time, trial.stabilisation_time, c.recording, c.noise, rng);
  if (recording) *recording = r;
  MotionMetricsOptions<double> o;
  o.impairment = c.impairment;
  o.q_nominal = q_n;
  o.end_time = r.end_time;
  o.filter = c.filter;
  try {
    const MotionMetrics<double> m = compute_motion_metrics<double>(r.t, r.q, r.qdot, o);
    trial.task_duration = m.task_duration;
    trial.psi_mean = m.psi_mean;
    trial.psi_interaction = compensation_cost_at<double>(c.impairment, r.t, r.q, q_n, r.end_time);
    trial.jerk = m.jerk.total;
    trial.wrist_displacement = m.blocked_excursion_max;
    trial.onset_at_start = m.onset.at_start;
    trial.onset_noise_limited = m.onset.noise_limited;
    trial.scored = true;
  } catch (const Error& e) {
    trial.note = std::string("metrics: ") + e.what();
  }
}
/// Runs the study: for each stature, participant, y_task and condition (HP, RP) one trial.
/// @throws Error naming the field when validate(config) fails
/// Real-time: no.
[[nodiscard]] inline StudyResult run_study(const StudyConfig& c) {
  validate(c).throw_if_invalid();
  const auto t0 = std::chrono::steady_clock::now();
  StudyResult out;
  HandoverOptimizer optimizer(c.solver);
  for (std::size_t s = 0; s < c.statures.size(); ++s) {
    const double stature = c.statures[s];
    const ArmModeld arm = make_arm_model(from_stature(stature, c.side), c.side);
    for (int r = 1; r <= c.repetitions; ++r) {
      std::mt19937_64 person = detail::study_rng(c.seed, s, static_cast<std::size_t>(r), 0, 0);
      std::normal_distribution<double> g(0.0, 1.0);
      JointVectord q_rest = c.rest_posture;
      for (int i = 0; i < kNumJoints; ++i)
        q_rest(i) += (c.impairment.blocked(i) ? c.prosthesis_sigma : c.rest_sigma) * g(person);
      q_rest = q_rest.cwiseMax(c.range_of_motion.lower).cwiseMin(c.range_of_motion.upper);
      std::ostringstream label;
      label << 'H' << std::lround(stature * 100) << '-' << r;
      for (std::size_t y = 0; y < c.y_tasks.size(); ++y)
        for (const char* condition : {"HP", "RP"}) {
          const bool robot = condition[0] == 'R';
          std::mt19937_64 rng =
              detail::study_rng(c.seed, s, static_cast<std::size_t>(r), y + 1, robot ? 2 : 1);
          StudyTrial t;
          t.subject = label.str();
          t.stature = stature;
          t.participant = r;
          t.condition = condition;
          t.y_task = c.y_tasks[y];
          GraspTarget target;
          if (robot) {
            const HandoverProblemd p = study_problem(c, stature, c.y_tasks[y], q_rest);
            const Solution sol = optimizer.solve(p);
            t.rp_status = sol.status;
            if (!sol.ok()) {
              t.note =
                  std::string("the optimiser found no optimum (") + to_string(sol.status) + ")";
              out.trials.push_back(std::move(t));
              continue;
            }
            target = robot_presentation(arm, sol.q, c.grasp, c.robot_position_sigma, rng);
          } else {
            target = human_presentation(c.passer, stature, c.y_tasks[y], rng);
          }
          simulate_trial(c, arm, q_rest, target, rng, t);
          out.trials.push_back(std::move(t));
        }
    }
  }
  out.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

/// The trials CSV (docs/study.md §4): header `subject,condition,y_task,T_f,psi_mean,
/// psi_interaction,J,wrist_displacement_deg`, one scored trial per line (units s, rad², rad²,
/// rad²/s⁵, deg), the input of `ergohand stats` and of the report's study view.
inline void write_trials_csv(std::ostream& out, const StudyResult& r) {
  out << "subject,condition,y_task,T_f,psi_mean,psi_interaction,J,wrist_displacement_deg\n";
  std::ostringstream line;
  line << std::setprecision(10);
  for (const StudyTrial& t : r.trials) {
    if (!t.scored) continue;
    line.str("");
    line << t.subject << ',' << t.condition << ',' << t.y_task << ',' << t.task_duration << ','
         << t.psi_mean << ',' << t.psi_interaction << ',' << t.jerk << ','
         << rad_to_deg(t.wrist_displacement) << '\n';
    out << line.str();
  }
}

}  // namespace ergohand
