#include "pose/json_scan.h"

#include <vector>

namespace pose {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool is_structural(char c) {
  return c == '{' || c == '}' || c == '[' || c == ']' || c == ',' || c == ':' || c == '"';
}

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

}  // namespace

JsonScanResult scan_json_structure(std::string_view text, int max_depth) {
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
      // A string: skip to its closing quote, honouring backslash escapes.
      size_t j = i + 1;
      while (j < n && text[j] != '"') {
        if (text[j] == '\0') return failure(text, j, "NUL byte: binary data, not JSON text");
        j += text[j] == '\\' ? 2 : 1;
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
    // A bare token (number, true, false, null or garbage the parser rejects).
    while (i < n && !is_space(text[i]) && !is_structural(text[i]) && text[i] != '\0') ++i;
    if (open.empty()) done = true;
  }
  if (!seen_value) return failure(text, n, "no JSON value (the text is empty)");
  // An unclosed bracket is left to the parser, which says what it expected.
  return JsonScanResult{true, {}};
}

}  // namespace pose
