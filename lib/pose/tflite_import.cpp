// TensorFlow Lite flatbuffer -> cv::dnn::Net. See tflite_import.h and
// docs/TFLITE.md for the operator coverage and the layout conventions.
#include "pose/tflite_import.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <set>

#include <opencv2/core.hpp>

#include "pose/tflite_reader.h"

namespace pose {
namespace {

using namespace tflite_detail;  // NOLINT: the reader is this file's vocabulary

// Names of BuiltinOperator values 0..116 as the public schema spells them
// (empty where the schema has a hole).
constexpr const char *kOperatorNames[] = {
    "ADD", "AVERAGE_POOL_2D", "CONCATENATION", "CONV_2D", "DEPTHWISE_CONV_2D",
    "DEPTH_TO_SPACE", "DEQUANTIZE", "EMBEDDING_LOOKUP", "FLOOR", "FULLY_CONNECTED",
    "HASHTABLE_LOOKUP", "L2_NORMALIZATION", "L2_POOL_2D",
    "LOCAL_RESPONSE_NORMALIZATION", "LOGISTIC", "LSH_PROJECTION", "LSTM",
    "MAX_POOL_2D", "MUL", "RELU", "RELU_N1_TO_1", "RELU6", "RESHAPE",
    "RESIZE_BILINEAR", "RNN", "SOFTMAX", "SPACE_TO_DEPTH", "SVDF", "TANH",
    "CONCAT_EMBEDDINGS", "SKIP_GRAM", "CALL", "CUSTOM", "EMBEDDING_LOOKUP_SPARSE",
    "PAD", "UNIDIRECTIONAL_SEQUENCE_RNN", "GATHER", "BATCH_TO_SPACE_ND",
    "SPACE_TO_BATCH_ND", "TRANSPOSE", "MEAN", "SUB", "DIV", "SQUEEZE",
    "UNIDIRECTIONAL_SEQUENCE_LSTM", "STRIDED_SLICE", "BIDIRECTIONAL_SEQUENCE_RNN",
    "EXP", "TOPK_V2", "SPLIT", "LOG_SOFTMAX", "DELEGATE",
    "BIDIRECTIONAL_SEQUENCE_LSTM", "CAST", "PRELU", "MAXIMUM", "ARG_MAX", "MINIMUM",
    "LESS", "NEG", "PADV2", "GREATER", "GREATER_EQUAL", "LESS_EQUAL", "SELECT",
    "SLICE", "SIN", "TRANSPOSE_CONV", "SPARSE_TO_DENSE", "TILE", "EXPAND_DIMS",
    "EQUAL", "NOT_EQUAL", "LOG", "SUM", "SQRT", "RSQRT", "SHAPE", "POW", "ARG_MIN",
    "FAKE_QUANT", "REDUCE_PROD", "REDUCE_MAX", "PACK", "LOGICAL_OR", "ONE_HOT",
    "LOGICAL_AND", "LOGICAL_NOT", "UNPACK", "REDUCE_MIN", "FLOOR_DIV",
    "REDUCE_ANY", "SQUARE", "ZEROS_LIKE", "FILL", "FLOOR_MOD", "RANGE",
    "RESIZE_NEAREST_NEIGHBOR", "LEAKY_RELU", "SQUARED_DIFFERENCE", "MIRROR_PAD",
    "ABS", "SPLIT_V", "UNIQUE", "CEIL", "REVERSE_V2", "ADD_N", "GATHER_ND", "COS",
    "WHERE", "RANK", "ELU", "REVERSE_SEQUENCE", "MATRIX_DIAG", "QUANTIZE",
    "MATRIX_SET_DIAG", "ROUND",
};

// A produced (non-constant) tensor: which layer output holds it (layer 0 is
// the net's input).
struct Activation {
  int layer_id = -1;
  int output_index = 0;
};

class Importer {
 public:
  Importer(const std::uint8_t *data, std::size_t size, const TfliteImportOptions &options)
      : file_(data, size), options_(options) {}

  cv::dnn::Net run(TfliteModelInfo *info);

