// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The optimiser's public vocabulary: Status, SolvePath, SolverOptions (and their validation)
/// and Solution. Eigen only: it does not need NLopt, so code that reads or writes solutions
/// links against ergohand::ergohand alone (docs/optimisation.md §2).
#pragma once

#include <ergohand/problem.hpp>
#include <ergohand/types.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace ergohand {

/// Outcome of a solve. Only Optimal promises a converged posture meeting every constraint.
enum class Status {
  Optimal,         ///< converged, every constraint within SolverOptions::feasibility_tolerance
  Infeasible,      ///< no feasible posture found; q is the least-violating one
  InvalidInput,    ///< the problem or the options failed validation; see Solution::validation
  MaxTime,         ///< the time budget ran out; q is the best posture so far (check max_violation)
  MaxEvaluations,  ///< the evaluation budget ran out; q is the best posture so far
  SolverFailure,   ///< no local run converged (numerical failure); q is the best posture so far
};

[[nodiscard]] constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::Optimal:
      return "optimal";
    case Status::Infeasible:
      return "infeasible";
    case Status::InvalidInput:
      return "invalid_input";
    case Status::MaxTime:
      return "max_time";
    case Status::MaxEvaluations:
      return "max_evaluations";
    case Status::SolverFailure:
      return "solver_failure";
  }
  return "unknown";
}

/// Which local run produced the returned posture.
enum class SolvePath {
  None,          ///< nothing ran (invalid input)
  Slsqp,         ///< NLopt SLSQP from the warm or measured start
  Auglag,        ///< NLopt AUGLAG + LBFGS from that start, polished by SLSQP
  SlsqpRestart,  ///< NLopt SLSQP from another start (nominal posture, centre of the bounds, …)
  Sqp,           ///< ergohand's own SQP from the warm start or the measured posture
  SqpRestart,    ///< ergohand's own SQP from another start
};

[[nodiscard]] constexpr const char* to_string(SolvePath p) noexcept {
  switch (p) {
    case SolvePath::None:
      return "none";
    case SolvePath::Slsqp:
      return "slsqp";
    case SolvePath::Auglag:
      return "auglag";
    case SolvePath::SlsqpRestart:
      return "slsqp_restart";
    case SolvePath::Sqp:
      return "sqp";
    case SolvePath::SqpRestart:
      return "sqp_restart";
  }
  return "unknown";
}

/// Tuning of HandoverOptimizer; the defaults suit the paper's problems in metres and radians.
/// Why each default is what it is: docs/optimisation.md §2 and §4.
struct SolverOptions {
  double feasibility_tolerance{1e-6};  ///< [m or rad] largest violation of a feasible posture, > 0
  double constraint_tolerance{1e-9};   ///< [m] per-constraint tolerance of the local runs, > 0
  double xtol_rel{1e-9};               ///< relative step tolerance of the local runs, ≥ 0
  double ftol_abs{1e-14};              ///< absolute objective tolerance of NLopt's runs, ≥ 0
  int max_evaluations{4000};           ///< objective evaluations over every run of one solve, ≥ 1
  int max_evaluations_per_attempt{400};  ///< cap of one local run, ≥ 1
  int max_evaluations_per_restart{60};   ///< cap of the SQP from each further cold start, ≥ 1
  double max_time_s{0.05};               ///< [s] wall-time budget of one solve, in (0, kMaxTimeS]
  int cold_starts{3};  ///< SQP starts of a cold solve (measured, nominal, midpoint, …), ≥ 1
  bool mirror_start{true};  ///< cold solves also start from the mirror branch of the best optimum
  bool cold_auglag{false};  ///< cold solves also run AUGLAG + LBFGS polished by SLSQP
  bool own_sqp{true};       ///< starts run ergohand's SQP (else NLopt SLSQP)
  bool fallbacks{true};     ///< AUGLAG + LBFGS and further starts when nothing is feasible
  int restarts{4};          ///< further NLopt SLSQP starts among the fallbacks, ≥ 0

  /// [s] largest accepted max_time_s: the deadline stays representable in steady_clock ticks.
  static constexpr double kMaxTimeS = 1e6;

  /// The defaults plus the cold AUGLAG attempt, for offline use (docs/optimisation.md §4).
  [[nodiscard]] static SolverOptions thorough() noexcept {
    SolverOptions o;
    o.cold_auglag = true;
    return o;
  }
};

/// Checks every SolverOptions field; the field is named "options.<member>".
/// HandoverOptimizer::solve() runs it and returns Status::InvalidInput when it fails.
[[nodiscard]] inline Validation validate(const SolverOptions& o) {
  using std::isfinite;
  const auto positive = [](double v) { return isfinite(v) && v > 0.0; };
  const auto non_negative = [](double v) { return isfinite(v) && v >= 0.0; };
  if (!positive(o.feasibility_tolerance))
    return {"options.feasibility_tolerance", "must be finite and positive"};
  if (!positive(o.constraint_tolerance))
    return {"options.constraint_tolerance", "must be finite and positive"};
  if (!non_negative(o.xtol_rel)) return {"options.xtol_rel", "must be finite and non-negative"};
  if (!non_negative(o.ftol_abs)) return {"options.ftol_abs", "must be finite and non-negative"};
  if (o.max_evaluations < 1) return {"options.max_evaluations", "must be at least 1"};
  if (o.max_evaluations_per_attempt < 1)
    return {"options.max_evaluations_per_attempt", "must be at least 1"};
  if (o.max_evaluations_per_restart < 1)
    return {"options.max_evaluations_per_restart", "must be at least 1"};
  if (!positive(o.max_time_s) || o.max_time_s > SolverOptions::kMaxTimeS)
    return {"options.max_time_s", "must be finite and in (0, 1e6] s"};
  if (o.cold_starts < 1) return {"options.cold_starts", "must be at least 1"};
  if (o.restarts < 0) return {"options.restarts", "must be non-negative"};
  return {};
}

/// Result of HandoverOptimizer::solve(). All positions in B.
struct Solution {
  Status status{Status::InvalidInput};
  SolvePath path{SolvePath::None};
  /// For InvalidInput: the offending field and the reason; ok() (empty field) otherwise.
  Validation validation{};
  JointVectord q{JointVectord::Constant(std::numeric_limits<double>::quiet_NaN())};  ///< q* [rad]
  double objective{std::numeric_limits<double>::quiet_NaN()};                        ///< f(q*)
  double psi{std::numeric_limits<double>::quiet_NaN()};           ///< Ψ(q*) [rad²]
  double psi_measured{std::numeric_limits<double>::quiet_NaN()};  ///< Ψ(q_m) [rad²]
  Vector3d object_position{Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())};
  Vector3d elbow_position{Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())};
  Isometry3d hand_pose{Isometry3d::Identity()};  ///< B_T_H(q*)
  ConstraintSummary<double> constraints{};       ///< every constraint's value and margin
  double max_violation{std::numeric_limits<double>::infinity()};  ///< [m or rad], ≥ 0
  int evaluations{0};       ///< objective evaluations over every local run
  int attempts{0};          ///< local runs started (own SQP and NLopt alike)
  double solve_time_us{0};  ///< wall time of solve()

  [[nodiscard]] bool ok() const noexcept { return status == Status::Optimal; }
};

}  // namespace ergohand
