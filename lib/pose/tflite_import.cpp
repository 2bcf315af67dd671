// TensorFlow Lite flatbuffer -> cv::dnn::Net. See tflite_import.h and
// docs/TFLITE.md for the operator coverage and the layout conventions.
#include "pose/tflite_import.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "tflite_schema_generated.h"

namespace pose {
namespace {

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
  kResizeNearestNeighbor = 97,
  kQuantize = 114,
};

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

constexpr float kInf = std::numeric_limits<float>::infinity();

// Internal failure; converted to the error string at the API boundary.
struct ImportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string &msg) { throw ImportError(msg); }

std::string type_name(tflite::TensorType t) {
  const char *n = tflite::EnumNameTensorType(t);
  return (n && *n) ? n : "TYPE_" + std::to_string(static_cast<int>(t));
}

std::size_t element_size(tflite::TensorType t) {
  switch (t) {
    case tflite::TensorType_FLOAT32:
    case tflite::TensorType_INT32:
      return 4;
    case tflite::TensorType_FLOAT16:
    case tflite::TensorType_INT16:
      return 2;
    case tflite::TensorType_UINT8:
    case tflite::TensorType_INT8:
    case tflite::TensorType_BOOL:
      return 1;
    case tflite::TensorType_INT64:
      return 8;
    default:
      return 0;
  }
}

// The integer range an 8/16-bit quantized tensor can hold.
bool quantized_range(tflite::TensorType t, float *lo, float *hi) {
  switch (t) {
    case tflite::TensorType_UINT8: *lo = 0; *hi = 255; return true;
    case tflite::TensorType_INT8: *lo = -128; *hi = 127; return true;
    case tflite::TensorType_INT16: *lo = -32768; *hi = 32767; return true;
    default: return false;
  }
}

// A produced (non-constant) tensor: which layer output holds it (layer 0 is
// the net's input).
struct Activation {
  int layer_id = -1;
  int output_index = 0;
};

class Importer {
 public:
  Importer(const std::uint8_t *data, std::size_t size, const TfliteImportOptions &options)
      : data_(data), size_(size), options_(options) {}

  cv::dnn::Net run(TfliteModelInfo *info);

 private:
  const tflite::Tensor &tensor(int index) const;
  std::string tensor_label(int index) const;
  std::vector<int> shape_of(int index) const;
  bool is_constant(int index) const;
  // A constant tensor as float in its TFLite layout (dequantised if needed).
  const cv::Mat &constant(int index);
  Activation activation(int index, const std::string &op) const;
  std::string unique_name(const std::string &base);
  int add_layer(const std::string &name, const std::string &type, cv::dnn::LayerParams &params,
                const std::vector<Activation> &inputs);
  // Adds the fused activation and the quantized-range clamp of tensor `out`
  // of tensor `out` after the operator's own layer (`core`), naming the last
  // layer of the chain after the tensor; records the tensor's producer.
  void finish_output(int out, tflite::ActivationFunctionType act,
                     const std::string &op_name, cv::dnn::LayerParams &core,
                     const std::string &core_type, const std::vector<Activation> &inputs);
  void import_operator(int op_index, const tflite::Operator &op);
  void conv(const tflite::Operator &op, bool depthwise, const std::string &op_name);
  void pool(const tflite::Operator &op, bool max, const std::string &op_name);
  void resize(const tflite::Operator &op, bool bilinear, const std::string &op_name);
  void concat(const tflite::Operator &op, const std::string &op_name);
  void add(const tflite::Operator &op, const std::string &op_name);
  void unary(const tflite::Operator &op, int code, const std::string &op_name);
  void dequantize(const tflite::Operator &op, const std::string &op_name);

  const std::uint8_t *data_;
  std::size_t size_;
  TfliteImportOptions options_;
  const tflite::Model *model_ = nullptr;
  const tflite::SubGraph *graph_ = nullptr;
  cv::dnn::Net net_;
  std::map<int, Activation> produced_;
  std::map<int, cv::Mat> constants_;
  std::set<std::string> names_;
  int last_layer_ = 0;
};

const tflite::Tensor &Importer::tensor(int index) const {
  const auto *tensors = graph_->tensors();
  if (!tensors || index < 0 || static_cast<flatbuffers::uoffset_t>(index) >= tensors->size())
    fail("tensor index " + std::to_string(index) + " is out of range");
  const tflite::Tensor *t = tensors->Get(index);
  if (!t) fail("tensor " + std::to_string(index) + " is missing");
  return *t;
}

