// SPDX-License-Identifier: BSD-3-Clause
// The MVN real-time network protocol (examples/xsens/protocol.hpp, reassembler.hpp,
// protocol_writer.hpp, udp.hpp) against docs/xsens.md, "The network stream in detail". The
// datagrams of the decoding tests are written byte by byte here, independently of the encoder.
#include "../examples/xsens/protocol.hpp"
#include "../examples/xsens/protocol_writer.hpp"
#include "../examples/xsens/reassembler.hpp"
#include "../examples/xsens/udp.hpp"
#include "helpers/errors.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace ergohand::xsens;
using Bytes = std::vector<std::uint8_t>;

/// Big-endian field appenders, written for the tests (not the encoder under test).
struct Build {
  Bytes b;
  Build& raw(std::initializer_list<int> bytes) {
    for (int x : bytes) b.push_back(static_cast<std::uint8_t>(x));
    return *this;
  }
  Build& u32(std::uint32_t v) {
    return raw({int(v >> 24), int((v >> 16) & 0xFF), int((v >> 8) & 0xFF), int(v & 0xFF)});
  }
  Build& u16(std::uint16_t v) { return raw({v >> 8, v & 0xFF}); }
  Build& f(float v) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &v, 4);
    return u32(bits);
  }
  Build& str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    for (char c : s) b.push_back(static_cast<std::uint8_t>(c));
    return *this;
  }
  /// Header per docs/xsens.md "Header" for a payload of `payload` bytes.
  Build& header(const char* type, std::uint32_t sample, int counter, int items,
                std::uint32_t time_ms, int character, int body, std::uint16_t payload) {
    raw({'M', 'X', 'T', 'P', type[0], type[1]});
    u32(sample);
    raw({counter, items});
    u32(time_ms);
    raw({character, body, 0, 0, 0, 0});
    return u16(payload);
  }
};

/// One type-02 item, 32 bytes.
void pose_item(Build& d, int id, float x, float y, float z, float w, float qx, float qy, float qz) {
  d.u32(static_cast<std::uint32_t>(id)).f(x).f(y).f(z).f(w).f(qx).f(qy).f(qz);
}

/// A type-02 datagram of `ids` (body count `body`), part `counter`, all identity orientations.
Bytes pose_datagram(std::uint32_t sample, int counter, const std::vector<int>& ids, int body,
                    int character = 0) {
  Build d;
  d.header("02", sample, counter, static_cast<int>(ids.size()), 1000 + sample, character, body,
           static_cast<std::uint16_t>(32 * ids.size()));
  for (int id : ids) pose_item(d, id, 0.1f * id, -0.5f, 1.0f, 1, 0, 0, 0);
  return d.b;
}

Reject decode(const Bytes& d, Message& m) { return decode_datagram(d.data(), d.size(), m); }

}  // namespace

TEST_CASE("header: the 24 bytes of the captured MXTP02 datagram decode field by field") {
  // docs/xsens.md "Header": "MXTP02", sample 6681, counter 0x80, 23 items, 27837 ms, character 0,
  // 23 segments / 0 props / 0 fingers, reserved 0, payload 736 = 23 × 32.
  Bytes d{0x4D, 0x58, 0x54, 0x50, 0x30, 0x32, 0x00, 0x00, 0x1A, 0x19, 0x80, 0x17,
          0x00, 0x00, 0x6C, 0xBD, 0x00, 0x17, 0x00, 0x00, 0x00, 0x00, 0x02, 0xE0};
  d.resize(24 + 736);
  Header h;
  REQUIRE(decode_header(d.data(), d.size(), h) == Reject::None);
  CHECK(h.type == MessageType::PoseQuaternion);
  CHECK(h.sample_counter == 6681);
  CHECK(h.datagram_counter == 0x80);
  CHECK(h.part_index() == 0);
  CHECK(h.is_last_part());
  CHECK(h.item_count == 23);
  CHECK(h.time_ms == 27837);
  CHECK(h.character_id == 0);
  CHECK(h.body_segment_count == 23);
  CHECK(h.prop_count == 0);
  CHECK(h.finger_segment_count == 0);
  CHECK(h.payload_size == 736);

  // Unsigned 32-bit counters (the SDK reads them signed), props and fingers at bytes 18–19,
  // the part index in bits 0–6.
  Bytes big{'M',  'X', 'T', 'P', '2', '0', 0xFF, 0xFF, 0xFF, 0xFE, 0x05, 0,
            0x80, 0,   0,   1,   7,   23,  2,    40,   0,    0,    0,    0};
  REQUIRE(decode_header(big.data(), big.size(), h) == Reject::None);
  CHECK(h.type == MessageType::JointAngles);
  CHECK(h.sample_counter == 0xFFFFFFFEu);
  CHECK(h.part_index() == 5);
  CHECK_FALSE(h.is_last_part());
  CHECK(h.time_ms == 0x80000001u);
  CHECK(h.character_id == 7);
  CHECK(h.prop_count == 2);
  CHECK(h.finger_segment_count == 40);
}

