// SPDX-License-Identifier: BSD-3-Clause
// ergohand against the paper's solver, side by side on the same problems, in one run.
//
//   compare_solvers [N] [seed]      (defaults 1000 and 20251)
//
// N random feasible problems of the paper's form (paper_problems.hpp) are solved by
//   ergohand_cold          HandoverOptimizer, default options (3-start SQP + mirror start)
//   ergohand_cold_thorough SolverOptions::thorough(): the default plus AUGLAG + polish
//   ergohand_cold_single   one SQP run from the measured posture
//   ergohand_warm        HandoverOptimizer, from the previous optimum after the measured
//                        posture moved up to ±3° per joint (the online re-solve)
//   alglib_aul_cold      ALGLIB minnlc + minnlcsetalgoaul from the measured posture (the
//                        paper's method)
//   alglib_aul_warm      the same from the previous optimum
//   nlopt_auglag         NLopt AUGLAG + LBFGS from the measured posture
// All get the same analytic gradients (ProblemEvaluator: one FK pass per point), the same
// start points and equivalent tolerances; every result is judged by the same independent
// feasibility check (ProblemEvaluator::summarize, 1e-6 m or rad). Heap allocations inside
// each solve are counted: C++ operator new (ergohand's own code) separately from C malloc
// (NLopt, ALGLIB). The last line of the output is one JSON object (docs/performance.md).
#include "paper_problems.hpp"

#include <nlopt.h>
#include <libalglib/optimization.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <new>
#include <string>
#include <vector>

