// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Every metric of one recorded handover in one call (docs/metrics.md): optional
/// zero-phase filtering, joint velocity and jerk, movement onset, the approach phase
/// [onset, end event], Ψ̄, max Ψ, the jerk integral J, SPARC, LDLJ and the blocked joints'
/// largest excursion. This is what `ergohand metrics` reports.
#pragma once

#include <ergohand/costs.hpp>
#include <ergohand/filters.hpp>
#include <ergohand/impairment.hpp>
#include <ergohand/metrics.hpp>
#include <ergohand/smoothness.hpp>
#include <ergohand/types.hpp>

#include <optional>
#include <sstream>
#include <string>

namespace ergohand {

/// Which low-pass filter precedes differentiation.
enum class FilterKind { None, Butterworth, SavitzkyGolay };

/// Filter choice and parameters; `to_string` names it in every result.
template <typename Scalar>
struct FilterSpec {
  FilterKind kind{FilterKind::None};
  Scalar cutoff_hz{Scalar(6)};  ///< Butterworth: −3 dB point of the zero-phase (combined) filter
  int butterworth_order{2};     ///< Butterworth: order of one pass
  int window{0};                ///< Savitzky–Golay: odd window length [samples]
  int order{0};                 ///< Savitzky–Golay: polynomial degree
};

/// "none", "butterworth:HZ" (":ORDER" appended when not 2) or "savgol:WINDOW:ORDER", the
/// grammar of the CLI's --filter.
template <typename Scalar>
[[nodiscard]] std::string to_string(const FilterSpec<Scalar>& f) {
  std::ostringstream os;
  switch (f.kind) {
    case FilterKind::None:
      os << "none";
      break;
    case FilterKind::Butterworth:
      os << "butterworth:" << f.cutoff_hz;
      if (f.butterworth_order != 2) os << ':' << f.butterworth_order;
      break;
    case FilterKind::SavitzkyGolay:
      os << "savgol:" << f.window << ':' << f.order;
      break;
  }
  return os.str();
}

/// Inputs of compute_motion_metrics besides the data.
template <typename Scalar>
struct MotionMetricsOptions {
  Impairment<Scalar> impairment{impairment_wrist_blocked<Scalar>()};  ///< W (paper: wrist)
  JointVector<Scalar> q_nominal{nominal_posture<Scalar>()};           ///< q_n [rad]
  std::optional<Scalar> end_time{};  ///< end event [s]; default: the last sample
  FilterSpec<Scalar> filter{};
  OnsetOptions<Scalar> onset{};
  SparcOptions<Scalar> sparc{};
  Scalar uniform_tolerance{Scalar(0.25)};  ///< see validate_uniform [sample periods]
  /// OnsetOptions::rest_floor_fraction used when a filter is applied (if onset's is lower):
  /// zero-phase filters spread a sharp onset earlier through their tails.
  Scalar filtered_rest_floor_fraction{Scalar(1e-3)};
};

/// All metrics over the approach phase [onset, end] (samples onset_index..end_index).
template <typename Scalar>
struct MotionMetrics {
  Eigen::Index samples{0};          ///< samples in the recording
  Eigen::Index onset_index{0};      ///< first sample of the phase
  Eigen::Index end_index{0};        ///< last sample of the phase
  Scalar onset_time{0};             ///< t at onset [s]
  Scalar task_duration{0};          ///< T_f = t_end − t_onset [s]
  Scalar sample_period{0};          ///< Δt [s]
  Scalar psi_mean{0};               ///< Ψ̄ [rad²]
  Scalar psi_max{0};                ///< max Ψ [rad²]
  JerkIntegral<Scalar> jerk{};      ///< J [rad²/s⁵]
  bool jerk_from_velocity{false};   ///< q⃛ from measured q̇ (the paper) rather than from q
  Scalar sparc{0};                  ///< SPARC of ‖q̇‖ (dimensionless)
  Scalar ldlj{0};                   ///< LDLJ of ‖q̇‖ (dimensionless)
  Scalar blocked_excursion_max{0};  ///< largest ‖Δq‖ of the blocked joints from onset [rad]
  Onset<Scalar> onset{};            ///< details of the onset detection
  std::string filter;               ///< to_string of the filter used
};

/// Checks a filter choice for data sampled at `sample_rate_hz`; the field is always "filter".
template <typename Scalar>
[[nodiscard]] Validation validate(const FilterSpec<Scalar>& f, Scalar sample_rate_hz) {
  if (f.kind == FilterKind::Butterworth) {
    const Validation v = validate_butterworth(f.cutoff_hz, sample_rate_hz, f.butterworth_order);
    if (!v) return {"filter", "butterworth " + v.field + ": " + v.reason};
  } else if (f.kind == FilterKind::SavitzkyGolay) {
    if (f.window < 3 || f.window % 2 == 0)
      return {"filter", "savgol window " + std::to_string(f.window) + " must be odd and >= 3"};
    if (f.order < 0 || f.order >= f.window)
      return {"filter", "savgol order " + std::to_string(f.order) + " must be below the window " +
                            std::to_string(f.window)};
  }
  return {};
}

namespace detail {
/// x filtered and differentiated: out_v = ẋ (or x itself when `x_is_velocity`), out_j = q⃛.
template <typename Scalar>
void velocity_and_jerk(const SampleVector<Scalar>& t_grid, const JointSamples<Scalar>& x,
                       bool x_is_velocity, const FilterSpec<Scalar>& spec, Scalar dt,
                       JointSamples<Scalar>& out_v, JointSamples<Scalar>& out_j) {
  const Eigen::Index n = x.rows();
  out_v.resize(n, kNumJoints);
  out_j.resize(n, kNumJoints);
  const int jerk_order = x_is_velocity ? 2 : 3;
  if (spec.kind == FilterKind::SavitzkyGolay) {
    if (spec.order < jerk_order + 1)
      throw Error("filter", "savgol order " + std::to_string(spec.order) + " must be at least " +
                                std::to_string(jerk_order + 1) + " to estimate the jerk from " +
                                (x_is_velocity ? "velocities" : "positions"));
    const SavitzkyGolay<Scalar> v(spec.window, spec.order, x_is_velocity ? 0 : 1);
    const SavitzkyGolay<Scalar> j(spec.window, spec.order, jerk_order);
    for (int i = 0; i < kNumJoints; ++i) {
      v.apply(x.col(i), dt, out_v.col(i));
      j.apply(x.col(i), dt, out_j.col(i));
    }
    return;
  }
  JointSamples<Scalar> smooth = x;
  if (spec.kind == FilterKind::Butterworth) {
    const ZeroPhaseButterworth<Scalar> f =
        make_zero_phase_butterworth(spec.cutoff_hz, Scalar(1) / dt, spec.butterworth_order);
    SampleVector<Scalar> scratch(f.scratch_size(n));
    for (int i = 0; i < kNumJoints; ++i) apply(f, x.col(i), smooth.col(i), scratch);
  }
  for (int i = 0; i < kNumJoints; ++i) {
    if (x_is_velocity)
      out_v.col(i) = smooth.col(i);
    else
      differentiate<Scalar>(t_grid, smooth.col(i), 1, out_v.col(i));
    differentiate<Scalar>(t_grid, smooth.col(i), jerk_order, out_j.col(i));
  }
}

/// Fewest samples the filter and the derivatives need.
template <typename Scalar>
Eigen::Index min_samples_for(const FilterSpec<Scalar>& spec, bool from_velocity) {
  const Eigen::Index diff = min_samples_to_differentiate(from_velocity ? 2 : 3);
  if (spec.kind == FilterKind::SavitzkyGolay) return std::max<Eigen::Index>(diff, spec.window);
  if (spec.kind == FilterKind::Butterworth) {
    const Eigen::Index pad = 3 * (2 * ((spec.butterworth_order + 1) / 2) + 1);
    return std::max<Eigen::Index>(diff, pad + 1);
  }
  return diff;
}
}  // namespace detail

/// Computes every metric of a recording.
/// @param t sample times [s], strictly increasing and uniformly sampled (validate_uniform)
/// @param q joint positions [rad], n × 8
/// @param qdot measured joint velocities [rad/s], n × 8, or 0 rows: then q̇ and q⃛ come from q
/// @throws Error naming the field: t (too few samples, not finite, not increasing,
///         non-uniform), q / qdot (row count, not finite), end_time, filter, or q when there is
///         no movement before the end event
/// Real-time: no (allocates O(n) working memory once).
template <typename Scalar>
[[nodiscard]] MotionMetrics<Scalar> compute_motion_metrics(
    const ConstSamplesRef<Scalar>& t, const Eigen::Ref<const JointSamples<Scalar>>& q,
    const Eigen::Ref<const JointSamples<Scalar>>& qdot,
    const MotionMetricsOptions<Scalar>& options) {
  validate(options.impairment).throw_if_invalid();
  if (!all_finite(options.q_nominal)) throw Error("q_nominal", "is not finite");
  const bool from_velocity = qdot.rows() > 0;
  validate_samples<Scalar>(t, q, detail::min_samples_for(options.filter, from_velocity), "q")
      .throw_if_invalid();
  if (from_velocity) validate_samples<Scalar>(t, qdot, 0, "qdot").throw_if_invalid();
  validate_uniform<Scalar>(t, options.uniform_tolerance).throw_if_invalid();
  validate(options.sparc).throw_if_invalid();
  validate(options.filter, Scalar(1) / uniform_period<Scalar>(t)).throw_if_invalid();

  const Eigen::Index n = t.size();
  MotionMetrics<Scalar> m;
  m.samples = n;
  m.sample_period = uniform_period<Scalar>(t);
  m.filter = to_string(options.filter);
  m.jerk_from_velocity = from_velocity;
  const Scalar dt = m.sample_period;
  // Differentiate on the ideal grid: rounded time stamps would otherwise add noise.
  const SampleVector<Scalar> grid =
      SampleVector<Scalar>::LinSpaced(n, t(0), t(0) + Scalar(n - 1) * dt);

  JointSamples<Scalar> v, jerk;
  if (from_velocity)
    detail::velocity_and_jerk<Scalar>(grid, qdot, true, options.filter, dt, v, jerk);
  else
    detail::velocity_and_jerk<Scalar>(grid, q, false, options.filter, dt, v, jerk);
  SampleVector<Scalar> speed(n), scratch(n);
  joint_speed<Scalar>(v, speed);

  m.end_index = n - 1;
  if (options.end_time) {
    const Scalar te = *options.end_time;
    using std::isfinite;
    if (!isfinite(te) || te < t(0) || te > t(n - 1) + Scalar(1e-3) * dt) {
      std::ostringstream os;
      os << te << " s is outside the recording [" << t(0) << ", " << t(n - 1) << "] s";
      throw Error("end_time", os.str());
    }
    while (m.end_index > 0 && t(m.end_index) > te + Scalar(1e-3) * dt) --m.end_index;
  }
  OnsetOptions<Scalar> onset_options = options.onset;
  if (options.filter.kind != FilterKind::None)
    onset_options.rest_floor_fraction =
        std::max(onset_options.rest_floor_fraction, options.filtered_rest_floor_fraction);
  m.onset = detect_onset<Scalar>(speed, m.end_index, onset_options, scratch);
  if (!m.onset.moved) {
    std::ostringstream os;
    os << "no movement before the end event at " << t(m.end_index) << " s (peak joint speed "
       << m.onset.peak_speed << " rad/s)";
    throw Error(options.end_time ? "end_time" : (from_velocity ? "qdot" : "q"), os.str());
  }
  m.onset_index = m.onset.index;
  if (m.end_index - m.onset_index < 2) {
    std::ostringstream os;
    os << "the approach phase from the onset (" << t(m.onset_index) << " s) to the end event ("
       << t(m.end_index) << " s) has " << m.end_index - m.onset_index + 1
       << " samples, at least 3 needed";
    throw Error("end_time", os.str());
  }
  const Eigen::Index a = m.onset_index, b = m.end_index, len = b - a + 1;
  m.onset_time = t(a);
  m.task_duration = t(b) - t(a);
  const CostSummary<Scalar> psi =
      summarize_compensation_cost<Scalar>(options.impairment, q, options.q_nominal, a, b);
  m.psi_mean = psi.mean;
  m.psi_max = psi.max;
  m.jerk = jerk_integral<Scalar>(grid, jerk, a, b);
  m.blocked_excursion_max = blocked_joint_excursion<Scalar>(options.impairment, q, a, b);
  SpectrumVector<Scalar> spectrum(sparc_fft_size(len, options.sparc.padding_level));
  m.sparc = sparc<Scalar>(speed.segment(a, len), Scalar(1) / dt, options.sparc, spectrum);
  m.ldlj = log_dimensionless_jerk<Scalar>(speed.segment(a, len), Scalar(1) / dt);
  return m;
}

#if defined(ERGOHAND_SEPARATE_COMPILATION)
// Instantiated once, in src/motion_metrics.cpp (docs/performance.md, "Separate compilation").
extern template MotionMetrics<double> compute_motion_metrics<double>(
    const ConstSamplesRef<double>&, const Eigen::Ref<const JointSamples<double>>&,
    const Eigen::Ref<const JointSamples<double>>&, const MotionMetricsOptions<double>&);
#endif

}  // namespace ergohand