std::string Importer::tensor_label(int index) const {
  const tflite::Tensor &t = tensor(index);
  std::string name = t.name() ? t.name()->str() : std::string();
  return name.empty() ? "#" + std::to_string(index) : "'" + name + "' (#" + std::to_string(index) + ")";
}

std::vector<int> Importer::shape_of(int index) const {
  const tflite::Tensor &t = tensor(index);
  std::vector<int> shape;
  if (t.shape())
    for (int d : *t.shape()) {
      if (d < 0) fail("tensor " + tensor_label(index) + " has a dynamic dimension");
      shape.push_back(d);
    }
  return shape;
}

bool Importer::is_constant(int index) const {
  if (constants_.count(index)) return true;
  const tflite::Tensor &t = tensor(index);
  if (t.buffer() == 0 || !model_->buffers() || t.buffer() >= model_->buffers()->size())
    return false;
  const tflite::Buffer *b = model_->buffers()->Get(t.buffer());
  return b && b->data() && b->data()->size() > 0;
}

const cv::Mat &Importer::constant(int index) {
  auto it = constants_.find(index);
  if (it != constants_.end()) return it->second;
  const tflite::Tensor &t = tensor(index);
  const std::string label = tensor_label(index);
  if (!model_->buffers() || t.buffer() >= model_->buffers()->size())
    fail("tensor " + label + " refers to buffer " + std::to_string(t.buffer()) +
         ", which does not exist");
  const tflite::Buffer *b = model_->buffers()->Get(t.buffer());
  if (!b || !b->data() || b->data()->size() == 0)
    fail("tensor " + label + " should be constant but has no data");
  const std::vector<int> shape = shape_of(index);
  std::size_t count = 1;
  for (int d : shape) {
    count *= static_cast<std::size_t>(d);
    if (count > (std::size_t{1} << 31)) fail("tensor " + label + " is too large");
  }
  const std::size_t esize = element_size(t.type());
  if (esize == 0 || t.type() == tflite::TensorType_BOOL || t.type() == tflite::TensorType_INT64)
    fail("constant tensor " + label + " has unsupported type " + type_name(t.type()));
  if (b->data()->size() != count * esize)
    fail("constant tensor " + label + " holds " + std::to_string(b->data()->size()) +
         " bytes, its shape and type need " + std::to_string(count * esize));
  const std::uint8_t *raw = b->data()->data();

  // Quantisation: per tensor or per channel along quantized_dimension.
  std::vector<float> scales;
  std::vector<std::int64_t> zeros;
  int qdim = 0;
  if (const auto *q = t.quantization(); q && q->scale() && q->scale()->size() > 0) {
    scales.assign(q->scale()->begin(), q->scale()->end());
    if (q->zero_point()) zeros.assign(q->zero_point()->begin(), q->zero_point()->end());
    qdim = q->quantized_dimension();
  }
  const bool integer = t.type() != tflite::TensorType_FLOAT32 && t.type() != tflite::TensorType_FLOAT16;
  std::size_t inner = 1, channels = 1;
  if (!scales.empty()) {
    if (scales.size() > 1) {
      if (qdim < 0 || qdim >= static_cast<int>(shape.size()) ||
          static_cast<std::size_t>(shape[qdim]) != scales.size())
        fail("tensor " + label + " has " + std::to_string(scales.size()) +
             " quantisation scales that do not match its dimension " + std::to_string(qdim));
      channels = scales.size();
      for (std::size_t i = qdim + 1; i < shape.size(); ++i) inner *= shape[i];
    }
    if (!zeros.empty() && zeros.size() != scales.size())
      fail("tensor " + label + " has " + std::to_string(zeros.size()) + " zero points for " +
           std::to_string(scales.size()) + " scales");
  }

  std::vector<int> mat_shape = shape.empty() ? std::vector<int>{1} : shape;
  cv::Mat out(static_cast<int>(mat_shape.size()), mat_shape.data(), CV_32F);
  float *dst = out.ptr<float>();
  for (std::size_t i = 0; i < count; ++i) {
    float v = 0;
    const std::uint8_t *p = raw + i * esize;
    switch (t.type()) {
      case tflite::TensorType_FLOAT32: std::memcpy(&v, p, 4); break;
      case tflite::TensorType_FLOAT16: {
        std::uint16_t h;
        std::memcpy(&h, p, 2);
        cv::float16_t f = cv::float16_t::fromBits(h);
        v = static_cast<float>(f);
        break;
      }
      case tflite::TensorType_INT32: {
        std::int32_t x;
        std::memcpy(&x, p, 4);
        v = static_cast<float>(x);
        break;
      }
      case tflite::TensorType_INT16: {
        std::int16_t x;
        std::memcpy(&x, p, 2);
        v = x;
        break;
      }
      case tflite::TensorType_UINT8: v = *p; break;
      case tflite::TensorType_INT8: v = static_cast<std::int8_t>(*p); break;
      default: break;
    }
    if (integer && !scales.empty()) {
      const std::size_t c = channels > 1 ? (i / inner) % channels : 0;
      const float zp = zeros.empty() ? 0.0f : static_cast<float>(zeros[c]);
      v = scales[c] * (v - zp);
    }
    dst[i] = v;
  }
  if (!std::isfinite(cv::sum(out)[0]))
    fail("constant tensor " + label + " contains non-finite values");
  return constants_.emplace(index, out).first->second;
}