 private:
  Activation activation(int index, const std::string &op) const;
  std::string unique_name(const std::string &base);
  int add_layer(const std::string &name, const std::string &type, cv::dnn::LayerParams &params,
                const std::vector<Activation> &inputs);
  // Adds the fused activation and the quantized-range clamp of tensor `out`
  // after the operator's own layer (`core`), naming the last layer of the
  // chain after the tensor; records the tensor's producer.
  void finish_output(int out, tflite::ActivationFunctionType act, const std::string &op_name,
                     cv::dnn::LayerParams &core, const std::string &core_type,
                     const std::vector<Activation> &inputs);
  void import_operator(int op_index, const tflite::Operator &op);
  void conv(const tflite::Operator &op, bool depthwise, const std::string &op_name);
  void pool(const tflite::Operator &op, bool max, const std::string &op_name);
  void resize(const tflite::Operator &op, bool bilinear, const std::string &op_name);
  void concat(const tflite::Operator &op, const std::string &op_name);
  void add(const tflite::Operator &op, const std::string &op_name);
  void unary(const tflite::Operator &op, int code, const std::string &op_name);
  void dequantize(const tflite::Operator &op, const std::string &op_name);

  TfliteFile file_;
  TfliteImportOptions options_;
  cv::dnn::Net net_;
  std::map<int, Activation> produced_;
  std::set<int> produced_set_;
  std::set<std::string> names_;
  int last_layer_ = 0;
};

Activation Importer::activation(int index, const std::string &op) const {
  auto it = produced_.find(index);
  if (it == produced_.end())
    fail(op + ": input tensor " + file_.tensor_label(index) +
         " is neither the graph input nor produced by an earlier operator");
  return it->second;
}

std::string Importer::unique_name(const std::string &base) {
  std::string name = base.empty() ? "tensor" : base;
  for (int i = 1; names_.count(name); ++i) name = base + "#" + std::to_string(i);
  names_.insert(name);
  return name;
}

int Importer::add_layer(const std::string &name, const std::string &type,
                        cv::dnn::LayerParams &params, const std::vector<Activation> &inputs) {
  params.name = unique_name(name);
  params.type = type;
  const int id = net_.addLayer(params.name, type, params);
  if (id < 0) fail("OpenCV DNN could not create a " + type + " layer for '" + name + "'");
  for (std::size_t i = 0; i < inputs.size(); ++i)
    net_.connect(inputs[i].layer_id, inputs[i].output_index, id, static_cast<int>(i));
  last_layer_ = id;
  return id;
}

void Importer::finish_output(int out, tflite::ActivationFunctionType act,
                             const std::string &op_name, cv::dnn::LayerParams &core,
                             const std::string &core_type, const std::vector<Activation> &inputs) {
  const std::string name = file_.tensor_name(out);
  const OutputClamp c = file_.output_clamp(out, act, options_.emulate_saturation, op_name);
  const bool clamp = c.clamps();
  const int core_id =
      add_layer(c.tanh || clamp ? name + "/" + core_type : name, core_type, core, inputs);
  Activation a{core_id, 0};
  if (c.tanh) {
    cv::dnn::LayerParams p;
    a = {add_layer(clamp ? name + "/tanh" : name, "TanH", p, {a}), 0};
  }
  if (clamp) {
    cv::dnn::LayerParams p;
    if (c.lo == 0 && !std::isfinite(c.hi)) {
      a = {add_layer(name, "ReLU", p, {a}), 0};
    } else {
      // OpenCV's ReLU6 is a general clip to [min_value, max_value].
      p.set("min_value", std::isfinite(c.lo) ? c.lo : -std::numeric_limits<float>::max());
      p.set("max_value", std::isfinite(c.hi) ? c.hi : std::numeric_limits<float>::max());
      a = {add_layer(name, "ReLU6", p, {a}), 0};
    }
  }
  produced_[out] = a;
  produced_set_.insert(out);
}

// TF's SAME pads max(0, (out-1)*stride + dilated kernel - in) in total with
// out = ceil(in/stride), the odd pixel at the end (bottom/right).
struct SamePads {
  int top = 0, bottom = 0, left = 0, right = 0;
  bool symmetric() const { return top == bottom && left == right; }
};

SamePads same_pads(int in_h, int in_w, int k_h, int k_w, int s_h, int s_w, int d_h, int d_w) {
  const int out_h = (in_h + s_h - 1) / s_h, out_w = (in_w + s_w - 1) / s_w;
  const int total_h = std::max(0, (out_h - 1) * s_h + (k_h - 1) * d_h + 1 - in_h);
  const int total_w = std::max(0, (out_w - 1) * s_w + (k_w - 1) * d_w + 1 - in_w);
  return {total_h / 2, total_h - total_h / 2, total_w / 2, total_w - total_w / 2};
}

void Importer::conv(const tflite::Operator &op, bool depthwise, const std::string &op_name) {
  const ConvParams c = file_.conv_params(op, depthwise, op_name);
  const std::vector<int> xs = file_.shape_of(c.input);
  const int wsizes[] = {c.out_channels,
                        static_cast<int>(c.weights.size() / c.out_channels / c.kernel_h /
                                         c.kernel_w),
                        c.kernel_h, c.kernel_w};
  cv::Mat blob(4, wsizes, CV_32F);
  std::copy(c.weights.begin(), c.weights.end(), blob.ptr<float>());

  cv::dnn::LayerParams p;
  p.set("kernel_h", c.kernel_h);
  p.set("kernel_w", c.kernel_w);
  p.set("stride_h", c.stride_h);
  p.set("stride_w", c.stride_w);
  p.set("dilation_h", c.dilation_h);
  p.set("dilation_w", c.dilation_w);
  p.set("num_output", c.out_channels);
  p.set("group", c.groups);
  // OpenCV 4.6's convolution takes equal pads only. Its "SAME" mode puts the
  // odd pixel at the end as TF does, but ignores the dilation; so: equal pads
  // explicitly, odd totals without dilation as "SAME", and the rare dilated
  // odd case through a separate zero Padding layer.
  Activation src = activation(c.input, op_name);
  const SamePads pads = c.same ? same_pads(xs[1], xs[2], c.kernel_h, c.kernel_w, c.stride_h,
                                           c.stride_w, c.dilation_h, c.dilation_w)
                               : SamePads{};
  if (pads.symmetric()) {
    p.set("pad_h", pads.top);
    p.set("pad_w", pads.left);
  } else if (c.dilation_h == 1 && c.dilation_w == 1) {
    p.set("pad_mode", "SAME");
  } else {
    cv::dnn::LayerParams pad;
    const int v[] = {0, 0, 0, 0, pads.top, pads.bottom, pads.left, pads.right};
    pad.set("paddings", cv::dnn::DictValue::arrayInt(v, 8));
    pad.set("value", 0.0f);
    src = {add_layer(file_.tensor_name(c.output) + "/pad", "Padding", pad, {src}), 0};
    p.set("pad_h", 0);
    p.set("pad_w", 0);
  }
  p.blobs.push_back(blob);
  if (!c.bias.empty()) {
    p.set("bias_term", true);
    p.blobs.push_back(cv::Mat(1, static_cast<int>(c.bias.size()), CV_32F,
                              const_cast<float *>(c.bias.data()))
                          .clone());
  } else {
    p.set("bias_term", false);
  }
  finish_output(c.output, c.activation, op_name, p, "Convolution", {src});
}

void Importer::pool(const tflite::Operator &op, bool max, const std::string &op_name) {
  const PoolParams o = file_.pool_params(op, op_name);
  cv::dnn::LayerParams p;
  p.set("pool", max ? "max" : "ave");
  p.set("kernel_h", o.kernel_h);
  p.set("kernel_w", o.kernel_w);
  p.set("stride_h", o.stride_h);
  p.set("stride_w", o.stride_w);
  p.set("pad_mode", o.same ? "SAME" : "VALID");
  // TF averages over the real pixels only.
  p.set("ave_pool_padded_area", false);
  const int x = op.inputs()->Get(0);
  finish_output(op.outputs()->Get(0), o.activation, op_name, p, "Pooling",
                {activation(x, op_name)});
}

void Importer::resize(const tflite::Operator &op, bool bilinear, const std::string &op_name) {
  const ResizeParams r = file_.resize_params(op, bilinear, op_name);
  const int x = op.inputs()->Get(0), out = op.outputs()->Get(0);
  cv::dnn::LayerParams p;
  p.set("interpolation", bilinear ? "bilinear" : "nearest");
  p.set("align_corners", r.align_corners);
  p.set("half_pixel_centers", r.half_pixel_centers);
  // An exact integer zoom keeps the net usable at other input sizes (the
  // file's sizes are only those of its nominal input); otherwise fixed size.
  if (r.zoom_h > 0) {
    p.set("zoom_factor_y", r.zoom_h);
    p.set("zoom_factor_x", r.zoom_w);
  } else {
    p.set("height", r.out_h);
    p.set("width", r.out_w);
  }
  finish_output(out, tflite::ActivationFunctionType_NONE, op_name, p, "Resize",
                {activation(x, op_name)});
}

void Importer::concat(const tflite::Operator &op, const std::string &op_name) {
  const int axis = file_.concat_axis_nchw(op, op_name);
  const auto *o = op.builtin_options_as_ConcatenationOptions();
  const int out = op.outputs()->Get(0);
  std::vector<Activation> ins;
  for (int i : *op.inputs()) {
    if (file_.is_constant(i) && !produced_.count(i))
      fail(op_name + ": constant input " + file_.tensor_label(i) + " is not supported");
    ins.push_back(activation(i, op_name));
  }
  cv::dnn::LayerParams p;
  p.set("axis", axis);
  finish_output(out, o->fused_activation_function(), op_name, p, "Concat", ins);
}

void Importer::add(const tflite::Operator &op, const std::string &op_name) {
  expect_arity(op, 2, 2, op_name, "two inputs and one output");
  const int a = op.inputs()->Get(0), b = op.inputs()->Get(1), out = op.outputs()->Get(0);
  if (!produced_.count(a) || !produced_.count(b) || file_.shape_of(a) != file_.shape_of(b))
    fail(op_name + ": only the sum of two computed tensors of the same shape is supported (" +
         file_.tensor_label(a) + ", " + file_.tensor_label(b) + ")");
  const auto *o = op.builtin_options_as_AddOptions();
  cv::dnn::LayerParams p;
  p.set("operation", "sum");
  finish_output(out, o ? o->fused_activation_function() : tflite::ActivationFunctionType_NONE,
                op_name, p, "Eltwise", {activation(a, op_name), activation(b, op_name)});
}

void Importer::unary(const tflite::Operator &op, int code, const std::string &op_name) {
  expect_arity(op, 1, 1, op_name, "one input and one output");
  const int x = op.inputs()->Get(0), out = op.outputs()->Get(0);
  cv::dnn::LayerParams p;
  std::string type;
  switch (code) {
    case kRelu: type = "ReLU"; break;
    case kRelu6: type = "ReLU6"; p.set("min_value", 0.0f); p.set("max_value", 6.0f); break;
    case kReluN1To1: type = "ReLU6"; p.set("min_value", -1.0f); p.set("max_value", 1.0f); break;
    case kLogistic: type = "Sigmoid"; break;
    case kTanh: type = "TanH"; break;
    default: type = "Identity"; break;  // QUANTIZE: real values stay real, clamp below
  }
  finish_output(out, tflite::ActivationFunctionType_NONE, op_name, p, type,
                {activation(x, op_name)});
}

void Importer::dequantize(const tflite::Operator &op, const std::string &op_name) {
  expect_arity(op, 1, 1, op_name, "one input and one output");
  const int x = op.inputs()->Get(0), out = op.outputs()->Get(0);
  if (file_.is_constant(x) && !produced_.count(x)) {
    // Weight dequantisation (8-bit or float16 weights): fold it at load.
    file_.alias_constant(out, x);
    return;
  }
  // Activations already hold real values in the float net.
  produced_[out] = activation(x, op_name);
  produced_set_.insert(out);
}

void Importer::import_operator(int op_index, const tflite::Operator &op) {
  std::string op_name;
  const int code = file_.operator_code(op_index, &op_name);
  file_.check_outputs_fresh(op, op_name, produced_set_);
  switch (code) {
    case kConv2d: conv(op, false, op_name); break;
    case kDepthwiseConv2d: conv(op, true, op_name); break;
    case kConcatenation: concat(op, op_name); break;
    case kResizeBilinear: resize(op, true, op_name); break;
    case kResizeNearestNeighbor: resize(op, false, op_name); break;
    case kAdd: add(op, op_name); break;
    case kMaxPool2d: pool(op, true, op_name); break;
    case kAveragePool2d: pool(op, false, op_name); break;
    case kRelu:
    case kRelu6:
    case kReluN1To1:
    case kLogistic:
    case kTanh:
    case kQuantize: unary(op, code, op_name); break;
    case kDequantize: dequantize(op, op_name); break;
    default:
      fail(op_name + " is not supported by gst-pose's TensorFlow Lite importer (supported: " +
           kSupportedOperators + ")");
  }
}

cv::dnn::Net Importer::run(TfliteModelInfo *info) {
  TfliteModelInfo mi;
  file_.describe(&mi);

  // Input: NHWC in the file, NCHW here; a quantized input is dequantised by
  // the first layer so callers feed the values of the file's input type.
  const int in = file_.input_tensor();
  const std::string input_name = mi.input.name.empty() ? "input" : mi.input.name;
  names_.insert(input_name);
  net_.setInputsNames({input_name});
  produced_[in] = {0, 0};
  produced_set_.insert(in);
  if (mi.input.quantized && options_.input_mode == TfliteInputMode::kFileType) {
    mi.input_dequantized_in_net = true;
    // real = scale * (q - zero_point), as OpenCV's Power layer: (shift + scale*x)^1.
    cv::dnn::LayerParams p;
    p.set("power", 1.0f);
    p.set("scale", mi.input.scale);
    p.set("shift", static_cast<float>(-mi.input.scale * mi.input.zero_point));
    produced_[in] = {add_layer(input_name + "/dequantize", "Power", p, {{0, 0}}), 0};
  }

  // Operators run in file order (TFLite stores them in execution order).
  for (int i = 0; i < file_.operator_count(); ++i) import_operator(i, file_.op(i));

  // Outputs: one is the result; several (heatmaps and PAFs split) are
  // concatenated along channels, fewer channels first, as OpenPose-style
  // models put the part heatmaps before the (twice as many) PAF channels.
  std::vector<int> outs = file_.output_tensors();
  for (int o : outs) {
    if (!produced_.count(o))
      fail("the output " + file_.tensor_label(o) + " is not computed by any operator");
    if (file_.shape_of(o).size() != 4)
      fail("the output " + file_.tensor_label(o) + " must be 4-D NHWC");
  }
  Activation result = produced_[outs[0]];
  std::string result_name = net_.getLayer(result.layer_id)->name;
  mi.output_channels = file_.shape_of(outs[0])[3];
  if (outs.size() > 1) {
    std::stable_sort(outs.begin(), outs.end(), [&](int a, int b) {
      return file_.shape_of(a)[3] < file_.shape_of(b)[3];
    });
    std::vector<Activation> ins;
    mi.output_channels = 0;
    for (int o : outs) {
      const std::vector<int> s = file_.shape_of(o), s0 = file_.shape_of(outs[0]);
      if (s[1] != s0[1] || s[2] != s0[2])
        fail("the outputs " + file_.tensor_label(outs[0]) + " and " + file_.tensor_label(o) +
             " have different sizes and cannot be joined into one tensor");
      ins.push_back(produced_[o]);
      mi.output_channels += s[3];
    }
    cv::dnn::LayerParams p;
    p.set("axis", 1);
    result = {add_layer("output_concat", "Concat", p, ins), 0};
    result_name = net_.getLayer(result.layer_id)->name;
  } else if (result.layer_id != last_layer_ || result.layer_id == 0) {
    // forward() without a name returns the last layer's output: make it ours.
    cv::dnn::LayerParams p;
    result = {add_layer(result_name + "/output", "Identity", p, {result}), 0};
    result_name = net_.getLayer(result.layer_id)->name;
  }
  mi.output_layer = result_name;
  if (info) *info = std::move(mi);
  return net_;
}

}  // namespace

const char *tflite_model_kind_name(TfliteModelKind kind) {
  switch (kind) {
    case TfliteModelKind::kFloat: return "float";
    case TfliteModelKind::kWeightQuantized: return "weight-quantized";
    case TfliteModelKind::kFullyQuantized: return "fully-quantized";
  }
  return "unknown";
}

std::string tflite_operator_name(int builtin_code) {
  constexpr int n = static_cast<int>(std::size(kOperatorNames));
  if (builtin_code >= 0 && builtin_code < n && kOperatorNames[builtin_code][0])
    return kOperatorNames[builtin_code];
  return "BUILTIN_" + std::to_string(builtin_code);
}

cv::dnn::Net read_tflite_net_from_buffer(const void *data, std::size_t size, TfliteModelInfo *info,
                                         std::string *error, const TfliteImportOptions &options) {
  try {
    if (!data) throw TfliteError("no data");
    Importer importer(static_cast<const std::uint8_t *>(data), size, options);
    cv::dnn::Net net = importer.run(info);
    if (error) error->clear();
    return net;
  } catch (const TfliteError &e) {
    if (error) *error = e.what();
  } catch (const cv::Exception &e) {
    if (error) *error = std::string("OpenCV DNN rejected the network: ") + e.what();
  } catch (const std::exception &e) {
    if (error) *error = std::string("TensorFlow Lite import failed: ") + e.what();
  }
  return cv::dnn::Net();
}

cv::dnn::Net read_tflite_net(const std::string &path, TfliteModelInfo *info, std::string *error,
                             const TfliteImportOptions &options) {
  std::size_t size = 0;
  std::vector<std::uint64_t> storage;
  try {
    storage = read_model_file(path, &size);
  } catch (const TfliteError &e) {
    if (error) *error = e.what();
    return cv::dnn::Net();
  }
  std::string detail;
  cv::dnn::Net net = read_tflite_net_from_buffer(storage.data(), size, info, &detail, options);
  if (error) *error = net.empty() ? "TensorFlow Lite model '" + path + "': " + detail : std::string();
  return net;
}

cv::dnn::Net read_tflite_net(const std::string &path, std::string *error) {
  return read_tflite_net(path, nullptr, error);
}

}  // namespace pose
