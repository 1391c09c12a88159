// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Decoder of the Xsens MVN real-time network streaming protocol (UDP, big-endian), one
/// datagram at a time (docs/xsens.md, "The network stream in detail"). The message types,
/// header and items are in messages.hpp; reassembly of samples split over several datagrams
/// and character filtering are in reassembler.hpp; the encoder used by `ergohand replay` and
/// the tests is in protocol_writer.hpp.
///
/// Every datagram is checked strictly: its length against the header's payload size, and
/// every item against its type's size. A bad datagram is rejected with a Reject reason, never
/// partly decoded and never a crash: the functions here read only inside the given buffer.
#pragma once

#include "messages.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace ergohand::xsens {

namespace detail {

/// Big-endian reads that never leave [data, data + size): past the end they return 0 and
/// clear ok().
class WireReader {
 public:
  WireReader(const std::uint8_t* data, std::size_t size) noexcept : p_(data), left_(size) {}

  [[nodiscard]] bool ok() const noexcept { return ok_; }
  [[nodiscard]] std::size_t remaining() const noexcept { return left_; }

  std::uint32_t u(std::size_t bytes) noexcept {
    if (!take(bytes)) return 0;
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < bytes; ++i) v = (v << 8) | p_[i];
    p_ += bytes;
    return v;
  }
  std::int32_t i32() noexcept { return static_cast<std::int32_t>(u(4)); }
  double f32() noexcept {
    const std::uint32_t bits = u(4);
    float f = 0;
    std::memcpy(&f, &bits, sizeof f);
    return static_cast<double>(f);
  }
  Eigen::Vector3d vec3() noexcept {
    const double x = f32(), y = f32(), z = f32();
    return {x, y, z};
  }
  /// w, x, y, z on the wire.
  Eigen::Quaterniond quat() noexcept {
    const double w = f32(), x = f32(), y = f32(), z = f32();
    return {w, x, y, z};
  }
  /// int32 length, then that many bytes (UTF-8, no terminator). False on a bad length.
  bool string(std::string& out) {
    const std::int32_t n = i32();
    if (!ok_ || n < 0 || static_cast<std::size_t>(n) > left_) return ok_ = false;
    out.assign(reinterpret_cast<const char*>(p_), static_cast<std::size_t>(n));
    p_ += n;
    left_ -= static_cast<std::size_t>(n);
    return true;
  }

 private:
  bool take(std::size_t bytes) noexcept {
    if (!ok_ || bytes > left_) return ok_ = false;
    left_ -= bytes;
    return true;
  }

  const std::uint8_t* p_;
  std::size_t left_;
  bool ok_{true};
};

[[nodiscard]] inline bool finite3(const Eigen::Vector3d& v) noexcept {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}
/// MVN sends normalised quaternions (sign not fixed); float rounding stays far below 1e-3.
[[nodiscard]] inline bool unit_quaternion(const Eigen::Quaterniond& q) noexcept {
  const double n = q.coeffs().norm();
  return std::isfinite(n) && std::abs(n - 1.0) <= 1e-3;
}
/// Largest segment ID the header allows in this datagram.
[[nodiscard]] inline int max_segment_id(const Header& h) noexcept {
  if (h.body_segment_count == 0) return kMaxSegmentId;  // MVN before 2019 leaves it at 0
  return h.body_segment_count + h.prop_count + h.finger_segment_count;
}

