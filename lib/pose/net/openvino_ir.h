// OpenVINO IR (the Open Model Zoo's format: an .xml graph and a .bin of
// weights) -> pose::net::Graph. See docs/POSEPAF.md for the subset read.
//
// Versions 10 and 11 of the IR. Layers (opset1..opset11 spellings): Parameter,
// Const (f16, f32, u8, i8, i32, i64 at .bin offsets), Convert, Reshape (of
// constants), Multiply, Add, Subtract, Convolution, GroupConvolution, ReLU,
// Elu, Clip, Sigmoid, Tanh, Concat (channels), Interpolate (integer zoom),
// MaxPool, AvgPool, FakeQuantize, Result.
//
// What the reader does with them:
// - Constant subgraphs are evaluated at load: a FakeQuantize of weights (u8
//   values with per-channel ranges) becomes the float weights it computes, and
//   the convolution is marked weights_were_quantized.
// - A FakeQuantize on an activation becomes a QuantRange: the input_range of
//   the convolution that reads it, or the output_range of the node that
//   produced it when an Add, Concat or Result reads it (input and output
//   ranges must be equal, as the Post-Training Optimization Tool writes them).
// - Multiply/Add/Subtract by a per-channel or scalar constant fold into the
//   convolution before them (bias, weight scale) or into a ChannelAffine: the
//   leading Multiply by 1/255 and Add of -0.502 of human-pose-estimation-0001
//   become one ChannelAffine on the raw BGR 0..255 input.
// - Activations fuse into the node before them when nothing else reads it.
// - Several Results become one Concat, fewer channels first (heatmaps, then
//   PAFs: the 57-channel COCO-18 layout); Graph::output_names lists them.
//
// Safety: the XML is parsed by libxml2 without network access, without DTDs
// (a document with one is refused) and so without entity expansion; the .xml
// may be 64 MiB and the .bin 2 GiB at most. Every problem is an error naming
// the file and the layer, never a crash.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "pose/net/graph.h"

namespace pose::net {

struct OpenVinoIrInfo {
  int version = 0;                                        // the IR version (10 or 11)
  std::string name;                                       // <net name=...>
  std::vector<std::pair<std::string, int>> layer_counts;  // per layer type, in file order
  int activation_ranges = 0;  // activation FakeQuantize layers kept as ranges
  int quantized_weights = 0;  // weight FakeQuantize layers folded into float weights
};

// Reads `xml_path` and its weights from `bin_path` (empty: the .bin beside the
// .xml, same name). Returns false and sets *error on any problem.
bool read_openvino_ir(const std::string &xml_path, const std::string &bin_path, Graph *graph,
                      std::string *error, OpenVinoIrInfo *info = nullptr);

// The same from memory; `xml_label` and `bin_label` name the data in messages.
bool read_openvino_ir_from_memory(const std::string &xml, const std::vector<std::uint8_t> &bin,
                                  const std::string &xml_label, const std::string &bin_label,
                                  Graph *graph, std::string *error, OpenVinoIrInfo *info = nullptr);

// The .bin path read_openvino_ir uses for `xml_path` when none is given.
std::string openvino_bin_path(const std::string &xml_path);

}  // namespace pose::net