TEST_CASE("type 02: segment poses decode to metres and w,x,y,z quaternions") {
  // Two segments written out byte by byte: RightUpperArm (9) at (0.25, -1, 1.5) with
  // q = (0.5, 0.5, 0.5, 0.5), and T8 (5) at (0, 0, 2) with q = (1, 0, 0, 0).
  const Bytes d{
      'M',  'X',  'T',  'P',  '0',  '2',  0x00, 0x00, 0x00, 0x2A, 0x80, 0x02,
      0x00, 0x00, 0x03, 0xE8, 0x00, 0x17, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40,  // header, payload 64
      0x00, 0x00, 0x00, 0x09, 0x3E, 0x80, 0x00, 0x00, 0xBF, 0x80, 0x00, 0x00,
      0x3F, 0xC0, 0x00, 0x00, 0x3F, 0x00, 0x00, 0x00, 0x3F, 0x00, 0x00, 0x00,
      0x3F, 0x00, 0x00, 0x00, 0x3F, 0x00, 0x00, 0x00,  // segment 9
      0x00, 0x00, 0x00, 0x05, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
      0x40, 0x00, 0x00, 0x00, 0x3F, 0x80, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};  // segment 5
  Message m;
  REQUIRE(decode(d, m) == Reject::None);
  CHECK(m.header.sample_counter == 42);
  CHECK(m.header.time_ms == 1000);
  REQUIRE(m.poses.size() == 2);
  CHECK(m.poses[0].segment_id == 9);
  CHECK(m.poses[0].position == Eigen::Vector3d(0.25, -1.0, 1.5));
  CHECK(m.poses[0].orientation.w() == 0.5);
  CHECK(m.poses[0].orientation.x() == 0.5);
  CHECK(m.poses[0].orientation.y() == 0.5);
  CHECK(m.poses[0].orientation.z() == 0.5);
  CHECK(m.poses[1].segment_id == 5);
  CHECK(m.poses[1].position == Eigen::Vector3d(0, 0, 2));
  CHECK(m.poses[1].orientation.w() == 1.0);
  CHECK(m.poses[1].orientation.vec().isZero(0));
  CHECK(m.joint_angles.empty());

  // The captured RightUpperArm of a captured datagram, through the float32 wire format.
  Build c;
  c.header("02", 6681, 0x80, 1, 27837, 0, 23, 32);
  pose_item(c, 9, -0.0128f, 0.2230f, 1.5700f, 0.7636f, 0.6395f, -0.0889f, 0.0017f);
  Message m2;
  REQUIRE(decode(c.b, m2) == Reject::None);
  CHECK(m2.poses[0].position.isApprox(Eigen::Vector3d(-0.0128, 0.2230, 1.5700), 1e-7));
  CHECK(m2.poses[0].orientation.coeffs().isApprox(Eigen::Vector4d(0.6395, -0.0889, 0.0017, 0.7636),
                                                  1e-7));
}

TEST_CASE("type 20: joint angles keep parent/child point IDs and degrees in item order") {
  Build d;
  d.header("20", 7, 0x80, 2, 50, 0, 23, 40);
  // jRightElbow: RightUpperArm (9) point 3 → RightForeArm (10) point 1; then jL5S1.
  d.u32(9 * 256 + 3).u32(10 * 256 + 1).f(26.179f).f(79.773f).f(32.081f);
  d.u32(1 * 256 + 13).u32(2 * 256 + 1).f(-0.857f).f(-0.687f).f(16.309f);
  Message m;
  REQUIRE(decode(d.b, m) == Reject::None);
  REQUIRE(m.joint_angles.size() == 2);
  CHECK(m.joint_angles[0].parent_point / 256 == 9);
  CHECK(m.joint_angles[0].parent_point % 256 == 3);
  CHECK(m.joint_angles[0].child_point == 10 * 256 + 1);
  CHECK(m.joint_angles[0].angle_deg.isApprox(Eigen::Vector3d(26.179, 79.773, 32.081), 1e-7));
  CHECK(m.joint_angles[1].parent_point == 269);
  CHECK(m.joint_angles[1].angle_deg.z() == Approx(16.309).epsilon(1e-7));
}

TEST_CASE("type 13: T-pose segment origins, then point definitions") {
  // First packet (docs/xsens.md "Message types and items"): 2 segments, 0 points.
  Build first;
  const std::uint16_t payload1 = 4 + (4 + 6 + 12) + (4 + 2 + 12) + 4;
  first.header("13", 0, 0x00, 0, 0, 0, 23, payload1);
  first.u32(2).str("Pelvis").f(0).f(0).f(1.0521f).str("L5").f(-0.0125f).f(0).f(1.1647f).u32(0);
  REQUIRE(first.b.size() == 24u + payload1);
  Message m;
  REQUIRE(decode(first.b, m) == Reject::None);
  REQUIRE(m.scale_segments.size() == 2);
  CHECK(m.scale_segments[0].name == "Pelvis");
  CHECK(m.scale_segments[0].origin.z() == Approx(1.0521).epsilon(1e-7));
  CHECK(m.scale_segments[1].name == "L5");
  CHECK(m.scale_segments[1].origin.x() == Approx(-0.0125).epsilon(1e-6));
  CHECK(m.scale_points.empty());

  // A following packet: 0 segments, 1 point (uint16 segment, uint16 point, name, flags, xyz).
  Build next;
  const std::uint16_t payload2 = 4 + 4 + (2 + 2 + 4 + 11 + 4 + 12);
  next.header("13", 0, 0x81, 0, 0, 0, 23, payload2);
  next.u32(0).u32(1).u16(9).u16(3).str("jRightElbow").u32(0x10).f(0).f(-0.2637f).f(0);
  Message p;
  REQUIRE(decode(next.b, p) == Reject::None);
  CHECK(p.scale_segments.empty());
  REQUIRE(p.scale_points.size() == 1);
  CHECK(p.scale_points[0].segment_id == 9);
  CHECK(p.scale_points[0].point_id == 3);
  CHECK(p.scale_points[0].name == "jRightElbow");
  CHECK(p.scale_points[0].flags == 0x10);
  CHECK(p.scale_points[0].position.y() == Approx(-0.2637).epsilon(1e-7));
}

