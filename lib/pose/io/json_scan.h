// A structural pre-scan of JSON text, run before the text reaches a JSON
// parser (json-glib parses nested values recursively, so 80,000 nested
// brackets overflow the stack). The scan is one loop with a counter, never
// recursive, and checks what a recursive parser cannot be trusted with:
//  - nesting depth at most max_depth;
//  - exactly one value: only whitespace after it (json-glib would keep the
//    first of two objects on one line and drop the second without a word);
//  - no NUL byte (binary data read as text);
//  - brackets that close what they opened;
//  - the tokens json-glib reads more loosely than RFC 8259: numbers follow its
//    grammar ("0x10", "00", "+1", ".5" are refused), bare words are only true,
//    false and null (no comments), strings hold no raw control character and
//    only JSON's escapes;
//  - integers fit in 64 bits signed (json-glib saturates larger ones, so the
//    readers' range checks would see the wrong value): the error names the
//    literal;
//  - no UTF-8 byte order mark at the start (named as one).
// The rest of the grammar (commas, colons, member names) is the parser's. No
// GLib or GStreamer types here.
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
