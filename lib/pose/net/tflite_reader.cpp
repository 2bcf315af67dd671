// The TensorFlow Lite file reader shared by the two importers (tflite_reader.h).
#include "pose/net/tflite_reader.h"

#include "pose/io/regular_file.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace pose::tflite_detail {
namespace {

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
bool integer_range(tflite::TensorType t, float *lo, float *hi) {
  switch (t) {
    case tflite::TensorType_UINT8:
      *lo = 0;
      *hi = 255;
      return true;
    case tflite::TensorType_INT8:
      *lo = -128;
      *hi = 127;
      return true;
    case tflite::TensorType_INT16:
      *lo = -32768;
      *hi = 32767;
      return true;
    default:
      return false;
  }
}

void check_positive(const std::string &op, const char *what, int v) {
  if (v <= 0) fail(op + ": " + what + " must be positive, the file says " + std::to_string(v));
}

// The zero points of `q`, copied byte-wise: the flatbuffers verifier checks a
// vector's 4-byte length prefix but not that its int64 elements are 8-byte
// aligned, so a hostile file can place them where Vector<int64_t>::Get would
// be a misaligned load (UBSan; found by fuzz_tflite_import).
std::vector<std::int64_t> zero_points_of(const tflite::QuantizationParameters *q) {
  std::vector<std::int64_t> zeros;
  if (!q || !q->zero_point()) return zeros;
  zeros.resize(q->zero_point()->size());
  if (!zeros.empty())
    std::memcpy(zeros.data(), q->zero_point()->Data(), zeros.size() * sizeof(std::int64_t));
  return zeros;
}

TfliteTensorInfo describe_tensor(const tflite::Tensor &t) {
  TfliteTensorInfo info;
  info.name = t.name() ? t.name()->str() : std::string();
  if (t.shape()) info.shape.assign(t.shape()->begin(), t.shape()->end());
  info.type = type_name(t.type());
  const auto *q = t.quantization();
  if (q && q->scale() && q->scale()->size() >= 1 && t.type() != tflite::TensorType_FLOAT32) {
    info.quantized = true;
    info.scale = q->scale()->Get(0);
    const std::vector<std::int64_t> zeros = zero_points_of(q);
    info.zero_point = zeros.empty() ? 0 : zeros[0];
  }
  return info;
}

}  // namespace

const char *const kSupportedOperators =
    "CONV_2D, DEPTHWISE_CONV_2D, CONCATENATION, RESIZE_BILINEAR, RESIZE_NEAREST_NEIGHBOR, "
    "ADD, MAX_POOL_2D, AVERAGE_POOL_2D, RELU, RELU6, RELU_N1_TO_1, LOGISTIC, TANH, "
    "QUANTIZE, DEQUANTIZE";

void fail(const std::string &msg) { throw TfliteError(msg); }

std::vector<std::uint64_t> read_model_file(const std::string &path, std::size_t *size) {
  std::string bytes, why;
  if (!read_regular_file(path, &bytes, &why, std::uint64_t{1} << 31))
    fail("TensorFlow Lite model: " + why);
  // In 8-byte words: the flatbuffer's 64-bit fields stay aligned.
  std::vector<std::uint64_t> storage((bytes.size() + 7) / 8);
  if (!bytes.empty()) std::memcpy(storage.data(), bytes.data(), bytes.size());
  *size = bytes.size();
  return storage;
}

void expect_arity(const tflite::Operator &op, std::size_t min_inputs, std::size_t max_inputs,
                  const std::string &label, const char *what) {
  if (!op.inputs() || op.inputs()->size() < min_inputs || op.inputs()->size() > max_inputs ||
      !op.outputs() || op.outputs()->size() != 1)
    fail(label + ": expected " + what);
}

