// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The handover posture problem (docs/optimisation.md §1) and its evaluation: objective, every
/// constraint and every gradient from one forward-kinematics pass. Eigen only; the solver
/// adapter lives in optimizer.hpp.
#pragma once

#include <ergohand/arm_model.hpp>
#include <ergohand/costs.hpp>
#include <ergohand/detail/assert.hpp>
#include <ergohand/impairment.hpp>
#include <ergohand/range_of_motion.hpp>
#include <ergohand/task.hpp>
#include <ergohand/types.hpp>

#include <algorithm>
#include <array>
#include <sstream>

namespace ergohand {

/// One posture problem: who the user is, how they are impaired, what they do now, and what
/// the handover must achieve.
template <typename Scalar>
struct HandoverProblem {
  ArmModel<Scalar> arm{};                                              ///< from make_arm_model()
  Impairment<Scalar> impairment{};                                     ///< W
  RangeOfMotion<Scalar> range_of_motion{rom_nasa_std_3000<Scalar>()};  ///< healthy table
  ObjectiveTerms<Scalar> terms{};                                      ///< q_m, q_n, α
  Scalar zeta{deg_to_rad(Scalar(5))};  ///< ζ [rad], tolerance of impaired joints (paper: 5°)
  Task<Scalar> task{};
};

using HandoverProblemd = HandoverProblem<double>;

/// Plausibility ranges of the objective's weight and the impaired joints' tolerance
/// (docs/optimisation.md §1). Bounds are inclusive.
struct ProblemLimits {
  /// Largest α: the solver scales y = s ⊙ q with s ∝ √α, and up to 1e3 every paper problem
  /// keeps its optimum (tests/test_optimizer.cpp); 1e300 overflows the objective.
  static constexpr double kMaxAlpha = 1e3;
  static constexpr double kMaxZeta = kPi<double>;  ///< [rad] largest ζ: a half turn
};

/// Checks every part of a problem (anthropometry, impairment, range of motion, postures,
/// α ∈ (0, 1e3], ζ ∈ [0, π] rad, task); the first problem found names its field.
template <typename Scalar>
[[nodiscard]] Validation validate(const HandoverProblem<Scalar>& p) {
  if (auto v = validate(p.arm.anthropometry, p.arm.side); !v) return v;
  if (auto v = validate(p.impairment); !v) return v;
  if (auto v = validate(p.range_of_motion); !v) return v;
  // Strings are built on the error path only: validate() runs inside solve().
  const auto not_finite = [](const char* field, int i) -> Validation {
    return {std::string(field) + "[" + std::to_string(i) + "]",
            "joint " + std::to_string(i + 1) + " (" + joint_name(i) + "): must be finite"};
  };
  for (int i = 0; i < kNumJoints; ++i) {
    using std::isfinite;
    if (!isfinite(p.terms.q_measured(i))) return not_finite("q_measured", i);
    if (!isfinite(p.terms.q_nominal(i))) return not_finite("q_nominal", i);
  }
  using std::isfinite;
  using L = ProblemLimits;
  if (!isfinite(p.terms.alpha) || !(p.terms.alpha > Scalar(0)))
    return {"alpha", "must be finite and positive"};
  if (p.terms.alpha > Scalar(L::kMaxAlpha)) {
    std::ostringstream os;
    os << p.terms.alpha << " is outside the plausible range (0, " << L::kMaxAlpha << "]";
    return {"alpha", os.str()};
  }
  if (!isfinite(p.zeta) || p.zeta < Scalar(0)) return {"zeta", "must be finite and non-negative"};
  if (p.zeta > Scalar(L::kMaxZeta)) {
    std::ostringstream os;
    os << p.zeta << " rad is outside the plausible range [0, pi] rad";
    return {"zeta", os.str()};
  }
  return validate(p.task);
}

/// What each reported constraint is.
enum class ConstraintKind {
  LowerBound,      ///< q_i ≥ lower_i (impaired bounds), margin in rad
  UpperBound,      ///< q_i ≤ upper_i, margin in rad
  RegionFace,      ///< object inside face i of the task region, margin in m
  Equality,        ///< object coordinate = value, margin = −|residual| in m
  ObjectDistance,  ///< ‖x_obj,xy‖ ≥ d_safe, margin in m
  ElbowDistance,   ///< ‖p_elbow,xy‖ ≥ d_elbow, margin in m
};

[[nodiscard]] constexpr const char* to_string(ConstraintKind k) noexcept {
  switch (k) {
    case ConstraintKind::LowerBound:
      return "lower_bound";
    case ConstraintKind::UpperBound:
      return "upper_bound";
    case ConstraintKind::RegionFace:
      return "region_face";
    case ConstraintKind::Equality:
      return "equality";
    case ConstraintKind::ObjectDistance:
      return "d_safe";
    case ConstraintKind::ElbowDistance:
      return "d_elbow";
  }
  return "unknown";
}

/// One constraint at a posture: `value` is the constrained quantity (angle, coordinate or
/// distance), `margin` how far inside it is (≥ 0 satisfied; for the equality −|residual|).
template <typename Scalar>
struct ConstraintReport {
  ConstraintKind kind{ConstraintKind::LowerBound};
  int index{0};  ///< joint or face index, 0-based; 0 otherwise
  Scalar value{0};
  Scalar limit{0};
  Scalar margin{0};
};

/// All constraints of a problem at one posture.
template <typename Scalar>
struct ConstraintSummary {
  static constexpr int kMaxReports = 2 * kNumJoints + TaskRegion<Scalar>::kMaxFaces + 3;
  std::array<ConstraintReport<Scalar>, kMaxReports> reports{};
  int count{0};
  /// Largest violation over every constraint, bounds included (≥ 0) [m or rad].
  Scalar max_violation{0};

