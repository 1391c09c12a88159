// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Reader for Xsens MVNX files (MVN's XML export), versions 3 and 4
/// (docs/xsens.md, "Recordings (MVNX)"; Xsens' MVN user manual). Built on pugixml. Setup-time code:
/// it allocates and throws ergohand::Error naming the element or attribute that is missing or
/// malformed.
#pragma once

#include <ergohand/types.hpp>
#include "mapping.hpp"
#include "pose.hpp"
#include "segments.hpp"

#include <pugixml.hpp>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace ergohand::xsens {

/// A `<point>` of a segment: its label and position in the segment frame, from the segment
/// origin, with the body in MVN's identity (T-) pose [m] (`pos_b` in v4, `pos_s` in v3).
struct MvnxPoint {
  std::string label;
  Vector3d position{Vector3d::Zero()};
};

struct MvnxSegment {
  std::string label;
  std::vector<MvnxPoint> points;
  /// The point called `label`, if the segment has it.
  [[nodiscard]] const MvnxPoint* point(std::string_view name) const noexcept {
    for (const MvnxPoint& p : points)
      if (p.label == name) return &p;
    return nullptr;
  }
};

/// A `<joint>`: parent and child connectors, "Segment/point".
struct MvnxJoint {
  std::string label;
  std::string connector1;  ///< on the parent (proximal) segment
  std::string connector2;  ///< on the child (distal) segment
};

/// One `<frame>`.
struct MvnxFrame {
  std::string type;  ///< "normal", "identity", "tpose", "tpose-isb" (v4), "npose" (v3), …
  double time_s{0};  ///< `time` [ms in the file] since the first normal frame
  long index{-1};    ///< `index`, the original frame number; −1 when absent
  MvnPose pose{};    ///< `orientation` and `position`
  /// MVN's joint angles (x, y, z) [deg] per joint (JointId order), when the frame has them:
  /// `jointAngle` (Euler ZXY) and `jointAngleXZY`.
  std::optional<std::array<Vector3d, kJointCount>> joint_angle;
  std::optional<std::array<Vector3d, kJointCount>> joint_angle_xzy;
};

/// A parsed MVNX document.
struct MvnxFile {
  int version{0};             ///< `mvnx version`: 3 or 4 (3.x, 4.x); others are refused
  double frame_rate_hz{0};    ///< `subject frameRate`
  std::string configuration;  ///< `subject configuration`, e.g. "FullBody", "UpperBody"
  std::array<MvnxSegment, kSegmentCount> segments{};  ///< index = segment_index(id)
  std::vector<MvnxJoint> joints;
  std::vector<MvnxFrame> frames;  ///< every frame, in file order

  /// Anatomical-frame constants to use with this file's orientations (docs/xsens.md, "Frames").
  [[nodiscard]] FrameConvention convention() const noexcept {
    return version <= 3 ? FrameConvention::V3 : FrameConvention::V4;
  }
  [[nodiscard]] const MvnxSegment& segment(SegmentId s) const noexcept {
    return segments[segment_index(s)];
  }
  /// Indices into `frames` of the frames of one type, in file order.
  [[nodiscard]] std::vector<std::size_t> frames_of_type(std::string_view type) const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < frames.size(); ++i)
      if (frames[i].type == type) out.push_back(i);
    return out;
  }
  /// The first frame of a type, or nullptr.
  [[nodiscard]] const MvnxFrame* first_frame(std::string_view type) const noexcept {
    for (const MvnxFrame& f : frames)
      if (f.type == type) return &f;
    return nullptr;
  }
};