TfliteFile::TfliteFile(const std::uint8_t *data, std::size_t size) : data_(data), size_(size) {
  if (!data_) fail("no data");
  if (size_ < 8)
    fail("the file is too small to be a TensorFlow Lite model (" + std::to_string(size_) +
         " bytes)");
  if (!tflite::ModelBufferHasIdentifier(data_))
    fail("not a TensorFlow Lite model (the flatbuffer identifier 'TFL3' is missing)");
  flatbuffers::Verifier verifier(data_, size_);
  if (!tflite::VerifyModelBuffer(verifier))
    fail("the TensorFlow Lite flatbuffer is corrupt or truncated (verification failed)");
  model_ = tflite::GetModel(data_);
  if (model_->version() != 3)
    fail("TensorFlow Lite schema version " + std::to_string(model_->version()) +
         " is not supported (expected 3)");
  if (!model_->subgraphs() || model_->subgraphs()->size() == 0) fail("the model has no subgraph");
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

  const int in = input_tensor();
  const tflite::Tensor &tin = tensor(in);
  const std::vector<int> ishape = shape_of(in);
  if (ishape.size() != 4 || ishape[0] != 1)
    fail("the input " + tensor_label(in) + " must be 1xHxWxC, it is " +
         std::to_string(ishape.size()) + "-D");
  if (tin.type() != tflite::TensorType_FLOAT32 && tin.type() != tflite::TensorType_UINT8 &&
      tin.type() != tflite::TensorType_INT8)
    fail("the input " + tensor_label(in) + " has unsupported type " + type_name(tin.type()));
  if (tin.type() != tflite::TensorType_FLOAT32 && !describe_tensor(tin).quantized)
    fail("the " + type_name(tin.type()) + " input " + tensor_label(in) +
         " has no quantisation parameters");
}

std::vector<int> TfliteFile::output_tensors() const {
  return std::vector<int>(graph_->outputs()->begin(), graph_->outputs()->end());
}

const tflite::Tensor &TfliteFile::tensor(int index) const {
  const auto *tensors = graph_->tensors();
  if (!tensors || index < 0 || static_cast<flatbuffers::uoffset_t>(index) >= tensors->size())
    fail("tensor index " + std::to_string(index) + " is out of range");
  const tflite::Tensor *t = tensors->Get(index);
  if (!t) fail("tensor " + std::to_string(index) + " is missing");
  return *t;
}

std::string TfliteFile::tensor_label(int index) const {
  const tflite::Tensor &t = tensor(index);
  std::string name = t.name() ? t.name()->str() : std::string();
  return name.empty() ? "#" + std::to_string(index)
                      : "'" + name + "' (#" + std::to_string(index) + ")";
}

std::string TfliteFile::tensor_name(int index) const {
  const tflite::Tensor &t = tensor(index);
  return t.name() && t.name()->size() ? t.name()->str() : "#" + std::to_string(index);
}

std::vector<int> TfliteFile::shape_of(int index) const {
  const tflite::Tensor &t = tensor(index);
  std::vector<int> shape;
  if (t.shape())
    for (int d : *t.shape()) {
      if (d < 0) fail("tensor " + tensor_label(index) + " has a dynamic dimension");
      shape.push_back(d);
    }
  return shape;
}

bool TfliteFile::is_constant(int index) const {
  if (constants_.count(index)) return true;
  const tflite::Tensor &t = tensor(index);
  if (t.buffer() == 0 || !model_->buffers() || t.buffer() >= model_->buffers()->size())
    return false;
  const tflite::Buffer *b = model_->buffers()->Get(t.buffer());
  return b && b->data() && b->data()->size() > 0;
}

void TfliteFile::alias_constant(int out, int in) {
  // The folded values then stand for `out`, whose declared shape every reader
  // of `out` trusts, so the two shapes must agree (a fuzzed file had a
  // 19-value input behind a larger output: a read past the values).
  if (shape_of(in) != shape_of(out))
    fail("DEQUANTIZE: input " + tensor_label(in) + " and output " + tensor_label(out) +
         " have different shapes");
  const cv::Mat &m = constant(in);
  if (constant_was_quantized(in)) quantized_constants_.insert(out);
  constants_[out] = m;
}