TEST_CASE("types 21, 22, 24 and 25 decode") {
  Message m;
  Build lin;
  lin.header("21", 1, 0x80, 1, 0, 0, 23, 40);
  lin.u32(11).f(1).f(2).f(3).f(0.5f).f(-0.5f).f(0).f(9.75f).f(0).f(-1);
  REQUIRE(decode(lin.b, m) == Reject::None);
  REQUIRE(m.linear.size() == 1);
  CHECK(m.linear[0].segment_id == 11);
  CHECK(m.linear[0].position == Eigen::Vector3d(1, 2, 3));
  CHECK(m.linear[0].velocity == Eigen::Vector3d(0.5, -0.5, 0));
  CHECK(m.linear[0].acceleration == Eigen::Vector3d(9.75, 0, -1));

  Build ang;
  ang.header("22", 1, 0x80, 1, 0, 0, 23, 44);
  ang.u32(10).f(0).f(1).f(0).f(0).f(0.25f).f(0).f(-2).f(4).f(0).f(0.125f);
  REQUIRE(decode(ang.b, m) == Reject::None);
  REQUIRE(m.angular.size() == 1);
  CHECK(m.angular[0].orientation.x() == 1.0);  // (w, x, y, z) = (0, 1, 0, 0)
  CHECK(m.angular[0].orientation.w() == 0.0);
  CHECK(m.angular[0].angular_velocity == Eigen::Vector3d(0.25, 0, -2));  // rad/s, unscaled
  CHECK(m.angular[0].angular_acceleration == Eigen::Vector3d(4, 0, 0.125));

  Build com;
  com.header("24", 1, 0x80, 1, 0, 0, 23, 12);
  com.f(0.0625f).f(-0.125f).f(0.96875f);
  REQUIRE(decode(com.b, m) == Reject::None);
  CHECK(m.center_of_mass == Eigen::Vector3d(0.0625, -0.125, 0.96875));

  Build tc;  // SPEC: a bare 12-byte string
  tc.header("25", 1, 0x80, 1, 0, 0, 23, 12);
  for (char c : std::string("04:17:11.850")) tc.raw({c});
  REQUIRE(decode(tc.b, m) == Reject::None);
  CHECK(m.time_code == "04:17:11.850");
  Build tc16;  // the SDK's form: an int32 length first
  tc16.header("25", 1, 0x80, 1, 0, 0, 23, 16).str("15:59:46.065");
  REQUIRE(decode(tc16.b, m) == Reject::None);
  CHECK(m.time_code == "15:59:46.065");
}

