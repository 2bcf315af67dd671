// libFuzzer target: the binary TensorFlow GraphDef reader (tf_graph.h) on
// arbitrary bytes. It must return a validated Graph or an error string; never
// crash, hang, allocate without bound or trip a sanitizer. A graph it returns
// is then sized at its native input (as the engines would), which must also
// fail cleanly or succeed.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "pose/net/graph.h"
#include "pose/net/tf_graph.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  pose::net::Graph graph;
  std::string error;
  if (!pose::net::tf_graph_from_buffer(data, size, &graph, &error)) {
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
