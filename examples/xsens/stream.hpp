// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The live stream's side of the mapping (docs/xsens.md, "The network stream in detail"): the
/// person's calibration from a type-13 scale message, a pose from a type-02 message, and, for
/// sending a recording as a stream, the turn of MVNX v3 segment frames into the stream's v4
/// frames and the type-13 message of a recording.
#pragma once

#include <ergohand/types.hpp>
#include "mapping.hpp"
#include "mvnx.hpp"
#include "pose.hpp"
#include "protocol.hpp"
#include "segments.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace ergohand::xsens {

/// The person's calibration from a type-13 scale message: the T-pose origins of the segments
/// (found by name, else by position in the message) and the hand length from the
/// hand's pTopOfHand point (0 when the message has no such point). The frames are the
/// stream's (v4); the carrying angle is 0, which the euler mapping's q does not depend on.
/// @throws Error naming `tpose` when one of segments 1..15 is missing, or the segment vectors'
///         field when they are not a valid Anthropometry
[[nodiscard]] inline MvnCalibration calibration_from_scale(const Message& scale, Side side) {
  std::array<Vector3d, kSegmentCount> origin{};
  std::array<bool, kSegmentCount> seen{};
  for (std::size_t i = 0; i < scale.scale_segments.size(); ++i) {
    const ScaleSegment& s = scale.scale_segments[i];
    const std::optional<SegmentId> id = segment_from_name(s.name);
    const std::size_t k = id ? segment_index(*id) : i;
    if (k >= origin.size()) continue;  // props
    origin[k] = s.origin;
    seen[k] = true;
  }
  // The segment vectors use the trunk and the arms: segments 1 (Pelvis) .. 15 (LeftHand).
  for (std::size_t k = 0; k < segment_index(SegmentId::LeftHand) + 1; ++k)
    if (!seen[k])
      throw Error("tpose",
                  "the T-pose (type 13) has no segment '" + std::string(kSegmentNames[k]) + "'");
  const int hand = static_cast<int>(arm_segments(side).hand);
  double hand_length = 0;
  for (const ScalePoint& p : scale.scale_points)
    if (p.segment_id == hand && p.name == arm_point_names(side).top_of_hand)
      hand_length = p.position.norm();
  MvnCalibration c;
  c.side = side;
  c.convention = FrameConvention::V4;
  c.anthropometry = segment_vectors(origin, hand_length, side, 0.0);
  return c;
}

/// The body segments (IDs 1..23) of a type-02 sample into `pose`; props and fingers are
/// ignored. Orientations are normalised.
/// @return false when a body segment is missing (`pose` is then partly overwritten)
/// Real-time: yes.
[[nodiscard]] inline bool pose_from_message(const Message& m, MvnPose& pose) noexcept {
  std::array<bool, kSegmentCount> seen{};
  for (const SegmentPose& s : m.poses) {
    if (s.segment_id < 1 || s.segment_id > kSegmentCount) continue;  // props, fingers
    const auto k = static_cast<std::size_t>(s.segment_id - 1);
    pose.orientation[k] = s.orientation.normalized();
    pose.position[k] = s.position;
    seen[k] = true;
  }
  for (const bool b : seen)
    if (!b) return false;
  return true;
}

/// Per segment, the turn T_s that takes a segment orientation of convention `from` to the
/// stream's (v4) segment frame, G_R_s(v4) = G_R_s(from) · T_s, so that every anatomical frame
/// G_R_s · K_s stays the same: T_s = K_s(from) · K_s(v4)ᵀ (docs/xsens.md, "Frames").
/// Index = segment_index(id); the identity for `from` = V4.
[[nodiscard]] inline std::array<Eigen::Quaterniond, kSegmentCount> stream_frame_turns(
    FrameConvention from) {
  std::array<Eigen::Quaterniond, kSegmentCount> turn;
  for (std::size_t k = 0; k < turn.size(); ++k) {
    const auto id = static_cast<SegmentId>(static_cast<int>(k) + 1);
    turn[k] = Eigen::Quaterniond(
        Matrix3<double>(detail::anatomical_constant(id, from) *
                        detail::anatomical_constant(id, FrameConvention::V4).transpose()));
  }
  return turn;
}

/// The type-13 scale message MVN would send for recording `f`: the identity-pose segment
/// origins (identity_origins()) and every segment's points, for character `character`.
[[nodiscard]] inline Message scale_message(const MvnxFile& f, std::uint8_t character) {
  Message scale;
  scale.header.type = MessageType::Scale;
  scale.header.character_id = character;
  const std::array<Vector3d, kSegmentCount> origin = identity_origins(f);
  for (std::size_t s = 0; s < origin.size(); ++s) {
    scale.scale_segments.push_back({std::string(kSegmentNames[s]), origin[s]});
    for (std::size_t k = 0; k < f.segments[s].points.size(); ++k)
      scale.scale_points.push_back(
          {static_cast<std::uint16_t>(s + 1), static_cast<std::uint16_t>(k + 1),
           f.segments[s].points[k].label, 0, f.segments[s].points[k].position});
  }
  return scale;
}

/// Replaces the items of the type-02 message `out` with the 23 body segments of `pose`, each
/// orientation turned by `turn` (stream_frame_turns()) and normalised. The header is kept.
inline void set_pose_items(const MvnPose& pose,
                           const std::array<Eigen::Quaterniond, kSegmentCount>& turn,
                           Message& out) {
  out.poses.clear();
  for (std::size_t s = 0; s < static_cast<std::size_t>(kSegmentCount); ++s)
    out.poses.push_back(
        {static_cast<int>(s + 1), pose.position[s], (pose.orientation[s] * turn[s]).normalized()});
}

}  // namespace ergohand::xsens