namespace detail {

[[noreturn]] inline void mvnx_fail(const std::string& field, const std::string& reason) {
  throw Error(field, reason);
}

/// Parses exactly `n` whitespace-separated numbers from `text`.
inline std::vector<double> mvnx_numbers(const char* text, std::size_t n, const std::string& field) {
  std::vector<double> v;
  v.reserve(n);
  const char* p = text;
  while (true) {
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
    if (*p == '\0') break;
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(p, &end);
    if (end == p || errno == ERANGE || !std::isfinite(x)) {
      std::string token(
          p, static_cast<std::size_t>(std::min<std::ptrdiff_t>(std::strcspn(p, " \t\r\n"), 32)));
      mvnx_fail(field, "number " + std::to_string(v.size() + 1) + " ('" + token +
                           "') is not a finite number");
    }
    v.push_back(x);
    if (v.size() > n) break;
    p = end;
  }
  if (v.size() != n) {
    std::ostringstream os;
    os << "expected " << n << " numbers, found "
       << (v.size() > n ? "more" : std::to_string(v.size()));
    mvnx_fail(field, os.str());
  }
  return v;
}

inline pugi::xml_node mvnx_child(const pugi::xml_node& parent, const char* name,
                                 const std::string& where) {
  pugi::xml_node c = parent.child(name);
  if (!c) mvnx_fail(where, std::string("missing element <") + name + ">");
  return c;
}

inline const char* mvnx_attribute(const pugi::xml_node& node, const char* name,
                                  const std::string& where) {
  pugi::xml_attribute a = node.attribute(name);
  if (!a) mvnx_fail(where, std::string("missing attribute '") + name + "'");
  return a.value();
}

inline double mvnx_number_attribute(const pugi::xml_node& node, const char* name,
                                    const std::string& where) {
  const char* text = mvnx_attribute(node, name, where);
  return mvnx_numbers(text, 1, where + "@" + name)[0];
}

inline std::array<Vector3d, kJointCount> mvnx_joint_angles(const pugi::xml_node& node,
                                                           const std::string& field) {
  const std::vector<double> v = mvnx_numbers(node.child_value(), 3 * kJointCount, field);
  std::array<Vector3d, kJointCount> out{};
  for (std::size_t j = 0; j < out.size(); ++j) out[j] = {v[3 * j], v[3 * j + 1], v[3 * j + 2]};
  return out;
}

}  // namespace detail