bool TfliteFile::constant_was_quantized(int index) {
  constant(index);
  return quantized_constants_.count(index) > 0;
}

const cv::Mat &TfliteFile::constant(int index) {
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
    zeros = zero_points_of(q);
    qdim = q->quantized_dimension();
  }
  const bool integer =
      t.type() != tflite::TensorType_FLOAT32 && t.type() != tflite::TensorType_FLOAT16;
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
      case tflite::TensorType_FLOAT32:
        std::memcpy(&v, p, 4);
        break;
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
      case tflite::TensorType_UINT8:
        v = *p;
        break;
      case tflite::TensorType_INT8:
        v = static_cast<std::int8_t>(*p);
        break;
      default:
        break;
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
  if (t.type() == tflite::TensorType_UINT8 || t.type() == tflite::TensorType_INT8)
    quantized_constants_.insert(index);
  return constants_.emplace(index, out).first->second;
}

bool TfliteFile::quantized_range(int index, float *lo, float *hi) const {
  const tflite::Tensor &t = tensor(index);
  float qlo, qhi;
  const auto *q = t.quantization();
  if (!q || !q->scale() || q->scale()->size() != 1 || !integer_range(t.type(), &qlo, &qhi))
    return false;
  const float s = q->scale()->Get(0);
  const std::vector<std::int64_t> zeros = zero_points_of(q);
  const float zp = zeros.size() == 1 ? static_cast<float>(zeros[0]) : 0.0f;
  *lo = s * (qlo - zp);
  *hi = s * (qhi - zp);
  return true;
}

const tflite::Operator &TfliteFile::op(int index) const {
  const tflite::Operator *op = graph_->operators()->Get(index);
  if (!op) fail("operator " + std::to_string(index) + " is missing");
  return *op;
}

int TfliteFile::operator_code(int index, std::string *label) const {
  const tflite::Operator &o = op(index);
  const auto *codes = model_->operator_codes();
  if (!codes || o.opcode_index() >= codes->size())
    fail("operator " + std::to_string(index) + " uses operator code " +
         std::to_string(o.opcode_index()) + ", which does not exist");
  const tflite::OperatorCode *oc = codes->Get(o.opcode_index());
  if (!oc) fail("operator " + std::to_string(index) + " has no operator code");
  // Old files use the byte field only, newer ones the int field: the larger.
  const int code = std::max<int>(oc->deprecated_builtin_code(), oc->builtin_code());
  *label = "operator " + std::to_string(index) + " (" + tflite_operator_name(code) + ")";
  if (code == kCustom && oc->custom_code())
    *label = "operator " + std::to_string(index) + " (CUSTOM '" + oc->custom_code()->str() + "')";
  if (!o.outputs() || o.outputs()->size() == 0) fail(*label + " has no outputs");
  return code;
}

void TfliteFile::check_outputs_fresh(const tflite::Operator &o, const std::string &label,
                                     const std::set<int> &produced) const {
  for (int out : *o.outputs())
    if (out >= 0 && (produced.count(out) || is_constant(out)))
      fail(label + " writes tensor " + tensor_label(out) + " which already has a value");
}

