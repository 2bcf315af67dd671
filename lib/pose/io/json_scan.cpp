#include "pose/io/json_scan.h"

#include <cerrno>
#include <cstdlib>
#include <limits>
#include <vector>

namespace pose {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool is_structural(char c) {
  return c == '{' || c == '}' || c == '[' || c == ']' || c == ',' || c == ':' || c == '"';
}
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Line and column (1-based) of text[pos], for messages.
std::string position_of(std::string_view text, size_t pos) {
  size_t line = 1, column = 1;
  for (size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

JsonScanResult failure(std::string_view text, size_t pos, const std::string &what) {
  JsonScanResult r;
  r.error = position_of(text, pos) + ": " + what;
  return r;
}

// A token as shown in a message: at most 40 characters of it.
std::string shown(std::string_view token) {
  if (token.size() <= 40) return "\"" + std::string(token) + "\"";
  return "\"" + std::string(token.substr(0, 40)) + "...\" (" + std::to_string(token.size()) +
         " characters)";
}

// RFC 8259 section 6: number = [ "-" ] int [ frac ] [ exp ], int = "0" or a
// non-zero digit followed by digits, frac = "." 1*DIGIT, exp = ("e" / "E")
// [ "-" / "+" ] 1*DIGIT. *is_integer: no frac and no exp.
bool is_json_number(std::string_view t, bool *is_integer) {
  size_t i = 0;
  const size_t n = t.size();
  if (i < n && t[i] == '-') ++i;
  if (i >= n || !is_digit(t[i])) return false;
  if (t[i] == '0')
    ++i;
  else
    while (i < n && is_digit(t[i])) ++i;
  *is_integer = true;
  if (i < n && t[i] == '.') {
    *is_integer = false;
    ++i;
    if (i >= n || !is_digit(t[i])) return false;
    while (i < n && is_digit(t[i])) ++i;
  }
  if (i < n && (t[i] == 'e' || t[i] == 'E')) {
    *is_integer = false;
    ++i;
    if (i < n && (t[i] == '+' || t[i] == '-')) ++i;
    if (i >= n || !is_digit(t[i])) return false;
    while (i < n && is_digit(t[i])) ++i;
  }
  return i == n;
}

// An integer token (already in the number grammar) that a 64-bit signed
// integer holds: json-glib saturates any other one without a word.
bool fits_int64(std::string_view t) {
  const std::string s(t);
  errno = 0;
  char *end = nullptr;
  (void)std::strtoll(s.c_str(), &end, 10);
  return errno != ERANGE && end && *end == '\0';
}

// Checks the bare token text[begin, end): a JSON number, true, false or null.
std::string check_token(std::string_view token) {
  if (token == "true" || token == "false" || token == "null") return {};
  bool is_integer = false;
  if (!is_json_number(token, &is_integer)) {
    const char c = token[0];
    if (c == '-' || is_digit(c) || c == '+' || c == '.')
      return shown(token) +
             " is not a JSON number (RFC 8259: an optional '-', then 0 or digits without a leading "
             "zero, an optional fraction and exponent; no hex, no '+', no leading '.')";
    return shown(token) +
           " is not a JSON value (a string needs double quotes; literals are "
           "true, false and null)";
  }
  if (is_integer && !fits_int64(token))
    return "integer " + shown(token) + " is out of range: integers must lie in [" +
           std::to_string(std::numeric_limits<long long>::min()) + ", " +
           std::to_string(std::numeric_limits<long long>::max()) + "]";
  return {};
}

bool is_hex(char c) { return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }

}  // namespace

JsonScanResult scan_json_structure(std::string_view text, int max_depth) {
  // A UTF-8 byte order mark: RFC 8259 says writers must not add one; it is
  // named as what it is rather than as unexpected content.
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF")
    return failure(text, 0,
                   "the text starts with a UTF-8 byte order mark (EF BB BF), which JSON does not "
                   "allow: save the file as UTF-8 without BOM");
  // The open brackets; never longer than max_depth, so the scan's memory is
  // bounded whatever the input.
  std::vector<char> open;
  open.reserve(max_depth > 0 ? static_cast<size_t>(max_depth) : 0);
  bool seen_value = false;  // the top-level value has begun
  bool done = false;        // ... and ended: only whitespace may follow
  size_t i = 0;
  const size_t n = text.size();
  while (i < n) {
    const char c = text[i];
    if (c == '\0') return failure(text, i, "NUL byte: binary data, not JSON text");
    if (is_space(c)) {
      ++i;
      continue;
    }
    if (done)
      return failure(text, i, "unexpected content after the JSON value (one value per text)");
    seen_value = true;
    if (c == '"') {
      // A string: skip to its closing quote. RFC 8259 section 7: control
      // characters must be escaped, and only the listed escapes exist.
      size_t j = i + 1;
      while (j < n && text[j] != '"') {
        const auto u = static_cast<unsigned char>(text[j]);
        if (u == 0) return failure(text, j, "NUL byte: binary data, not JSON text");
        if (u < 0x20)
          return failure(text, j,
                         "control character " + std::to_string(u) +
                             " inside a string (JSON needs it escaped, e.g. \\n or \\u001f)");
        if (text[j] == '\\') {
          if (j + 1 >= n) break;  // unterminated: the parser reports it
          const char e = text[j + 1];
          if (e == 'u') {
            for (size_t k = j + 2; k < j + 6; ++k)
              if (k >= n || !is_hex(text[k]))
                return failure(text, j, "\\u must be followed by four hex digits");
            j += 6;
            continue;
          }
          if (e != '"' && e != '\\' && e != '/' && e != 'b' && e != 'f' && e != 'n' && e != 'r' &&
              e != 't')
            return failure(
                text, j,
                std::string("'\\") + e +
                    "' is not a JSON escape (\\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX)");
          j += 2;
          continue;
        }
        ++j;
      }
      if (j >= n) return JsonScanResult{true, {}};  // unterminated: the parser reports it
      i = j + 1;
      if (open.empty()) done = true;
      continue;
    }
    if (c == '{' || c == '[') {
      if (static_cast<int>(open.size()) >= max_depth)
        return failure(text, i, "nesting deeper than " + std::to_string(max_depth) + " levels");
      open.push_back(c);
      ++i;
      continue;
    }
    if (c == '}' || c == ']') {
      const char want = c == '}' ? '{' : '[';
      if (open.empty()) return failure(text, i, std::string("'") + c + "' closes nothing");
      if (open.back() != want)
        return failure(text, i, std::string("'") + c + "' closes a '" + open.back() + "'");
      open.pop_back();
      ++i;
      if (open.empty()) done = true;
      continue;
    }
    if (c == ',' || c == ':') {
      if (open.empty())
        return failure(text, i, std::string("'") + c + "' outside any object or array");
      ++i;
      continue;
    }
    // A bare token: a number, true, false or null. Checked here because
    // json-glib reads more than JSON ("0x10" as 16, "00" as 0, comments).
    const size_t start = i;
    while (i < n && !is_space(text[i]) && !is_structural(text[i]) && text[i] != '\0') ++i;
    const std::string bad = check_token(text.substr(start, i - start));
    if (!bad.empty()) return failure(text, start, bad);
    if (open.empty()) done = true;
  }
  if (!seen_value) return failure(text, n, "no JSON value (the text is empty)");
  // An unclosed bracket is left to the parser, which says what it expected.
  return JsonScanResult{true, {}};
}

}  // namespace pose