/// Appends the payload's items to `out`; on failure `out`'s vectors are as they were.
[[nodiscard]] inline Reject decode_payload(const Header& h, WireReader& r, Message& out) {
  const std::size_t n = h.item_count;
  if (const std::size_t size = item_size(h.type); size != 0 && n * size != h.payload_size)
    return Reject::WrongCount;
  const int max_id = max_segment_id(h);
  const auto id_ok = [max_id](std::int32_t id) { return id >= 1 && id <= max_id; };
  switch (h.type) {
    case MessageType::PoseQuaternion: {
      const std::size_t first = out.poses.size();
      for (std::size_t i = 0; i < n; ++i) {
        SegmentPose s;
        s.segment_id = r.i32();
        s.position = r.vec3();
        s.orientation = r.quat();
        if (!id_ok(s.segment_id) || !finite3(s.position) || !unit_quaternion(s.orientation)) {
          out.poses.resize(first);
          return Reject::BadItem;
        }
        out.poses.push_back(s);
      }
      return Reject::None;
    }
    case MessageType::JointAngles: {
      const std::size_t first = out.joint_angles.size();
      for (std::size_t i = 0; i < n; ++i) {
        JointAngle j;
        j.parent_point = r.i32();
        j.child_point = r.i32();
        j.angle_deg = r.vec3();
        if (j.parent_point < 0 || j.child_point < 0 || !finite3(j.angle_deg)) {
          out.joint_angles.resize(first);
          return Reject::BadItem;
        }
        out.joint_angles.push_back(j);
      }
      return Reject::None;
    }
    case MessageType::LinearKinematics: {
      const std::size_t first = out.linear.size();
      for (std::size_t i = 0; i < n; ++i) {
        LinearKinematics k;
        k.segment_id = r.i32();
        k.position = r.vec3();
        k.velocity = r.vec3();
        k.acceleration = r.vec3();
        if (!id_ok(k.segment_id) || !finite3(k.position) || !finite3(k.velocity) ||
            !finite3(k.acceleration)) {
          out.linear.resize(first);
          return Reject::BadItem;
        }
        out.linear.push_back(k);
      }
      return Reject::None;
    }
    case MessageType::AngularKinematics: {
      const std::size_t first = out.angular.size();
      for (std::size_t i = 0; i < n; ++i) {
        AngularKinematics k;
        k.segment_id = r.i32();
        k.orientation = r.quat();
        k.angular_velocity = r.vec3();
        k.angular_acceleration = r.vec3();
        if (!id_ok(k.segment_id) || !unit_quaternion(k.orientation) ||
            !finite3(k.angular_velocity) || !finite3(k.angular_acceleration)) {
          out.angular.resize(first);
          return Reject::BadItem;
        }
        out.angular.push_back(k);
      }
      return Reject::None;
    }
    case MessageType::CenterOfMass: {
      // `items` is not meaningful for this type (docs/xsens.md, "Message types and items"): only
      // the size counts.
      if (h.payload_size != 12) return Reject::WrongCount;
      const Eigen::Vector3d c = r.vec3();
      if (!finite3(c)) return Reject::BadItem;
      out.center_of_mass = c;
      return Reject::None;
    }
    case MessageType::TimeCode: {
      // SPEC: 12 characters; the SDK sends an int32 length (12) first.
      if (h.payload_size == 16 && r.i32() != 12) return Reject::BadItem;
      if (h.payload_size != 12 && h.payload_size != 16) return Reject::WrongCount;
      std::string text(12, ' ');
      for (char& c : text) {
        c = static_cast<char>(r.u(1));
        if (c < 0x20 || c > 0x7E) return Reject::BadItem;
      }
      out.time_code = text;
      return Reject::None;
    }
    case MessageType::Scale: {
      const std::size_t first_segment = out.scale_segments.size();
      const std::size_t first_point = out.scale_points.size();
      const auto fail = [&](Reject why) {
        out.scale_segments.resize(first_segment);
        out.scale_points.resize(first_point);
        return why;
      };
      const std::int32_t segments = r.i32();
      // Each segment needs at least 16 bytes, each point 24: a count beyond that is a lie.
      if (segments < 0 || static_cast<std::size_t>(segments) > r.remaining() / 16)
        return fail(Reject::WrongCount);
      for (std::int32_t i = 0; i < segments; ++i) {
        ScaleSegment s;
        if (!r.string(s.name)) return fail(Reject::BadItem);
        s.origin = r.vec3();
        if (!r.ok()) return fail(Reject::WrongCount);
        if (!finite3(s.origin)) return fail(Reject::BadItem);
        out.scale_segments.push_back(std::move(s));
      }
      const std::int32_t points = r.i32();
      if (!r.ok() || points < 0 || static_cast<std::size_t>(points) > r.remaining() / 24)
        return fail(Reject::WrongCount);
      for (std::int32_t i = 0; i < points; ++i) {
        ScalePoint p;
        p.segment_id = static_cast<std::uint16_t>(r.u(2));
        p.point_id = static_cast<std::uint16_t>(r.u(2));
        if (!r.string(p.name)) return fail(Reject::BadItem);
        p.flags = r.u(4);
        p.position = r.vec3();
        if (!r.ok()) return fail(Reject::WrongCount);
        if (!id_ok(p.segment_id) || !finite3(p.position)) return fail(Reject::BadItem);
        out.scale_points.push_back(std::move(p));
      }
      if (r.remaining() != 0) return fail(Reject::WrongCount);
      return Reject::None;
    }
    default:
      return Reject::WrongType;
  }
}

}  // namespace detail

/// Decodes and checks the 24-byte header and the datagram's length against it.
/// @param data,size one whole UDP datagram
/// @return Reject::None, or why the header or the length is wrong (WrongType for a
///         well-formed header of a type decode_datagram() does not decode)
/// Real-time: yes.
[[nodiscard]] inline Reject decode_header(const std::uint8_t* data, std::size_t size,
                                          Header& out) noexcept {
  if (data == nullptr || size < kHeaderSize) return Reject::Truncated;
  const auto digit = [](std::uint8_t c) { return c >= '0' && c <= '9'; };
  if (std::memcmp(data, "MXTP", 4) != 0 || !digit(data[4]) || !digit(data[5]))
    return Reject::NotMvn;
  detail::WireReader r(data + 6, kHeaderSize - 6);
  Header h;
  h.type = static_cast<MessageType>((data[4] - '0') * 10 + (data[5] - '0'));
  h.sample_counter = r.u(4);
  h.datagram_counter = static_cast<std::uint8_t>(r.u(1));
  h.item_count = static_cast<std::uint8_t>(r.u(1));
  h.time_ms = r.u(4);
  h.character_id = static_cast<std::uint8_t>(r.u(1));
  h.body_segment_count = static_cast<std::uint8_t>(r.u(1));
  h.prop_count = static_cast<std::uint8_t>(r.u(1));
  h.finger_segment_count = static_cast<std::uint8_t>(r.u(1));
  r.u(2);  // reserved
  h.payload_size = static_cast<std::uint16_t>(r.u(2));
  out = h;
  if (size < kHeaderSize + h.payload_size) return Reject::Truncated;
  if (size > kHeaderSize + h.payload_size) return Reject::Oversized;
  return is_decoded(h.type) ? Reject::None : Reject::WrongType;
}

/// Decodes one datagram and appends its items to `out`, whose header it overwrites. On a
/// rejection `out`'s items are left as they were (its header may already be overwritten).
/// No reassembly and no character filter: see Reassembler for those.
/// @param data,size one whole UDP datagram
/// Real-time: allocates only when an item list grows past its capacity (and for type-13
/// strings); never throws on bad input.
[[nodiscard]] inline Reject decode_datagram(const std::uint8_t* data, std::size_t size,
                                            Message& out) {
  Header h;
  if (const Reject why = decode_header(data, size, h); why != Reject::None) return why;
  out.header = h;
  detail::WireReader r(data + kHeaderSize, h.payload_size);
  return detail::decode_payload(h, r, out);
}

}  // namespace ergohand::xsens
