// libFuzzer target: gst-pose-eval's readers of COCO annotation and result
// files. Either gives a value or an error message; never a crash or a hang.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "coco_eval.h"
#include "json_strict.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const std::string_view text(reinterpret_cast<const char *>(data), size);
  auto ds = pose::eval::parse_dataset_json(text);
  if (!ds.ok() && ds.error().empty()) abort();
  // Accepted means RFC 8259 JSON, integers within 64 bits (ids saturated).
  if (ds.ok() && !pose_fuzz::is_strict_json(text)) abort();
  auto res = pose::eval::parse_results_json(text);
  if (!res.ok() && res.error().empty()) abort();
  if (res.ok() && !pose_fuzz::is_strict_json(text)) abort();
  if (ds.ok() && res.ok()) {
    auto e = pose::eval::evaluate(ds.value(), res.value());
    if (!e.ok() && e.error().empty()) abort();
  }
  return 0;
}
