// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// A JSON Lines file written with stdio (buffered), and the pieces the logs of `move` and
/// `handover` build their lines from: numbers (a non-finite one is null), arrays, poses
/// ({"position": [3], "quaternion_wxyz": [4]}) and escaped strings. One writer thread; no
/// allocation once open.
#pragma once

#include <ergohand/types.hpp>

#include <Eigen/Geometry>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace ergohand::panda {

/// A pose as 7 numbers: position [m] then the quaternion (w, x, y, z), w ≥ 0.
using PoseArray = std::array<double, 7>;

/// The pose as PoseArray. Real-time: yes.
[[nodiscard]] inline PoseArray pose_array(const Isometry3d& T) noexcept {
  Eigen::Quaterniond q(T.linear());
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d p = T.translation();
  return {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
}

/// The file. Every writer does nothing while no file is open.
class JsonLinesFile {
 public:
  JsonLinesFile() = default;
  ~JsonLinesFile() { close(); }
  JsonLinesFile(const JsonLinesFile&) = delete;
  JsonLinesFile& operator=(const JsonLinesFile&) = delete;

  /// Creates (truncates) the file. @return "" or why it cannot be created
  std::string open(const std::string& path) {
    close();
    file_ = std::fopen(path.c_str(), "w");
    return file_ ? "" : std::strerror(errno);
  }
  [[nodiscard]] bool is_open() const noexcept { return file_ != nullptr; }
  /// Flushes and closes. @return false on a write error
  bool close() noexcept {
    if (!file_) return true;
    const bool ok = std::fflush(file_) == 0 && !std::ferror(file_);
    std::fclose(file_);
    file_ = nullptr;
    return ok;
  }

  /// Verbatim JSON text (keys, punctuation, a line's end).
  void text(const char* s) noexcept {
    if (file_) std::fputs(s, file_);
  }
  /// One already formatted line and its newline.
  void line(const std::string& s) noexcept {
    if (file_) std::fprintf(file_, "%s\n", s.c_str());
  }
  /// %.10g; null when not finite.
  void number(double x) noexcept {
    if (!file_) return;
    if (std::isfinite(x))
      std::fprintf(file_, "%.10g", x);
    else
      std::fputs("null", file_);
  }
  /// [v0·scale, …] of a std::array or an Eigen vector.
  template <class Values>
  void array(const Values& v, double scale = 1.0) noexcept {
    const char* separator = "[";
    for (const double x : v) {
      text(separator);
      number(x * scale);
      separator = ",";
    }
    text(*separator == '[' ? "[]" : "]");
  }
  void pose(const PoseArray& p) noexcept {
    text("{\"position\":");
    array(std::array<double, 3>{p[0], p[1], p[2]});
    text(",\"quaternion_wxyz\":");
    array(std::array<double, 4>{p[3], p[4], p[5], p[6]});
    text("}");
  }
  /// A JSON string: quotes and backslashes escaped, control characters as \u00XX.
  void string(const char* s) noexcept {
    if (!file_) return;
    std::fputc('"', file_);
    for (; *s; ++s) {
      const unsigned char c = static_cast<unsigned char>(*s);
      if (c == '"' || c == '\\')
        std::fprintf(file_, "\\%c", c);
      else if (c < 0x20)
        std::fprintf(file_, "\\u%04x", c);
      else
        std::fputc(c, file_);
    }
    std::fputc('"', file_);
  }

 private:
  std::FILE* file_{nullptr};
};

}  // namespace ergohand::panda
