// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The vocabulary of the Xsens MVN real-time network streaming protocol (docs/xsens.md, "The
/// network stream in detail"; Xsens' "MVN real-time network streaming protocol
/// specification"): message types, the 24-byte header, the decoded items, a whole message,
/// and the reasons a datagram is rejected. The decoder is protocol.hpp.
#pragma once

#include "segments.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ergohand::xsens {

/// Every datagram starts with this header (docs/xsens.md, "Header").
inline constexpr std::size_t kHeaderSize = 24;
/// MVN's default network-streamer port ("9 = X, M = 6, E = 3", docs/xsens.md "Transport").
inline constexpr std::uint16_t kDefaultPort = 9763;
/// The header's payload size is a uint16.
inline constexpr std::size_t kMaxPayloadSize = 65535;
/// Bits 0–6 of the datagram counter index the parts of one sample; bit 7 marks the last.
inline constexpr std::size_t kMaxParts = 128;
inline constexpr std::uint8_t kLastPartFlag = 0x80;
/// Largest segment ID a pose may carry: 23 body segments, 4 props, 2 × 20 finger segments.
inline constexpr int kMaxSegmentId = kSegmentCount + 4 + 40;

/// Message types: the two ASCII digits after "MXTP", read as a decimal number (docs/xsens.md,
/// "Message types and items").
enum class MessageType : std::uint8_t {
  PoseEuler = 1,           ///< not decoded (Y-up, cm; for MotionBuilder/Maya)
  PoseQuaternion = 2,      ///< segment origin [m] + orientation per segment, Z-up
  PosePositions = 3,       ///< not decoded (virtual markers)
  PoseUnity = 5,           ///< not decoded (left-handed, Unity's segment order)
  MetaData = 12,           ///< not decoded (tagged text)
  Scale = 13,              ///< T-pose segment origins and point definitions
  JointAngles = 20,        ///< MVN's joint angles [deg]
  LinearKinematics = 21,   ///< position, velocity, acceleration per segment
  AngularKinematics = 22,  ///< orientation, angular velocity, acceleration per segment
  TrackerKinematics = 23,  ///< not decoded (its item size differs between MVN versions)
  CenterOfMass = 24,       ///< one position [m]
  TimeCode = 25,           ///< "HH:MM:SS.mmm"
};

/// Whether decode_datagram() decodes messages of this type.
[[nodiscard]] constexpr bool is_decoded(MessageType t) noexcept {
  switch (t) {
    case MessageType::PoseQuaternion:
    case MessageType::Scale:
    case MessageType::JointAngles:
    case MessageType::LinearKinematics:
    case MessageType::AngularKinematics:
    case MessageType::CenterOfMass:
    case MessageType::TimeCode:
      return true;
    default:
      return false;
  }
}

/// Bytes per item of the fixed-size item types; 0 for the others.
[[nodiscard]] constexpr std::size_t item_size(MessageType t) noexcept {
  switch (t) {
    case MessageType::PoseQuaternion:
      return 32;
    case MessageType::JointAngles:
      return 20;
    case MessageType::LinearKinematics:
      return 40;
    case MessageType::AngularKinematics:
      return 44;
    default:
      return 0;
  }
}

/// The 24-byte header of every datagram (docs/xsens.md, "Header").
struct Header {
  MessageType type{MessageType::PoseQuaternion};
  std::uint32_t sample_counter{0};  ///< +1 per sampled frame; shared by a sample's parts
  std::uint8_t datagram_counter{kLastPartFlag};  ///< part index (bits 0–6) | kLastPartFlag
  std::uint8_t item_count{0};                    ///< items in this datagram (segments, joints, …)
  std::uint32_t time_ms{0};      ///< time code [ms] since the start of the stream or recording
  std::uint8_t character_id{0};  ///< avatar; 0 in single-subject scenes
  std::uint8_t body_segment_count{kSegmentCount};  ///< 0 before MVN 2019
  std::uint8_t prop_count{0};
  std::uint8_t finger_segment_count{0};  ///< 0 or 40
  std::uint16_t payload_size{0};         ///< bytes after the header

  [[nodiscard]] constexpr int part_index() const noexcept { return datagram_counter & 0x7F; }
  [[nodiscard]] constexpr bool is_last_part() const noexcept {
    return (datagram_counter & kLastPartFlag) != 0;
  }
};

