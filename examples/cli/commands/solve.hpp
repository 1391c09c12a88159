// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// `ergohand solve`: the recommended handover posture (docs/cli.md, "ergohand solve";
/// docs/optimisation.md §1).
#pragma once

#include <ergohand/optimizer.hpp>
#include "../help.hpp"
#include "../json/model.hpp"
#include "../json/write.hpp"
#include "requests.hpp"

#include <optional>

namespace ergohand::cli {

/// A posture request.
struct SolveRequest {
  HandoverProblemd problem;
  std::optional<JointVectord> warm_start;  ///< [rad]
  SolverOptions options;
};

[[nodiscard]] inline SolveRequest read_solve_request(const json& request) {
  SolveRequest r;
  HandoverProblemd& p = r.problem;
  p.arm = read_arm(request);
  p.impairment = read_impairment(request);
  p.range_of_motion = read_range_of_motion(request);
  p.terms.q_measured = read_joints_deg(request, "q_measured_deg");
  if (find_member(request, "q_nominal_deg"))
    p.terms.q_nominal = read_joints_deg(request, "q_nominal_deg");
  p.terms.alpha = number_or(request, "", "alpha", p.terms.alpha);
  if (const json* zeta = find_member(request, "zeta_deg"))
    p.zeta = deg_to_rad(read_number(*zeta, "zeta_deg"));
  p.task = read_task(request);
  if (find_member(request, "warm_start_deg"))
    r.warm_start = read_joints_deg(request, "warm_start_deg");
  r.options = read_solver_options(request);
  return r;
}

/// The answer of `ergohand solve` for a solution that passed validation.
[[nodiscard]] inline json solution_to_json(const Solution& s) {
  json constraints = json::array();
  for (int i = 0; i < s.constraints.count; ++i)
    constraints.push_back(constraint_to_json(s.constraints.reports[static_cast<std::size_t>(i)]));
  json j = {{"status", to_string(s.status)},
            {"q_deg", to_json(rad_to_deg(s.q))},
            {"objective", s.objective},
            {"psi", s.psi},
            {"psi_measured", s.psi_measured},
            {"object_position", to_json(s.object_position)},
            {"elbow_position", to_json(s.elbow_position)},
            {"hand_pose", pose_to_json(s.hand_pose)},
            {"max_violation", s.max_violation},
            {"evaluations", s.evaluations},
            {"solve_time_us", s.solve_time_us},
            {"attempts", s.attempts},
            {"path", to_string(s.path)},
            {"constraints", std::move(constraints)}};
  // A reason for other outcomes (a solver set-up failure), when the library gives one.
  if (!s.validation.ok()) j["message"] = s.validation.reason;
  return j;
}

/// `ergohand solve` on one request.
/// @param optimizer reused across requests (one per thread)
/// @throws Failure for invalid input, including a solve that reports Status::InvalidInput
[[nodiscard]] inline json run_solve(const json& request, HandoverOptimizer& optimizer) {
  const SolveRequest r = read_solve_request(request);
  optimizer.set_options(r.options);
  const Solution s =
      r.warm_start ? optimizer.solve(r.problem, *r.warm_start) : optimizer.solve(r.problem);
  if (s.status == Status::InvalidInput)
    throw Failure(request_field(s.validation.field), s.validation.reason);
  return solution_to_json(s);
}

/// Registers `ergohand solve`; a batch reuses one optimizer.
inline void register_solve(CLI::App& app, Runner& runner) {
  add_request_command(
      app, "solve", solve_help,
      [](const RequestOptions& o) {
        HandoverOptimizer optimizer;
        return run_requests([&optimizer](const json& r) { return run_solve(r, optimizer); }, o);
      },
      runner);
}

}  // namespace ergohand::cli