ConvParams TfliteFile::conv_params(const tflite::Operator &op, bool depthwise,
                                   const std::string &label) {
  expect_arity(op, 2, 3, label, "(input, filter[, bias]) and one output");
  const auto *in = op.inputs();
  const int x = in->Get(0), w = in->Get(1), b = in->size() > 2 ? in->Get(2) : -1;
  ConvParams p;
  p.input = x;
  p.output = op.outputs()->Get(0);
  const std::vector<int> xs = shape_of(x), ws = shape_of(w);
  if (xs.size() != 4 || ws.size() != 4)
    fail(label + ": input " + tensor_label(x) + " and filter " + tensor_label(w) +
         " must be 4-D (NHWC, OHWI)");
  if (!is_constant(w))
    fail(label + ": filter " + tensor_label(w) +
         " is not constant; only constant filters are supported");

  int multiplier = 1;
  tflite::Padding padding = tflite::Padding_SAME;
  if (depthwise) {
    const auto *o = op.builtin_options_as_DepthwiseConv2DOptions();
    if (!o) fail(label + ": missing DepthwiseConv2DOptions");
    padding = o->padding();
    p.stride_w = o->stride_w();
    p.stride_h = o->stride_h();
    p.dilation_w = o->dilation_w_factor();
    p.dilation_h = o->dilation_h_factor();
    multiplier = o->depth_multiplier();
    p.activation = o->fused_activation_function();
  } else {
    const auto *o = op.builtin_options_as_Conv2DOptions();
    if (!o) fail(label + ": missing Conv2DOptions");
    padding = o->padding();
    p.stride_w = o->stride_w();
    p.stride_h = o->stride_h();
    p.dilation_w = o->dilation_w_factor();
    p.dilation_h = o->dilation_h_factor();
    p.activation = o->fused_activation_function();
  }
  check_positive(label, "stride_w", p.stride_w);
  check_positive(label, "stride_h", p.stride_h);
  check_positive(label, "dilation_w_factor", p.dilation_w);
  check_positive(label, "dilation_h_factor", p.dilation_h);
  if (padding != tflite::Padding_SAME && padding != tflite::Padding_VALID)
    fail(label + ": unknown padding " + std::to_string(static_cast<int>(padding)));
  p.same = padding == tflite::Padding_SAME;

  const int cin = xs[3];
  const cv::Mat &wf = constant(w);
  p.weights_quantized = constant_was_quantized(w);
  const int kh = ws[1], kw = ws[2];
  p.kernel_h = kh;
  p.kernel_w = kw;
  check_positive(label, "filter height", kh);
  check_positive(label, "filter width", kw);
  const float *src = wf.ptr<float>();
  if (depthwise) {
    // 1HWC (C = cin * multiplier) -> (cin*multiplier) x 1 x H x W, groups = cin.
    if (ws[0] != 1) fail(label + ": depthwise filter " + tensor_label(w) + " must be 1xHxWxC");
    const int cout = ws[3];
    if (multiplier <= 0 && cin > 0) multiplier = cout / cin;  // old files leave it 0
    // 64-bit product: a hostile multiplier overflowed int (found by fuzz_tflite_import).
    if (cin <= 0 || multiplier <= 0 ||
        static_cast<std::int64_t>(cout) != static_cast<std::int64_t>(cin) * multiplier)
      fail(label + ": depthwise filter has " + std::to_string(cout) + " channels for " +
           std::to_string(cin) + " input channels and depth multiplier " +
           std::to_string(multiplier));
    p.out_channels = cout;
    p.groups = cin;
    p.weights.resize(static_cast<std::size_t>(cout) * kh * kw);
    for (int o = 0; o < cout; ++o)
      for (int y = 0; y < kh; ++y)
        for (int xx = 0; xx < kw; ++xx)
          p.weights[(static_cast<std::size_t>(o) * kh + y) * kw + xx] =
              src[(static_cast<std::size_t>(y) * kw + xx) * cout + o];
  } else {
    // OHWI -> OIHW. Fewer filter than input channels means a grouped conv.
    const int cout = ws[0], ci = ws[3];
    // cin > 0 first: an input of 0 channels made cin / ci zero, a division
    // by zero below (found by fuzz_tflite_import).
    if (ci <= 0 || cin <= 0 || cin % ci != 0 || cout % (cin / ci) != 0)
      fail(label + ": filter " + tensor_label(w) + " has " + std::to_string(ci) +
           " input channels, the input has " + std::to_string(cin));
    p.out_channels = cout;
    p.groups = cin / ci;
    p.weights.resize(static_cast<std::size_t>(cout) * ci * kh * kw);
    for (int o = 0; o < cout; ++o)
      for (int y = 0; y < kh; ++y)
        for (int xx = 0; xx < kw; ++xx)
          for (int c = 0; c < ci; ++c)
            p.weights[((static_cast<std::size_t>(o) * ci + c) * kh + y) * kw + xx] =
                src[((static_cast<std::size_t>(o) * kh + y) * kw + xx) * ci + c];
  }
  if (b >= 0) {
    if (!is_constant(b)) fail(label + ": bias " + tensor_label(b) + " is not constant");
    const cv::Mat &bf = constant(b);
    if (static_cast<int>(bf.total()) != p.out_channels)
      fail(label + ": bias " + tensor_label(b) + " has " + std::to_string(bf.total()) +
           " values for " + std::to_string(p.out_channels) + " output channels");
    p.bias.assign(bf.ptr<float>(), bf.ptr<float>() + bf.total());
  }
  return p;
}