TEST_CASE("bad datagrams are rejected with a counted reason, never decoded") {
  Reassembler r;
  const Bytes good = pose_datagram(1, 0x80, {1, 2}, 2);
  Message m;
  REQUIRE(decode(good, m) == Reject::None);

  struct Case {
    const char* what;
    Bytes datagram;
    Reject expected;
  };
  std::vector<Case> cases;
  cases.push_back({"empty", {}, Reject::Truncated});
  cases.push_back({"header cut", Bytes(good.begin(), good.begin() + 23), Reject::Truncated});
  cases.push_back({"payload cut", Bytes(good.begin(), good.end() - 1), Reject::Truncated});
  Bytes longer = good;
  longer.push_back(0);
  cases.push_back({"one byte too many", longer, Reject::Oversized});
  Bytes magic = good;
  magic[0] = 'N';
  cases.push_back({"magic", magic, Reject::NotMvn});
  Bytes letters = good;
  letters[5] = 'A';
  cases.push_back({"type not digits", letters, Reject::NotMvn});
  for (const char* t : {"01", "03", "05", "12", "23", "99"}) {
    Bytes other = good;
    other[4] = static_cast<std::uint8_t>(t[0]);
    other[5] = static_cast<std::uint8_t>(t[1]);
    cases.push_back({"type not decoded", other, Reject::WrongType});
  }
  Bytes count = good;
  count[11] = 3;  // three items announced, two sent
  cases.push_back({"item count vs payload", count, Reject::WrongCount});
  Build short_item;  // payload 30: not a multiple of 32
  short_item.header("02", 1, 0x80, 1, 0, 0, 1, 30);
  short_item.b.resize(24 + 30);
  cases.push_back({"item size", short_item.b, Reject::WrongCount});
  Build com;
  com.header("24", 1, 0x80, 1, 0, 0, 23, 8).f(0).f(0);
  cases.push_back({"centre of mass size", com.b, Reject::WrongCount});
  Build tc;
  tc.header("25", 1, 0x80, 1, 0, 0, 23, 11);
  tc.b.resize(24 + 11, '0');
  cases.push_back({"time code size", tc.b, Reject::WrongCount});
  Build scale_over;  // announces 3 segments, holds 1
  scale_over.header("13", 0, 0x80, 0, 0, 0, 23, 4 + 4 + 2 + 12 + 4);
  scale_over.u32(3).str("L5").f(0).f(0).f(1).u32(0);
  cases.push_back({"scale count", scale_over.b, Reject::WrongCount});
  Build scale_left;  // one byte after the points
  scale_left.header("13", 0, 0x80, 0, 0, 0, 23, 4 + 4 + 1);
  scale_left.u32(0).u32(0).raw({0});
  cases.push_back({"scale leftover", scale_left.b, Reject::WrongCount});
  Build scale_name;  // a name running past the payload
  scale_name.header("13", 0, 0x80, 0, 0, 0, 23, 4 + 4 + 2 + 12 + 4);
  scale_name.u32(1).u32(200).raw({'L', '5'}).f(0).f(0).f(1).u32(0);
  cases.push_back({"scale name length", scale_name.b, Reject::BadItem});

  const auto bad_pose = [](int id, float x, float w) {
    Build d;
    d.header("02", 1, 0x80, 1, 0, 0, 23, 32);
    pose_item(d, id, x, 0, 0, w, 0, 0, 0);
    return d.b;
  };
  cases.push_back({"segment ID 0", bad_pose(0, 0, 1), Reject::BadItem});
  cases.push_back({"segment ID past the header's counts", bad_pose(24, 0, 1), Reject::BadItem});
  cases.push_back(
      {"NaN position", bad_pose(1, std::numeric_limits<float>::quiet_NaN(), 1), Reject::BadItem});
  cases.push_back({"infinite position", bad_pose(1, std::numeric_limits<float>::infinity(), 1),
                   Reject::BadItem});
  cases.push_back({"non-unit quaternion", bad_pose(1, 0, 0.9f), Reject::BadItem});
  Build angle;
  angle.header("20", 1, 0x80, 1, 0, 0, 23, 20);
  angle.u32(256).u32(512).f(0).f(std::numeric_limits<float>::infinity()).f(0);
  cases.push_back({"infinite joint angle", angle.b, Reject::BadItem});
  Build text;
  text.header("25", 1, 0x80, 1, 0, 0, 23, 12);
  text.raw({'0', '4', ':', '1', '7', ':', '1', '1', '.', '8', '5', 0});
  cases.push_back({"time code with a NUL", text.b, Reject::BadItem});

  std::array<std::uint64_t, kRejectReasons> expected{};
  for (const Case& c : cases) {
    INFO(c.what);
    Message out;
    const Reject why = decode_datagram(c.datagram.data(), c.datagram.size(), out);
    CHECK(to_string(why) == std::string(to_string(c.expected)));
    CHECK(out.poses.empty());
    CHECK(out.scale_segments.empty());
    CHECK(r.push(c.datagram) == nullptr);
    CHECK(r.last_reject() == c.expected);
    ++expected[static_cast<std::size_t>(c.expected)];
  }
  CHECK(r.rejected().count == expected);
  CHECK(r.rejected().total() == cases.size());
  CHECK(r.datagrams() == cases.size());
  CHECK(r.samples() == 0);
  // The reassembler still works after all that.
  CHECK(r.push(good) != nullptr);
  CHECK(r.last_reject() == Reject::None);
}

TEST_CASE("a pose sample must hold every announced segment exactly once") {
  Reassembler r;
  CHECK(r.push(pose_datagram(1, 0x80, {1, 2, 3}, 3)) != nullptr);
  CHECK(r.push(pose_datagram(2, 0x80, {1, 3}, 3)) == nullptr);  // segment 2 missing
  CHECK(r.last_reject() == Reject::WrongCount);
  CHECK(r.push(pose_datagram(3, 0x80, {1, 3, 3}, 3)) == nullptr);  // segment 3 twice
  CHECK(r.last_reject() == Reject::BadItem);
  // A split sample is checked as a whole: 3 in both parts.
  CHECK(r.push(pose_datagram(4, 0x00, {1, 3}, 3)) == nullptr);
  CHECK(r.last_reject() == Reject::None);
  CHECK(r.push(pose_datagram(4, 0x81, {3}, 3)) == nullptr);
  CHECK(r.last_reject() == Reject::BadItem);
  CHECK(r.rejected()[Reject::WrongCount] == 1);
  CHECK(r.rejected()[Reject::BadItem] == 2);
  CHECK(r.samples() == 1);
}

TEST_CASE("split samples reassemble in any arrival order") {
  // 23 segments in three parts 0x00, 0x01, 0x82 (docs/xsens.md "Split samples").
  std::vector<int> ids(23);
  std::iota(ids.begin(), ids.end(), 1);
  const std::vector<Bytes> parts{pose_datagram(500, 0x00, {ids.begin(), ids.begin() + 8}, 23),
                                 pose_datagram(500, 0x01, {ids.begin() + 8, ids.begin() + 16}, 23),
                                 pose_datagram(500, 0x82, {ids.begin() + 16, ids.end()}, 23)};
  std::vector<std::size_t> order{0, 1, 2};
  do {
    INFO("order " << order[0] << order[1] << order[2]);
    Reassembler r;
    CHECK(r.push(parts[order[0]]) == nullptr);
    CHECK(r.push(parts[order[1]]) == nullptr);
    CHECK(r.rejected().total() == 0);
    const Message* m = r.push(parts[order[2]]);
    REQUIRE(m != nullptr);
    CHECK(m->header.sample_counter == 500);
    CHECK(m->header.time_ms == 1500);
    CHECK(m->header.item_count == 23);
    REQUIRE(m->poses.size() == 23);
    for (std::size_t i = 0; i < 23; ++i) {  // in part order, whatever the arrival order
      CHECK(m->poses[i].segment_id == static_cast<int>(i + 1));
      CHECK(m->poses[i].position.x() == Approx(0.1 * (i + 1)).epsilon(1e-6));
    }
    CHECK(r.samples() == 1);
  } while (std::next_permutation(order.begin(), order.end()));
}

