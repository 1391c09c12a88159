// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Parsing one JSON request of the `ergohand` command-line tool (docs/cli.md, "Errors and exit
/// codes"): size, nesting depth and duplicate keys are checked while parsing, and every error
/// names the request path where parsing stopped.
#pragma once

#include "../failure.hpp"
#include "value.hpp"

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ergohand::cli {

/// Largest request [bytes]: the whole input of a single request, one line in --batch mode.
inline constexpr std::size_t kMaxRequestBytes = std::size_t{16} << 20;

namespace detail {

/// SAX handler that builds the DOM and knows the path of the value being parsed, so that a
/// number too large for a double (`1e999`, which nlohmann refuses while parsing) or a duplicate
/// key is reported against its field rather than against the whole input. It also bounds the
/// nesting depth: nlohmann copies values recursively, so a deeply nested input would overflow
/// the stack.
class PathTrackingSax {
 public:
  /// Far deeper than any request needs.
  static constexpr std::size_t kMaxDepth = 64;

  explicit PathTrackingSax(json& root) : root_(root) {}

  bool null() { return add(json(nullptr)); }
  bool boolean(bool v) { return add(json(v)); }
  bool number_integer(json::number_integer_t v) { return add(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return add(json(v)); }
  bool number_float(json::number_float_t v, const json::string_t& /*text*/) { return add(json(v)); }
  bool string(json::string_t& v) { return add(json(std::move(v))); }
  bool binary(json::binary_t& v) { return add(json(std::move(v))); }
  bool start_object(std::size_t /*size*/) { return open(json::object()); }
  bool key(json::string_t& k) {
    Frame& f = frames_.back();
    f.key = k;
    if (f.node->contains(k)) {
      error_path_ = path();
      error_ = "duplicate key " + quote(k);
      stopped_by_handler_ = true;
      return false;
    }
    return true;
  }
  bool end_object() { return close(); }
  bool start_array(std::size_t /*size*/) { return open(json::array()); }
  bool end_array() { return close(); }
  bool parse_error(std::size_t /*position*/, const std::string& /*last_token*/,
                   const json::exception& ex) {
    error_path_ = path();
    // The message quotes the last token read, which may be a whole 50 MB string.
    error_ = excerpt(without_exception_tag(ex.what()), 2 * kMaxQuoted);
    number_overflow_ = ex.id == 406;
    return false;
  }

  /// Request path of the value where parsing stopped; empty at the top level.
  [[nodiscard]] const std::string& error_path() const noexcept { return error_path_; }
  [[nodiscard]] const std::string& error() const noexcept { return error_; }
  [[nodiscard]] bool number_overflow() const noexcept { return number_overflow_; }
  /// True when the handler stopped parsing: kMaxDepth reached, or a duplicate key.
  [[nodiscard]] bool stopped_by_handler() const noexcept { return stopped_by_handler_; }

 private:
  struct Frame {
    json* node;
    std::string key;  ///< last key read, for objects
  };

  /// Inserts a value into the innermost container and returns where it now lives. Only the
  /// innermost container grows, so the pointers held by outer frames stay valid.
  json* insert(json&& v) {
    if (frames_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    Frame& f = frames_.back();
    if (f.node->is_array()) {
      f.node->push_back(std::move(v));
      return &f.node->back();
    }
    json& slot = (*f.node)[f.key];
    slot = std::move(v);
    return &slot;
  }
  bool add(json&& v) {
    insert(std::move(v));
    return true;
  }
  bool open(json&& container) {
    if (frames_.size() == kMaxDepth) {
      error_path_ = path();
      error_ = "nested deeper than " + std::to_string(kMaxDepth) + " levels";
      stopped_by_handler_ = true;
      return false;
    }
    frames_.push_back({insert(std::move(container)), {}});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }
  /// Outer frames point at their open child, the innermost one at the value being read.
  [[nodiscard]] std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      if (f.node->is_array()) {
        const std::size_t i = f.node->size() - (&f == &frames_.back() ? 0 : 1);
        p += "[" + std::to_string(i) + "]";
      } else {
        if (!p.empty()) p += ".";
        p += f.key;
      }
    }
    // Keys are the user's: keep messages one readable line.
    return excerpt(p, 2 * kMaxQuoted);
  }

  json& root_;
  std::vector<Frame> frames_;
  std::string error_path_, error_;
  bool number_overflow_{false}, stopped_by_handler_{false};
};

}  // namespace detail

/// Parses one request.
/// @param text one JSON value (the whole input, or one `--batch` line), at most
///        kMaxRequestBytes
/// @return the request; it must be a JSON object
/// @throws Failure("input", …) for oversized or malformed JSON; naming the field of a number
///         that does not fit a double, of a duplicate key or of nesting beyond 64 levels
[[nodiscard]] inline json parse_request(std::string_view text) {
  if (text.size() > kMaxRequestBytes)
    throw Failure("input", "request of " + std::to_string(text.size()) +
                               " bytes exceeds the maximum of 16 MiB (16777216 bytes)");
  json request;
  detail::PathTrackingSax sax(request);
  if (!json::sax_parse(text, &sax)) {
    const std::string field = sax.error_path().empty() ? "input" : sax.error_path();
    if (sax.number_overflow()) throw Failure(field, sax.error() + " (not a finite double)");
    if (sax.stopped_by_handler()) throw Failure(field, sax.error());
    std::string reason = "invalid JSON: " + sax.error();
    if (!sax.error_path().empty()) reason += " (near " + sax.error_path() + ")";
    throw Failure("input", reason);
  }
  if (!request.is_object())
    throw Failure("input", std::string("expected a JSON object, got ") + request.type_name());
  return request;
}

}  // namespace ergohand::cli
