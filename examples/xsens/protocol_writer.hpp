// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Encoder of the MVN real-time network protocol: the inverse of protocol.hpp, used by
/// `ergohand replay` to send a recording as a real MVN stream and by the round-trip tests.
/// Samples too large for one datagram are split on item boundaries, as MVN does
/// (docs/xsens.md, "Split samples").
#pragma once

#include <ergohand/types.hpp>
#include "protocol.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace ergohand::xsens {

/// Default largest datagram: an Ethernet MTU (1500) less the IPv4 and UDP headers, so that no
/// datagram needs IP fragmentation. A 23-segment pose (760 bytes) fits; a scale message does
/// not and is split.
inline constexpr std::size_t kDefaultMaxDatagramSize = 1472;

namespace detail {

/// Appends big-endian fields.
class WireWriter {
 public:
  explicit WireWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  void u(std::uint32_t v, std::size_t bytes) {
    for (std::size_t i = bytes; i-- > 0;) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void i32(std::int32_t v) { u(static_cast<std::uint32_t>(v), 4); }
  void f32(double v) {
    const auto f = static_cast<float>(v);
    std::uint32_t bits = 0;
    std::memcpy(&bits, &f, sizeof bits);
    u(bits, 4);
  }
  void vec3(const Eigen::Vector3d& v) {
    f32(v.x());
    f32(v.y());
    f32(v.z());
  }
  void quat(const Eigen::Quaterniond& q) {
    f32(q.w());
    f32(q.x());
    f32(q.y());
    f32(q.z());
  }
  void string(const std::string& s) {
    i32(static_cast<std::int32_t>(s.size()));
    out_.insert(out_.end(), s.begin(), s.end());
  }

 private:
  std::vector<std::uint8_t>& out_;
};

/// Writes the header of `h` with the given counter, item count and payload size.
inline void write_header(std::vector<std::uint8_t>& out, const Header& h, std::uint8_t counter,
                         std::uint8_t items, std::size_t payload) {
  const auto type = static_cast<int>(h.type);
  out.insert(out.end(), {'M', 'X', 'T', 'P', static_cast<std::uint8_t>('0' + type / 10),
                         static_cast<std::uint8_t>('0' + type % 10)});
  WireWriter w(out);
  w.u(h.sample_counter, 4);
  w.u(counter, 1);
  w.u(items, 1);
  w.u(h.time_ms, 4);
  w.u(h.character_id, 1);
  w.u(h.body_segment_count, 1);
  w.u(h.prop_count, 1);
  w.u(h.finger_segment_count, 1);
  w.u(0, 2);
  w.u(static_cast<std::uint32_t>(payload), 2);
}

/// One serialised item (or, for types 24 and 25, the whole payload).
using Chunk = std::vector<std::uint8_t>;

/// Packs chunks into datagrams of at most `max_size` bytes. `framing` bytes per datagram are
/// reserved for `frame(datagram, first, end)`, which writes the payload of chunks [first, end)
/// (type 13 adds its counts around them). Item counts are capped at 255 (one byte).
template <typename Frame>
std::vector<std::vector<std::uint8_t>> pack(const Header& h, const std::vector<Chunk>& chunks,
                                            std::size_t max_size, std::size_t framing,
                                            bool count_items, Frame&& frame) {
  std::vector<std::vector<std::uint8_t>> datagrams;
  std::size_t next = 0;
  do {
    std::size_t payload = framing, end = next;
    while (end < chunks.size() && (count_items ? end - next < 255 : true) &&
           kHeaderSize + payload + chunks[end].size() <= max_size)
      payload += chunks[end++].size();
    if (end == next && next < chunks.size())
      throw Error("max_datagram_size", std::to_string(max_size) + " bytes cannot hold one " +
                                           std::to_string(chunks[next].size()) + "-byte item");
    if (payload > kMaxPayloadSize) throw Error("max_datagram_size", "payload over 65535 bytes");
    if (datagrams.size() == kMaxParts)
      throw Error("max_datagram_size", "the message needs more than 128 datagrams");
    std::vector<std::uint8_t> d;
    d.reserve(kHeaderSize + payload);
    const auto index = static_cast<std::uint8_t>(datagrams.size());
    const bool last = end == chunks.size();
    write_header(d, h, static_cast<std::uint8_t>(index | (last ? kLastPartFlag : 0)),
                 static_cast<std::uint8_t>(count_items ? end - next : h.item_count), payload);
    frame(d, next, end);
    datagrams.push_back(std::move(d));
    next = end;
  } while (next < chunks.size());
  return datagrams;
}

}  // namespace detail

/// Serialises `m` (the items of its header's type) as one or more datagrams.
///
/// The header's type, sample counter, time, character and segment counts are written as
/// given; datagram counters, item counts and payload sizes are computed. Item types are split
/// on item boundaries; type 13 sends the segment origins first and the points in the following
/// datagrams, as MVN does. Types 24 and 25 are one datagram (25 as SPEC's bare
/// 12 characters).
/// @param max_datagram_size largest datagram [bytes], header included
/// @throws Error naming the field when the type is not encodable, a time code is not 12
///         characters, or one item does not fit
[[nodiscard]] inline std::vector<std::vector<std::uint8_t>> encode_message(
    const Message& m, std::size_t max_datagram_size = kDefaultMaxDatagramSize) {
  using detail::Chunk;
  std::vector<Chunk> chunks;
  const auto add = [&chunks](auto&& write) {
    chunks.emplace_back();
    detail::WireWriter w(chunks.back());
    write(w);
  };
  const auto items = [&](std::size_t framing, bool count_items) {
    return detail::pack(m.header, chunks, max_datagram_size, framing, count_items,
                        [&chunks](std::vector<std::uint8_t>& d, std::size_t a, std::size_t b) {
                          for (std::size_t i = a; i < b; ++i)
                            d.insert(d.end(), chunks[i].begin(), chunks[i].end());
                        });
  };
  switch (m.header.type) {
    case MessageType::PoseQuaternion:
      for (const SegmentPose& s : m.poses)
        add([&s](auto& w) {
          w.i32(s.segment_id);
          w.vec3(s.position);
          w.quat(s.orientation);
        });
      return items(0, true);
    case MessageType::JointAngles:
      for (const JointAngle& j : m.joint_angles)
        add([&j](auto& w) {
          w.i32(j.parent_point);
          w.i32(j.child_point);
          w.vec3(j.angle_deg);
        });
      return items(0, true);
    case MessageType::LinearKinematics:
      for (const LinearKinematics& k : m.linear)
        add([&k](auto& w) {
          w.i32(k.segment_id);
          w.vec3(k.position);
          w.vec3(k.velocity);
          w.vec3(k.acceleration);
        });
      return items(0, true);
    case MessageType::AngularKinematics:
      for (const AngularKinematics& k : m.angular)
        add([&k](auto& w) {
          w.i32(k.segment_id);
          w.quat(k.orientation);
          w.vec3(k.angular_velocity);
          w.vec3(k.angular_acceleration);
        });
      return items(0, true);
    case MessageType::CenterOfMass:
      add([&m](auto& w) { w.vec3(m.center_of_mass); });
      return items(0, false);
    case MessageType::TimeCode:
      if (m.time_code.size() != 12)
        throw Error("time_code", "must be 12 characters HH:MM:SS.mmm, got '" + m.time_code + "'");
      add([&m](auto& w) {
        for (char c : m.time_code) w.u(static_cast<std::uint8_t>(c), 1);
      });
      return items(0, false);
    case MessageType::Scale: {
      // The segments and 0 points first, then 0 segments and a share of the points (MVN sends
      // all segments in the first datagram; more are split like the points).
      for (const ScaleSegment& s : m.scale_segments)
        add([&s](auto& w) {
          w.string(s.name);
          w.vec3(s.origin);
        });
      Header h = m.header;
      h.item_count = 0;
      const auto with_counts = [&chunks](std::vector<std::uint8_t>& d, std::size_t a, std::size_t b,
                                         bool segments) {
        detail::WireWriter w(d);
        w.i32(segments ? static_cast<std::int32_t>(b - a) : 0);
        if (!segments) w.i32(static_cast<std::int32_t>(b - a));
        for (std::size_t i = a; i < b; ++i) d.insert(d.end(), chunks[i].begin(), chunks[i].end());
        if (segments) w.i32(0);
      };
      auto datagrams =
          detail::pack(h, chunks, max_datagram_size, 8, false,
                       [&](auto& d, std::size_t a, std::size_t b) { with_counts(d, a, b, true); });
      if (m.scale_points.empty()) return datagrams;
      chunks.clear();
      for (const ScalePoint& p : m.scale_points)
        add([&p](auto& w) {
          w.u(p.segment_id, 2);
          w.u(p.point_id, 2);
          w.string(p.name);
          w.u(p.flags, 4);
          w.vec3(p.position);
        });
      auto points =
          detail::pack(h, chunks, max_datagram_size, 8, false,
                       [&](auto& d, std::size_t a, std::size_t b) { with_counts(d, a, b, false); });
      if (datagrams.size() + points.size() > kMaxParts)
        throw Error("max_datagram_size", "the message needs more than 128 datagrams");
      for (auto& d : points) datagrams.push_back(std::move(d));
      // Number the parts of both lists as one sample.
      for (std::size_t i = 0; i < datagrams.size(); ++i) {
        const bool last = i + 1 == datagrams.size();
        datagrams[i][10] = static_cast<std::uint8_t>(i | (last ? kLastPartFlag : 0));
      }
      return datagrams;
    }
    default:
      throw Error("type", "message type " + std::to_string(static_cast<int>(m.header.type)) +
                              " is not encodable");
  }
}

}  // namespace ergohand::xsens
