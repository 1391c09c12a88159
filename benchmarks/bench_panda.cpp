// SPDX-License-Identifier: BSD-3-Clause
// The Panda adapter's kinematics (examples/panda, docs/panda.md §2–§3): FK of the flange
// (against the same chain as a product of the library's generic ergohand::dh_transform, the
// peer), FK with the Jacobian, and IK on random reachable poses: per-call time as a
// benchmark, and p50/p99/max and the success rate over 10,000 poses as counters.
#include <ergohand/dh_chain.hpp>
#include "command_check.hpp"
#include "controller.hpp"
#include "ik.hpp"
#include "kinematics.hpp"
#include "statistics.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <random>
#include <vector>

using namespace ergohand;
using namespace ergohand::panda;

namespace {

constexpr int kPostures = 64;  // cycled, so that branch prediction does not see one posture

const std::array<Joints, kPostures>& postures() {
  static const auto qs = [] {
    std::array<Joints, kPostures> out;
    std::mt19937_64 rng(1);
    for (Joints& q : out) q = random_posture(rng, 0.0);
    return out;
  }();
  return qs;
}

/// The IK set: TCP poses of random postures 5° inside the limits (fixed seed).
const std::vector<Isometry3d>& ik_targets() {
  static const auto ts = [] {
    std::vector<Isometry3d> out;
    std::mt19937_64 rng(20260512);
    for (int k = 0; k < 10000; ++k)
      out.push_back(tcp_pose(random_posture(rng, deg_to_rad(5.0)), default_F_T_G()));
    return out;
  }();
  return ts;
}

void BM_PandaFlangePose(benchmark::State& state) {
  const auto& qs = postures();
  std::size_t i = 0;
  for (auto _ : state) {
    const Isometry3d T = flange_pose(qs[i++ % kPostures]);
    benchmark::DoNotOptimize(T.matrix().data());
  }
}
BENCHMARK(BM_PandaFlangePose)->Apply(bench::with_statistics);

/// Peer: the same chain as seven generic 4 × 4 ergohand::dh_transform products (the modified
/// table regrouped as standard rows (θ_i, d_i, a_{i+1}, α_{i+1}), tests/test_panda_kinematics).
void BM_PandaFlangePoseGenericDh(benchmark::State& state) {
  const auto& qs = postures();
  std::size_t i = 0;
  for (auto _ : state) {
    const Joints& q = qs[i++ % kPostures];
    Isometry3d T = Isometry3d::Identity();
    for (std::size_t j = 0; j < 7; ++j)
      T = T * dh_transform(kDhTable[j + 1].a, kDhTable[j + 1].alpha, kDhTable[j].d,
                           q(static_cast<int>(j)));
    T.translate(Eigen::Vector3d(0, 0, kDhTable[7].d));
    benchmark::DoNotOptimize(T.matrix().data());
  }
}
BENCHMARK(BM_PandaFlangePoseGenericDh)->Apply(bench::with_statistics);

void BM_PandaTcpPoseAndJacobian(benchmark::State& state) {
  const auto& qs = postures();
  const Isometry3d FG = default_F_T_G();
  Isometry3d T;
  Jacobian J;
  std::size_t i = 0;
  for (auto _ : state) {
    tcp_pose_and_jacobian(qs[i++ % kPostures], FG, T, J);
    benchmark::DoNotOptimize(J.data());
    benchmark::DoNotOptimize(T.matrix().data());
  }
}
BENCHMARK(BM_PandaTcpPoseAndJacobian)->Apply(bench::with_statistics);

/// Mean time of one IK call over the set (seed: libfranka's start posture).
void BM_PandaIk(benchmark::State& state) {
  const auto& ts = ik_targets();
  const IkOptions o;
  const Joints seed = libfranka_start_posture();
  std::size_t i = 0;
  for (auto _ : state) {
    const IkResult r = solve_ik(ts[i++ % ts.size()], default_F_T_G(), seed, o);
    benchmark::DoNotOptimize(r.q.data());
  }
}
BENCHMARK(BM_PandaIk)->Unit(benchmark::kMicrosecond)->Repetitions(5);

/// One pass over all 10,000 poses, each call timed: p50, p99, max [µs], success rate, the
/// worst pose error of the successes [m, rad], mean attempts.
void BM_PandaIkPercentiles(benchmark::State& state) {
  const auto& ts = ik_targets();
  const IkOptions o;
  const Joints seed = libfranka_start_posture();
  std::vector<double> us(ts.size());
  int ok = 0, attempts = 0;
  double worst_pos = 0, worst_rot = 0;
  for (auto _ : state) {
    ok = attempts = 0;
    for (std::size_t k = 0; k < ts.size(); ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const IkResult r = solve_ik(ts[k], default_F_T_G(), seed, o);
      const auto t1 = std::chrono::steady_clock::now();
      us[k] = std::chrono::duration<double, std::micro>(t1 - t0).count();
      attempts += r.attempts;
      if (r.success) {
        ++ok;
        worst_pos = std::max(worst_pos, r.position_error_m);
        worst_rot = std::max(worst_rot, r.rotation_error_rad);
      }
    }
  }
  std::sort(us.begin(), us.end());
  const auto at = [&](double p) { return us[static_cast<std::size_t>(p * (us.size() - 1))]; };
  const double n = static_cast<double>(ts.size());
  state.counters["p50_us"] = at(0.50);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = us.back();
  state.counters["success"] = ok / n;
  state.counters["worst_pos_m"] = worst_pos;
  state.counters["worst_rot_rad"] = worst_rot;
  state.counters["attempts"] = attempts / n;
}
BENCHMARK(BM_PandaIkPercentiles)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);