TEST_CASE("inconsistent, stale and abandoned parts are counted") {
  std::vector<int> ids(23);
  std::iota(ids.begin(), ids.end(), 1);
  const auto part = [&](std::uint32_t sample, int counter, int from, int to) {
    return pose_datagram(sample, counter, {ids.begin() + from, ids.begin() + to}, 23);
  };
  Reassembler r;
  CHECK(r.push(part(10, 0x00, 0, 10)) == nullptr);
  CHECK(r.push(part(10, 0x00, 0, 10)) == nullptr);  // the same part again
  CHECK(r.last_reject() == Reject::BadPart);
  CHECK(r.push(part(10, 0x02, 10, 15)) == nullptr);
  CHECK(r.push(part(10, 0x81, 15, 23)) == nullptr);  // last = 1, but part 2 exists
  CHECK(r.last_reject() == Reject::BadPart);
  CHECK(r.push(part(9, 0x01, 10, 23)) == nullptr);  // older sample
  CHECK(r.last_reject() == Reject::Stale);
  CHECK(r.push(part(11, 0x00, 0, 10)) == nullptr);  // newer: sample 10 is given up
  CHECK(r.last_reject() == Reject::None);
  CHECK(r.rejected()[Reject::Incomplete] == 1);
  CHECK(r.push(part(11, 0x81, 10, 23)) != nullptr);
  CHECK(r.push(part(12, 0x81, 0, 23)) == nullptr);  // last = 1 arrives first
  CHECK(r.push(part(12, 0x03, 0, 23)) == nullptr);  // a part after the last one
  CHECK(r.last_reject() == Reject::BadPart);
  CHECK(r.rejected()[Reject::BadPart] == 3);
  CHECK(r.rejected()[Reject::Stale] == 1);
  // The sample counter wraps: 0 comes after 0xFFFFFFFF.
  Reassembler w;
  CHECK(w.push(part(0xFFFFFFFFu, 0x00, 0, 10)) == nullptr);
  CHECK(w.push(part(0, 0x80, 0, 23)) != nullptr);
  CHECK(w.rejected()[Reject::Incomplete] == 1);
  CHECK(w.rejected()[Reject::Stale] == 0);
}

namespace {

/// A 23-segment pose sample with counter `sample`, as the encoder writes it: one datagram, or
/// several of at most `max_size` bytes.
std::vector<Bytes> encoded_pose(std::uint32_t sample, std::size_t max_size = 1472) {
  Message m;
  m.header.type = MessageType::PoseQuaternion;
  m.header.sample_counter = sample;
  m.header.time_ms = sample * 4;
  m.poses.resize(kSegmentCount);
  for (int id = 1; id <= kSegmentCount; ++id) {
    SegmentPose& s = m.poses[static_cast<std::size_t>(id - 1)];
    s.segment_id = id;
    s.position << 0.1 * id, 0.0, 1.0;
  }
  return encode_message(m, max_size);
}

/// Feeds a 112-sample stream with counters first, first + 1, …, each sample in one datagram
/// or split (`max_size`); returns how many samples came out.
int replay_into(Reassembler& r, std::uint32_t first, std::size_t max_size = 1472) {
  int delivered = 0;
  for (std::uint32_t k = 0; k < 112; ++k)
    for (const Bytes& d : encoded_pose(first + k, max_size))
      if (const Message* m = r.push(d); m != nullptr) {
        CHECK(m->header.sample_counter == first + k);
        ++delivered;
      }
  return delivered;
}

}  // namespace

