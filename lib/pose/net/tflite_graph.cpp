// TensorFlow Lite -> pose::net::Graph (tflite_graph.h). The file is read with
// the reader read_tflite_net() uses; this file only maps operators to nodes.
#include "pose/net/tflite_graph.h"

#include <algorithm>
#include <cfloat>
#include <map>
#include <set>

#include "pose/net/tflite_reader.h"

namespace pose::net {
namespace {

using namespace pose::tflite_detail;  // NOLINT: the reader is this file's vocabulary

// What a computed tensor is in the graph, and the bounds its values are known
// to lie in (a clamp inside them is a no-op and is left out).
struct Value {
  int node = -1;
  float lo = -kInf, hi = kInf;
};

class GraphBuilder {
 public:
  GraphBuilder(const std::uint8_t *data, std::size_t size, const TfliteImportOptions &options)
      : file_(data, size), options_(options) {}

  void run(Graph *graph, TfliteModelInfo *info);

 private:
  const Value &value(int tensor, const std::string &label) const;
  int add(Node node) { return graph_.add(std::move(node)); }
  // Records `out` as computed by `node` (whose op takes a fused activation
  // when `fusable`), applying the fused activation and the saturation clamp.
  void finish(int out, Node node, bool fusable, tflite::ActivationFunctionType act,
              const std::string &label, float in_lo = -kInf, float in_hi = kInf);
  void import_operator(int index);
  void conv(const tflite::Operator &op, bool depthwise, const std::string &label);
  void pool(const tflite::Operator &op, bool max, const std::string &label);
  void resize(const tflite::Operator &op, bool bilinear, const std::string &label);
  void concat(const tflite::Operator &op, const std::string &label);
  void add_op(const tflite::Operator &op, const std::string &label);
  void unary(const tflite::Operator &op, int code, const std::string &label);
  void dequantize(const tflite::Operator &op, const std::string &label);
  QuantRange range_of(int tensor) const;