PoolParams TfliteFile::pool_params(const tflite::Operator &op, const std::string &label) const {
  expect_arity(op, 1, 1, label, "one input and one output");
  const auto *o = op.builtin_options_as_Pool2DOptions();
  if (!o) fail(label + ": missing Pool2DOptions");
  check_positive(label, "filter_width", o->filter_width());
  check_positive(label, "filter_height", o->filter_height());
  check_positive(label, "stride_w", o->stride_w());
  check_positive(label, "stride_h", o->stride_h());
  PoolParams p;
  p.kernel_h = o->filter_height();
  p.kernel_w = o->filter_width();
  p.stride_h = o->stride_h();
  p.stride_w = o->stride_w();
  p.same = o->padding() != tflite::Padding_VALID;
  p.activation = o->fused_activation_function();
  return p;
}

ResizeParams TfliteFile::resize_params(const tflite::Operator &op, bool bilinear,
                                       const std::string &label) {
  expect_arity(op, 2, 2, label, "(input, size) and one output");
  const int x = op.inputs()->Get(0), sz = op.inputs()->Get(1);
  const std::vector<int> xs = shape_of(x);
  if (xs.size() != 4) fail(label + ": input " + tensor_label(x) + " must be 4-D");
  if (!is_constant(sz) || tensor(sz).type() != tflite::TensorType_INT32)
    fail(label + ": the size input " + tensor_label(sz) + " must be a constant INT32 tensor");
  const cv::Mat &s = constant(sz);
  if (s.total() != 2) fail(label + ": the size input must hold (height, width)");
  ResizeParams p;
  p.out_h = static_cast<int>(s.ptr<float>()[0]);
  p.out_w = static_cast<int>(s.ptr<float>()[1]);
  check_positive(label, "output height", p.out_h);
  check_positive(label, "output width", p.out_w);
  if (bilinear) {
    if (const auto *o = op.builtin_options_as_ResizeBilinearOptions()) {
      p.align_corners = o->align_corners();
      p.half_pixel_centers = o->half_pixel_centers();
    }
  } else if (const auto *o = op.builtin_options_as_ResizeNearestNeighborOptions()) {
    p.align_corners = o->align_corners();
    p.half_pixel_centers = o->half_pixel_centers();
  }
  if (p.align_corners && p.half_pixel_centers)
    fail(label + ": align_corners and half_pixel_centers cannot both be set");
  if (xs[1] > 0 && xs[2] > 0 && p.out_h % xs[1] == 0 && p.out_w % xs[2] == 0) {
    p.zoom_h = p.out_h / xs[1];
    p.zoom_w = p.out_w / xs[2];
  }
  return p;
}

int TfliteFile::concat_axis_nchw(const tflite::Operator &op, const std::string &label) const {
  if (!op.inputs() || op.inputs()->size() < 1 || !op.outputs() || op.outputs()->size() != 1)
    fail(label + ": expected inputs and one output");
  const auto *o = op.builtin_options_as_ConcatenationOptions();
  if (!o) fail(label + ": missing ConcatenationOptions");
  const int rank = static_cast<int>(shape_of(op.outputs()->Get(0)).size());
  int axis = o->axis();
  if (axis < 0) axis += rank;
  if (rank != 4 || axis < 0 || axis > 3)
    fail(label + ": axis " + std::to_string(axis) + " of a rank-" + std::to_string(rank) +
         " tensor; only 4-D NHWC tensors are supported");
  static constexpr int kMap[] = {0, 2, 3, 1};
  return kMap[axis];
}