  /// This = other in the entries that count (a whole-struct copy moves all kMaxReports, as a
  /// string instruction with a high start-up cost).
  void assign_used(const ConstraintSummary& other) noexcept {
    std::copy_n(other.reports.begin(), other.count, reports.begin());
    count = other.count;
    max_violation = other.max_violation;
  }
};

/// Evaluates a HandoverProblem at postures q: objective, constraints in solver form
/// (`c(q) ≤ 0`, `h(q) = 0`, each scaled to metres), their gradients and the reported
/// quantities, all from a single forward-kinematics pass per posture.
///
/// Inequality order: region faces, then the object distance, then the elbow distance.
/// Real-time: evaluate() and summarize() yes (no allocation); reset() yes.
template <typename Scalar>
class ProblemEvaluator {
 public:
  static constexpr int kMaxInequalities = TaskRegion<Scalar>::kMaxFaces + 2;

  /// Binds the evaluator to a problem (kept by reference: it must outlive the evaluator's use)
  /// and derives the impaired bounds.
  void reset(const HandoverProblem<Scalar>& p) noexcept {
    problem_ = &p;
    bounds_ = impaired_bounds(p.range_of_motion, p.impairment, p.terms.q_measured, p.zeta);
    valid_ = false;
  }

  /// @pre reset() was called (ERGOHAND_ASSERT), as for every member below
  [[nodiscard]] const HandoverProblem<Scalar>& problem() const noexcept {
    ERGOHAND_ASSERT(problem_ != nullptr, "ProblemEvaluator used before reset()");
    return *problem_;
  }
  /// Impaired bounds (Eq. 4–5).
  [[nodiscard]] const RangeOfMotion<Scalar>& bounds() const noexcept { return bounds_; }
  [[nodiscard]] int num_inequalities() const noexcept { return problem().task.region.size() + 2; }
  [[nodiscard]] bool has_equality() const noexcept { return problem().task.equality.has_value(); }

