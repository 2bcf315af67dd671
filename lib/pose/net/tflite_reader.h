// Reading a TensorFlow Lite flatbuffer, for tflite_to_graph()
// (net/tflite_graph.cpp):
// the verification, the tensor and buffer checks, the weight dequantisation,
// the NHWC -> NCHW weight layouts and the operator options. Internal header
// (not installed).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "pose/net/tflite_graph.h"
#include "tflite_schema_generated.h"

namespace pose::tflite_detail {

// Builtin operator codes (TensorFlow Lite's BuiltinOperator enum).
enum BuiltinCode : int {
  kAdd = 0,
  kAveragePool2d = 1,
  kConcatenation = 2,
  kConv2d = 3,
  kDepthwiseConv2d = 4,
  kDequantize = 6,
  kLogistic = 14,
  kMaxPool2d = 17,
  kRelu = 19,
  kReluN1To1 = 20,
  kRelu6 = 21,
  kResizeBilinear = 23,
  kTanh = 28,
  kCustom = 32,
  kResizeNearestNeighbor = 97,
  kQuantize = 114,
};

// The operators both importers take, for the "not supported" message.
extern const char *const kSupportedOperators;

constexpr float kInf = std::numeric_limits<float>::infinity();

// Internal failure; converted to the error string at the API boundary.
struct TfliteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string &msg);

// A convolution's parameters and its weights in OIHW (depthwise: (C*M) x 1 x kh
// x kw with groups = C; a filter with fewer input channels than its input: a
// grouped convolution).
struct ConvParams {
  int kernel_h = 1, kernel_w = 1, stride_h = 1, stride_w = 1, dilation_h = 1, dilation_w = 1;
  bool same = true;  // TensorFlow SAME padding (else VALID)
  tflite::ActivationFunctionType activation = tflite::ActivationFunctionType_NONE;
  int out_channels = 0, groups = 1;
  std::vector<float> weights;  // OIHW
  std::vector<float> bias;     // out_channels, or empty
  bool weights_quantized = false;
  int input = -1, output = -1;  // tensor indices
};

struct PoolParams {
  int kernel_h = 1, kernel_w = 1, stride_h = 1, stride_w = 1;
  bool same = true;
  tflite::ActivationFunctionType activation = tflite::ActivationFunctionType_NONE;
};

struct ResizeParams {
  int out_h = 0, out_w = 0;
  bool align_corners = false, half_pixel_centers = false;
  // The file's size as a whole zoom of its nominal input (0 when it is not one).
  int zoom_h = 0, zoom_w = 0;
};

// What a produced tensor's value is clamped to: the operator's fused
// activation intersected (when saturation is emulated) with the range its
// 8-bit type holds. tanh: a fused TANH before the clamp.
struct OutputClamp {
  float lo = -kInf, hi = kInf;
  bool tanh = false;
  bool clamps() const { return lo > -kInf || hi < kInf; }
};

class TfliteFile {
 public:
  // Verifies the buffer (identifier, flatbuffers Verifier, schema version, one
  // subgraph with one 1xHxWxC float/uint8/int8 input and outputs). Throws
  // TfliteError. The bytes must outlive the object.
  TfliteFile(const std::uint8_t *data, std::size_t size);

  const tflite::Model &model() const { return *model_; }
  const tflite::SubGraph &graph() const { return *graph_; }
  int input_tensor() const { return graph_->inputs()->Get(0); }
  std::vector<int> output_tensors() const;

  const tflite::Tensor &tensor(int index) const;
  std::string tensor_label(int index) const;
  std::string tensor_name(int index) const;  // the name, or "#index"
  std::vector<int> shape_of(int index) const;
  bool is_constant(int index) const;
  // A constant tensor as float in its TFLite layout (dequantised if needed).
  const cv::Mat &constant(int index);
  // True when the constant's file data is 8-bit (directly or behind DEQUANTIZE).
  bool constant_was_quantized(int index);
  // DEQUANTIZE of a constant: `out` holds `in`'s dequantised values.
  void alias_constant(int out, int in);
  // The per-tensor real range of a quantized (8/16-bit) tensor:
  // [scale * (qmin - zp), scale * (qmax - zp)]; false when it is not one.
  bool quantized_range(int index, float *lo, float *hi) const;

  int operator_count() const { return static_cast<int>(graph_->operators()->size()); }
  const tflite::Operator &op(int index) const;
  // The operator's builtin code; *label = "operator 3 (CONV_2D)". Checks that
  // it has outputs and writes no tensor that already has a value (`produced`
  // says which activations exist).
  int operator_code(int index, std::string *label) const;
  void check_outputs_fresh(const tflite::Operator &op, const std::string &label,
                           const std::set<int> &produced) const;

  ConvParams conv_params(const tflite::Operator &op, bool depthwise, const std::string &label);
  PoolParams pool_params(const tflite::Operator &op, const std::string &label) const;
  ResizeParams resize_params(const tflite::Operator &op, bool bilinear, const std::string &label);
  // CONCATENATION's NHWC axis as an NCHW axis.
  int concat_axis_nchw(const tflite::Operator &op, const std::string &label) const;
  OutputClamp output_clamp(int out, tflite::ActivationFunctionType act, bool emulate_saturation,
                           const std::string &label) const;

  // Fills the parts of *info that depend on the file only: description,
  // input, outputs, kind and operator counts (output_layer, output_channels
  // and input_dequantized_in_net are the importer's).
  void describe(TfliteModelInfo *info) const;

 private:
  const std::uint8_t *data_;
  std::size_t size_;
  const tflite::Model *model_ = nullptr;
  const tflite::SubGraph *graph_ = nullptr;
  std::map<int, cv::Mat> constants_;
  std::set<int> quantized_constants_;
};

// Reads a model file into 8-aligned storage (flatbuffers' scalar reads need
// it); *size gets the byte count. Throws TfliteError naming the file.
std::vector<std::uint64_t> read_model_file(const std::string &path, std::size_t *size);

// One operator's inputs/outputs count check.
void expect_arity(const tflite::Operator &op, std::size_t min_inputs, std::size_t max_inputs,
                  const std::string &label, const char *what);

}  // namespace pose::tflite_detail
