// TensorFlow Lite flatbuffer import into an OpenCV DNN network.
//
// OpenCV 4.6 has no TensorFlow Lite reader and Debian bookworm ships no
// TensorFlow Lite runtime, so this reads the flatbuffer (schema subset in
// tflite_schema.fbs) into a pose::net::Graph (net/tflite_graph.h) and builds
// that with pose::net::build_opencv_net() (net/opencv_graph.h), in NCHW, so a
// .tflite model runs through the same Net as the Caffe/TensorFlow/ONNX formats. Quantized tensors
// are dequantised at load and the net runs in float; the 8-bit value ranges of a fully quantized
// model are kept as clamps, so the float net saturates where the uint8 one would.
//
// The net's single input is NCHW float holding the values of the TFLite input
// tensor in its own domain: for a float input the float values, for a uint8
// input the uint8 values (0..255) as float, whose dequantisation is the net's
// first layer (TfliteInputMode::kReal drops it). Its output is NCHW float,
// real values (quantized outputs are not requantised).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/dnn.hpp>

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
  // Name of the layer whose output is the net's result (forward() with no
  // name returns the same blob: it is the last layer added).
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

// Reads a .tflite file. Returns an empty net and sets *error (when non-null)
// with a message naming the file and the problem on failure.
cv::dnn::Net read_tflite_net(const std::string &path, std::string *error);

// Same, also filling *info (when non-null).
cv::dnn::Net read_tflite_net(const std::string &path, TfliteModelInfo *info, std::string *error,
                             const TfliteImportOptions &options = {});

// From a flatbuffer in memory (the bytes are only read during the call).
cv::dnn::Net read_tflite_net_from_buffer(const void *data, std::size_t size, TfliteModelInfo *info,
                                         std::string *error,
                                         const TfliteImportOptions &options = {});

// TensorFlow Lite's name for a builtin operator code ("CONV_2D"), or
// "BUILTIN_<n>" for codes this importer does not know by name.
std::string tflite_operator_name(int builtin_code);

}  // namespace pose