  /// Evaluates everything at q, unless q is the posture of the previous call.
  void evaluate(const JointVector<Scalar>& q) noexcept {
    const HandoverProblem<Scalar>& p = problem();
    if (valid_ && q == q_) return;
    q_ = q;
    valid_ = true;
    objective_ = objective(p.impairment, p.terms, q, &objective_grad_);
    forward_kinematics(p.arm, q, frames_);
    object_ = segment_point(frames_, Segment::Hand, p.task.object_in_hand);
    point_jacobian(frames_, Segment::Hand, object_, J_object_);
    elbow_ = landmark(frames_, Landmark::Elbow);
    point_jacobian(frames_, Segment::UpperArm, elbow_, J_elbow_);

    const int nf = p.task.region.size();
    for (int i = 0; i < nf; ++i) {
      const Vector3<Scalar> n = p.task.region.normal(i);
      ineq_(i) = -p.task.region.margin(i, object_);
      ineq_jac_.row(i) = n.transpose() * J_object_;
    }
    distance_row(nf, object_, J_object_, p.task.d_safe);
    distance_row(nf + 1, elbow_, J_elbow_, p.task.d_elbow);
    if (p.task.equality) {
      const int k = static_cast<int>(p.task.equality->axis);
      eq_ = object_(k) - p.task.equality->value;
      eq_grad_ = J_object_.row(k).transpose();
    }
  }

  [[nodiscard]] Scalar objective_value() const noexcept { return objective_; }
  [[nodiscard]] const JointVector<Scalar>& objective_gradient() const noexcept {
    return objective_grad_;
  }
  /// Scaled inequality values c(q) ≤ 0 [m], first num_inequalities() entries.
  [[nodiscard]] const Eigen::Matrix<Scalar, kMaxInequalities, 1>& inequalities() const noexcept {
    return ineq_;
  }
  [[nodiscard]] const Eigen::Matrix<Scalar, kMaxInequalities, kNumJoints>& inequality_jacobian()
      const noexcept {
    return ineq_jac_;
  }
  [[nodiscard]] Scalar equality() const noexcept { return eq_; }
  [[nodiscard]] const JointVector<Scalar>& equality_gradient() const noexcept { return eq_grad_; }
  [[nodiscard]] const ArmFrames<Scalar>& frames() const noexcept { return frames_; }
  [[nodiscard]] const Vector3<Scalar>& object_position() const noexcept { return object_; }
  [[nodiscard]] const Vector3<Scalar>& elbow_position() const noexcept { return elbow_; }

  /// The Hessian ∇²(f + λ_h h + Σ_i λ_i c_i) [q] at the evaluated posture, for the equality
  /// multiplier `lambda_equality` (ignored without an equality) and the first
  /// num_inequalities() entries of `lambda` (a vector of at least that size): f's diagonal,
  /// the second derivatives of the object and elbow points weighted by the multipliers
  /// (point_hessian), and the Gauss–Newton part of the distance rows. Real-time: yes.
  template <typename Multipliers>
  void lagrangian_hessian(Scalar lambda_equality, const Eigen::MatrixBase<Multipliers>& lambda,
                          JointMatrix<Scalar>& H) const noexcept {
    const HandoverProblem<Scalar>& p = problem();
    ERGOHAND_ASSERT(lambda.size() >= num_inequalities(),
                    "ProblemEvaluator::lagrangian_hessian: one multiplier per inequality");
    H = objective_hessian_diagonal(p.impairment, p.terms).asDiagonal();
    // Each constraint is a function of one point x: Σ λ ∇²c = Jᵀ(Σ λ ∂²c/∂x²)J + Σ_k w_k ∇²x_k
    // with the weights w = Σ λ ∂c/∂x.
    const int nf = p.task.region.size();
    Vector3<Scalar> w_object = Vector3<Scalar>::Zero(), w_elbow = Vector3<Scalar>::Zero();
    for (int i = 0; i < nf; ++i) w_object += lambda(i) * p.task.region.normal(i);
    if (p.task.equality) w_object(static_cast<int>(p.task.equality->axis)) += lambda_equality;
    // c = (d² − ‖x_xy‖²) s, s = 1/(2 max(d, 5 cm)): ∂c/∂x = −2s x_xy, ∂²c/∂x² = −2s P_xy.
    const auto distance = [&H](Scalar l, const Vector3<Scalar>& x, const PointJacobian<Scalar>& J,
                               Scalar d, Vector3<Scalar>& weight) {
      if (l == Scalar(0)) return;
      using std::max;
      const Scalar k = -l / max(d, Scalar(0.05));
      H.noalias() += k * (J.template topRows<2>().transpose() * J.template topRows<2>());
      weight += k * Vector3<Scalar>(x.x(), x.y(), Scalar(0));
    };
    distance(lambda(nf), object_, J_object_, p.task.d_safe, w_object);
    distance(lambda(nf + 1), elbow_, J_elbow_, p.task.d_elbow, w_elbow);
    if (!w_object.isZero(Scalar(0)))
      detail::add_point_hessian(frames_, Segment::Hand, J_object_, w_object, H);
    if (!w_elbow.isZero(Scalar(0)))
      detail::add_point_hessian(frames_, Segment::UpperArm, J_elbow_, w_elbow, H);
  }