TEST_CASE("a counter far from the stream's restarts its state instead of stalling it") {
  // docs/xsens.md: a counter more than kCounterWindow samples behind the sample in progress,
  // or any counter ahead, gives up that sample and starts afresh.
  const std::size_t split = 400;  // three parts per pose
  REQUIRE(encoded_pose(0, split).size() == 3);
  const Bytes stray_part = encoded_pose(0, split).front();  // part 0 of 3, never completed
  const auto with_counter = [&](std::uint32_t sample) {
    Bytes d = stray_part;  // the sample counter is header bytes 6..9, big-endian
    if (d.size() >= kHeaderSize)
      for (std::size_t i = 0; i < 4; ++i)
        d[6 + i] = static_cast<std::uint8_t>(sample >> (24 - 8 * i));
    return d;
  };
  const std::size_t size = GENERATE(std::size_t{1472}, std::size_t{400});
  INFO("datagrams of at most " << size << " bytes");
  SECTION("a stray part far ahead: 0x7FFFFFF0, or 1000 ahead of a stream at 0..111") {
    const std::uint32_t stray = GENERATE(0x7FFFFFF0u, 1000u, 0xFFFFFF00u);
    INFO("stray counter " << stray);
    Reassembler r;
    CHECK(r.push(with_counter(stray)) == nullptr);
    CHECK(r.last_reject() == Reject::None);
    CHECK(replay_into(r, 0, size) == 112);
    CHECK(r.rejected()[Reject::Stale] == 0);
    CHECK(r.rejected()[Reject::Incomplete] == 1);
    CHECK(r.samples() == 112);
  }
  SECTION("a stray part far behind a running stream") {
    Reassembler r;
    CHECK(replay_into(r, 5000, size) == 112);
    CHECK(r.push(with_counter(5000 - 1000)) == nullptr);
    CHECK(r.last_reject() == Reject::None);
    CHECK(replay_into(r, 5112, size) == 112);
    CHECK(r.rejected()[Reject::Stale] == 0);
    CHECK(r.rejected()[Reject::Incomplete] == 1);
  }
  SECTION("the counter wraps around in the middle of a stream") {
    Reassembler r;
    CHECK(replay_into(r, 0xFFFFFFC0u, size) == 112);  // 0xFFFFFFC0 … 0x2F
    CHECK(r.rejected().total() == 0);
  }
  SECTION("the stream restarts at 0 while a sample is unfinished") {
    Reassembler r;
    CHECK(replay_into(r, 3000, size) == 112);
    CHECK(r.push(with_counter(3112)) == nullptr);  // the restart cut this sample short
    CHECK(replay_into(r, 0, size) == 112);
    CHECK(r.rejected()[Reject::Stale] == 0);
    CHECK(r.rejected()[Reject::Incomplete] == 1);
  }
  SECTION("a late part within the window is still stale") {
    Reassembler r;
    CHECK(r.push(with_counter(100)) == nullptr);
    CHECK(r.push(with_counter(100 - kCounterWindow)) == nullptr);
    CHECK(r.last_reject() == Reject::Stale);
    CHECK(r.push(with_counter(100 - kCounterWindow - 1)) == nullptr);  // just outside
    CHECK(r.last_reject() == Reject::None);
    CHECK(r.rejected()[Reject::Stale] == 1);
    CHECK(r.rejected()[Reject::Incomplete] == 1);
  }
}

TEST_CASE("a pose without body-segment counts needs every body segment, or is counted") {
  // MVN before 2019 sends 0 as the body-segment count: the sample cannot be checked against
  // the header, so all 23 body segments must be there.
  std::vector<int> ids(23);
  std::iota(ids.begin(), ids.end(), 1);
  Reassembler r;
  CHECK(r.push(pose_datagram(1, 0x80, ids, 0)) != nullptr);
  ids.pop_back();  // no LeftToe
  CHECK(r.push(pose_datagram(2, 0x80, ids, 0)) == nullptr);
  CHECK(r.last_reject() == Reject::WrongCount);
  CHECK(r.push(pose_datagram(3, 0x80, {1, 2, 3}, 0)) == nullptr);
  CHECK(r.last_reject() == Reject::WrongCount);
  CHECK(r.rejected()[Reject::WrongCount] == 2);
  CHECK(r.samples() == 1);
}

TEST_CASE("only the chosen character's datagrams are accepted") {
  // docs/xsens.md "Segment IDs and characters": an object streamed as character 1 with one segment
  // must not overwrite the subject's pose.
  const Bytes subject = pose_datagram(3, 0x80, {1, 2}, 2, 0);
  const Bytes object = pose_datagram(3, 0x80, {1}, 1, 1);
  Reassembler zero;
  CHECK(zero.character_id() == 0);
  CHECK(zero.push(object) == nullptr);
  CHECK(zero.last_reject() == Reject::OtherCharacter);
  Bytes other_type = object;
  other_type[5] = '1';  // type 01, not decoded, is still filtered as another character's
  CHECK(zero.push(other_type) == nullptr);
  CHECK(zero.last_reject() == Reject::OtherCharacter);
  const Message* m = zero.push(subject);
  REQUIRE(m != nullptr);
  CHECK(m->poses.size() == 2);
  CHECK(zero.rejected()[Reject::OtherCharacter] == 2);

  Reassembler one(1);
  CHECK(one.push(subject) == nullptr);
  CHECK(one.last_reject() == Reject::OtherCharacter);
  m = one.push(object);
  REQUIRE(m != nullptr);
  CHECK(m->header.character_id == 1);
  CHECK(m->poses.size() == 1);
}

