// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Xsens MVN body segments, joints and the point names the adapter uses
/// (docs/xsens.md, "Segment IDs and characters", "Segment vectors"). Shared by the MVNX reader and
/// the network stream.
#pragma once

#include <ergohand/types.hpp>

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace ergohand::xsens {

/// Number of body segments of an MVN character (fingers and props excluded).
inline constexpr int kSegmentCount = 23;
/// Number of anatomical joints MVN reports (`<joints>` in MVNX, items 0–21 of type 20).
inline constexpr int kJointCount = 22;

/// MVN body segment IDs: 1-based, as in the network protocol and MVNX `<segment id>`.
enum class SegmentId : int {
  Pelvis = 1,
  L5 = 2,
  L3 = 3,
  T12 = 4,
  T8 = 5,
  Neck = 6,
  Head = 7,
  RightShoulder = 8,
  RightUpperArm = 9,
  RightForeArm = 10,
  RightHand = 11,
  LeftShoulder = 12,
  LeftUpperArm = 13,
  LeftForeArm = 14,
  LeftHand = 15,
  RightUpperLeg = 16,
  RightLowerLeg = 17,
  RightFoot = 18,
  RightToe = 19,
  LeftUpperLeg = 20,
  LeftLowerLeg = 21,
  LeftFoot = 22,
  LeftToe = 23,
};

/// 0-based array index of a segment (ID − 1), for `std::array<…, kSegmentCount>`.
[[nodiscard]] constexpr std::size_t segment_index(SegmentId s) noexcept {
  return static_cast<std::size_t>(static_cast<int>(s) - 1);
}

inline constexpr std::array<std::string_view, kSegmentCount> kSegmentNames{"Pelvis",
                                                                           "L5",
                                                                           "L3",
                                                                           "T12",
                                                                           "T8",
                                                                           "Neck",
                                                                           "Head",
                                                                           "RightShoulder",
                                                                           "RightUpperArm",
                                                                           "RightForeArm",
                                                                           "RightHand",
                                                                           "LeftShoulder",
                                                                           "LeftUpperArm",
                                                                           "LeftForeArm",
                                                                           "LeftHand",
                                                                           "RightUpperLeg",
                                                                           "RightLowerLeg",
                                                                           "RightFoot",
                                                                           "RightToe",
                                                                           "LeftUpperLeg",
                                                                           "LeftLowerLeg",
                                                                           "LeftFoot",
                                                                           "LeftToe"};

/// MVN's label of a segment ("RightUpperArm").
[[nodiscard]] constexpr std::string_view segment_name(SegmentId s) noexcept {
  return kSegmentNames[segment_index(s)];
}

/// Segment with MVN label `name`, if any.
[[nodiscard]] constexpr std::optional<SegmentId> segment_from_name(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kSegmentNames.size(); ++i)
    if (kSegmentNames[i] == name) return static_cast<SegmentId>(static_cast<int>(i) + 1);
  return std::nullopt;
}

/// MVN's anatomical joints in MVNX `<joints>` order, which is also the item order of the
/// type-20 joint-angle datagram (items 0–21).
enum class JointId : int {
  L5S1 = 0,
  L4L3,
  L1T12,
  T9T8,
  T1C7,
  C1Head,
  RightT4Shoulder,  ///< jRightC7Shoulder in MVNX v3
  RightShoulder,
  RightElbow,
  RightWrist,
  LeftT4Shoulder,  ///< jLeftC7Shoulder in MVNX v3
  LeftShoulder,
  LeftElbow,
  LeftWrist,
  RightHip,
  RightKnee,
  RightAnkle,
  RightBallFoot,
  LeftHip,
  LeftKnee,
  LeftAnkle,
  LeftBallFoot,
};

[[nodiscard]] constexpr std::size_t joint_index(JointId j) noexcept {
  return static_cast<std::size_t>(j);
}

inline constexpr std::array<std::string_view, kJointCount> kJointNames{
    "jL5S1",       "jL4L3",          "jL1T12",           "jT9T8",
    "jT1C7",       "jC1Head",        "jRightT4Shoulder", "jRightShoulder",
    "jRightElbow", "jRightWrist",    "jLeftT4Shoulder",  "jLeftShoulder",
    "jLeftElbow",  "jLeftWrist",     "jRightHip",        "jRightKnee",
    "jRightAnkle", "jRightBallFoot", "jLeftHip",         "jLeftKnee",
    "jLeftAnkle",  "jLeftBallFoot"};

