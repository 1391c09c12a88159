// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Turns a stream of MVN datagrams into whole samples: filters by character (avatar) ID,
/// reassembles samples split over several datagrams, in any arrival order, and counts every
/// rejected datagram by reason (docs/xsens.md, "The network stream in detail").
#pragma once

#include "protocol.hpp"

#include <array>
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ergohand::xsens {

/// How far (in samples) a datagram's sample counter may lie behind the sample being assembled
/// and still be taken for a late part of the stream (Reject::Stale). A counter farther away in
/// either direction is a restart of the stream, a wrap-around or a stray datagram: the sample
/// in progress is given up (Reject::Incomplete) and the new counter starts afresh, so that one
/// stray datagram cannot stall the stream. 64 samples are 0.27 s at MVN's 240 Hz.
inline constexpr std::uint32_t kCounterWindow = 64;

/// Stateful receiver side of the protocol, one per socket.
///
/// Each decoded message type is assembled on its own: MVN numbers the parts of a sample per
/// type (counters 0x00, 0x01, …, last | 0x80; a sample in one datagram is 0x80). One sample
/// per type is assembled at a time; a part of a newer sample gives up the unfinished one
/// (counted as Reject::Incomplete), a part of an older one is Reject::Stale when it lies at
/// most kCounterWindow samples behind, and restarts the stream's state otherwise.
///
/// A pose sample must hold every segment its header announces (body + props + fingers), each
/// once, and all 23 body segments when the header announces none (body count 0); otherwise it
/// is rejected whole (WrongCount, or BadItem for a repeated ID).
class Reassembler {
 public:
  /// @param character_id the only character (avatar) whose datagrams are accepted
  explicit Reassembler(std::uint8_t character_id = 0) : character_id_(character_id) {}

  /// Feeds one datagram.
  /// @return the completed sample, valid until the next call, or nullptr when the datagram was
  ///         stored as a part or rejected (see last_reject())
  /// Real-time: a sample in one datagram needs no allocation once the item lists have grown;
  /// parts of split samples are copied. Never throws on bad input.
  [[nodiscard]] const Message* push(const std::uint8_t* data, std::size_t size) {
    ++datagrams_;
    last_ = accept(data, size);
    counters_.add(last_);
    if (last_ != Reject::None || !complete_) return nullptr;
    complete_ = false;
    ++samples_;
    return &done_;
  }
  [[nodiscard]] const Message* push(const std::vector<std::uint8_t>& datagram) {
    return push(datagram.data(), datagram.size());
  }

  /// Why the last datagram was not accepted (None if it was, even as a part).
  [[nodiscard]] Reject last_reject() const noexcept { return last_; }
  /// Rejections so far, per reason.
  [[nodiscard]] const RejectCounters& rejected() const noexcept { return counters_; }
  [[nodiscard]] std::uint64_t datagrams() const noexcept { return datagrams_; }
  /// Completed samples returned by push().
  [[nodiscard]] std::uint64_t samples() const noexcept { return samples_; }
  [[nodiscard]] std::uint8_t character_id() const noexcept { return character_id_; }

 private:
  /// One sample of one type being assembled.
  struct Slot {
    bool active{false};
    std::uint32_t sample{0};
    int last_index{-1};  ///< index of the part with the last flag, once seen
    std::bitset<kMaxParts> received;
    std::array<std::vector<std::uint8_t>, kMaxParts> parts;
  };

  [[nodiscard]] static std::size_t slot_of(MessageType t) noexcept {
    switch (t) {
      case MessageType::PoseQuaternion:
        return 0;
      case MessageType::Scale:
        return 1;
      case MessageType::JointAngles:
        return 2;
      case MessageType::LinearKinematics:
        return 3;
      case MessageType::AngularKinematics:
        return 4;
      case MessageType::CenterOfMass:
        return 5;
      default:
        return 6;  // TimeCode; other types never get here
    }
  }

  /// Serial-number order, so that the 32-bit sample counter may wrap.
  [[nodiscard]] static bool newer(std::uint32_t a, std::uint32_t b) noexcept {
    return static_cast<std::int32_t>(a - b) > 0;
  }

  static void reset(Slot& s) noexcept {
    s.active = false;
    s.last_index = -1;
    s.received.reset();
  }

  /// Checks a whole sample; fills done_'s header item count.
  [[nodiscard]] Reject finish() {
    Header& h = done_.header;
    if (h.type == MessageType::PoseQuaternion) {
      // IDs run up to body + prop + finger counts, each a header byte: at most 3 · 255.
      std::bitset<3 * 255 + 1> seen;
      for (const SegmentPose& s : done_.poses) {
        const auto id = static_cast<std::size_t>(s.segment_id);
        if (s.segment_id < 0 || id >= seen.size() || seen[id]) return Reject::BadItem;
        seen.set(id);
      }
      if (h.body_segment_count != 0 &&
          done_.poses.size() != static_cast<std::size_t>(detail::max_segment_id(h)))
        return Reject::WrongCount;
      // Without counts in the header (MVN before 2019), every body segment must be there.
      if (h.body_segment_count == 0)
        for (std::size_t id = 1; id <= static_cast<std::size_t>(kSegmentCount); ++id)
          if (!seen[id]) return Reject::WrongCount;
    }
    const std::size_t items =
        done_.poses.size() + done_.joint_angles.size() + done_.linear.size() + done_.angular.size();
    h.item_count = static_cast<std::uint8_t>(items > 255 ? 255 : items);
    complete_ = true;
    return Reject::None;
  }

  [[nodiscard]] Reject accept(const std::uint8_t* data, std::size_t size) {
    Header h;
    const Reject header = decode_header(data, size, h);
    // Another character's datagrams are filtered whatever their type.
    if ((header == Reject::None || header == Reject::WrongType) && h.character_id != character_id_)
      return Reject::OtherCharacter;
    if (header != Reject::None) return header;

    scratch_.clear();
    if (const Reject why = decode_datagram(data, size, scratch_); why != Reject::None) return why;

    Slot& slot = slots_[slot_of(h.type)];
    if (slot.active && slot.sample != h.sample_counter) {
      // Older, but within the window: a late part of a sample already given up. Farther
      // away, in either direction: a restart, a wrap or a stray datagram; start afresh.
      if (!newer(h.sample_counter, slot.sample) && slot.sample - h.sample_counter <= kCounterWindow)
        return Reject::Stale;
      counters_.add(Reject::Incomplete);
      reset(slot);
    }
    const int index = h.part_index();
    if (!slot.active && index == 0 && h.is_last_part()) {
      std::swap(done_, scratch_);  // the common case: a whole sample in one datagram
      return finish();
    }

    if (slot.active) {
      const bool repeated = slot.received[static_cast<std::size_t>(index)];
      const bool past_last = slot.last_index >= 0 && index > slot.last_index;
      bool before_parts = false;  // a last part with parts already received after it
      if (h.is_last_part())
        for (std::size_t i = static_cast<std::size_t>(index) + 1; i < kMaxParts; ++i)
          before_parts = before_parts || slot.received[i];
      if (repeated || past_last || (h.is_last_part() && slot.last_index >= 0) || before_parts)
        return Reject::BadPart;
    } else {
      slot.active = true;
      slot.sample = h.sample_counter;
    }
    slot.parts[static_cast<std::size_t>(index)].assign(data, data + size);
    slot.received.set(static_cast<std::size_t>(index));
    if (h.is_last_part()) slot.last_index = index;
    if (slot.last_index < 0 ||
        slot.received.count() != static_cast<std::size_t>(slot.last_index) + 1)
      return Reject::None;

    done_.clear();
    for (int i = 0; i <= slot.last_index; ++i) {
      const std::vector<std::uint8_t>& part = slot.parts[static_cast<std::size_t>(i)];
      // Each part was checked on arrival, so this cannot fail.
      if (const Reject why = decode_datagram(part.data(), part.size(), done_);
          why != Reject::None) {
        reset(slot);
        return why;
      }
    }
    reset(slot);
    return finish();
  }

  std::uint8_t character_id_;
  std::array<Slot, 7> slots_{};
  Message scratch_, done_;
  RejectCounters counters_;
  Reject last_{Reject::None};
  bool complete_{false};
  std::uint64_t datagrams_{0}, samples_{0};
};

}  // namespace ergohand::xsens