// (controller benchmarks)
/// One control step of the impedance law: FK and Jacobian of G, the law with the null-space
/// term; range(0) = 1 adds the acceleration feed-forward through a mass matrix.
Matrix7 bench_mass() {
  Matrix7 A;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) A(i, j) = 0.05 * std::cos(1.0 + i + 2.0 * j);
  Matrix7 M = A * A.transpose();
  M.diagonal().array() += 0.5;
  return M;
}

TrajectorySample<double> bench_sample(const Joints& q) {
  TrajectorySample<double> d;
  Isometry3d T = tcp_pose(q, default_F_T_G());
  T.translation() += Eigen::Vector3d(0.01, -0.005, 0.002);
  d.pose = T.matrix();
  d.velocity << 0.1, 0.0, -0.05;
  d.acceleration << 0.3, 0.1, 0.0;
  return d;
}

/// Arg 0: no mass matrix; 1: with M, the diagonal damping (ζ = 0); 2: with M, the damping
/// designed from Λ (ζ = 1, the default).
void BM_PandaImpedanceStep(benchmark::State& state) {
  const auto& qs = postures();
  ImpedanceGains gains;
  if (state.range(0) == 1) gains.damping_ratio = 0.0;
  ImpedanceController ctl(gains);
  const Matrix7 M = bench_mass();
  const Matrix7* mass = state.range(0) != 0 ? &M : nullptr;
  const TrajectorySample<double> d = bench_sample(libfranka_start_posture());
  const Joints dq = Joints::Constant(0.1), c = Joints::Constant(0.01);
  const Joints q_n = libfranka_start_posture();
  ImpedanceOutput out;
  std::size_t i = 0;
  for (auto _ : state) {
    ctl.step(qs[i++ % kPostures], dq, d, q_n, c, mass, out);
    benchmark::DoNotOptimize(out.tau.data());
  }
}
BENCHMARK(BM_PandaImpedanceStep)->Arg(0)->Arg(1)->Arg(2)->Apply(bench::with_statistics);

/// 100,000 control steps (with the mass matrix and the designed damping), each timed: p50,
/// p99, max [µs].
void BM_PandaImpedanceStepPercentiles(benchmark::State& state) {
  const auto& qs = postures();
  ImpedanceController ctl;
  const Matrix7 M = bench_mass();
  const TrajectorySample<double> d = bench_sample(libfranka_start_posture());
  const Joints dq = Joints::Constant(0.1), c = Joints::Constant(0.01);
  const Joints q_n = libfranka_start_posture();
  ImpedanceOutput out;
  std::vector<double> us(100000);
  for (auto _ : state) {
    for (std::size_t k = 0; k < us.size(); ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      ctl.step(qs[k % kPostures], dq, d, q_n, c, &M, out);
      benchmark::DoNotOptimize(out.tau.data());
      const auto t1 = std::chrono::steady_clock::now();
      us[k] = std::chrono::duration<double, std::micro>(t1 - t0).count();
    }
  }
  std::sort(us.begin(), us.end());
  const auto at = [&](double p) { return us[static_cast<std::size_t>(p * (us.size() - 1))]; };
  state.counters["p50_us"] = at(0.50);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = us.back();
}
BENCHMARK(BM_PandaImpedanceStepPercentiles)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3);

/// One command through the 1 kHz rules (pose and joints), as every backend runs it.
void BM_PandaCommandCheck(benchmark::State& state) {
  const Joints q = libfranka_start_posture();
  const Isometry3d T = tcp_pose(q, default_F_T_G());
  CommandChecker check(T, q);
  Eigen::Matrix4d pose = T.matrix();
  for (auto _ : state) {
    check.command(pose);
    check.joints(q);
    benchmark::DoNotOptimize(pose.data());
  }
  benchmark::DoNotOptimize(check.violation_count());
}
BENCHMARK(BM_PandaCommandCheck)->Apply(bench::with_statistics);

}  // namespace

BENCHMARK_MAIN();
