// TensorFlow Lite flatbuffer -> pose::net::Graph.
//
// The file reading (pose/net/tflite_reader.h) into the engine-neutral Graph,
// which either engine runs (engine.h; on OpenCV DNN through build_opencv_net()).
// OpenCV 4.6 has no TensorFlow Lite reader and Debian bookworm ships no
// TensorFlow Lite runtime: quantized tensors are dequantised at load and the
// graph runs in float (or INT8 on oneDNN). The Graph holds:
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
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "pose/net/graph.h"

namespace pose {

// How a model stores its numbers.
enum class TfliteModelKind {
  kFloat,            // float weights and activations
  kWeightQuantized,  // 8-bit (or float16) weights, float activations
  kFullyQuantized,   // 8-bit weights and activations (uint8/int8 input)
};

const char *tflite_model_kind_name(TfliteModelKind kind);

// A graph input or output as stored in the file (shape in TFLite's NHWC).
struct TfliteTensorInfo {
  std::string name;
  std::vector<int> shape;
  std::string type;  // "FLOAT32", "UINT8", "INT8", ...
  // Per-tensor affine quantisation: real = scale * (q - zero_point). Only
  // meaningful when quantized is true.
  bool quantized = false;
  float scale = 1.0f;
  std::int64_t zero_point = 0;
};

struct TfliteModelInfo {
  TfliteModelKind kind = TfliteModelKind::kFloat;
  std::string description;  // the file's description string ("TOCO Converted.")
  TfliteTensorInfo input;
  std::vector<TfliteTensorInfo> outputs;  // the subgraph outputs, file order
  // Name of the node whose output is the network's result.
  std::string output_layer;
  int output_channels = 0;  // channels of the net's NCHW output
  // True when the net's first layer dequantises the input (quantized input
  // and TfliteInputMode::kFileType): feed it values of the file's input type.
  bool input_dequantized_in_net = false;
  // Builtin operators used, with their counts, in order of first use.
  std::vector<std::pair<std::string, int>> operators;

  int input_height() const { return input.shape.size() == 4 ? input.shape[1] : 0; }
  int input_width() const { return input.shape.size() == 4 ? input.shape[2] : 0; }
  int input_channels() const { return input.shape.size() == 4 ? input.shape[3] : 0; }
};

// What the net's input holds for a model with a quantized (uint8/int8) input.
enum class TfliteInputMode {
  // The values of the file's input type (0..255 for uint8), dequantised by the
  // net's first layer with the file's scale and zero point: what a TFLite
  // runtime would compute.
  kFileType,
  // Real values, fed straight to the float graph (no input dequantisation):
  // for files whose input quantisation does not match what the network was
  // trained on (PINTO's mobilenet_v2_1.4_224_uint8, see docs/TFLITE.md).
  kReal,
};

struct TfliteImportOptions {
  TfliteInputMode input_mode = TfliteInputMode::kFileType;
  // Clamp each quantized activation to the range its 8-bit type can hold, as
  // the quantized kernels do (for fully quantized models this is also where
  // their ReLU/ReLU6 live). Off gives the unclamped float network.
  bool emulate_saturation = true;
};

// TensorFlow Lite's name for a builtin operator code ("CONV_2D", from the
// schema's BuiltinOperator enum), or "BUILTIN_<n>" for codes it does not name.
std::string tflite_operator_name(int builtin_code);

}  // namespace pose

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