/// Parses an MVNX document held in memory (the entry point of the fuzzing harness).
/// @throws Error whose field names the element ("mvnx.subject.frames.frame[4].position") and
///         whose reason says what is missing or wrong; field "mvnx" when the text is not XML
[[nodiscard]] inline MvnxFile parse_mvnx(std::string_view text) {
  using detail::mvnx_fail;
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed =
      doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_auto);
  if (!parsed) {
    std::ostringstream os;
    os << "not an XML document: " << parsed.description() << " at byte " << parsed.offset;
    mvnx_fail("mvnx", os.str());
  }
  const pugi::xml_node root = doc.child("mvnx");
  if (!root) mvnx_fail("mvnx", "missing root element <mvnx> (is this an MVNX file?)");

  MvnxFile file;
  const double version = detail::mvnx_number_attribute(root, "version", "mvnx");
  // 3.x and 4.x are read; a newer version may change the format, so it is refused.
  if (!(version >= 3 && version < 5))
    mvnx_fail("mvnx@version", "version " + std::string(root.attribute("version").value()) +
                                  " is not supported (3 or 4)");
  file.version = version >= 4 ? 4 : 3;

  const pugi::xml_node subject = detail::mvnx_child(root, "subject", "mvnx");
  file.frame_rate_hz = detail::mvnx_number_attribute(subject, "frameRate", "mvnx.subject");
  if (!(file.frame_rate_hz > 0)) mvnx_fail("mvnx.subject@frameRate", "must be positive");
  file.configuration = subject.attribute("configuration").value();

  // Segments, by their MVN label (IDs follow from the label; the file's order is not trusted).
  const pugi::xml_node segments = detail::mvnx_child(subject, "segments", "mvnx.subject");
  std::array<bool, kSegmentCount> seen{};
  const char* point_element = file.version >= 4 ? "pos_b" : "pos_s";
  for (const pugi::xml_node seg : segments.children("segment")) {
    const std::string label = detail::mvnx_attribute(seg, "label", "mvnx.subject.segments.segment");
    const std::optional<SegmentId> id = segment_from_name(label);
    if (!id) continue;  // props or unknown segments are not needed
    const std::string where = "mvnx.subject.segments.segment[" + label + "]";
    MvnxSegment& out = file.segments[segment_index(*id)];
    out.label = label;
    seen[segment_index(*id)] = true;
    for (const pugi::xml_node pt : seg.child("points").children("point")) {
      MvnxPoint p;
      p.label = detail::mvnx_attribute(pt, "label", where + ".points.point");
      const std::string pw = where + ".points.point[" + p.label + "]";
      const pugi::xml_node pos = detail::mvnx_child(pt, point_element, pw);
      const std::vector<double> v =
          detail::mvnx_numbers(pos.child_value(), 3, pw + "." + point_element);
      p.position = {v[0], v[1], v[2]};
      out.points.push_back(std::move(p));
    }
  }
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (!seen[i])
      mvnx_fail("mvnx.subject.segments", "missing segment '" + std::string(kSegmentNames[i]) + "'");

  if (const pugi::xml_node joints = subject.child("joints")) {
    for (const pugi::xml_node j : joints.children("joint")) {
      MvnxJoint out;
      out.label = detail::mvnx_attribute(j, "label", "mvnx.subject.joints.joint");
      const std::string where = "mvnx.subject.joints.joint[" + out.label + "]";
      out.connector1 = detail::mvnx_child(j, "connector1", where).child_value();
      out.connector2 = detail::mvnx_child(j, "connector2", where).child_value();
      file.joints.push_back(std::move(out));
    }
  }

  const pugi::xml_node frames = detail::mvnx_child(subject, "frames", "mvnx.subject");
  const double segment_count =
      detail::mvnx_number_attribute(frames, "segmentCount", "mvnx.subject.frames");
  if (segment_count != kSegmentCount)
    mvnx_fail("mvnx.subject.frames@segmentCount",
              "only " + std::to_string(kSegmentCount) + "-segment bodies are supported");
  std::size_t k = 0;
  for (const pugi::xml_node fr : frames.children("frame")) {
    const std::string where = "mvnx.subject.frames.frame[" + std::to_string(k++) + "]";
    MvnxFrame f;
    f.type = detail::mvnx_attribute(fr, "type", where);
    f.time_s = detail::mvnx_number_attribute(fr, "time", where) / 1000.0;
    if (fr.attribute("index")) {
      const double index = detail::mvnx_number_attribute(fr, "index", where);
      if (!(index == std::floor(index) && std::abs(index) < 1e15))
        mvnx_fail(where + "@index", "must be an integer");
      f.index = static_cast<long>(index);
    }
    const std::vector<double> q =
        detail::mvnx_numbers(detail::mvnx_child(fr, "orientation", where).child_value(),
                             4 * kSegmentCount, where + ".orientation");
    const std::vector<double> p =
        detail::mvnx_numbers(detail::mvnx_child(fr, "position", where).child_value(),
                             3 * kSegmentCount, where + ".position");
    for (std::size_t s = 0; s < static_cast<std::size_t>(kSegmentCount); ++s) {
      Eigen::Quaterniond qs(q[4 * s], q[4 * s + 1], q[4 * s + 2], q[4 * s + 3]);
      const double n = qs.norm();
      if (!(n > 0.5 && n < 1.5))
        mvnx_fail(where + ".orientation", "segment " + std::string(kSegmentNames[s]) +
                                              ": quaternion norm " + std::to_string(n) +
                                              " is not near 1");
      f.pose.orientation[s] = qs.normalized();
      f.pose.position[s] = {p[3 * s], p[3 * s + 1], p[3 * s + 2]};
    }
    if (const pugi::xml_node ja = fr.child("jointAngle"))
      f.joint_angle = detail::mvnx_joint_angles(ja, where + ".jointAngle");
    if (const pugi::xml_node ja = fr.child("jointAngleXZY"))
      f.joint_angle_xzy = detail::mvnx_joint_angles(ja, where + ".jointAngleXZY");
    file.frames.push_back(std::move(f));
  }
  if (file.frames_of_type("normal").empty())
    mvnx_fail("mvnx.subject.frames", "no <frame type=\"normal\">");
  return file;
}

/// Reads and parses an MVNX file.
/// @throws Error with field "file" when it cannot be read, else as parse_mvnx()
[[nodiscard]] inline MvnxFile read_mvnx(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("file", "cannot open '" + path + "'");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw Error("file", "cannot read '" + path + "'");
  return parse_mvnx(buffer.str());
}

