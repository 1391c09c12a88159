// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Healthy joint ranges of motion (two named tables, docs/model.md §8) and the impaired bounds
/// that the impairment matrix derives from them (docs/model.md §9; docs/optimisation.md §1, Eq.
/// 4–5).
#pragma once

#include <ergohand/impairment.hpp>
#include <ergohand/types.hpp>

#include <sstream>

namespace ergohand {

/// Joint intervals `[lower, upper]` [rad] in the library's sign convention, with their source.
template <typename Scalar>
struct RangeOfMotion {
  JointVector<Scalar> lower{JointVector<Scalar>::Constant(-kPi<Scalar>)};
  JointVector<Scalar> upper{JointVector<Scalar>::Constant(kPi<Scalar>)};
  const char* source{"custom"};  ///< where the numbers come from

  template <typename NewScalar>
  [[nodiscard]] RangeOfMotion<NewScalar> cast() const {
    return {lower.template cast<NewScalar>(), upper.template cast<NewScalar>(), source};
  }
};

using RangeOfMotiond = RangeOfMotion<double>;

/// Checks finiteness and lower ≤ upper per joint.
/// @param field prefix of the field name in messages
template <typename Scalar>
[[nodiscard]] Validation validate(const RangeOfMotion<Scalar>& rom,
                                  const char* field = "range_of_motion") {
  for (int i = 0; i < kNumJoints; ++i) {
    using std::isfinite;
    if (!isfinite(rom.lower(i)) || !isfinite(rom.upper(i))) {
      std::ostringstream os;
      os << "joint " << i + 1 << " (" << joint_name(i) << "): bounds must be finite";
      return {std::string(field) + "[" + std::to_string(i) + "]", os.str()};
    }
    if (rom.lower(i) > rom.upper(i)) {
      std::ostringstream os;
      os << "joint " << i + 1 << " (" << joint_name(i) << "): lower bound " << rom.lower(i)
         << " rad exceeds upper bound " << rom.upper(i) << " rad";
      return {std::string(field) + "[" + std::to_string(i) + "]", os.str()};
    }
  }
  return {};
}

/// Builds a range of motion from bounds in degrees. @throws Error naming the joint.
template <typename Scalar = double>
[[nodiscard]] RangeOfMotion<Scalar> make_range_of_motion_deg(const JointVector<Scalar>& lower_deg,
                                                             const JointVector<Scalar>& upper_deg,
                                                             const char* source = "custom") {
  RangeOfMotion<Scalar> rom{deg_to_rad(lower_deg), deg_to_rad(upper_deg), source};
  validate(rom).throw_if_invalid();
  return rom;
}

namespace detail {
/// Thoracolumbar range used with both tables (AAOS: flexion 80°, extension 25°).
inline constexpr double kTrunkExtensionDeg = 25, kTrunkFlexionDeg = 80;
template <typename Scalar>
RangeOfMotion<Scalar> rom_from_deg(std::array<double, 8> lo, std::array<double, 8> hi,
                                   const char* source) {
  RangeOfMotion<Scalar> r;
  for (int i = 0; i < kNumJoints; ++i) {
    r.lower(i) = deg_to_rad(Scalar(lo[static_cast<std::size_t>(i)]));
    r.upper(i) = deg_to_rad(Scalar(hi[static_cast<std::size_t>(i)]));
  }
  r.source = source;
  return r;
}
}  // namespace detail

/// NASA-STD-3000 values as commonly reproduced (the paper's table; not yet checked against the
/// primary document, see docs/model.md). Trunk from AAOS.
/// Degrees: shoulder flexion 188 / extension 61, abduction 134 / adduction 48, internal 97 /
/// external 34, elbow 0–142, pronation 77 / supination 113, wrist flexion 90 / extension 99,
/// radial 27 / ulnar 47.
template <typename Scalar = double>
[[nodiscard]] RangeOfMotion<Scalar> rom_nasa_std_3000() {
  using detail::kTrunkExtensionDeg;
  using detail::kTrunkFlexionDeg;
  return detail::rom_from_deg<Scalar>({-kTrunkExtensionDeg, -48, -61, -34, 0, -113, -99, -47},
                                      {kTrunkFlexionDeg, 134, 188, 97, 142, 77, 90, 27},
                                      "NASA-STD-3000 (as commonly reproduced, unchecked against "
                                      "the primary document; trunk: AAOS)");
}

/// AAOS clinical normal values (Norkin & White, Measurement of Joint Motion, Table A.1).
/// Adduction past the body is limited by the trunk: −30°.
/// Degrees: flexion 180 / extension 60, abduction 180, internal 70 / external 90, elbow 0–150,
/// pronation 80 / supination 80, wrist flexion 80 / extension 70, radial 20 / ulnar 30,
/// thoracolumbar flexion 80 / extension 25.
template <typename Scalar = double>
[[nodiscard]] RangeOfMotion<Scalar> rom_aaos() {
  using detail::kTrunkExtensionDeg;
  using detail::kTrunkFlexionDeg;
  return detail::rom_from_deg<Scalar>({-kTrunkExtensionDeg, -30, -60, -90, 0, -80, -70, -30},
                                      {kTrunkFlexionDeg, 180, 180, 70, 150, 80, 80, 20},
                                      "AAOS (Norkin & White, Table A.1; adduction -30 deg)");
}

/// Impaired bounds (docs/optimisation.md Eq. 4–5):
/// `lower = q_min + W((q_m − ζ) − q_min)`, `upper = q_max − W(q_max − (q_m + ζ))`.
/// A blocked joint (w = 1) gets exactly q_m ± ζ, even when q_m lies outside the healthy table;
/// lower ≤ upper always holds for ζ ≥ 0.
/// @param zeta [rad] tolerance around the measured angle of impaired joints, ≥ 0
/// Real-time: yes.
template <typename Scalar>
[[nodiscard]] RangeOfMotion<Scalar> impaired_bounds(const RangeOfMotion<Scalar>& healthy,
                                                    const Impairment<Scalar>& W,
                                                    const JointVector<Scalar>& q_measured,
                                                    Scalar zeta) noexcept {
  RangeOfMotion<Scalar> r;
  const auto lo_m = (q_measured.array() - zeta).matrix();
  const auto hi_m = (q_measured.array() + zeta).matrix();
  // Evaluated as the convex combination (1 − w)·q_min + w·(q_m − ζ), algebraically the same as
  // Eq. 4–5 but exact in floating point at w = 0 and w = 1, and monotone in the bounds, so
  // lower ≤ upper holds bit for bit. `q_min + w((q_m − ζ) − q_min)` rounds: at w = 1 it can miss
  // q_m − ζ by an ulp, and with ζ = 0 give lower > upper, which NLopt rejects.
  const JointVector<Scalar> h = JointVector<Scalar>::Ones() - W.w;
  r.lower = h.cwiseProduct(healthy.lower) + W.w.cwiseProduct(lo_m);
  r.upper = h.cwiseProduct(healthy.upper) + W.w.cwiseProduct(hi_m);
  r.source = "impaired";
  return r;
}

}  // namespace ergohand