// --- Allocation counters: glibc's malloc family interposed, operator new replaced. ----------
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
}
namespace counters {
std::atomic<long> c_allocations{0};
std::atomic<long> cxx_allocations{0};
}  // namespace counters
extern "C" {
void* malloc(std::size_t n) {
  ++counters::c_allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  ++counters::c_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  ++counters::c_allocations;
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}
namespace counters {
inline void* allocate(std::size_t n) {
  ++cxx_allocations;
  if (void* p = __libc_malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
}  // namespace counters
void* operator new(std::size_t n) { return counters::allocate(n); }
void* operator new[](std::size_t n) { return counters::allocate(n); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }

using namespace ergohand;

namespace {

using Clock = std::chrono::steady_clock;

/// Tolerances shared by every solver (SolverOptions' defaults).
constexpr double kXtolRel = 1e-9;
constexpr double kFtolAbs = 1e-14;
constexpr double kConstraintTolerance = 1e-9;
constexpr double kFeasible = 1e-6;  ///< acceptance: largest violation [m or rad]
constexpr int kMaxEvaluations = 4000;

/// ALGLIB AUL settings, tuned so that its results pass the feasibility check (see
/// docs/performance.md): penalty ρ, outer iterations, inner stopping rule.
constexpr double kAlglibRho = 1000.0;
constexpr int kAlglibOuterIterations = 10;
constexpr double kAlglibEpsX = 1e-9;

/// What a solver returns: its posture and how many evaluations it used.
struct Outcome {
  JointVectord q;
  int evaluations{0};
};

struct Result {
  JointVectord q;
  int evaluations{0};
  double time_us{0};
  long c_allocations{0}, cxx_allocations{0};
};

/// The outcome as judged by the library's own check, whatever the solver claimed.
struct Judged {
  double objective{0};
  double violation{0};
};

Judged judge(const HandoverProblemd& p, const JointVectord& q) {
  ProblemEvaluator<double> e;
  e.reset(p);
  ConstraintSummary<double> s;
  e.summarize(q, s);
  return {e.objective_value(), s.max_violation};
}

template <typename F>
Result timed(F&& solve) {
  const long c0 = counters::c_allocations, x0 = counters::cxx_allocations;
  const auto t0 = Clock::now();
  Result r;
  const Outcome o = solve();
  r.time_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  r.q = o.q;
  r.evaluations = o.evaluations;
  r.cxx_allocations = counters::cxx_allocations - x0;
  r.c_allocations = counters::c_allocations - c0 - r.cxx_allocations;  // new calls malloc too
  return r;
}

// --- ALGLIB minnlc, AUL -------------------------------------------------------------------
struct AlglibContext {
  ProblemEvaluator<double>* evaluator;
  int equalities, inequalities;
};

/// fi = [f, h (equalities), c (inequalities, ≤ 0)], jac row by row, as minnlc expects.
void alglib_jacobian(const alglib::real_1d_array& x, alglib::real_1d_array& fi,
                     alglib::real_2d_array& jac, void* ptr) {
  auto* ctx = static_cast<AlglibContext*>(ptr);
  ProblemEvaluator<double>& e = *ctx->evaluator;
  e.evaluate(Eigen::Map<const JointVectord>(x.getcontent()));
  fi[0] = e.objective_value();
  for (int j = 0; j < kNumJoints; ++j) jac[0][j] = e.objective_gradient()(j);
  int row = 1;
  if (ctx->equalities == 1) {
    fi[row] = e.equality();
    for (int j = 0; j < kNumJoints; ++j) jac[row][j] = e.equality_gradient()(j);
    ++row;
  }
  for (int i = 0; i < ctx->inequalities; ++i, ++row) {
    fi[row] = e.inequalities()(i);
    for (int j = 0; j < kNumJoints; ++j) jac[row][j] = e.inequality_jacobian()(i, j);
  }
}

Outcome solve_alglib(const HandoverProblemd& p, const JointVectord& start) {
  ProblemEvaluator<double> e;
  e.reset(p);
  AlglibContext ctx{&e, e.has_equality() ? 1 : 0, e.num_inequalities()};
  const JointVectord x0 = start.cwiseMax(e.bounds().lower).cwiseMin(e.bounds().upper);
  alglib::real_1d_array x, lower, upper;
  x.setcontent(kNumJoints, x0.data());
  lower.setcontent(kNumJoints, e.bounds().lower.data());
  upper.setcontent(kNumJoints, e.bounds().upper.data());
  alglib::minnlcstate state;
  alglib::minnlccreate(kNumJoints, x, state);
  alglib::minnlcsetbc(state, lower, upper);
  alglib::minnlcsetnlc(state, ctx.equalities, ctx.inequalities);
  alglib::minnlcsetcond(state, kAlglibEpsX, kMaxEvaluations);
  alglib::minnlcsetalgoaul(state, kAlglibRho, kAlglibOuterIterations);
  alglib::minnlcoptimize(state, alglib_jacobian, nullptr, &ctx);
  alglib::minnlcreport report;
  alglib::minnlcresults(state, x, report);
  Outcome out;
  for (int j = 0; j < kNumJoints; ++j) out.q(j) = x[j];
  out.evaluations = static_cast<int>(report.nfev);
  return out;
}

// --- NLopt AUGLAG + LBFGS -----------------------------------------------------------------
double nlopt_objective(unsigned, const double* x, double* grad, void* data) {
  auto& e = *static_cast<ProblemEvaluator<double>*>(data);
  e.evaluate(Eigen::Map<const JointVectord>(x));
  if (grad) Eigen::Map<JointVectord>{grad} = e.objective_gradient();
  return e.objective_value();
}
void nlopt_inequalities(unsigned m, double* c, unsigned, const double* x, double* grad,
                        void* data) {
  auto& e = *static_cast<ProblemEvaluator<double>*>(data);
  e.evaluate(Eigen::Map<const JointVectord>(x));
  const auto rows = static_cast<Eigen::Index>(m);
  Eigen::Map<Eigen::VectorXd>(c, rows) = e.inequalities().head(rows);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, kNumJoints, Eigen::RowMajor>;
  if (grad) Eigen::Map<RowMajor>(grad, rows, kNumJoints) = e.inequality_jacobian().topRows(rows);
}
double nlopt_equality(unsigned, const double* x, double* grad, void* data) {
  auto& e = *static_cast<ProblemEvaluator<double>*>(data);
  e.evaluate(Eigen::Map<const JointVectord>(x));
  if (grad) Eigen::Map<JointVectord>{grad} = e.equality_gradient();
  return e.equality();
}

Outcome solve_nlopt_auglag(const HandoverProblemd& p, const JointVectord& start) {
  ProblemEvaluator<double> e;
  e.reset(p);
  nlopt_opt opt = nlopt_create(NLOPT_AUGLAG, kNumJoints);
  nlopt_opt local = nlopt_create(NLOPT_LD_LBFGS, kNumJoints);
  nlopt_set_xtol_rel(local, kXtolRel);
  nlopt_set_ftol_abs(local, kFtolAbs);
  nlopt_set_local_optimizer(opt, local);
  nlopt_destroy(local);
  nlopt_set_lower_bounds(opt, e.bounds().lower.data());
  nlopt_set_upper_bounds(opt, e.bounds().upper.data());
  nlopt_set_xtol_rel(opt, kXtolRel);
  nlopt_set_ftol_abs(opt, kFtolAbs);
  nlopt_set_maxeval(opt, kMaxEvaluations);
  nlopt_set_min_objective(opt, nlopt_objective, &e);
  std::vector<double> tol(static_cast<std::size_t>(e.num_inequalities()), kConstraintTolerance);
  nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(e.num_inequalities()),
                                   nlopt_inequalities, &e, tol.data());
  if (e.has_equality())
    nlopt_add_equality_constraint(opt, nlopt_equality, &e, kConstraintTolerance);
  JointVectord q = start.cwiseMax(e.bounds().lower).cwiseMin(e.bounds().upper);
  double f = 0;
  nlopt_optimize(opt, q.data(), &f);
  const int evaluations = nlopt_get_numevals(opt);
  nlopt_destroy(opt);
  return {q, evaluations};
}

// --- Statistics -------------------------------------------------------------------------
struct Row {
  std::vector<double> times;
  int feasible{0};
  double objective_sum{0};
  long c_allocations{0}, cxx_allocations{0}, evaluations{0};

  void add(const HandoverProblemd& p, const Result& r) {
    times.push_back(r.time_us);
    const Judged j = judge(p, r.q);
    if (j.violation <= kFeasible) ++feasible;
    objective_sum += j.objective;
    c_allocations += r.c_allocations;
    evaluations += r.evaluations;
    cxx_allocations += r.cxx_allocations;
  }
  [[nodiscard]] double percentile(double f) const {
    std::vector<double> t = times;
    std::sort(t.begin(), t.end());
    const auto k = static_cast<std::size_t>(f * static_cast<double>(t.size() - 1) + 0.5);
    return t[std::min(k, t.size() - 1)];
  }
  [[nodiscard]] double mean_objective() const {
    return objective_sum / static_cast<double>(times.size());
  }
};

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 1000;
  const unsigned seed = argc > 2 ? static_cast<unsigned>(std::atoi(argv[2])) : 20251u;
  if (n <= 0) {
    std::fprintf(stderr, "usage: compare_solvers [N > 0] [seed]\n");
    return 2;
  }
  int redrawn = 0;
  const std::vector<bench::PaperCase> cases = bench::paper_cases(n, seed, &redrawn);
  std::printf(
      "compare_solvers: %d problems of the paper's form (seed %u; %d infeasible draws "
      "redrawn)\n",
      n, seed, redrawn);

  HandoverOptimizer cold;
  HandoverOptimizer thorough(SolverOptions::thorough());
  SolverOptions single_options;
  single_options.cold_starts = 1;
  single_options.mirror_start = false;
  HandoverOptimizer single(single_options);
  HandoverOptimizer warm;
  // One solve each first, so that the optimisers' one-time set-up is not timed.
  (void)cold.solve(cases[0].problem);
  (void)thorough.solve(cases[0].problem);
  (void)single.solve(cases[0].problem);
  (void)warm.solve(cases[0].moved, cases[0].reference_q);

  const std::vector<std::string> names{
      "ergohand_cold",   "ergohand_cold_thorough", "ergohand_cold_single", "ergohand_warm",
      "alglib_aul_cold", "alglib_aul_warm",        "nlopt_auglag"};
  std::map<std::string, Row> rows;
  for (const bench::PaperCase& c : cases) {
    const JointVectord& q_m = c.problem.terms.q_measured;
    const auto outcome = [](const Solution& s) { return Outcome{s.q, s.evaluations}; };
    rows["ergohand_cold"].add(c.problem, timed([&] { return outcome(cold.solve(c.problem)); }));
    rows["ergohand_cold_thorough"].add(c.problem,
                                       timed([&] { return outcome(thorough.solve(c.problem)); }));
    rows["ergohand_cold_single"].add(c.problem,
                                     timed([&] { return outcome(single.solve(c.problem)); }));
    // Online use: the previous re-solve of this user's problem (untimed) leaves the
    // optimiser's SQP Hessian behind; then the posture moves and the timed re-solve starts
    // from the previous optimum, like every warm solver here.
    (void)warm.solve(c.problem, c.reference_q);
    rows["ergohand_warm"].add(c.moved,
                              timed([&] { return outcome(warm.solve(c.moved, c.reference_q)); }));
    rows["alglib_aul_cold"].add(c.problem, timed([&] { return solve_alglib(c.problem, q_m); }));
    rows["alglib_aul_warm"].add(c.moved,
                                timed([&] { return solve_alglib(c.moved, c.reference_q); }));
    rows["nlopt_auglag"].add(c.problem, timed([&] { return solve_nlopt_auglag(c.problem, q_m); }));
  }

  std::printf("\n%-24s %10s %10s %10s %9s %15s %7s %10s %12s\n", "solver", "p50 [us]", "p99 [us]",
              "max [us]", "feasible", "mean objective", "evals", "new/solve", "malloc/solve");
  for (const std::string& name : names) {
    const Row& r = rows[name];
    std::printf("%-24s %10.1f %10.1f %10.1f %4d/%-4d %15.9f %7.1f %10.2f %12.2f\n", name.c_str(),
                r.percentile(0.5), r.percentile(0.99), r.percentile(1.0), r.feasible, n,
                r.mean_objective(), static_cast<double>(r.evaluations) / n,
                static_cast<double>(r.cxx_allocations) / n,
                static_cast<double>(r.c_allocations) / n);
  }
  const double ratio_cold =
      rows["alglib_aul_cold"].percentile(0.5) / rows["ergohand_cold"].percentile(0.5);
  const double ratio_cold_thorough =
      rows["alglib_aul_cold"].percentile(0.5) / rows["ergohand_cold_thorough"].percentile(0.5);
  const double ratio_cold_single =
      rows["alglib_aul_cold"].percentile(0.5) / rows["ergohand_cold_single"].percentile(0.5);
  const double ratio_warm =
      rows["alglib_aul_warm"].percentile(0.5) / rows["ergohand_warm"].percentile(0.5);
  std::printf(
      "\np50 ratios: ALGLIB cold / ergohand cold %.1f, / thorough cold %.1f, / single-start "
      "%.1f; ALGLIB warm / ergohand warm %.1f\n",
      ratio_cold, ratio_cold_thorough, ratio_cold_single, ratio_warm);
  std::printf(
      "allocations: 'new' counts C++ operator new (ergohand's code), 'malloc' C "
      "allocations (NLopt, ALGLIB)\n\n");

  std::printf("{\"problems\": %d, \"seed\": %u, \"solvers\": {", n, seed);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const Row& r = rows[names[i]];
    std::printf(
        "%s\"%s\": {\"p50_us\": %.2f, \"p99_us\": %.2f, \"max_us\": %.2f, "
        "\"feasible\": %d, \"mean_objective\": %.12g, \"cxx_allocations_per_solve\": "
        "%.3f, \"c_allocations_per_solve\": %.3f}",
        i ? ", " : "", names[i].c_str(), r.percentile(0.5), r.percentile(0.99), r.percentile(1.0),
        r.feasible, r.mean_objective(), static_cast<double>(r.cxx_allocations) / n,
        static_cast<double>(r.c_allocations) / n);
  }
  std::printf(
      "}, \"ratio_p50_cold\": %.3f, \"ratio_p50_cold_thorough\": %.3f, "
      "\"ratio_p50_cold_single\": %.3f, "
      "\"ratio_p50_warm\": %.3f}\n",
      ratio_cold, ratio_cold_thorough, ratio_cold_single, ratio_warm);
  return 0;
}