/// Why a datagram (or an assembled sample) was not accepted. Every reason is counted.
enum class Reject : std::uint8_t {
  None = 0,        ///< accepted
  Truncated,       ///< shorter than the header, or than header + payload size
  Oversized,       ///< longer than header + payload size
  NotMvn,          ///< does not start with "MXTP" and two digits
  WrongType,       ///< a message type this parser does not decode
  WrongCount,      ///< items × item size ≠ payload, counts that do not fill the payload
                   ///< exactly, or a pose without every segment the header announces
  BadItem,         ///< an item's content: non-finite number, segment ID out of range or
                   ///< repeated, non-unit quaternion, string running past the payload
  OtherCharacter,  ///< another character (avatar) than the one listened to: filtered out
  BadPart,         ///< datagram counter inconsistent with the sample's other parts
  Stale,           ///< a part of an older sample than the one being assembled
  Incomplete,      ///< a sample given up unfinished because a newer one began (once per sample)
};
inline constexpr std::size_t kRejectReasons = 11;

[[nodiscard]] constexpr const char* to_string(Reject r) noexcept {
  constexpr std::array<const char*, kRejectReasons> kNames{
      "none",     "truncated",       "oversized", "not_mvn", "wrong_type", "wrong_count",
      "bad_item", "other_character", "bad_part",  "stale",   "incomplete"};
  const auto i = static_cast<std::size_t>(r);
  return i < kNames.size() ? kNames[i] : "unknown";
}

/// How many datagrams (or samples, for Incomplete) were rejected, per reason.
struct RejectCounters {
  std::array<std::uint64_t, kRejectReasons> count{};

  void add(Reject r) noexcept {
    if (r != Reject::None) ++count[static_cast<std::size_t>(r)];
  }
  [[nodiscard]] std::uint64_t operator[](Reject r) const noexcept {
    return count[static_cast<std::size_t>(r)];
  }
  [[nodiscard]] std::uint64_t total() const noexcept {
    std::uint64_t n = 0;
    for (std::size_t i = 1; i < kRejectReasons; ++i) n += count[i];
    return n;
  }
};

/// Type 02 item: one segment's pose in MVN's global frame (Z up).
struct SegmentPose {
  int segment_id{0};                                               ///< 1-based (segments.hpp)
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};               ///< segment origin [m]
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};  ///< segment → global
};

/// Type 20 item. Point IDs are 256 × segment ID + local point ID.
struct JointAngle {
  std::int32_t parent_point{0};
  std::int32_t child_point{0};
  Eigen::Vector3d angle_deg{Eigen::Vector3d::Zero()};  ///< MVN's (x, y, z) [deg]
};

/// Type 21 item, global frame.
struct LinearKinematics {
  int segment_id{0};
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};      ///< [m]
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};      ///< [m/s]
  Eigen::Vector3d acceleration{Eigen::Vector3d::Zero()};  ///< [m/s²]
};

/// Type 22 item, global frame.
struct AngularKinematics {
  int segment_id{0};
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d angular_velocity{Eigen::Vector3d::Zero()};      ///< [rad/s]
  Eigen::Vector3d angular_acceleration{Eigen::Vector3d::Zero()};  ///< [rad/s²]
};

/// Type 13, first part: a segment origin in the ideal T-pose (every orientation identity).
/// The segment ID is the position in Message::scale_segments + 1.
struct ScaleSegment {
  std::string name;
  Eigen::Vector3d origin{Eigen::Vector3d::Zero()};  ///< global frame, Z up [m]
};

/// Type 13, following parts: a point defined on a segment.
struct ScalePoint {
  std::uint16_t segment_id{0};
  std::uint16_t point_id{
      0};  ///< local, 1-based in `<points>` order (docs/xsens.md, "Message types and items")
  std::string name;
  std::uint32_t flags{0};
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};  ///< from the segment origin [m]
};

/// A decoded datagram, or a whole sample once reassembled: the vector of the header's type
/// holds the items, the others are empty.
struct Message {
  Header header;
  std::vector<SegmentPose> poses;                           ///< type 02
  std::vector<JointAngle> joint_angles;                     ///< type 20, in the stream's item order
  std::vector<LinearKinematics> linear;                     ///< type 21
  std::vector<AngularKinematics> angular;                   ///< type 22
  std::vector<ScaleSegment> scale_segments;                 ///< type 13
  std::vector<ScalePoint> scale_points;                     ///< type 13
  Eigen::Vector3d center_of_mass{Eigen::Vector3d::Zero()};  ///< type 24 [m]
  std::string time_code;                                    ///< type 25

  /// Empties every item list, keeping the capacity.
  void clear() noexcept {
    poses.clear();
    joint_angles.clear();
    linear.clear();
    angular.clear();
    scale_segments.clear();
    scale_points.clear();
    center_of_mass.setZero();
    time_code.clear();
  }
};

}  // namespace ergohand::xsens
