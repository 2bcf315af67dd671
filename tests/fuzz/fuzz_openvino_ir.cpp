// libFuzzer target: the OpenVINO IR reader (lib/pose/net/openvino_ir.h) on
// arbitrary input, split at its first NUL byte into the .xml text and the
// .bin weights. It must give a Graph or an error naming the layer; never a
// crash, a hang or a sanitizer finding (libxml2 itself is not instrumented).
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "pose/net/openvino_ir.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const void *nul = std::memchr(data, 0, size);
  const size_t xml_len = nul ? static_cast<const uint8_t *>(nul) - data : size;
  const std::string xml(reinterpret_cast<const char *>(data), xml_len);
  const std::vector<std::uint8_t> bin(nul ? data + xml_len + 1 : data + size, data + size);
  pose::net::Graph graph;
  std::string error;
  const bool ok =
      pose::net::read_openvino_ir_from_memory(xml, bin, "fuzz.xml", "fuzz.bin", &graph, &error);
  if (!ok && error.empty()) abort();  // a failure must say why
  return 0;
}
