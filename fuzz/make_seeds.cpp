// SPDX-License-Identifier: BSD-3-Clause
// Writes the seed corpora of the fuzz harnesses: datagrams of every decoded type built with the
// encoder from values of docs/xsens.md (one per file, for fuzz_datagram), framed
// datagram streams (for fuzz_reassembler), and MVNX documents (for fuzz_mvnx): a small
// synthetic one, plus the sample recordings cut to a few frames when their folder is given.
//
// Usage: make_fuzz_seeds OUT_DIR [MVNX_DATA_DIR]
#include "../examples/xsens/protocol_writer.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

namespace {

using namespace ergohand::xsens;
namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

void write(const fs::path& file, const Bytes& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + file.string());
}
void write(const fs::path& file, const std::string& text) {
  write(file, Bytes(text.begin(), text.end()));
}

/// Messages of every encodable type; positions and orientations near the captured ones.
std::vector<Message> messages() {
  std::vector<Message> out;
  Message base;
  base.header.sample_counter = 6681;
  base.header.time_ms = 27837;
  Message pose = base;
  pose.header.type = MessageType::PoseQuaternion;
  for (int id = 1; id <= kSegmentCount; ++id) {
    const double a = 0.05 * id;
    pose.poses.push_back({id, Eigen::Vector3d(0.069, 0.411 - 0.01 * id, 1.048 + 0.02 * id),
                          Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()))});
  }
  out.push_back(pose);
  Message joints = base;
  joints.header.type = MessageType::JointAngles;
  for (int j = 0; j < 28; ++j)
    joints.joint_angles.push_back({256 * (j % 23 + 1) + 1, 256 * (j % 22 + 2) + 1,
                                   Eigen::Vector3d(26.179, 79.773, 32.081 - j)});
  out.push_back(joints);
  Message lin = base;
  lin.header.type = MessageType::LinearKinematics;
  for (int id = 1; id <= kSegmentCount; ++id)
    lin.linear.push_back(
        {id, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0, -9.81)});
  out.push_back(lin);
  Message ang = base;
  ang.header.type = MessageType::AngularKinematics;
  for (int id = 1; id <= kSegmentCount; ++id)
    ang.angular.push_back(
        {id, Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0.5, 0), Eigen::Vector3d(1, 0, 0)});
  out.push_back(ang);
  Message scale = base;
  scale.header.type = MessageType::Scale;
  scale.header.sample_counter = 0;
  scale.header.time_ms = 0;
  for (int id = 1; id <= kSegmentCount; ++id)
    scale.scale_segments.push_back({std::string(segment_name(static_cast<SegmentId>(id))),
                                    Eigen::Vector3d(-0.0124, -0.03 * id, 1.0521 + 0.01 * id)});
  for (int k = 0; k < 40; ++k)
    scale.scale_points.push_back(
        {static_cast<std::uint16_t>(k % 23 + 1), static_cast<std::uint16_t>(k / 23 + 1),
         k % 2 ? "jRightElbow" : "pRightTopOfHand", 0, Eigen::Vector3d(0, -0.2637, 0)});
  out.push_back(scale);
  Message com = base;
  com.header.type = MessageType::CenterOfMass;
  com.center_of_mass = Eigen::Vector3d(0.05, 0.4, 0.95);
  out.push_back(com);
  Message tc = base;
  tc.header.type = MessageType::TimeCode;
  tc.time_code = "04:17:11.850";
  out.push_back(tc);
  return out;
}

void add_record(Bytes& stream, const Bytes& d) {
  stream.push_back(static_cast<std::uint8_t>(d.size() >> 8));
  stream.push_back(static_cast<std::uint8_t>(d.size() & 0xFF));
  stream.insert(stream.end(), d.begin(), d.end());
}

