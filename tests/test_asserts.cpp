// SPDX-License-Identifier: BSD-3-Clause
// Tests of ERGOHAND_ASSERT (detail/assert.hpp) in the headers it guards. This executable is
// compiled with ERGOHAND_ENABLE_ASSERTS, so the checks run in every build type: each death
// test forks, breaks a precondition in the child, and checks that the child aborted with the
// message on stderr. tests/test_types.cpp checks that the macro is off under NDEBUG.
#include <ergohand/detail/assert.hpp>
#include <ergohand/detail/dense_qp.hpp>
#include <ergohand/detail/finite_difference.hpp>
#include <ergohand/problem.hpp>
#include <ergohand/task.hpp>

#include <catch2/catch.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <string>

using namespace ergohand;

namespace {

struct ChildResult {
  bool aborted{false};
  std::string stderr_text;
};

/// Runs f in a forked child with stderr captured. The child exits 0 when f returns.
template <typename F>
ChildResult run_in_child(F f) {
  int fds[2];
  REQUIRE(pipe(fds) == 0);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    close(fds[0]);
    dup2(fds[1], STDERR_FILENO);
    std::signal(SIGABRT, SIG_DFL);  // not Catch's fatal-signal report
    f();
    _exit(0);
  }
  close(fds[1]);
  ChildResult r;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;)
    r.stderr_text.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  r.aborted = WIFSIGNALED(status) && WTERMSIG(status) == SIGABRT;
  return r;
}

template <typename F>
void expect_precondition_failure(F f, const std::string& message) {
  const ChildResult r = run_in_child(f);
  CAPTURE(r.stderr_text);
  CHECK(r.aborted);
  CHECK_THAT(r.stderr_text, Catch::Contains("ergohand: precondition failed: " + message));
}

TaskRegiond two_faces() {
  TaskRegiond r;
  r.add_halfspace({1.0, 0.0, 0.0}, 1.0);
  r.add_halfspace({0.0, 1.0, 0.0}, 1.0);
  return r;
}

}  // namespace

#if ERGOHAND_ASSERTS_ENABLED

TEST_CASE("a passing ERGOHAND_ASSERT does nothing; a failing one aborts with its message",
          "[asserts]") {
  const ChildResult ok = run_in_child([] { ERGOHAND_ASSERT(1 + 1 == 2, "arithmetic"); });
  CHECK_FALSE(ok.aborted);
  CHECK(ok.stderr_text.empty());
  expect_precondition_failure([] { ERGOHAND_ASSERT(1 + 1 == 3, "arithmetic"); },
                              "arithmetic (1 + 1 == 3) at ");
}

TEST_CASE("TaskRegion face accessors check the index", "[asserts][task]") {
  const TaskRegiond r = two_faces();
  CHECK(r.normal(1).y() == 1.0);  // in range: fine
  expect_precondition_failure([&] { (void)r.normal(2); },
                              "TaskRegion::normal: face index out of range");
  expect_precondition_failure([&] { (void)r.normal(-1); },
                              "TaskRegion::normal: face index out of range");
  expect_precondition_failure([&] { (void)r.offset(2); },
                              "TaskRegion::offset: face index out of range");
  expect_precondition_failure([&] { (void)r.margin(5, Vector3d::Zero()); },
                              "TaskRegion::margin: face index out of range");
}

TEST_CASE("ProblemEvaluator used before reset() stops", "[asserts][problem]") {
  expect_precondition_failure(
      [] {
        ProblemEvaluator<double> e;
        e.evaluate(JointVectord::Zero());
      },
      "ProblemEvaluator used before reset()");
  expect_precondition_failure([] { (void)ProblemEvaluator<double>{}.num_inequalities(); },
                              "ProblemEvaluator used before reset()");
  expect_precondition_failure(
      [] {
        ProblemEvaluator<double> e;
        ConstraintSummary<double> s;
        e.summarize(JointVectord::Zero(), s);
      },
      "ProblemEvaluator used before reset()");
}

TEST_CASE("dynamic sizes are checked: DenseQp rows and bounds, Fornberg stencils",
          "[asserts][dense_qp]") {
  using Qp = detail::DenseQp<2, 4>;
  expect_precondition_failure(
      [] {
        Qp qp;
        Qp::Rows A(2, 2);
        A << 1, 0, 0, 1;
        Qp::Values b(3);  // one bound too many
        b.setZero();
        Qp::Vector x;
        Qp::Values u;
        (void)qp.solve(Qp::Matrix::Identity(), Qp::Vector::Zero(), A, b, 0, x, u);
      },
      "DenseQp::solve: one bound per constraint row");
  expect_precondition_failure(
      [] {
        Qp qp;
        Qp::Rows A(1, 2);
        A << 1, 0;
        Qp::Values b(1);
        b.setZero();
        Qp::Vector x;
        Qp::Values u;
        (void)qp.solve(Qp::Matrix::Identity(), Qp::Vector::Zero(), A, b, 2, x, u);
      },
      "DenseQp::solve: num_equalities outside [0, rows]");
  expect_precondition_failure(
      [] {
        const double nodes[8] = {0, 1, 2, 3, 4, 5, 6, 7};
        std::array<double, detail::kMaxStencil> w{};
        detail::fornberg_weights(0.0, nodes, 8, 1, w);
      },
      "fornberg_weights: n outside [1, kMaxStencil]");
  expect_precondition_failure(
      [] {
        const double nodes[3] = {0, 1, 2};
        std::array<double, detail::kMaxStencil> w{};
        detail::fornberg_weights(0.0, nodes, 3, 3, w);
      },
      "fornberg_weights: m outside");
}

#else
#error "test_asserts must be compiled with ERGOHAND_ENABLE_ASSERTS"
#endif