namespace {

float rnd(std::mt19937& g, float lo, float hi) {
  return std::uniform_real_distribution<float>(lo, hi)(g);
}

Eigen::Quaterniond random_unit(std::mt19937& g) {
  Eigen::Vector4f v(rnd(g, -1, 1), rnd(g, -1, 1), rnd(g, -1, 1), rnd(g, -1, 1));
  v.normalize();  // float components, so the float32 wire format keeps them exactly
  return {double(v[3]), double(v[0]), double(v[1]), double(v[2])};
}

Eigen::Vector3d random_vec(std::mt19937& g, float scale = 2) {
  return {double(rnd(g, -scale, scale)), double(rnd(g, -scale, scale)),
          double(rnd(g, -scale, scale))};
}

void require_equal(const Message& a, const Message& b) {
  CHECK(a.header.type == b.header.type);
  CHECK(a.header.sample_counter == b.header.sample_counter);
  CHECK(a.header.time_ms == b.header.time_ms);
  CHECK(a.header.character_id == b.header.character_id);
  REQUIRE(a.poses.size() == b.poses.size());
  for (std::size_t i = 0; i < a.poses.size(); ++i) {
    CHECK(a.poses[i].segment_id == b.poses[i].segment_id);
    CHECK(a.poses[i].position == b.poses[i].position);
    CHECK(a.poses[i].orientation.coeffs() == b.poses[i].orientation.coeffs());
  }
  REQUIRE(a.joint_angles.size() == b.joint_angles.size());
  for (std::size_t i = 0; i < a.joint_angles.size(); ++i) {
    CHECK(a.joint_angles[i].parent_point == b.joint_angles[i].parent_point);
    CHECK(a.joint_angles[i].child_point == b.joint_angles[i].child_point);
    CHECK(a.joint_angles[i].angle_deg == b.joint_angles[i].angle_deg);
  }
  REQUIRE(a.linear.size() == b.linear.size());
  for (std::size_t i = 0; i < a.linear.size(); ++i) {
    CHECK(a.linear[i].segment_id == b.linear[i].segment_id);
    CHECK(a.linear[i].position == b.linear[i].position);
    CHECK(a.linear[i].velocity == b.linear[i].velocity);
    CHECK(a.linear[i].acceleration == b.linear[i].acceleration);
  }
  REQUIRE(a.angular.size() == b.angular.size());
  for (std::size_t i = 0; i < a.angular.size(); ++i) {
    CHECK(a.angular[i].segment_id == b.angular[i].segment_id);
    CHECK(a.angular[i].orientation.coeffs() == b.angular[i].orientation.coeffs());
    CHECK(a.angular[i].angular_velocity == b.angular[i].angular_velocity);
    CHECK(a.angular[i].angular_acceleration == b.angular[i].angular_acceleration);
  }
  REQUIRE(a.scale_segments.size() == b.scale_segments.size());
  for (std::size_t i = 0; i < a.scale_segments.size(); ++i) {
    CHECK(a.scale_segments[i].name == b.scale_segments[i].name);
    CHECK(a.scale_segments[i].origin == b.scale_segments[i].origin);
  }
  REQUIRE(a.scale_points.size() == b.scale_points.size());
  for (std::size_t i = 0; i < a.scale_points.size(); ++i) {
    CHECK(a.scale_points[i].segment_id == b.scale_points[i].segment_id);
    CHECK(a.scale_points[i].point_id == b.scale_points[i].point_id);
    CHECK(a.scale_points[i].name == b.scale_points[i].name);
    CHECK(a.scale_points[i].flags == b.scale_points[i].flags);
    CHECK(a.scale_points[i].position == b.scale_points[i].position);
  }
  CHECK(a.center_of_mass == b.center_of_mass);
  CHECK(a.time_code == b.time_code);
}

/// One message of each encodable type with random float32-exact content.
std::vector<Message> random_messages(std::mt19937& g) {
  std::vector<Message> out;
  Message base;
  base.header.sample_counter = 123456;
  base.header.time_ms = 98765;
  base.header.character_id = 0;
  Message pose = base;
  pose.header.type = MessageType::PoseQuaternion;
  for (int id = 1; id <= kSegmentCount; ++id)
    pose.poses.push_back({id, random_vec(g), random_unit(g)});
  out.push_back(pose);
  Message joints = base;
  joints.header.type = MessageType::JointAngles;
  for (int j = 0; j < 28; ++j)
    joints.joint_angles.push_back({256 * (j % 23 + 1) + 1, 256 * (j % 22 + 2), random_vec(g, 90)});
  out.push_back(joints);
  Message lin = base;
  lin.header.type = MessageType::LinearKinematics;
  for (int id = 1; id <= kSegmentCount; ++id)
    lin.linear.push_back({id, random_vec(g), random_vec(g), random_vec(g)});
  out.push_back(lin);
  Message ang = base;
  ang.header.type = MessageType::AngularKinematics;
  for (int id = 1; id <= kSegmentCount; ++id)
    ang.angular.push_back({id, random_unit(g), random_vec(g), random_vec(g)});
  out.push_back(ang);
  Message scale = base;
  scale.header.type = MessageType::Scale;
  for (int id = 1; id <= kSegmentCount; ++id)
    scale.scale_segments.push_back(
        {std::string(segment_name(static_cast<SegmentId>(id))), random_vec(g)});
  for (int k = 0; k < 120; ++k)
    scale.scale_points.push_back(
        {static_cast<std::uint16_t>(k % 23 + 1), static_cast<std::uint16_t>(k / 23 + 1),
         "pPoint" + std::to_string(k), static_cast<std::uint32_t>(k), random_vec(g)});
  out.push_back(scale);
  Message com = base;
  com.header.type = MessageType::CenterOfMass;
  com.center_of_mass = random_vec(g);
  out.push_back(com);
  Message tc = base;
  tc.header.type = MessageType::TimeCode;
  tc.time_code = "12:34:56.789";
  out.push_back(tc);
  return out;
}

}  // namespace

