// TensorFlow Lite flatbuffer -> pose::net::Graph.
//
// The file reading (pose/net/tflite_reader.h) into the engine-neutral Graph;
// read_tflite_net() is this Graph built by build_opencv_net(). The Graph holds:
// - weights OHWI / 1HWC(depthwise) -> OIHW, 8-bit and float16 weights folded to
//   float (weights_were_quantized set for 8-bit filters);
// - SAME -> PadMode::kSameUpper, VALID -> PadMode::kValid (resolved per input size);
// - fused RELU/RELU6/RELU_N1_TO_1 and, with emulate_saturation, each quantized
//   activation's 8-bit range as the node's clip (fully quantized files keep
//   their ReLU6s only there); TANH as its own kActivation when a clip follows;
// - every quantized activation's scale/zero point as the node's output_range
//   (and a convolution's input tensor's as its input_range), for an INT8 engine;
// - a quantized input with TfliteInputMode::kFileType: a kChannelAffine
//   dequantising it (scale, -scale * zero_point) right after the input; with
//   kReal nothing (real values go straight to the float graph);
// - RESIZE_* with the file's align_corners / half_pixel_centers, as a whole zoom
//   of its input, or else the file's fixed output size (Node::out_h/out_w: the
//   graph then runs at the file's input size only);
// - several outputs joined along channels, fewer channels first (heatmaps, then PAFs).
#pragma once

#include <cstddef>
#include <string>

#include "pose/net/graph.h"
#include "pose/net/tflite_import.h"

namespace pose::net {

// From a flatbuffer in memory (read only during the call). Returns false and
// sets *error (naming the operator and tensor) on failure; *info (optional)
// gets what read_tflite_net() reports about the file.
bool tflite_to_graph(const void *data, std::size_t size, const TfliteImportOptions &options,
                     Graph *graph, std::string *error, TfliteModelInfo *info = nullptr);

// From a .tflite file; errors name the file.
bool read_tflite_graph(const std::string &path, const TfliteImportOptions &options, Graph *graph,
                       std::string *error, TfliteModelInfo *info = nullptr);

}  // namespace pose::net
