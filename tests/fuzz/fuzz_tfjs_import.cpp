// libFuzzer target: the TensorFlow.js graph-model importer (tfjs_graph.h) on
// arbitrary bytes: the model JSON up to the first NUL byte, the weight shard
// after it (given for whatever path the manifest names). It must return a
// validated Graph or an error string; never crash, hang, allocate without
// bound or trip a sanitizer. A graph it returns is then sized at its native
// input (as the engines would), which must also fail cleanly or succeed.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "pose/net/graph.h"
#include "pose/net/tfjs_graph.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *bytes = reinterpret_cast<const char *>(data);
  const void *nul = std::memchr(bytes, 0, size);
  const size_t json_len = nul ? static_cast<size_t>(static_cast<const char *>(nul) - bytes) : size;
  const std::string_view json(bytes, json_len);
  const std::string shard = nul ? std::string(bytes + json_len + 1, size - json_len - 1) : "";
  auto reader = [&](const std::string &, std::size_t max_bytes, std::string *out,
                    std::string *error) {
    if (shard.size() > max_bytes) {
      *error = "too large";
      return false;
    }
    *out = shard;
    return true;
  };
  pose::net::Graph graph;
  std::string error;
  if (!pose::net::tfjs_graph_from_buffers(json, reader, &graph, &error)) {
    if (error.empty()) abort();  // a failure must say why
    return 0;
  }
  if (!error.empty()) abort();
  std::string check;
  if (!pose::net::validate_graph(graph, &check)) abort();  // returned graphs are valid
  if (graph.native_height > 0 && graph.native_width > 0 && graph.native_height <= 512 &&
      graph.native_width <= 512) {
    std::vector<int> hs, ws;
    if (pose::net::infer_sizes(graph, graph.native_height, graph.native_width, &hs, &ws, &check))
      (void)pose::net::count_macs(graph, graph.native_height, graph.native_width);
  }
  return 0;
}