/// Segment origins in MVN's identity pose, accumulated from the `<points>` along the
/// `<joints>` (child origin = parent origin + the parent's connector point), with the pelvis at
/// the global origin. Works for v3 and v4 alike. Leg segments not reached stay at zero.
/// @throws Error naming the joint whose connector does not resolve, or the trunk/arm segment
///         that no joint reaches
[[nodiscard]] inline std::array<Vector3d, kSegmentCount> identity_origins(const MvnxFile& file) {
  std::array<Vector3d, kSegmentCount> origin;
  origin.fill(Vector3d::Zero());
  std::array<bool, kSegmentCount> known{};
  known[segment_index(SegmentId::Pelvis)] = true;
  const auto split = [](const std::string& c, const std::string& where) {
    const std::size_t slash = c.find('/');
    if (slash == std::string::npos)
      throw Error(where, "connector '" + c + "' is not 'Segment/point'");
    return std::pair<std::string, std::string>(c.substr(0, slash), c.substr(slash + 1));
  };
  // <joints> lists parents before children; a second pass would only be needed otherwise.
  for (const MvnxJoint& j : file.joints) {
    const std::string where = "mvnx.subject.joints.joint[" + j.label + "]";
    const auto [parent_name, point] = split(j.connector1, where + ".connector1");
    const auto [child_name, unused] = split(j.connector2, where + ".connector2");
    (void)unused;
    const std::optional<SegmentId> parent = segment_from_name(parent_name);
    const std::optional<SegmentId> child = segment_from_name(child_name);
    if (!parent || !child) continue;  // props, fingers
    if (!known[segment_index(*parent)]) continue;
    const MvnxPoint* p = file.segment(*parent).point(point);
    if (!p)
      throw Error(where + ".connector1",
                  "segment " + parent_name + " has no point '" + point + "'");
    origin[segment_index(*child)] = origin[segment_index(*parent)] + p->position;
    known[segment_index(*child)] = true;
  }
  // The trunk and both arms are needed for the segment vectors; legs are optional.
  for (int id = 1; id <= static_cast<int>(SegmentId::LeftHand); ++id)
    if (!known[static_cast<std::size_t>(id - 1)])
      throw Error("mvnx.subject.joints",
                  "no joint connects segment '" +
                      std::string(kSegmentNames[static_cast<std::size_t>(id - 1)]) +
                      "' to the pelvis");
  return origin;
}

/// Length of the hand, wrist to the pTopOfHand point [m].
/// @throws Error when the hand segment lacks the point
[[nodiscard]] inline double hand_length(const MvnxFile& file, Side side) {
  const ArmPointNames names = arm_point_names(side);
  const MvnxPoint* p = file.segment(arm_segments(side).hand).point(names.top_of_hand);
  if (!p)
    throw Error("mvnx.subject.segments.segment[" +
                    std::string(segment_name(arm_segments(side).hand)) + "].points",
                "missing point '" + std::string(names.top_of_hand) + "'");
  return p->position.norm();
}

/// Per-frame carrying-angle estimates (MVN's elbow valgus x [rad]) of every normal frame.
[[nodiscard]] inline std::vector<double> elbow_valgus_series(const MvnxFile& file, Side side) {
  std::vector<double> out;
  for (const MvnxFrame& f : file.frames) {
    if (f.type != "normal") continue;
    double valgus = 0;
    (void)euler_mapping(f.pose, side, file.convention(), &valgus);
    out.push_back(valgus);
  }
  return out;
}

/// The person's calibration from a recording: segment vectors from the `<points>`, the hand
/// length from pTopOfHand, and the carrying angle γ as the median elbow valgus over the normal
/// frames (docs/model.md §3).
/// @param with_carrying_angle false gives γ = 0, the paper's model (to show what γ is for)
/// @throws Error naming what is missing
[[nodiscard]] inline MvnCalibration calibrate(const MvnxFile& file, Side side,
                                              bool with_carrying_angle = true) {
  MvnCalibration c;
  c.side = side;
  c.convention = file.convention();
  const double gamma = with_carrying_angle ? median(elbow_valgus_series(file, side)) : 0.0;
  c.anthropometry = segment_vectors(identity_origins(file), hand_length(file, side), side, gamma);
  return c;
}

}  // namespace ergohand::xsens
