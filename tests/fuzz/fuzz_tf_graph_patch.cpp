// libFuzzer target: the TensorFlow text-graph patch on arbitrary text. It must
// return ok with a text or an error; never crash, hang or trip a sanitizer.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "pose/net/tf_graph_patch.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const std::string_view text(reinterpret_cast<const char *>(data), size);
  pose::TfGraphPatchResult r = pose::patch_tf_text_graph(text);
  if (!r.ok && r.error.empty()) abort();
  if (r.ok && r.patched.size() != r.zoom_factors.size()) abort();
  return 0;
}