  /// Every constraint at q in natural units, with the largest violation.
  void summarize(const JointVector<Scalar>& q, ConstraintSummary<Scalar>& out) noexcept {
    evaluate(q);
    const HandoverProblem<Scalar>& p = problem();
    out.count = 0;
    out.max_violation = Scalar(0);
    const auto add = [&out](ConstraintKind kind, int index, Scalar value, Scalar limit,
                            Scalar margin) {
      out.reports[static_cast<std::size_t>(out.count++)] = {kind, index, value, limit, margin};
      // NaN margins must count as violated.
      if (!(margin >= -out.max_violation)) out.max_violation = -margin;
    };
    for (int i = 0; i < kNumJoints; ++i) {
      add(ConstraintKind::LowerBound, i, q(i), bounds_.lower(i), q(i) - bounds_.lower(i));
      add(ConstraintKind::UpperBound, i, q(i), bounds_.upper(i), bounds_.upper(i) - q(i));
    }
    for (int i = 0; i < p.task.region.size(); ++i)
      add(ConstraintKind::RegionFace, i, p.task.region.normal(i).dot(object_),
          p.task.region.offset(i), p.task.region.margin(i, object_));
    if (p.task.equality) {
      using std::abs;
      const int k = static_cast<int>(p.task.equality->axis);
      add(ConstraintKind::Equality, k, object_(k), p.task.equality->value,
          -abs(object_(k) - p.task.equality->value));
    }
    const Scalar d_obj = object_.template head<2>().norm();
    const Scalar d_elb = elbow_.template head<2>().norm();
    add(ConstraintKind::ObjectDistance, 0, d_obj, p.task.d_safe, d_obj - p.task.d_safe);
    add(ConstraintKind::ElbowDistance, 0, d_elb, p.task.d_elbow, d_elb - p.task.d_elbow);
  }

 private:
  /// `(d² − ‖x_xy‖²) / (2 max(d, 5 cm)) ≤ 0`: squared for a smooth gradient, scaled so that it
  /// reads as metres near the boundary.
  void distance_row(int row, const Vector3<Scalar>& x, const PointJacobian<Scalar>& J,
                    Scalar d) noexcept {
    using std::max;
    const Scalar scale = Scalar(1) / (Scalar(2) * max(d, Scalar(0.05)));
    const Vector3<Scalar> xy(x.x(), x.y(), Scalar(0));
    ineq_(row) = (d * d - xy.squaredNorm()) * scale;
    ineq_jac_.row(row) = (Scalar(-2) * scale) * (xy.transpose() * J);
  }

  const HandoverProblem<Scalar>* problem_{nullptr};
  RangeOfMotion<Scalar> bounds_{};
  bool valid_{false};
  JointVector<Scalar> q_{JointVector<Scalar>::Zero()};
  Scalar objective_{0};
  JointVector<Scalar> objective_grad_{JointVector<Scalar>::Zero()};
  ArmFrames<Scalar> frames_{};
  Vector3<Scalar> object_{Vector3<Scalar>::Zero()}, elbow_{Vector3<Scalar>::Zero()};
  PointJacobian<Scalar> J_object_{PointJacobian<Scalar>::Zero()};
  PointJacobian<Scalar> J_elbow_{PointJacobian<Scalar>::Zero()};
  Eigen::Matrix<Scalar, kMaxInequalities, 1> ineq_{
      Eigen::Matrix<Scalar, kMaxInequalities, 1>::Zero()};
  Eigen::Matrix<Scalar, kMaxInequalities, kNumJoints> ineq_jac_{
      Eigen::Matrix<Scalar, kMaxInequalities, kNumJoints>::Zero()};
  Scalar eq_{0};
  JointVector<Scalar> eq_grad_{JointVector<Scalar>::Zero()};
};

}  // namespace ergohand