TEST_CASE("encoder and decoder round-trip every type, split or not, in any order") {
  std::mt19937 g(20261213);
  for (const Message& m : random_messages(g)) {
    for (const std::size_t max_size : {kDefaultMaxDatagramSize, std::size_t(300)}) {
      INFO("type " << int(m.header.type) << ", datagrams of at most " << max_size << " bytes");
      const std::vector<Bytes> datagrams = encode_message(m, max_size);
      for (const Bytes& d : datagrams) CHECK(d.size() <= max_size);
      // Scale messages are always split (segments first); the rest only when too large.
      if (m.header.type == MessageType::Scale) CHECK(datagrams.size() >= 2);
      if (m.header.type == MessageType::PoseQuaternion)
        CHECK(datagrams.size() == (max_size == 300 ? 3u : 1u));
      std::vector<std::size_t> order(datagrams.size());
      std::iota(order.begin(), order.end(), 0);
      for (int shuffle = 0; shuffle < 3; ++shuffle) {
        Reassembler r;
        const Message* out = nullptr;
        for (std::size_t k = 0; k < order.size(); ++k) {
          out = r.push(datagrams[order[k]]);
          CHECK((out != nullptr) == (k + 1 == order.size()));
          CHECK(r.last_reject() == Reject::None);
        }
        REQUIRE(out != nullptr);
        require_equal(*out, m);
        std::shuffle(order.begin(), order.end(), g);
      }
    }
  }
}

TEST_CASE("encoder: the captured pose datagram's layout and the scale packet's counters") {
  std::mt19937 g(7);
  Message pose = random_messages(g)[0];
  const std::vector<Bytes> d = encode_message(pose);
  REQUIRE(d.size() == 1);
  CHECK(d[0].size() == 760);  // as the capture: 24 + 23 × 32
  CHECK(std::string(d[0].begin(), d[0].begin() + 6) == "MXTP02");
  CHECK(d[0][10] == 0x80);
  CHECK(d[0][11] == 23);
  CHECK(d[0][17] == 23);

  Message scale = random_messages(g)[4];
  const std::vector<Bytes> s = encode_message(scale);
  REQUIRE(s.size() >= 2);
  for (std::size_t i = 0; i < s.size(); ++i) {
    Header h;
    REQUIRE(decode_header(s[i].data(), s[i].size(), h) == Reject::None);
    CHECK(h.part_index() == static_cast<int>(i));
    CHECK(h.is_last_part() == (i + 1 == s.size()));
    CHECK(h.item_count == 0);
  }
}

TEST_CASE("encoder errors name the field") {
  Message tc;
  tc.header.type = MessageType::TimeCode;
  tc.time_code = "12:34";
  auto e = ergohand::test::error_of([&] { (void)encode_message(tc); });
  REQUIRE(e);
  CHECK(e->field() == "time_code");

  Message euler;
  euler.header.type = MessageType::PoseEuler;
  e = ergohand::test::error_of([&] { (void)encode_message(euler); });
  REQUIRE(e);
  CHECK(e->field() == "type");
  CHECK(std::string(e->what()).find("not encodable") != std::string::npos);

  std::mt19937 g(3);
  const Message pose = random_messages(g)[0];
  e = ergohand::test::error_of([&] { (void)encode_message(pose, 40); });
  REQUIRE(e);
  CHECK(e->field() == "max_datagram_size");
  CHECK(std::string(e->what()).find("32-byte item") != std::string::npos);
  e = ergohand::test::error_of([&] { (void)encode_message(pose, 24 + 32); });  // 23 parts: fine
  CHECK_FALSE(e);
}

TEST_CASE("random corruption of valid datagrams never crashes and is always classified") {
  std::mt19937 g(99);
  const std::vector<Message> messages = random_messages(g);
  std::vector<Bytes> valid;
  for (const Message& m : messages)
    for (const Bytes& d : encode_message(m, 400)) valid.push_back(d);
#ifdef ERGOHAND_SANITIZED
  const int rounds = 3000;
#else
  const int rounds = 30000;
#endif
  Reassembler r;
  std::uniform_int_distribution<std::size_t> pick(0, valid.size() - 1);
  for (int k = 0; k < rounds; ++k) {
    Bytes d = valid[pick(g)];
    switch (k % 3) {
      case 0:  // flip bytes
        for (int f = 0; f < 3; ++f) d[g() % d.size()] = static_cast<std::uint8_t>(g());
        break;
      case 1:  // cut
        d.resize(g() % d.size());
        break;
      default:  // random tail
        d.resize(g() % (d.size() + 16), static_cast<std::uint8_t>(g()));
    }
    Message m;
    const Reject why = decode_datagram(d.data(), d.size(), m);
    CHECK(static_cast<std::size_t>(why) < kRejectReasons);
    (void)r.push(d);
  }
  CHECK(r.datagrams() == static_cast<std::uint64_t>(rounds));
  CHECK(r.rejected().total() > 0);
}

TEST_CASE("UDP: a datagram sent over loopback arrives whole; receive() times out") {
  UdpReceiver rx(0, "127.0.0.1");
  REQUIRE(rx.port() != 0);
  UdpSender tx("127.0.0.1", rx.port());
  const Bytes d = pose_datagram(77, 0x80, {1, 2}, 2);
  tx.send(d);
  REQUIRE(rx.receive(5.0) == ReceiveStatus::Datagram);
  CHECK(Bytes(rx.data(), rx.data() + rx.size()) == d);

  const auto start = std::chrono::steady_clock::now();
  CHECK(rx.receive(0.2) == ReceiveStatus::Timeout);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(waited >= 0.19);
  CHECK(waited < 2.0);
  CHECK(rx.size() == 0);

  // A port in use and an unknown host are reported, not ignored.
  CHECK_THROWS_AS(UdpReceiver(rx.port(), "127.0.0.1"), UdpError);
  CHECK_THROWS_WITH(UdpSender("no-such-host.invalid", 9), Catch::Contains("no-such-host.invalid"));
}
