// SPDX-License-Identifier: BSD-3-Clause
// Forward kinematics and point Jacobians of the 8-DoF arm, and (when Debian's
// liborocos-kdl-dev is found) Orocos KDL's recursive solvers on the same chain, in one run.
// docs/performance.md has the numbers and the command.
#include <ergohand/arm_model.hpp>
#include "statistics.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#ifdef ERGOHAND_HAVE_KDL
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#endif

using namespace ergohand;

namespace {

constexpr int kPostures = 64;  // cycled, so that branch prediction does not see one posture

const ArmModeld& model() {
  static const ArmModeld m = make_arm_model(from_stature(1.83));
  return m;
}

const std::array<JointVectord, kPostures>& postures() {
  static const auto qs = [] {
    std::array<JointVectord, kPostures> out;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1.2, 1.2);
    for (JointVectord& q : out)
      for (int i = 0; i < kNumJoints; ++i) q(i) = u(rng);
    return out;
  }();
  return qs;
}

/// The hand point of the paper's problems: 8 cm beyond the wrist, 3 cm towards the palm.
const Vector3d kObjectInHand(0.0, 0.03, -0.08);

void BM_ForwardKinematics(benchmark::State& state) {
  ArmFrames<double> frames;
  std::size_t k = 0;
  for (auto _ : state) {
    forward_kinematics(model(), postures()[k++ % kPostures], frames);
    benchmark::DoNotOptimize(frames);
  }
}

void BM_PointJacobian(benchmark::State& state) {
  ArmFrames<double> frames;
  forward_kinematics(model(), postures()[0], frames);
  const Vector3d p = segment_point(frames, Segment::Hand, kObjectInHand);
  PointJacobian<double> J;
  for (auto _ : state) {
    benchmark::DoNotOptimize(frames);
    point_jacobian(frames, Segment::Hand, p, J);
    benchmark::DoNotOptimize(J);
  }
}

/// What one evaluation of the handover problem needs: FK, the object point and the elbow,
/// and both Jacobians.
void BM_FkHandAndElbowJacobians(benchmark::State& state) {
  ArmFrames<double> frames;
  PointJacobian<double> J_obj, J_elbow;
  std::size_t k = 0;
  for (auto _ : state) {
    forward_kinematics(model(), postures()[k++ % kPostures], frames);
    const Vector3d obj = segment_point(frames, Segment::Hand, kObjectInHand);
    point_jacobian(frames, Segment::Hand, obj, J_obj);
    point_jacobian(frames, Segment::UpperArm, landmark(frames, Landmark::Elbow), J_elbow);
    benchmark::DoNotOptimize(J_obj);
    benchmark::DoNotOptimize(J_elbow);
  }
}

#ifdef ERGOHAND_HAVE_KDL
/// The same chain in KDL: a fixed base rotation B_R_dh0, then one segment per DH row with
/// the joint's sign and offset. KDL's Segment takes its tip frame at q = 0, joint rotation
/// included, hence DH(a, α, d, offset).
KDL::Chain kdl_chain() {
  KDL::Chain chain;
  const Matrix3<double> R = B_R_dh0<double>();
  chain.addSegment(
      KDL::Segment(KDL::Joint(KDL::Joint::None),
                   KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2),
                                            R(2, 0), R(2, 1), R(2, 2)))));
  for (const DHRow<double>& row : model().dh())
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ, row.sign, row.offset),
                                  KDL::Frame::DH(row.a, row.alpha, row.d, row.offset)));
  return chain;
}

KDL::JntArray to_kdl(const JointVectord& q) {
  KDL::JntArray out(kNumJoints);
  for (int i = 0; i < kNumJoints; ++i) out(static_cast<unsigned>(i)) = q(i);
  return out;
}

/// Segment counts up to the elbow centre (base + 5 rows: origin of DH frame 5) and the wrist.
constexpr int kKdlElbowSegments = 1 + 5;
constexpr int kKdlWristSegments = 1 + kNumJoints;

/// The benchmark compares like with like only if both chains agree: checked once at start-up.
bool kdl_matches_ergohand() {
  const KDL::Chain chain = kdl_chain();
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  double worst = 0.0;
  for (const JointVectord& q : postures()) {
    ArmFrames<double> frames;
    forward_kinematics(model(), q, frames);
    const KDL::JntArray qk = to_kdl(q);
    KDL::Frame elbow, wrist;
    fk.JntToCart(qk, elbow, kKdlElbowSegments);
    fk.JntToCart(qk, wrist, kKdlWristSegments);
    const Vector3d e(elbow.p.x(), elbow.p.y(), elbow.p.z());
    const Vector3d w(wrist.p.x(), wrist.p.y(), wrist.p.z());
    worst = std::max(worst, (e - landmark(frames, Landmark::Elbow)).norm());
    worst = std::max(worst, (w - landmark(frames, Landmark::Wrist)).norm());
    KDL::Jacobian J(kNumJoints);
    jac.JntToJac(qk, J, kKdlWristSegments);
    PointJacobian<double> mine;
    point_jacobian(frames, Segment::Hand, landmark(frames, Landmark::Wrist), mine);
    for (int j = 0; j < kNumJoints; ++j)
      for (int r = 0; r < 3; ++r)
        worst = std::max(
            worst, std::abs(J(static_cast<unsigned>(r), static_cast<unsigned>(j)) - mine(r, j)));
  }
  if (worst > 1e-12) std::fprintf(stderr, "KDL chain differs from ergohand's by %g\n", worst);
  return worst <= 1e-12;
}

/// KDL's recursive solvers doing the same work as BM_FkHandAndElbowJacobians: the object
/// point, and the Jacobians of the object point and of the elbow.
void BM_KdlFkHandAndElbowJacobians(benchmark::State& state) {
  const KDL::Chain chain = kdl_chain();
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  std::array<KDL::JntArray, kPostures> qs;
  for (int i = 0; i < kPostures; ++i) qs[static_cast<std::size_t>(i)] = to_kdl(postures()[i]);
  KDL::Jacobian J_obj(kNumJoints), J_elbow(kNumJoints);
  KDL::Frame hand;
  const KDL::Vector H_p(kObjectInHand.x(), kObjectInHand.y(), kObjectInHand.z());
  std::size_t k = 0;
  for (auto _ : state) {
    const KDL::JntArray& q = qs[k++ % kPostures];
    fk.JntToCart(q, hand, kKdlWristSegments);
    const KDL::Vector obj = hand * H_p;
    jac.JntToJac(q, J_obj, kKdlWristSegments);
    J_obj.changeRefPoint(obj - hand.p);
    jac.JntToJac(q, J_elbow, kKdlElbowSegments);
    benchmark::DoNotOptimize(J_obj);
    benchmark::DoNotOptimize(J_elbow);
  }
}
#endif

}  // namespace

BENCHMARK(BM_ForwardKinematics)->Apply(bench::with_statistics);
BENCHMARK(BM_PointJacobian)->Apply(bench::with_statistics);
BENCHMARK(BM_FkHandAndElbowJacobians)->Apply(bench::with_statistics);
#ifdef ERGOHAND_HAVE_KDL
BENCHMARK(BM_KdlFkHandAndElbowJacobians)->Apply(bench::with_statistics);
#endif

int main(int argc, char** argv) {
#ifdef ERGOHAND_HAVE_KDL
  if (!kdl_matches_ergohand()) return EXIT_FAILURE;
#else
  std::fprintf(stderr, "bench_kinematics: Orocos KDL not found, its comparison is skipped\n");
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return EXIT_FAILURE;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return EXIT_SUCCESS;
}