Activation Importer::activation(int index, const std::string &op) const {
  auto it = produced_.find(index);
  if (it == produced_.end())
    fail(op + ": input tensor " + tensor_label(index) +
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
  const tflite::Tensor &t = tensor(out);
  const std::string name = t.name() ? t.name()->str() : "#" + std::to_string(out);

  float lo = -kInf, hi = kInf;
  bool tanh = false;
  switch (act) {
    case tflite::ActivationFunctionType_NONE: break;
    case tflite::ActivationFunctionType_RELU: lo = 0; break;
    case tflite::ActivationFunctionType_RELU_N1_TO_1: lo = -1; hi = 1; break;
    case tflite::ActivationFunctionType_RELU6: lo = 0; hi = 6; break;
    case tflite::ActivationFunctionType_TANH: tanh = true; break;
    default:
      fail(op_name + " producing " + tensor_label(out) + ": fused activation " +
           std::to_string(static_cast<int>(act)) + " is not supported");
  }
  // A quantized activation saturates at the ends of its integer range.
  if (options_.emulate_saturation) {
    float qlo, qhi;
    const auto *q = t.quantization();
    if (q && q->scale() && q->scale()->size() == 1 && quantized_range(t.type(), &qlo, &qhi)) {
      const float s = q->scale()->Get(0);
      const float zp = (q->zero_point() && q->zero_point()->size() == 1)
                           ? static_cast<float>(q->zero_point()->Get(0)) : 0.0f;
      lo = std::max(lo, s * (qlo - zp));
      hi = std::min(hi, s * (qhi - zp));
    }
  }
  const bool clamp = std::isfinite(lo) || std::isfinite(hi);
  const int core_id = add_layer(tanh || clamp ? name + "/" + core_type : name, core_type, core, inputs);
  Activation a{core_id, 0};
  if (tanh) {
    cv::dnn::LayerParams p;
    a = {add_layer(clamp ? name + "/tanh" : name, "TanH", p, {a}), 0};
  }
  if (clamp) {
    cv::dnn::LayerParams p;
    if (lo == 0 && !std::isfinite(hi)) {
      a = {add_layer(name, "ReLU", p, {a}), 0};
    } else {
      // OpenCV's ReLU6 is a general clip to [min_value, max_value].
      p.set("min_value", std::isfinite(lo) ? lo : -std::numeric_limits<float>::max());
      p.set("max_value", std::isfinite(hi) ? hi : std::numeric_limits<float>::max());
      a = {add_layer(name, "ReLU6", p, {a}), 0};
    }
  }
  produced_[out] = a;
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

void check_positive(const std::string &op, const char *what, int v) {
  if (v <= 0) fail(op + ": " + what + " must be positive, the file says " + std::to_string(v));
}

void Importer::conv(const tflite::Operator &op, bool depthwise, const std::string &op_name) {
  const auto *in = op.inputs();
  if (!in || in->size() < 2 || !op.outputs() || op.outputs()->size() != 1)
    fail(op_name + ": expected (input, filter[, bias]) and one output");
  const int x = in->Get(0), w = in->Get(1), b = in->size() > 2 ? in->Get(2) : -1;
  const int out = op.outputs()->Get(0);
  const std::vector<int> xs = shape_of(x), ws = shape_of(w);
  if (xs.size() != 4 || ws.size() != 4)
    fail(op_name + ": input " + tensor_label(x) + " and filter " + tensor_label(w) +
         " must be 4-D (NHWC, OHWI)");
  if (!is_constant(w))
    fail(op_name + ": filter " + tensor_label(w) + " is not constant; only constant filters are supported");

  int stride_w = 1, stride_h = 1, dil_w = 1, dil_h = 1, multiplier = 1;
  tflite::Padding padding = tflite::Padding_SAME;
  tflite::ActivationFunctionType act = tflite::ActivationFunctionType_NONE;
  if (depthwise) {
    const auto *o = op.builtin_options_as_DepthwiseConv2DOptions();
    if (!o) fail(op_name + ": missing DepthwiseConv2DOptions");
    padding = o->padding(); stride_w = o->stride_w(); stride_h = o->stride_h();
    dil_w = o->dilation_w_factor(); dil_h = o->dilation_h_factor();
    multiplier = o->depth_multiplier(); act = o->fused_activation_function();
  } else {
    const auto *o = op.builtin_options_as_Conv2DOptions();
    if (!o) fail(op_name + ": missing Conv2DOptions");
    padding = o->padding(); stride_w = o->stride_w(); stride_h = o->stride_h();
    dil_w = o->dilation_w_factor(); dil_h = o->dilation_h_factor();
    act = o->fused_activation_function();
  }
  check_positive(op_name, "stride_w", stride_w);
  check_positive(op_name, "stride_h", stride_h);
  check_positive(op_name, "dilation_w_factor", dil_w);
  check_positive(op_name, "dilation_h_factor", dil_h);
  if (padding != tflite::Padding_SAME && padding != tflite::Padding_VALID)
    fail(op_name + ": unknown padding " + std::to_string(static_cast<int>(padding)));

  const int cin = xs[3];
  const cv::Mat &wf = constant(w);
  const int kh = ws[1], kw = ws[2];
  int cout = 0, group = 1;
  cv::Mat blob;
  if (depthwise) {
    // 1HWC (C = cin * multiplier) -> (cin*multiplier) x 1 x H x W, groups = cin.
    if (ws[0] != 1) fail(op_name + ": depthwise filter " + tensor_label(w) + " must be 1xHxWxC");
    cout = ws[3];
    if (multiplier <= 0 && cin > 0) multiplier = cout / cin;  // old files leave it 0
    if (cin <= 0 || cout != cin * multiplier)
      fail(op_name + ": depthwise filter has " + std::to_string(cout) + " channels for " +
           std::to_string(cin) + " input channels and depth multiplier " + std::to_string(multiplier));
    group = cin;
    const int sizes[] = {cout, 1, kh, kw};
    blob.create(4, sizes, CV_32F);
    const float *src = wf.ptr<float>();
    float *dst = blob.ptr<float>();
    for (int o = 0; o < cout; ++o)
      for (int y = 0; y < kh; ++y)
        for (int xx = 0; xx < kw; ++xx) dst[(o * kh + y) * kw + xx] = src[(y * kw + xx) * cout + o];
  } else {
    // OHWI -> OIHW. Fewer filter than input channels means a grouped conv.
    cout = ws[0];
    const int ci = ws[3];
    // cin > 0 first: an input of 0 channels made cin / ci zero, a division
    // by zero below (found by fuzz_tflite_import).
    if (ci <= 0 || cin <= 0 || cin % ci != 0 || cout % (cin / ci) != 0)
      fail(op_name + ": filter " + tensor_label(w) + " has " + std::to_string(ci) +
           " input channels, the input has " + std::to_string(cin));
    group = cin / ci;
    const int sizes[] = {cout, ci, kh, kw};
    blob.create(4, sizes, CV_32F);
    const float *src = wf.ptr<float>();
    float *dst = blob.ptr<float>();
    for (int o = 0; o < cout; ++o)
      for (int y = 0; y < kh; ++y)
        for (int xx = 0; xx < kw; ++xx)
          for (int c = 0; c < ci; ++c)
            dst[((o * ci + c) * kh + y) * kw + xx] = src[((o * kh + y) * kw + xx) * ci + c];
  }

  cv::dnn::LayerParams p;
  p.set("kernel_h", kh);
  p.set("kernel_w", kw);
  p.set("stride_h", stride_h);
  p.set("stride_w", stride_w);
  p.set("dilation_h", dil_h);
  p.set("dilation_w", dil_w);
  p.set("num_output", cout);
  p.set("group", group);
  // OpenCV 4.6's convolution takes equal pads only. Its "SAME" mode puts the
  // odd pixel at the end as TF does, but ignores the dilation; so: equal pads
  // explicitly, odd totals without dilation as "SAME", and the rare dilated
  // odd case through a separate zero Padding layer.
  Activation src = activation(x, op_name);
  const SamePads pads = padding == tflite::Padding_SAME
                            ? same_pads(xs[1], xs[2], kh, kw, stride_h, stride_w, dil_h, dil_w)
                            : SamePads{};
  if (pads.symmetric()) {
    p.set("pad_h", pads.top);
    p.set("pad_w", pads.left);
  } else if (dil_h == 1 && dil_w == 1) {
    p.set("pad_mode", "SAME");
  } else {
    cv::dnn::LayerParams pad;
    const int v[] = {0, 0, 0, 0, pads.top, pads.bottom, pads.left, pads.right};
    pad.set("paddings", cv::dnn::DictValue::arrayInt(v, 8));
    pad.set("value", 0.0f);
    const std::string tname = tensor(out).name() ? tensor(out).name()->str() : "conv";
    src = {add_layer(tname + "/pad", "Padding", pad, {src}), 0};
    p.set("pad_h", 0);
    p.set("pad_w", 0);
  }
  p.blobs.push_back(blob);
  if (b >= 0) {
    if (!is_constant(b)) fail(op_name + ": bias " + tensor_label(b) + " is not constant");
    const cv::Mat &bf = constant(b);
    if (static_cast<int>(bf.total()) != cout)
      fail(op_name + ": bias " + tensor_label(b) + " has " + std::to_string(bf.total()) +
           " values for " + std::to_string(cout) + " output channels");
    p.set("bias_term", true);
    p.blobs.push_back(bf.reshape(1, 1).clone());
  } else {
    p.set("bias_term", false);
  }
  finish_output(out, act, op_name, p, "Convolution", {src});
}

void Importer::pool(const tflite::Operator &op, bool max, const std::string &op_name) {
  if (!op.inputs() || op.inputs()->size() != 1 || !op.outputs() || op.outputs()->size() != 1)
    fail(op_name + ": expected one input and one output");
  const auto *o = op.builtin_options_as_Pool2DOptions();
  if (!o) fail(op_name + ": missing Pool2DOptions");
  check_positive(op_name, "filter_width", o->filter_width());
  check_positive(op_name, "filter_height", o->filter_height());
  check_positive(op_name, "stride_w", o->stride_w());
  check_positive(op_name, "stride_h", o->stride_h());
  cv::dnn::LayerParams p;
  p.set("pool", max ? "max" : "ave");
  p.set("kernel_h", o->filter_height());
  p.set("kernel_w", o->filter_width());
  p.set("stride_h", o->stride_h());
  p.set("stride_w", o->stride_w());
  p.set("pad_mode", o->padding() == tflite::Padding_VALID ? "VALID" : "SAME");
  // TF averages over the real pixels only.
  p.set("ave_pool_padded_area", false);
  const int x = op.inputs()->Get(0);
  finish_output(op.outputs()->Get(0), o->fused_activation_function(), op_name, p, "Pooling",
                {activation(x, op_name)});
}

void Importer::resize(const tflite::Operator &op, bool bilinear, const std::string &op_name) {
  if (!op.inputs() || op.inputs()->size() != 2 || !op.outputs() || op.outputs()->size() != 1)
    fail(op_name + ": expected (input, size) and one output");
  const int x = op.inputs()->Get(0), sz = op.inputs()->Get(1), out = op.outputs()->Get(0);
  const std::vector<int> xs = shape_of(x);
  if (xs.size() != 4) fail(op_name + ": input " + tensor_label(x) + " must be 4-D");
  if (!is_constant(sz) || tensor(sz).type() != tflite::TensorType_INT32)
    fail(op_name + ": the size input " + tensor_label(sz) + " must be a constant INT32 tensor");
  const cv::Mat &s = constant(sz);
  if (s.total() != 2) fail(op_name + ": the size input must hold (height, width)");
  const int oh = static_cast<int>(s.ptr<float>()[0]), ow = static_cast<int>(s.ptr<float>()[1]);
  check_positive(op_name, "output height", oh);
  check_positive(op_name, "output width", ow);
  bool align = false, half = false;
  if (bilinear) {
    if (const auto *o = op.builtin_options_as_ResizeBilinearOptions()) {
      align = o->align_corners();
      half = o->half_pixel_centers();
    }
  } else if (const auto *o = op.builtin_options_as_ResizeNearestNeighborOptions()) {
    align = o->align_corners();
    half = o->half_pixel_centers();
  }
  if (align && half) fail(op_name + ": align_corners and half_pixel_centers cannot both be set");
  cv::dnn::LayerParams p;
  p.set("interpolation", bilinear ? "bilinear" : "nearest");
  p.set("align_corners", align);
  p.set("half_pixel_centers", half);
  // An exact integer zoom keeps the net usable at other input sizes (the
  // file's sizes are only those of its nominal input); otherwise fixed size.
  if (xs[1] > 0 && xs[2] > 0 && oh % xs[1] == 0 && ow % xs[2] == 0 && !align) {
    p.set("zoom_factor_y", oh / xs[1]);
    p.set("zoom_factor_x", ow / xs[2]);
  } else {
    p.set("height", oh);
    p.set("width", ow);
  }
  finish_output(out, tflite::ActivationFunctionType_NONE, op_name, p, "Resize",
                {activation(x, op_name)});
}

int nhwc_axis_to_nchw(int axis, int rank, const std::string &op) {
  if (axis < 0) axis += rank;
  if (rank != 4 || axis < 0 || axis > 3)
    fail(op + ": axis " + std::to_string(axis) + " of a rank-" + std::to_string(rank) +
         " tensor; only 4-D NHWC tensors are supported");
  static constexpr int kMap[] = {0, 2, 3, 1};
  return kMap[axis];
}

void Importer::concat(const tflite::Operator &op, const std::string &op_name) {
  if (!op.inputs() || op.inputs()->size() < 1 || !op.outputs() || op.outputs()->size() != 1)
    fail(op_name + ": expected inputs and one output");
  const auto *o = op.builtin_options_as_ConcatenationOptions();
  if (!o) fail(op_name + ": missing ConcatenationOptions");
  const int out = op.outputs()->Get(0);
  const int axis = nhwc_axis_to_nchw(o->axis(), static_cast<int>(shape_of(out).size()), op_name);
  std::vector<Activation> ins;
  for (int i : *op.inputs()) {
    if (is_constant(i) && !produced_.count(i))
      fail(op_name + ": constant input " + tensor_label(i) + " is not supported");
    ins.push_back(activation(i, op_name));
  }
  cv::dnn::LayerParams p;
  p.set("axis", axis);
  finish_output(out, o->fused_activation_function(), op_name, p, "Concat", ins);
}

void Importer::add(const tflite::Operator &op, const std::string &op_name) {
  if (!op.inputs() || op.inputs()->size() != 2 || !op.outputs() || op.outputs()->size() != 1)
    fail(op_name + ": expected two inputs and one output");
  const int a = op.inputs()->Get(0), b = op.inputs()->Get(1), out = op.outputs()->Get(0);
  if (!produced_.count(a) || !produced_.count(b) || shape_of(a) != shape_of(b))
    fail(op_name + ": only the sum of two computed tensors of the same shape is supported (" +
         tensor_label(a) + ", " + tensor_label(b) + ")");
  const auto *o = op.builtin_options_as_AddOptions();
  cv::dnn::LayerParams p;
  p.set("operation", "sum");
  finish_output(out, o ? o->fused_activation_function() : tflite::ActivationFunctionType_NONE,
                op_name, p, "Eltwise", {activation(a, op_name), activation(b, op_name)});
}

void Importer::unary(const tflite::Operator &op, int code, const std::string &op_name) {
  if (!op.inputs() || op.inputs()->size() != 1 || !op.outputs() || op.outputs()->size() != 1)
    fail(op_name + ": expected one input and one output");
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
  if (!op.inputs() || op.inputs()->size() != 1 || !op.outputs() || op.outputs()->size() != 1)
    fail(op_name + ": expected one input and one output");
  const int x = op.inputs()->Get(0), out = op.outputs()->Get(0);
  if (is_constant(x) && !produced_.count(x)) {
    // Weight dequantisation (8-bit or float16 weights): fold it at load. The
    // folded values then stand for `out`, whose declared shape every reader
    // of `out` trusts, so the two shapes must agree (a fuzzed file had a
    // 19-value input behind a larger output: a read past the values).
    if (shape_of(x) != shape_of(out))
      fail(op_name + ": input " + tensor_label(x) + " and output " + tensor_label(out) +
           " have different shapes");
    constants_[out] = constant(x);
    return;
  }
  // Activations already hold real values in the float net.
  produced_[out] = activation(x, op_name);
}

void Importer::import_operator(int op_index, const tflite::Operator &op) {
  const auto *codes = model_->operator_codes();
  if (!codes || op.opcode_index() >= codes->size())
    fail("operator " + std::to_string(op_index) + " uses operator code " +
         std::to_string(op.opcode_index()) + ", which does not exist");
  const tflite::OperatorCode *oc = codes->Get(op.opcode_index());
  if (!oc) fail("operator " + std::to_string(op_index) + " has no operator code");
  const int code = std::max<int>(oc->deprecated_builtin_code(), oc->builtin_code());
  const std::string name = tflite_operator_name(code);
  std::string op_name = "operator " + std::to_string(op_index) + " (" + name + ")";
  if (code == 32 /* CUSTOM */ && oc->custom_code())
    op_name = "operator " + std::to_string(op_index) + " (CUSTOM '" + oc->custom_code()->str() + "')";
  if (!op.outputs() || op.outputs()->size() == 0) fail(op_name + " has no outputs");
  for (int o : *op.outputs())
    if (o >= 0 && (produced_.count(o) || is_constant(o)))
      fail(op_name + " writes tensor " + tensor_label(o) + " which already has a value");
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
      fail(op_name + " is not supported by gst-pose's TensorFlow Lite importer (supported: "
           "CONV_2D, DEPTHWISE_CONV_2D, CONCATENATION, RESIZE_BILINEAR, RESIZE_NEAREST_NEIGHBOR, "
           "ADD, MAX_POOL_2D, AVERAGE_POOL_2D, RELU, RELU6, RELU_N1_TO_1, LOGISTIC, TANH, "
           "QUANTIZE, DEQUANTIZE)");
  }
}

TfliteTensorInfo describe(const tflite::Tensor &t) {
  TfliteTensorInfo info;
  info.name = t.name() ? t.name()->str() : std::string();
  if (t.shape()) info.shape.assign(t.shape()->begin(), t.shape()->end());
  info.type = type_name(t.type());
  const auto *q = t.quantization();
  if (q && q->scale() && q->scale()->size() >= 1 && t.type() != tflite::TensorType_FLOAT32) {
    info.quantized = true;
    info.scale = q->scale()->Get(0);
    info.zero_point = (q->zero_point() && q->zero_point()->size() >= 1) ? q->zero_point()->Get(0) : 0;
  }
  return info;
}

cv::dnn::Net Importer::run(TfliteModelInfo *info) {
  if (size_ < 8) fail("the file is too small to be a TensorFlow Lite model (" + std::to_string(size_) + " bytes)");
  if (!tflite::ModelBufferHasIdentifier(data_))
    fail("not a TensorFlow Lite model (the flatbuffer identifier 'TFL3' is missing)");
  flatbuffers::Verifier verifier(data_, size_);
  if (!tflite::VerifyModelBuffer(verifier))
    fail("the TensorFlow Lite flatbuffer is corrupt or truncated (verification failed)");
  model_ = tflite::GetModel(data_);
  if (model_->version() != 3)
    fail("TensorFlow Lite schema version " + std::to_string(model_->version()) +
         " is not supported (expected 3)");
  if (!model_->subgraphs() || model_->subgraphs()->size() == 0)
    fail("the model has no subgraph");
  if (model_->subgraphs()->size() > 1)
    fail("the model has " + std::to_string(model_->subgraphs()->size()) +
         " subgraphs; only single-subgraph models are supported");
  graph_ = model_->subgraphs()->Get(0);
  if (!graph_->tensors() || !graph_->operators() || graph_->operators()->size() == 0)
    fail("the model's subgraph has no tensors or no operators");
  if (!graph_->inputs() || graph_->inputs()->size() != 1)
    fail("the model must have exactly one input (an image), it has " +
         std::to_string(graph_->inputs() ? graph_->inputs()->size() : 0));
  if (!graph_->outputs() || graph_->outputs()->size() == 0) fail("the model has no outputs");

  TfliteModelInfo mi;
  mi.description = model_->description() ? model_->description()->str() : std::string();

  // Input: NHWC in the file, NCHW here; a quantized input is dequantised by
  // the first layer so callers feed the values of the file's input type.
  const int in = graph_->inputs()->Get(0);
  const tflite::Tensor &tin = tensor(in);
  mi.input = describe(tin);
  const std::vector<int> ishape = shape_of(in);
  if (ishape.size() != 4 || ishape[0] != 1)
    fail("the input " + tensor_label(in) + " must be 1xHxWxC, it is " + std::to_string(ishape.size()) + "-D");
  if (tin.type() != tflite::TensorType_FLOAT32 && tin.type() != tflite::TensorType_UINT8 &&
      tin.type() != tflite::TensorType_INT8)
    fail("the input " + tensor_label(in) + " has unsupported type " + type_name(tin.type()));
  if (tin.type() != tflite::TensorType_FLOAT32 && !mi.input.quantized)
    fail("the " + type_name(tin.type()) + " input " + tensor_label(in) + " has no quantisation parameters");
  const std::string input_name = mi.input.name.empty() ? "input" : mi.input.name;
  names_.insert(input_name);
  net_.setInputsNames({input_name});
  produced_[in] = {0, 0};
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
  std::vector<std::pair<std::string, int>> counts;
  bool int8_weights = false, quantized_activations = false;
  for (flatbuffers::uoffset_t i = 0; i < graph_->operators()->size(); ++i) {
    const tflite::Operator *op = graph_->operators()->Get(i);
    if (!op) fail("operator " + std::to_string(i) + " is missing");
    import_operator(static_cast<int>(i), *op);
    const auto *oc = model_->operator_codes()->Get(op->opcode_index());
    const std::string n = tflite_operator_name(std::max<int>(oc->deprecated_builtin_code(), oc->builtin_code()));
    auto it = std::find_if(counts.begin(), counts.end(), [&](auto &c) { return c.first == n; });
    if (it == counts.end()) counts.emplace_back(n, 1); else ++it->second;
  }
  for (flatbuffers::uoffset_t i = 0; i < graph_->tensors()->size(); ++i) {
    const tflite::Tensor *t = graph_->tensors()->Get(i);
    const bool integer = t->type() == tflite::TensorType_UINT8 || t->type() == tflite::TensorType_INT8 ||
                         t->type() == tflite::TensorType_FLOAT16;
    if (!integer) continue;
    if (is_constant(static_cast<int>(i))) int8_weights = true; else quantized_activations = true;
  }
  mi.kind = quantized_activations ? TfliteModelKind::kFullyQuantized
            : int8_weights        ? TfliteModelKind::kWeightQuantized
                                  : TfliteModelKind::kFloat;
  mi.operators = counts;

  // Outputs: one is the result; several (heatmaps and PAFs split) are
  // concatenated along channels, fewer channels first, as OpenPose-style
  // models put the part heatmaps before the (twice as many) PAF channels.
  std::vector<int> outs(graph_->outputs()->begin(), graph_->outputs()->end());
  for (int o : outs) {
    mi.outputs.push_back(describe(tensor(o)));
    if (!produced_.count(o)) fail("the output " + tensor_label(o) + " is not computed by any operator");
    if (shape_of(o).size() != 4) fail("the output " + tensor_label(o) + " must be 4-D NHWC");
  }
  Activation result = produced_[outs[0]];
  std::string result_name = net_.getLayer(result.layer_id)->name;
  mi.output_channels = shape_of(outs[0])[3];
  if (outs.size() > 1) {
    std::stable_sort(outs.begin(), outs.end(),
                     [&](int a, int b) { return shape_of(a)[3] < shape_of(b)[3]; });
    std::vector<Activation> ins;
    mi.output_channels = 0;
    for (int o : outs) {
      const std::vector<int> s = shape_of(o), s0 = shape_of(outs[0]);
      if (s[1] != s0[1] || s[2] != s0[2])
        fail("the outputs " + tensor_label(outs[0]) + " and " + tensor_label(o) +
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
    if (!data) throw ImportError("no data");
    Importer importer(static_cast<const std::uint8_t *>(data), size, options);
    cv::dnn::Net net = importer.run(info);
    if (error) error->clear();
    return net;
  } catch (const ImportError &e) {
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
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    if (error) *error = "cannot open TensorFlow Lite model '" + path + "'";
    return cv::dnn::Net();
  }
  // flatbuffers needs the bytes 8-aligned for its scalar reads; a vector of
  // uint64_t gives that.
  f.seekg(0, std::ios::end);
  const std::streamoff len = f.tellg();
  f.seekg(0, std::ios::beg);
  if (len < 0 || static_cast<std::uint64_t>(len) > (std::uint64_t{1} << 31)) {
    if (error) *error = "TensorFlow Lite model '" + path + "' cannot be read or is over 2 GiB";
    return cv::dnn::Net();
  }
  std::vector<std::uint64_t> storage((static_cast<std::size_t>(len) + 7) / 8);
  if (len > 0 && !f.read(reinterpret_cast<char *>(storage.data()), len)) {
    if (error) *error = "cannot read TensorFlow Lite model '" + path + "'";
    return cv::dnn::Net();
  }
  std::string detail;
  cv::dnn::Net net = read_tflite_net_from_buffer(storage.data(), static_cast<std::size_t>(len), info,
                                                 &detail, options);
  if (error) *error = net.empty() ? "TensorFlow Lite model '" + path + "': " + detail : std::string();
  return net;
}

cv::dnn::Net read_tflite_net(const std::string &path, std::string *error) {
  return read_tflite_net(path, nullptr, error);
}

}  // namespace pose