  TfliteFile file_;
  TfliteImportOptions options_;
  Graph graph_;
  std::map<int, Value> values_;
  std::set<int> produced_;
  bool input_range_known_ = true;  // false with kReal: the file's input range is not the real one
};

const Value &GraphBuilder::value(int tensor, const std::string &label) const {
  auto it = values_.find(tensor);
  if (it == values_.end())
    fail(label + ": input tensor " + file_.tensor_label(tensor) +
         " is neither the graph input nor produced by an earlier operator");
  return it->second;
}

QuantRange GraphBuilder::range_of(int tensor) const {
  QuantRange r;
  if (tensor == file_.input_tensor() && !input_range_known_) return r;
  if (file_.quantized_range(tensor, &r.lo, &r.hi)) {
    r.valid = true;
    r.levels = 256;
  }
  return r;
}

Activation clip_activation(const OutputClamp &c) {
  if (c.lo == 0 && c.hi == kInf) return Activation::relu();
  return Activation::clip(c.lo > -kInf ? c.lo : -FLT_MAX, c.hi < kInf ? c.hi : FLT_MAX);
}

void GraphBuilder::finish(int out, Node node, bool fusable, tflite::ActivationFunctionType act,
                          const std::string &label, float in_lo, float in_hi) {
  const OutputClamp c = file_.output_clamp(out, act, options_.emulate_saturation, label);
  const std::string name = file_.tensor_name(out);
  node.name = name;
  // A clamp is a no-op when the values already lie inside it.
  const bool clamp =
      c.clamps() && !(c.tanh ? (c.lo <= -1 && c.hi >= 1) : (c.lo <= in_lo && c.hi >= in_hi));
  Value v;
  if (c.tanh) {
    if (fusable) {
      node.activation = {ActivationKind::kTanh};
    } else {
      const int id = add(std::move(node));
      node = Node{};
      node.op = OpKind::kActivation;
      node.name = name + "/tanh";
      node.inputs = {id};
      node.activation = {ActivationKind::kTanh};
    }
    v.lo = -1;
    v.hi = 1;
    if (clamp) {
      const int id = add(std::move(node));
      node = Node{};
      node.op = OpKind::kActivation;
      node.name = name + "/clip";
      node.inputs = {id};
      node.activation = clip_activation(c);
    }
  } else if (clamp) {
    if (fusable) {
      node.activation = clip_activation(c);
    } else {
      const int id = add(std::move(node));
      node = Node{};
      node.op = OpKind::kActivation;
      node.name = name + "/clip";
      node.inputs = {id};
      node.activation = clip_activation(c);
    }
  } else {
    v.lo = in_lo;
    v.hi = in_hi;
  }
  if (clamp) {
    v.lo = std::max(v.lo, c.lo);
    v.hi = std::min(v.hi, c.hi);
  }
  node.output_range = range_of(out);
  v.node = add(std::move(node));
  values_[out] = v;
  produced_.insert(out);
}

void GraphBuilder::conv(const tflite::Operator &op, bool depthwise, const std::string &label) {
  ConvParams c = file_.conv_params(op, depthwise, label);
  Node n;
  n.op = OpKind::kConvolution;
  n.inputs = {value(c.input, label).node};
  n.channels = c.out_channels;
  n.kernel_h = c.kernel_h;
  n.kernel_w = c.kernel_w;
  n.stride_h = c.stride_h;
  n.stride_w = c.stride_w;
  n.dilation_h = c.dilation_h;
  n.dilation_w = c.dilation_w;
  n.pad_mode = c.same ? PadMode::kSameUpper : PadMode::kValid;
  n.groups = c.groups;
  n.weights = std::move(c.weights);
  n.bias = std::move(c.bias);
  n.weights_were_quantized = c.weights_quantized;
  n.input_range = range_of(c.input);
  finish(c.output, std::move(n), true, c.activation, label);
}

void GraphBuilder::pool(const tflite::Operator &op, bool max, const std::string &label) {
  const PoolParams p = file_.pool_params(op, label);
  const Value &in = value(op.inputs()->Get(0), label);
  Node n;
  n.op = max ? OpKind::kMaxPool : OpKind::kAvgPool;
  n.inputs = {in.node};
  n.kernel_h = p.kernel_h;
  n.kernel_w = p.kernel_w;
  n.stride_h = p.stride_h;
  n.stride_w = p.stride_w;
  n.pad_mode = p.same ? PadMode::kSameUpper : PadMode::kValid;
  finish(op.outputs()->Get(0), std::move(n), false, p.activation, label, in.lo, in.hi);
}

void GraphBuilder::resize(const tflite::Operator &op, bool bilinear, const std::string &label) {
  const ResizeParams r = file_.resize_params(op, bilinear, label);
  const int x = op.inputs()->Get(0);
  const Value &in = value(x, label);
  Node n;
  n.op = OpKind::kResize;
  n.inputs = {in.node};
  n.bilinear = bilinear;
  if (r.zoom_h > 0) {
    // A whole zoom keeps the graph usable at other input sizes.
    n.zoom_h = r.zoom_h;
    n.zoom_w = r.zoom_w;
  } else {
    n.out_h = r.out_h;
    n.out_w = r.out_w;
  }
  n.coordinates = r.align_corners        ? ResizeCoordinates::kAlignCorners
                  : r.half_pixel_centers ? ResizeCoordinates::kHalfPixel
                                         : ResizeCoordinates::kAsymmetric;
  finish(op.outputs()->Get(0), std::move(n), false, tflite::ActivationFunctionType_NONE, label,
         in.lo, in.hi);
}

void GraphBuilder::concat(const tflite::Operator &op, const std::string &label) {
  const int axis = file_.concat_axis_nchw(op, label);
  if (axis != 1)
    fail(label + ": concatenates along NHWC axis " + std::to_string(axis == 0 ? 0 : axis - 1) +
         "; the graph representation joins channels only");
  Node n;
  n.op = OpKind::kConcat;
  float lo = kInf, hi = -kInf;
  for (int i : *op.inputs()) {
    if (file_.is_constant(i) && !produced_.count(i))
      fail(label + ": constant input " + file_.tensor_label(i) + " is not supported");
    const Value &v = value(i, label);
    n.inputs.push_back(v.node);
    lo = std::min(lo, v.lo);
    hi = std::max(hi, v.hi);
  }
  const auto *o = op.builtin_options_as_ConcatenationOptions();
  finish(op.outputs()->Get(0), std::move(n), false, o->fused_activation_function(), label, lo, hi);
}

void GraphBuilder::add_op(const tflite::Operator &op, const std::string &label) {
  expect_arity(op, 2, 2, label, "two inputs and one output");
  const int a = op.inputs()->Get(0), b = op.inputs()->Get(1);
  if (!produced_.count(a) || !produced_.count(b) || file_.shape_of(a) != file_.shape_of(b))
    fail(label + ": only the sum of two computed tensors of the same shape is supported (" +
         file_.tensor_label(a) + ", " + file_.tensor_label(b) + ")");
  Node n;
  n.op = OpKind::kAdd;
  n.inputs = {value(a, label).node, value(b, label).node};
  const auto *o = op.builtin_options_as_AddOptions();
  finish(op.outputs()->Get(0), std::move(n), true,
         o ? o->fused_activation_function() : tflite::ActivationFunctionType_NONE, label);
}

void GraphBuilder::unary(const tflite::Operator &op, int code, const std::string &label) {
  expect_arity(op, 1, 1, label, "one input and one output");
  const int x = op.inputs()->Get(0), out = op.outputs()->Get(0);
  const Value in = value(x, label);
  // The operator as a fused activation of an identity: RELU -> RELU, ...
  tflite::ActivationFunctionType act = tflite::ActivationFunctionType_NONE;
  Node n;
  n.op = OpKind::kActivation;
  n.inputs = {in.node};
  switch (code) {
    case kRelu:
      n.activation = Activation::relu();
      break;
    case kRelu6:
      n.activation = Activation::relu6();
      break;
    case kReluN1To1:
      n.activation = Activation::clip(-1, 1);
      break;
    case kLogistic:
      n.activation = {ActivationKind::kSigmoid};
      break;
    case kTanh:
      n.activation = {ActivationKind::kTanh};
      break;
    default:
      break;  // QUANTIZE: real values stay real, only the clamp
  }
  if (n.activation.kind == ActivationKind::kNone) {
    const OutputClamp c = file_.output_clamp(out, act, options_.emulate_saturation, label);
    if (!c.clamps() || (c.lo <= in.lo && c.hi >= in.hi)) {
      values_[out] = in;  // nothing to compute
      produced_.insert(out);
      return;
    }
    n.activation = clip_activation(c);
    Value v{-1, std::max(in.lo, c.lo), std::min(in.hi, c.hi)};
    n.name = file_.tensor_name(out);
    n.output_range = range_of(out);
    v.node = add(std::move(n));
    values_[out] = v;
    produced_.insert(out);
    return;
  }
  // The activation itself, then the saturation clamp (as its own node).
  const float lo = code == kLogistic ? 0.0f : code == kTanh ? -1.0f : n.activation.lo;
  const float hi = code == kRelu ? kInf : code == kRelu6 ? 6.0f : 1.0f;
  const OutputClamp c = file_.output_clamp(out, act, options_.emulate_saturation, label);
  if (c.clamps() && !(c.lo <= lo && c.hi >= hi)) {
    n.name = file_.tensor_name(out) + "/" + tflite_operator_name(code);
    const int id = add(std::move(n));
    n = Node{};
    n.op = OpKind::kActivation;
    n.inputs = {id};
    n.activation = clip_activation(c);
  }
  n.name = file_.tensor_name(out);
  n.output_range = range_of(out);
  Value v{-1, std::max(lo, c.lo), std::min(hi, c.hi)};
  v.node = add(std::move(n));
  values_[out] = v;
  produced_.insert(out);
}

void GraphBuilder::dequantize(const tflite::Operator &op, const std::string &label) {
  expect_arity(op, 1, 1, label, "one input and one output");
  const int x = op.inputs()->Get(0), out = op.outputs()->Get(0);
  if (file_.is_constant(x) && !produced_.count(x)) {
    file_.alias_constant(out, x);  // weight dequantisation: folded at load
    return;
  }
  values_[out] = value(x, label);  // activations already hold real values
  produced_.insert(out);
}

void GraphBuilder::import_operator(int index) {
  const tflite::Operator &op = file_.op(index);
  std::string label;
  const int code = file_.operator_code(index, &label);
  file_.check_outputs_fresh(op, label, produced_);
  switch (code) {
    case kConv2d:
      conv(op, false, label);
      break;
    case kDepthwiseConv2d:
      conv(op, true, label);
      break;
    case kConcatenation:
      concat(op, label);
      break;
    case kResizeBilinear:
      resize(op, true, label);
      break;
    case kResizeNearestNeighbor:
      resize(op, false, label);
      break;
    case kAdd:
      add_op(op, label);
      break;
    case kMaxPool2d:
      pool(op, true, label);
      break;
    case kAveragePool2d:
      pool(op, false, label);
      break;
    case kRelu:
    case kRelu6:
    case kReluN1To1:
    case kLogistic:
    case kTanh:
    case kQuantize:
      unary(op, code, label);
      break;
    case kDequantize:
      dequantize(op, label);
      break;
    default:
      fail(label + " is not supported by gst-pose's TensorFlow Lite importer (supported: " +
           kSupportedOperators + ")");
  }
}

void GraphBuilder::run(Graph *graph, TfliteModelInfo *info) {
  TfliteModelInfo mi;
  file_.describe(&mi);
  const int in = file_.input_tensor();
  Node input;
  input.op = OpKind::kInput;
  input.name = mi.input.name.empty() ? "input" : mi.input.name;
  input.channels = mi.input_channels();
  if (input.channels <= 0) fail("the input " + file_.tensor_label(in) + " has no channels");
  graph_.native_height = mi.input_height();
  graph_.native_width = mi.input_width();
  Value v{graph_.add(std::move(input))};
  if (mi.input.quantized && options_.input_mode == TfliteInputMode::kFileType) {
    // real = scale * (q - zero_point): what a TensorFlow Lite runtime computes.
    mi.input_dequantized_in_net = true;
    Node dq;
    dq.op = OpKind::kChannelAffine;
    dq.name = graph_.nodes[0].name + "/dequantize";
    dq.inputs = {v.node};
    dq.scale = {mi.input.scale};
    dq.shift = {static_cast<float>(-mi.input.scale * mi.input.zero_point)};
    dq.output_range = range_of(in);
    v.lo = dq.output_range.lo;
    v.hi = dq.output_range.hi;
    v.node = graph_.add(std::move(dq));
  } else if (mi.input.quantized) {
    input_range_known_ = false;  // kReal: the file's input quantisation is not what is fed
  }
  values_[in] = v;
  produced_.insert(in);

  for (int i = 0; i < file_.operator_count(); ++i) import_operator(i);

  std::vector<int> outs = file_.output_tensors();
  for (int o : outs) {
    if (!values_.count(o))
      fail("the output " + file_.tensor_label(o) + " is not computed by any operator");
    if (file_.shape_of(o).size() != 4)
      fail("the output " + file_.tensor_label(o) + " must be 4-D NHWC");
  }
  // Several outputs (heatmaps and PAFs split): joined, fewer channels first,
  // as read_tflite_net() does.
  std::stable_sort(outs.begin(), outs.end(),
                   [&](int a, int b) { return file_.shape_of(a)[3] < file_.shape_of(b)[3]; });
  mi.output_channels = 0;
  for (int o : outs) {
    graph_.output_names.push_back(file_.tensor_name(o));
    mi.output_channels += file_.shape_of(o)[3];
  }
  if (outs.size() == 1) {
    graph_.output = values_[outs[0]].node;
    mi.output_layer = graph_.nodes[graph_.output].name;
  } else {
    Node cat;
    cat.op = OpKind::kConcat;
    cat.name = "output_concat";
    for (int o : outs) {
      const std::vector<int> s = file_.shape_of(o), s0 = file_.shape_of(outs[0]);
      if (s[1] != s0[1] || s[2] != s0[2])
        fail("the outputs " + file_.tensor_label(outs[0]) + " and " + file_.tensor_label(o) +
             " have different sizes and cannot be joined into one tensor");
      cat.inputs.push_back(values_[o].node);
    }
    graph_.output = graph_.add(std::move(cat));
    mi.output_layer = "output_concat";
  }
  // The output grid's stride: the nominal input over the output size.
  const std::vector<int> os = file_.shape_of(outs[0]);
  if (os[1] > 0 && graph_.native_height % os[1] == 0)
    graph_.output_stride = graph_.native_height / os[1];
  graph_.source = "TensorFlow Lite (" + std::string(tflite_model_kind_name(mi.kind)) + ", " +
                  std::to_string(file_.operator_count()) + " operators)";
  std::string error;
  if (!validate_graph(graph_, &error)) fail("the imported graph is inconsistent: " + error);
  if (static_cast<int>(graph_.nodes[graph_.output].channels) != mi.output_channels)
    fail("the graph's output has " + std::to_string(graph_.nodes[graph_.output].channels) +
         " channels, the file's outputs " + std::to_string(mi.output_channels));
  *graph = std::move(graph_);
  if (info) *info = std::move(mi);
}

}  // namespace

bool tflite_to_graph(const void *data, std::size_t size, const TfliteImportOptions &options,
                     Graph *graph, std::string *error, TfliteModelInfo *info) {
  try {
    GraphBuilder builder(static_cast<const std::uint8_t *>(data), size, options);
    builder.run(graph, info);
    if (error) error->clear();
    return true;
  } catch (const TfliteError &e) {
    if (error) *error = e.what();
  } catch (const std::exception &e) {
    if (error) *error = std::string("TensorFlow Lite import failed: ") + e.what();
  }
  return false;
}

bool read_tflite_graph(const std::string &path, const TfliteImportOptions &options, Graph *graph,
                       std::string *error, TfliteModelInfo *info) {
  std::string detail;
  try {
    std::size_t size = 0;
    const std::vector<std::uint64_t> storage = read_model_file(path, &size);
    if (tflite_to_graph(storage.data(), size, options, graph, &detail, info)) {
      graph->source += " '" + path + "'";
      if (error) error->clear();
      return true;
    }
  } catch (const TfliteError &e) {
    if (error) *error = e.what();
    return false;
  }
  if (error) *error = "TensorFlow Lite model '" + path + "': " + detail;
  return false;
}

}  // namespace pose::net