/// MVN's (v4) label of a joint ("jRightElbow").
[[nodiscard]] constexpr std::string_view joint_label(JointId j) noexcept {
  return kJointNames[joint_index(j)];
}

/// A joint's proximal (parent, MVNX `connector1`) and distal (child, `connector2`) segments.
struct JointSegments {
  SegmentId parent;
  SegmentId child;
};

[[nodiscard]] constexpr JointSegments joint_segments(JointId j) noexcept {
  using S = SegmentId;
  constexpr std::array<JointSegments, kJointCount> kTable{{
      {S::Pelvis, S::L5},
      {S::L5, S::L3},
      {S::L3, S::T12},
      {S::T12, S::T8},
      {S::T8, S::Neck},
      {S::Neck, S::Head},
      {S::T8, S::RightShoulder},
      {S::RightShoulder, S::RightUpperArm},
      {S::RightUpperArm, S::RightForeArm},
      {S::RightForeArm, S::RightHand},
      {S::T8, S::LeftShoulder},
      {S::LeftShoulder, S::LeftUpperArm},
      {S::LeftUpperArm, S::LeftForeArm},
      {S::LeftForeArm, S::LeftHand},
      {S::Pelvis, S::RightUpperLeg},
      {S::RightUpperLeg, S::RightLowerLeg},
      {S::RightLowerLeg, S::RightFoot},
      {S::RightFoot, S::RightToe},
      {S::Pelvis, S::LeftUpperLeg},
      {S::LeftUpperLeg, S::LeftLowerLeg},
      {S::LeftLowerLeg, S::LeftFoot},
      {S::LeftFoot, S::LeftToe},
  }};
  return kTable[joint_index(j)];
}

/// The segments of one arm, for code that handles both sides.
struct ArmSegments {
  SegmentId shoulder;   ///< clavicle / shoulder girdle
  SegmentId upper_arm;  ///< origin = glenohumeral joint centre (jRight/LeftShoulder)
  SegmentId forearm;    ///< origin = elbow centre
  SegmentId hand;       ///< origin = wrist centre
};

[[nodiscard]] constexpr ArmSegments arm_segments(Side side) noexcept {
  using S = SegmentId;
  return side == Side::Right
             ? ArmSegments{S::RightShoulder, S::RightUpperArm, S::RightForeArm, S::RightHand}
             : ArmSegments{S::LeftShoulder, S::LeftUpperArm, S::LeftForeArm, S::LeftHand};
}

/// Joints of one arm: shoulder girdle (T8 → shoulder segment), shoulder, elbow, wrist.
struct ArmJoints {
  JointId girdle;
  JointId shoulder;
  JointId elbow;
  JointId wrist;
};

[[nodiscard]] constexpr ArmJoints arm_joints(Side side) noexcept {
  using J = JointId;
  return side == Side::Right
             ? ArmJoints{J::RightT4Shoulder, J::RightShoulder, J::RightElbow, J::RightWrist}
             : ArmJoints{J::LeftT4Shoulder, J::LeftShoulder, J::LeftElbow, J::LeftWrist};
}

/// Point (`<points>`) labels used for the segment vectors, per side (docs/xsens.md, "Segment
/// vectors").
struct ArmPointNames {
  std::string_view t8_to_girdle_v4;  ///< on T8: the shoulder-girdle joint, MVNX v4 label
  std::string_view t8_to_girdle_v3;  ///< the same point in MVNX v3
  std::string_view shoulder;         ///< on the shoulder segment: glenohumeral centre
  std::string_view elbow;            ///< on the upper arm
  std::string_view wrist;            ///< on the forearm
  std::string_view top_of_hand;      ///< on the hand: fingertip end, gives the hand length
};

[[nodiscard]] constexpr ArmPointNames arm_point_names(Side side) noexcept {
  return side == Side::Right
             ? ArmPointNames{"jRightT4Shoulder", "jRightC7Shoulder", "jRightShoulder",
                             "jRightElbow",      "jRightWrist",      "pRightTopOfHand"}
             : ArmPointNames{"jLeftT4Shoulder", "jLeftC7Shoulder", "jLeftShoulder",
                             "jLeftElbow",      "jLeftWrist",      "pLeftTopOfHand"};
}

}  // namespace ergohand::xsens
