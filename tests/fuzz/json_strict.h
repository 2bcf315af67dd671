// An RFC 8259 validator for the fuzz targets' oracle: what a gst-pose JSON
// reader accepts must be JSON (issue 26: json-glib read "0x10" as 16, "00"
// as 0, and saturated integers beyond 64 bits). Recursive: only called on
// text a reader accepted, which the pre-scan bounds to 64 levels.
#pragma once

#include <cerrno>
#include <cstdlib>
#include <string>
#include <string_view>

namespace pose_fuzz {

class StrictJson {
 public:
  explicit StrictJson(std::string_view t) : t_(t) {}
  // One JSON value with only whitespace around it; integers within 64 bits.
  bool valid() {
    ws();
    if (!value()) return false;
    ws();
    return i_ == t_.size();
  }

 private:
  bool value() {
    if (i_ >= t_.size()) return false;
    const char c = t_[i_];
    if (c == '{') return object();
    if (c == '[') return array();
    if (c == '"') return string();
    if (c == '-' || (c >= '0' && c <= '9')) return number();
    return literal("true") || literal("false") || literal("null");
  }
  bool object() {
    ++i_;
    ws();
    if (peek('}')) return ++i_, true;
    for (;;) {
      ws();
      if (!string()) return false;
      ws();
      if (!peek(':')) return false;
      ++i_;
      ws();
      if (!value()) return false;
      ws();
      if (peek('}')) return ++i_, true;
      if (!peek(',')) return false;
      ++i_;
    }
  }
  bool array() {
    ++i_;
    ws();
    if (peek(']')) return ++i_, true;
    for (;;) {
      ws();
      if (!value()) return false;
      ws();
      if (peek(']')) return ++i_, true;
      if (!peek(',')) return false;
      ++i_;
    }
  }
  bool string() {
    if (!peek('"')) return false;
    for (++i_; i_ < t_.size(); ++i_) {
      const auto u = static_cast<unsigned char>(t_[i_]);
      if (u == '"') return ++i_, true;
      if (u < 0x20) return false;
      if (u == '\\') {
        if (++i_ >= t_.size()) return false;
        const char e = t_[i_];
        if (e == 'u') {
          for (int k = 0; k < 4; ++k)
            if (++i_ >= t_.size() || !std::isxdigit(static_cast<unsigned char>(t_[i_])))
              return false;
        } else if (std::string_view("\"\\/bfnrt").find(e) == std::string_view::npos) {
          return false;
        }
      }
    }
    return false;
  }
  bool number() {
    const size_t start = i_;
    bool integer = true;
    if (peek('-')) ++i_;
    if (peek('0')) {
      ++i_;
    } else if (digit()) {
      while (digit()) ++i_;
    } else {
      return false;
    }
    if (peek('.')) {
      integer = false;
      ++i_;
      if (!digit()) return false;
      while (digit()) ++i_;
    }
    if (peek('e') || peek('E')) {
      integer = false;
      ++i_;
      if (peek('+') || peek('-')) ++i_;
      if (!digit()) return false;
      while (digit()) ++i_;
    }
    if (!integer) return true;
    const std::string lit(t_.substr(start, i_ - start));
    errno = 0;
    (void)std::strtoll(lit.c_str(), nullptr, 10);
    return errno != ERANGE;
  }
  bool literal(std::string_view word) {
    if (t_.substr(i_, word.size()) != word) return false;
    i_ += word.size();
    return true;
  }
  bool digit() const { return i_ < t_.size() && t_[i_] >= '0' && t_[i_] <= '9'; }
  bool peek(char c) const { return i_ < t_.size() && t_[i_] == c; }
  void ws() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\t' || t_[i_] == '\n' || t_[i_] == '\r'))
      ++i_;
  }
  std::string_view t_;
  size_t i_ = 0;
};

inline bool is_strict_json(std::string_view text) { return StrictJson(text).valid(); }

}  // namespace pose_fuzz
