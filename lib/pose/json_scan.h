// A structural pre-scan of JSON text, run before the text reaches a JSON
// parser (json-glib parses nested values recursively, so 80,000 nested
// brackets overflow the stack). The scan is one loop with a counter, never
// recursive, and checks what a recursive parser cannot be trusted with:
//  - nesting depth at most max_depth;
//  - exactly one value: only whitespace after it (json-glib would keep the
//    first of two objects on one line and drop the second without a word);
//  - no NUL byte (binary data read as text);
//  - brackets that close what they opened.
// It does not validate the grammar inside the value (strings, numbers,
// commas): the parser that follows does. No GLib or GStreamer types here.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace pose {

// Deep enough for every schema read here (gst-pose frames nest 4 levels, COCO
// annotations 4), shallow enough for any thread's stack in the parsers.
inline constexpr int kMaxJsonDepth = 64;

struct JsonScanResult {
  bool ok = false;
  std::string error;  // "line L, column C: ..." (1-based), empty when ok
};

// Scans text; see the file comment for what is checked.
JsonScanResult scan_json_structure(std::string_view text, int max_depth = kMaxJsonDepth);

}  // namespace pose