/// A complete, small MVNX v4 document with every element the reader looks at.
std::string synthetic_mvnx() {
  // Each segment has one connector point "p" (where its children attach), plus the hands'
  // pTopOfHand: enough for identity_origins() and the segment vectors.
  std::string segments, orientation, position;
  for (int id = 1; id <= kSegmentCount; ++id) {
    const auto seg = static_cast<SegmentId>(id);
    const std::string name(segment_name(seg));
    std::string p = "0 0 0.1";  // trunk: up
    if (name.rfind("Right", 0) == 0) p = "0 -0.25 0";
    if (name.rfind("Left", 0) == 0) p = "0 0.25 0";
    if (name.find("Leg") != std::string::npos || name.find("Foot") != std::string::npos)
      p = "0 0 -0.4";
    segments += "<segment label=\"" + name + "\" id=\"" + std::to_string(id) +
                "\"><points><point label=\"p\"><pos_b>" + p + "</pos_b></point>";
    if (seg == SegmentId::RightHand || seg == SegmentId::LeftHand)
      segments += "<point label=\"p" + name.substr(0, name.size() - 4) + "TopOfHand\"><pos_b>0 " +
                  (seg == SegmentId::RightHand ? "-" : "") + "0.18 0</pos_b></point>";
    segments += "</points></segment>\n";
    orientation += "1 0 0 0 ";
    position += "0 " + std::to_string(-0.05 * id) + " " + std::to_string(1.0 + 0.02 * id) + " ";
  }
  std::string joints, angles;
  for (int j = 0; j < kJointCount; ++j) {
    const auto js = joint_segments(static_cast<JointId>(j));
    joints += "<joint label=\"" + std::string(joint_label(static_cast<JointId>(j))) +
              "\"><connector1>" + std::string(segment_name(js.parent)) +
              "/p</connector1>"
              "<connector2>" +
              std::string(segment_name(js.child)) + "/p</connector2></joint>\n";
    angles += "0 0 0 ";
  }
  const auto frame = [&](const std::string& type, const std::string& attrs) {
    return "<frame " + attrs + " type=\"" + type + "\"><orientation>" + orientation +
           "</orientation><position>" + position + "</position><jointAngle>" + angles +
           "</jointAngle><jointAngleXZY>" + angles + "</jointAngleXZY></frame>\n";
  };
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<mvnx version=\"4\" xmlns=\"http://www.xsens.com/mvn/mvnx\">\n"
         "<mvn version=\"2019.0.0\" build=\"1\"/>\n"
         "<subject label=\"seed\" frameRate=\"60\" segmentCount=\"23\" "
         "configuration=\"FullBody\">\n"
         "<segments>\n" +
         segments + "</segments>\n<joints>\n" + joints +
         "</joints>\n<frames segmentCount=\"23\" sensorCount=\"0\" jointCount=\"22\">\n" +
         frame("identity", "time=\"0\" tc=\"00:00:00:00\" ms=\"0\"") +
         frame("tpose", "time=\"0\" tc=\"00:00:00:00\" ms=\"0\"") +
         frame("tpose-isb", "time=\"0\" tc=\"00:00:00:00\" ms=\"0\"") +
         frame("normal", "time=\"0\" index=\"0\" tc=\"00:00:00:00\" ms=\"0\"") +
         frame("normal", "time=\"17\" index=\"1\" tc=\"00:00:00:01\" ms=\"17\"") +
         "</frames>\n</subject>\n</mvnx>\n";
}

/// `text` cut after its `keep`-th `</frame>`, with the open elements closed again.
std::string cut_frames(const std::string& text, int keep) {
  std::size_t at = 0;
  for (int k = 0; k < keep; ++k) {
    const std::size_t next = text.find("</frame>", at);
    if (next == std::string::npos) return text;
    at = next + 8;
  }
  return text.substr(0, at) + "\n</frames>\n</subject>\n</mvnx>\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: make_fuzz_seeds OUT_DIR [MVNX_DATA_DIR]\n";
    return 2;
  }
  const fs::path out(argv[1]);
  for (const char* sub : {"datagram", "reassembler", "mvnx"}) fs::create_directories(out / sub);

  int n = 0;
  Bytes stream_all{0}, stream_reversed{0}, stream_other{1};
  for (const Message& m : messages()) {
    for (const std::size_t max_size : {kDefaultMaxDatagramSize, std::size_t(300)}) {
      const auto parts = encode_message(m, max_size);
      for (const Bytes& d : parts) {
        write(out / "datagram" / ("d" + std::to_string(n++) + ".bin"), d);
        add_record(stream_all, d);
        add_record(stream_other, d);
      }
      for (auto it = parts.rbegin(); it != parts.rend(); ++it) add_record(stream_reversed, *it);
    }
  }
  // The SDK's 16-byte time code (an int32 length first).
  Message tc = messages().back();
  Bytes tc16 = encode_message(tc)[0];
  tc16[23] = 16;
  tc16.insert(tc16.begin() + 24, {0, 0, 0, 12});
  write(out / "datagram" / "time_code_16.bin", tc16);
  write(out / "reassembler" / "in_order.bin", stream_all);
  write(out / "reassembler" / "reversed.bin", stream_reversed);
  write(out / "reassembler" / "character_1.bin", stream_other);

  write(out / "mvnx" / "synthetic.mvnx", synthetic_mvnx());
  if (argc > 2) {
    for (const char* name : {"test_mocap.mvnx", "Meri-020.mvnx"}) {
      std::ifstream in(fs::path(argv[2]) / name, std::ios::binary);
      if (!in) continue;
      const std::string text{std::istreambuf_iterator<char>(in), {}};
      write(out / "mvnx" / name, cut_frames(text, 5));  // fixed frames + a normal one or two
    }
  }
  std::cout << "make_fuzz_seeds: " << n + 1 << " datagrams, 3 streams, MVNX seeds in "
            << (out / "mvnx").string() << '\n';
  return 0;
}