OutputClamp TfliteFile::output_clamp(int out, tflite::ActivationFunctionType act,
                                     bool emulate_saturation, const std::string &label) const {
  OutputClamp c;
  switch (act) {
    case tflite::ActivationFunctionType_NONE:
      break;
    case tflite::ActivationFunctionType_RELU:
      c.lo = 0;
      break;
    case tflite::ActivationFunctionType_RELU_N1_TO_1:
      c.lo = -1;
      c.hi = 1;
      break;
    case tflite::ActivationFunctionType_RELU6:
      c.lo = 0;
      c.hi = 6;
      break;
    case tflite::ActivationFunctionType_TANH:
      c.tanh = true;
      break;
    default:
      fail(label + " producing " + tensor_label(out) + ": fused activation " +
           std::to_string(static_cast<int>(act)) + " is not supported");
  }
  // A quantized activation saturates at the ends of its integer range.
  float qlo, qhi;
  if (emulate_saturation && quantized_range(out, &qlo, &qhi)) {
    c.lo = std::max(c.lo, qlo);
    c.hi = std::min(c.hi, qhi);
  }
  return c;
}

void TfliteFile::describe(TfliteModelInfo *info) const {
  info->description = model_->description() ? model_->description()->str() : std::string();
  info->input = describe_tensor(tensor(input_tensor()));
  info->outputs.clear();
  for (int o : output_tensors()) info->outputs.push_back(describe_tensor(tensor(o)));
  std::vector<std::pair<std::string, int>> counts;
  for (int i = 0; i < operator_count(); ++i) {
    std::string label;
    const std::string n = tflite_operator_name(operator_code(i, &label));
    auto it = std::find_if(counts.begin(), counts.end(), [&](auto &c) { return c.first == n; });
    if (it == counts.end())
      counts.emplace_back(n, 1);
    else
      ++it->second;
  }
  info->operators = counts;
  bool int8_weights = false, quantized_activations = false;
  for (flatbuffers::uoffset_t i = 0; i < graph_->tensors()->size(); ++i) {
    const tflite::Tensor *t = graph_->tensors()->Get(i);
    if (!t) continue;
    const bool integer = t->type() == tflite::TensorType_UINT8 ||
                         t->type() == tflite::TensorType_INT8 ||
                         t->type() == tflite::TensorType_FLOAT16;
    if (!integer) continue;
    if (is_constant(static_cast<int>(i)))
      int8_weights = true;
    else
      quantized_activations = true;
  }
  info->kind = quantized_activations ? TfliteModelKind::kFullyQuantized
               : int8_weights        ? TfliteModelKind::kWeightQuantized
                                     : TfliteModelKind::kFloat;
}

}  // namespace pose::tflite_detail

namespace pose {

const char *tflite_model_kind_name(TfliteModelKind kind) {
  switch (kind) {
    case TfliteModelKind::kFloat:
      return "float";
    case TfliteModelKind::kWeightQuantized:
      return "weight-quantized";
    case TfliteModelKind::kFullyQuantized:
      return "fully-quantized";
  }
  return "unknown";
}

std::string tflite_operator_name(int builtin_code) {
  const auto code = static_cast<tflite::BuiltinOperator>(builtin_code);
  const char *name =
      flatbuffers::IsOutRange(code, tflite::BuiltinOperator_MIN, tflite::BuiltinOperator_MAX)
          ? ""
          : tflite::EnumNameBuiltinOperator(code);
  if (name && *name) return name;
  return "BUILTIN_" + std::to_string(builtin_code);
}

}  // namespace pose
