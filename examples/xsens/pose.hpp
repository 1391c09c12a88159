// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// One MVN body pose, independent of its source, and the mapping from it to the 8-DoF model's
/// joint angles q1..q8 with residuals (docs/model.md §2, docs/xsens.md "The mappings").
///
/// Sources: the MVNX reader (mvnx.hpp) fills MvnPose from a file's `orientation`/`position`;
/// the network stream (stream.hpp) fills it from type-02 "pose, quaternion" samples. Both are
/// MVN's global frame (Z up, metres) with segment-to-global quaternions, so everything below
/// works the same for both.
///
/// The functions declared here are defined in mapping.hpp, which this header includes at its
/// end: including either header is enough.
#pragma once

#include <ergohand/anthropometry.hpp>
#include <ergohand/arm_model.hpp>
#include <ergohand/types.hpp>
#include "segments.hpp"

#include <array>
#include <optional>
#include <string_view>

namespace ergohand::xsens {

/// Per-frame body pose in MVN's global frame G (Z up, right-handed, metres).
struct MvnPose {
  /// `G_R_s` per segment (w, x, y, z as MVN sends them), index = segment_index(id).
  std::array<Eigen::Quaterniond, kSegmentCount> orientation{};
  /// Segment origin (its proximal joint centre) in G [m], index = segment_index(id).
  std::array<Eigen::Vector3d, kSegmentCount> position{};

  [[nodiscard]] const Eigen::Quaterniond& q(SegmentId s) const noexcept {
    return orientation[segment_index(s)];
  }
  [[nodiscard]] const Eigen::Vector3d& p(SegmentId s) const noexcept {
    return position[segment_index(s)];
  }
};

/// Which constants K_s relate MVN's segment frames to the anatomical (ISB-like) frames
/// (docs/xsens.md, "Frames"). The live stream uses the v4 frames.
enum class FrameConvention { V4, V3 };

/// Euler sequences MVN reports joint angles in (both stored as x, y, z components).
enum class EulerOrder { ZXY, XZY };

/// How MVN angles become the model's q (docs/model.md §2; docs/xsens.md, "The mappings").
enum class Mapping {
  Euler,  ///< MVN's angles with the conventions of docs/xsens.md (default)
  Fit,    ///< posture fit to the measured points, started from and regularised to Euler
};

[[nodiscard]] constexpr const char* to_string(Mapping m) noexcept {
  return m == Mapping::Euler ? "euler" : "fit";
}
[[nodiscard]] constexpr std::optional<Mapping> mapping_from_string(std::string_view s) noexcept {
  if (s == "euler") return Mapping::Euler;
  if (s == "fit") return Mapping::Fit;
  return std::nullopt;
}

/// Distance of the hand point from the wrist, along the hand's long axis [m].
inline constexpr double kHandPointDistance = 0.08;

/// What the mapping needs to know about the person, fixed over a recording.
struct MvnCalibration {
  Side side{Side::Right};
  FrameConvention convention{FrameConvention::V4};
  /// Segment vectors for `side` (segment_vectors()), carrying_angle = measured γ [rad].
  Anthropometryd anthropometry{};
};

/// One frame mapped to the model. Points are relative to the shoulder, in B [m].
struct MappedPose {
  JointVectord q{JointVectord::Zero()};        ///< [rad], the chosen mapping
  JointVectord q_euler{JointVectord::Zero()};  ///< [rad], the euler mapping of the same frame
  /// Largest distance between a measured and a modelled arm point (elbow, wrist, hand point),
  /// both relative to the shoulder [m].
  double arm_residual{0};
  /// Distance between measured and modelled shoulder, both relative to L5/S1 [m].
  double trunk_residual{0};
  /// MVN's elbow x (valgus) of this frame [rad], the per-frame estimate of γ.
  double elbow_valgus{0};
  std::array<Vector3d, 3> measured{};  ///< elbow, wrist, hand point − shoulder
  std::array<Vector3d, 3> modelled{};  ///< the same from forward kinematics at q
  Vector3d measured_shoulder_from_l5{Vector3d::Zero()};
  Vector3d modelled_shoulder_from_l5{Vector3d::Zero()};
};

/// Anatomical frame `G_R_A = G_R_s · K_s` of a segment (docs/xsens.md, "Frames", eq. 1). Columns
/// are the anatomical X (forward), Y (along the segment, proximal), Z (right) axes in G. Real-time:
/// yes.
[[nodiscard]] Matrix3<double> anatomical_frame(const MvnPose& pose, SegmentId s,
                                               FrameConvention convention) noexcept;

/// MVN's joint angle (x, y, z) [deg] of `joint`, recomputed from the segment orientations with
/// the recipe of docs/xsens.md, eq. 2 (equal to MVNX `jointAngle` for ZXY, `jointAngleXZY` for
/// XZY). Real-time: yes.
[[nodiscard]] Vector3d joint_angles_deg(const MvnPose& pose, JointId joint, EulerOrder order,
                                        FrameConvention convention) noexcept;

/// Body frame `G_T_B`: origin at jL5S1 (the L5 segment origin), z up, x the pelvis heading
/// (the pelvis' anatomical forward axis projected on the horizontal plane).
/// Real-time: yes.
[[nodiscard]] Isometry3d body_frame(const MvnPose& pose, FrameConvention convention) noexcept;

/// Segment vectors of one arm (in B, N-pose, docs/model.md §3; docs/xsens.md eq. 3) from segment
/// origins in MVN's identity/T-pose (every orientation identity: MVNX `identity` frame, or the
/// type-13 scale packet). Vectors off a segment's axis are turned from the T-pose to the N-pose
/// (palms to the thighs) with the v4 anatomical constants.
/// @param tpose_origin segment origins in G [m], index = segment_index(id)
/// @param hand_length [m] wrist to fingertip (pTopOfHand), informative
/// @param carrying_angle γ [rad]
/// @throws Error naming the field when the result is not a valid Anthropometry for `side`
[[nodiscard]] Anthropometryd segment_vectors(
    const std::array<Vector3d, kSegmentCount>& tpose_origin, double hand_length, Side side,
    double carrying_angle = 0.0);

/// Maps MVN poses to the model's q, one frame at a time. Keeps the previous fit as the warm
/// start, so feed frames in time order (or call reset()).
class PoseMapper {
 public:
  /// @throws Error naming the field when the calibration's anthropometry is invalid
  explicit PoseMapper(const MvnCalibration& calibration, Mapping mapping = Mapping::Euler);

  /// Maps one frame. Real-time: yes (no allocation, no exceptions).
  [[nodiscard]] MappedPose map(const MvnPose& pose) noexcept;
  /// Forgets the warm start.
  void reset() noexcept { has_previous_ = false; }

  [[nodiscard]] const ArmModeld& model() const noexcept { return model_; }
  [[nodiscard]] const MvnCalibration& calibration() const noexcept { return calibration_; }
  [[nodiscard]] Mapping mapping() const noexcept { return mapping_; }

 private:
  MvnCalibration calibration_;
  Mapping mapping_;
  ArmModeld model_;
  JointVectord previous_q_{JointVectord::Zero()};
  JointVectord previous_q_euler_{JointVectord::Zero()};
  bool has_previous_{false};
};

}  // namespace ergohand::xsens

#include "mapping.hpp"  // the definitions of the functions declared above
