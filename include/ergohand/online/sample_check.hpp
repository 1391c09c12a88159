// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Plausibility of measured postures (docs/online.md §3): a sample is refused when a value is
/// not finite, it is not newer than the last accepted one, a joint moved faster than a bound
/// since the last accepted sample, or a joint lies far outside the healthy range of motion.
#pragma once

#include <ergohand/online/session_types.hpp>
#include <ergohand/range_of_motion.hpp>
#include <ergohand/types.hpp>

#include <cmath>

namespace ergohand {

/// Checks samples in arrival order against the last accepted one. Not thread-safe; one per
/// stream (the solver thread's).
class SampleChecker {
 public:
  /// @param rom the healthy range of motion (HandoverProblem::range_of_motion)
  /// @param max_joint_speed_rad_s [rad/s] bound on |Δq_i| / Δt against the last accepted sample
  /// @param rom_margin_rad [rad] refused when q_i < lower_i − margin or q_i > upper_i + margin
  SampleChecker(const RangeOfMotion<double>& rom, double max_joint_speed_rad_s,
                double rom_margin_rad) noexcept
      : rom_(rom), max_speed_(max_joint_speed_rad_s), margin_(rom_margin_rad) {}
  /// The bounds of `p` (SessionParameters::max_joint_speed_rad_s, rom_margin_rad).
  SampleChecker(const RangeOfMotion<double>& rom, const SessionParameters& p) noexcept
      : SampleChecker(rom, p.max_joint_speed_rad_s, p.rom_margin_rad) {}

  /// The verdict on `s`; an accepted sample becomes the reference of the next. `joint` is set
  /// to the offending joint's index (0–7) for JointSpeed and OutsideRom, −1 otherwise.
  /// The speed bound compares with the last accepted sample over the time between their
  /// captures (PostureSample::capture_s; their arrivals when a capture time is unknown), so
  /// after a refused glitch the allowed jump grows with the time since: a real movement is
  /// accepted again at the latest after |Δq| / max_joint_speed_rad_s. Real-time: yes.
  [[nodiscard]] SampleVerdict check(const PostureSample& s, int& joint) noexcept {
    joint = -1;
    if (!std::isfinite(s.arrival_s) || !all_finite(s.q)) return SampleVerdict::NotFinite;
    if (have_last_ && !(s.arrival_s > last_.arrival_s)) return SampleVerdict::NotNewer;
    for (int i = 0; i < kNumJoints; ++i)
      if (s.q(i) < rom_.lower(i) - margin_ || s.q(i) > rom_.upper(i) + margin_) {
        joint = i;
        return SampleVerdict::OutsideRom;
      }
    if (have_last_) {
      // Between capture times when both are known and ordered, else between arrivals.
      const double captured = s.capture_s - last_.capture_s;
      const double dt = captured > 0.0 ? captured : s.arrival_s - last_.arrival_s;
      for (int i = 0; i < kNumJoints; ++i)
        if (std::abs(s.q(i) - last_.q(i)) > max_speed_ * dt) {
          joint = i;
          return SampleVerdict::JointSpeed;
        }
    }
    last_ = s;
    have_last_ = true;
    return SampleVerdict::Accepted;
  }
  [[nodiscard]] SampleVerdict check(const PostureSample& s) noexcept {
    int joint = -1;
    return check(s, joint);
  }

 private:
  RangeOfMotion<double> rom_;
  double max_speed_;
  double margin_;
  PostureSample last_{};
  bool have_last_{false};
};

}  // namespace ergohand
