// pose::net::Graph -> cv::dnn::Net (see opencv_graph.h for the mapping).
#include "pose/net/opencv_graph.h"

#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

namespace pose::net {
namespace {

struct BuildError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Builder {
 public:
  Builder(const Graph &graph, const OpenCvNetOptions &options) : graph_(graph), options_(options) {}

  cv::dnn::Net run();

 private:
  [[noreturn]] void fail(int id, const std::string &what) const {
    const Node &n = graph_.nodes[id];
    throw BuildError("node " + std::to_string(id) + " '" + n.name + "': " + what);
  }
  std::string unique_name(const std::string &base);
  int add_layer(const std::string &name, const std::string &type, cv::dnn::LayerParams &params,
                const std::vector<int> &inputs);
  int add_activation(const std::string &name, const Activation &act, int input);
  int add_quantization(const std::string &name, const QuantRange &range, int input, int channels);
  // The layer holding node `id`'s input value quantised with `range` (the
  // value itself when not emulating).
  int quantized_input(int input_node, const QuantRange &range);
  void padding_for(int id, cv::dnn::LayerParams &p, int *pre_pad_layer, int input_layer,
                   bool convolution);
  int convolution(int id);
  int pooling(int id, bool max);
  int resize(int id);
  // Scale with bias; on `input_layer` when given (>= 0), else the node's input.
  int channel_affine(int id, int input_layer = -1);

  const Graph &graph_;
  OpenCvNetOptions options_;
  cv::dnn::Net net_;
  std::set<std::string> names_;
  std::vector<int> layer_of_;  // node id -> layer id holding its value
  std::map<std::tuple<int, float, float, int, std::vector<float>, std::vector<float>>, int>
      quantized_inputs_;
  std::vector<int> heights_, widths_;  // per node, when the input size is known
  bool sizes_known_ = false;
  int last_layer_ = 0;
};

std::string Builder::unique_name(const std::string &base) {
  std::string name = base.empty() ? "layer" : base;
  for (int i = 1; names_.count(name); ++i) name = base + "#" + std::to_string(i);
  names_.insert(name);
  return name;
}

int Builder::add_layer(const std::string &name, const std::string &type,
                       cv::dnn::LayerParams &params, const std::vector<int> &inputs) {
  params.name = unique_name(name);
  params.type = type;
  const int id = net_.addLayer(params.name, type, params);
  if (id < 0) throw BuildError("OpenCV DNN could not create a " + type + " layer '" + name + "'");
  for (size_t i = 0; i < inputs.size(); ++i) net_.connect(inputs[i], 0, id, static_cast<int>(i));
  last_layer_ = id;
  return id;
}

int Builder::add_activation(const std::string &name, const Activation &act, int input) {
  cv::dnn::LayerParams p;
  switch (act.kind) {
    case ActivationKind::kNone:
      return input;
    case ActivationKind::kRelu:
      return add_layer(name + "/relu", "ReLU", p, {input});
    case ActivationKind::kClip:
      // OpenCV's ReLU6 is a general clip to [min_value, max_value].
      p.set("min_value", act.lo);
      p.set("max_value", act.hi);
      return add_layer(name + "/clip", "ReLU6", p, {input});
    case ActivationKind::kElu:
      p.set("alpha", act.alpha);
      return add_layer(name + "/elu", "ELU", p, {input});
    case ActivationKind::kSigmoid:
      return add_layer(name + "/sigmoid", "Sigmoid", p, {input});
    case ActivationKind::kTanh:
      return add_layer(name + "/tanh", "TanH", p, {input});
    case ActivationKind::kPrelu:
      if (act.slope.size() == 1) {
        p.set("negative_slope", act.slope[0]);
        return add_layer(name + "/leaky_relu", "ReLU", p, {input});
      }
      p.blobs.push_back(cv::Mat(act.slope, true).reshape(1, 1));
      return add_layer(name + "/prelu", "PReLU", p, {input});
  }
  return input;
}

// What an 8-bit runtime computes for a FakeQuantize whose input and output
// ranges are equal: clamp to [lo, hi], then snap to one of `levels` evenly
// spaced values: lo + round((x - lo) / step) * step, step = (hi - lo) / (levels - 1).
// As layers: x -> (x - lo) / step (Power, or Scale for per-channel ranges),
// clamp to [0, levels - 1], Round, and back.
int Builder::add_quantization(const std::string &name, const QuantRange &range, int input,
                              int channels) {
  if (!range.valid || !graph_.emulate_quantization) return input;
  const bool per_channel = !range.channel_lo.empty() || !range.channel_hi.empty();
  if (per_channel && (range.channel_lo.size() != static_cast<size_t>(channels) ||
                      range.channel_hi.size() != static_cast<size_t>(channels)))
    throw BuildError("'" + name + "': per-channel quantisation ranges for " +
                     std::to_string(range.channel_lo.size()) + " channels on a value of " +
                     std::to_string(channels));
  const std::vector<float> lo = per_channel ? range.channel_lo : std::vector<float>{range.lo};
  const std::vector<float> hi = per_channel ? range.channel_hi : std::vector<float>{range.hi};
  std::vector<float> step(lo.size());
  for (size_t c = 0; c < lo.size(); ++c) {
    if (!(hi[c] > lo[c]) || range.levels < 2)
      throw BuildError("'" + name + "': quantisation range [" + std::to_string(lo[c]) + ", " +
                       std::to_string(hi[c]) + "] with " + std::to_string(range.levels) +
                       " levels cannot be emulated");
    step[c] = (hi[c] - lo[c]) / static_cast<float>(range.levels - 1);
  }
  // y = a * x + b, per channel or for all.
  auto affine = [&](const std::string &suffix, const std::vector<float> &a,
                    const std::vector<float> &b, int from) {
    cv::dnn::LayerParams p;
    if (!per_channel) {
      p.set("power", 1.0f);
      p.set("scale", a[0]);
      p.set("shift", b[0]);
      return add_layer(name + suffix, "Power", p, {from});
    }
    p.set("axis", 1);
    p.set("bias_term", true);
    p.blobs.push_back(cv::Mat(a, true).reshape(1, 1));
    p.blobs.push_back(cv::Mat(b, true).reshape(1, 1));
    return add_layer(name + suffix, "Scale", p, {from});
  };
  std::vector<float> inv_step(lo.size()), offset(lo.size());
  for (size_t c = 0; c < lo.size(); ++c) {
    inv_step[c] = 1.0f / step[c];
    offset[c] = -lo[c] / step[c];
  }
  int l = affine("/fq_to_steps", inv_step, offset, input);
  cv::dnn::LayerParams clamp, round;
  clamp.set("min_value", 0.0f);
  clamp.set("max_value", static_cast<float>(range.levels - 1));
  l = add_layer(name + "/fq_clamp", "ReLU6", clamp, {l});
  l = add_layer(name + "/fq_round", "Round", round, {l});
  return affine("/fq", step, lo, l);
}

int Builder::quantized_input(int input_node, const QuantRange &range) {
  const int layer = layer_of_[input_node];
  if (!range.valid || !graph_.emulate_quantization) return layer;
  // Already quantised the same way by its producer's output_range.
  if (same_range(range, graph_.nodes[input_node].output_range)) return layer;
  const auto key = std::make_tuple(input_node, range.lo, range.hi, range.levels, range.channel_lo,
                                   range.channel_hi);
  auto it = quantized_inputs_.find(key);
  if (it != quantized_inputs_.end()) return it->second;
  const int q = add_quantization(graph_.nodes[input_node].name + "/input_q", range, layer,
                                 graph_.nodes[input_node].channels);
  quantized_inputs_.emplace(key, q);
  return q;
}

// Sets the window's padding on `p`. For a convolution with pads that differ
// between the two sides, adds a zero Padding layer in front (*pre_pad_layer
// becomes the layer the op must read).
void Builder::padding_for(int id, cv::dnn::LayerParams &p, int *pre_pad_layer, int input_layer,
                          bool convolution) {
  const Node &n = graph_.nodes[id];
  *pre_pad_layer = input_layer;
  int t = 0, l = 0, b = 0, r = 0;
  if (n.pad_mode == PadMode::kExplicit || n.pad_mode == PadMode::kValid) {
    resolve_padding(n, 1, 1, &t, &l, &b, &r);
  } else if (sizes_known_) {
    const int in = n.inputs[0];
    resolve_padding(n, heights_[in], widths_[in], &t, &l, &b, &r);
  } else if (n.stride_h == 1 && n.stride_w == 1) {
    // At stride 1 the total is (k - 1) * dilation whatever the size.
    resolve_padding(n, 64, 64, &t, &l, &b, &r);
  } else if (n.pad_mode == PadMode::kSameUpper && n.dilation_h == 1 && n.dilation_w == 1) {
    p.set("pad_mode", "SAME");
    return;
  } else {
    fail(id,
         "its padding (SAME with stride > 1 and dilation, or same_lower) depends on the "
         "input size; build the net with OpenCvNetOptions::input_height/input_width");
  }
  if (t == b && l == r) {
    p.set("pad_h", t);
    p.set("pad_w", l);
    return;
  }
  if (!convolution) {
    p.set("pad_t", t);
    p.set("pad_l", l);
    p.set("pad_b", b);
    p.set("pad_r", r);
    return;
  }
  cv::dnn::LayerParams pad;
  const int v[] = {0, 0, 0, 0, t, b, l, r};
  pad.set("paddings", cv::dnn::DictValue::arrayInt(v, 8));
  pad.set("value", 0.0f);
  *pre_pad_layer = add_layer(n.name + "/pad", "Padding", pad, {input_layer});
  p.set("pad_h", 0);
  p.set("pad_w", 0);
}

int Builder::convolution(int id) {
  const Node &n = graph_.nodes[id];
  const int in_channels = graph_.nodes[n.inputs[0]].channels;
  cv::dnn::LayerParams p;
  p.set("kernel_h", n.kernel_h);
  p.set("kernel_w", n.kernel_w);
  p.set("stride_h", n.stride_h);
  p.set("stride_w", n.stride_w);
  p.set("dilation_h", n.dilation_h);
  p.set("dilation_w", n.dilation_w);
  p.set("num_output", n.channels);
  p.set("group", n.groups);
  int src = quantized_input(n.inputs[0], n.input_range);
  padding_for(id, p, &src, src, true);
  const int sizes[] = {n.channels, in_channels / n.groups, n.kernel_h, n.kernel_w};
  cv::Mat w(4, sizes, CV_32F);
  std::copy(n.weights.begin(), n.weights.end(), w.ptr<float>());
  p.blobs.push_back(w);
  p.set("bias_term", !n.bias.empty());
  if (!n.bias.empty()) p.blobs.push_back(cv::Mat(n.bias, true).reshape(1, 1));
  return add_layer(n.name, "Convolution", p, {src});
}

int Builder::pooling(int id, bool max) {
  const Node &n = graph_.nodes[id];
  cv::dnn::LayerParams p;
  p.set("pool", max ? "max" : "ave");
  p.set("kernel_h", n.kernel_h);
  p.set("kernel_w", n.kernel_w);
  p.set("stride_h", n.stride_h);
  p.set("stride_w", n.stride_w);
  // OpenCV rounds the output size up by default (Caffe); the Graph rounds down.
  p.set("ceil_mode", false);
  p.set("ave_pool_padded_area", false);
  if (n.dilation_h != 1 || n.dilation_w != 1) fail(id, "dilated pooling is not supported");
  int src = layer_of_[n.inputs[0]];
  padding_for(id, p, &src, src, false);
  return add_layer(n.name, "Pooling", p, {src});
}

int Builder::resize(int id) {
  const Node &n = graph_.nodes[id];
  cv::dnn::LayerParams p;
  p.set("interpolation", n.bilinear ? "bilinear" : "nearest");
  if (n.out_h > 0) {
    p.set("height", n.out_h);
    p.set("width", n.out_w);
  } else {
    p.set("zoom_factor_y", n.zoom_h);
    p.set("zoom_factor_x", n.zoom_w);
  }
  p.set("align_corners", n.coordinates == ResizeCoordinates::kAlignCorners);
  p.set("half_pixel_centers", n.coordinates == ResizeCoordinates::kHalfPixel);
  return add_layer(n.name, "Resize", p, {layer_of_[n.inputs[0]]});
}

int Builder::channel_affine(int id, int input_layer) {
  const Node &n = graph_.nodes[id];
  const int c = n.channels;
  auto per_channel = [&](const std::vector<float> &v, float empty_value) {
    cv::Mat m(1, c, CV_32F);
    for (int i = 0; i < c; ++i)
      m.at<float>(0, i) = v.empty() ? empty_value : v.size() == 1 ? v[0] : v[i];
    return m;
  };
  cv::dnn::LayerParams p;
  p.set("axis", 1);
  p.set("bias_term", true);
  p.blobs.push_back(per_channel(n.scale, 1.0f));
  p.blobs.push_back(per_channel(n.shift, 0.0f));
  return add_layer(n.name, "Scale", p, {input_layer >= 0 ? input_layer : layer_of_[n.inputs[0]]});
}

cv::dnn::Net Builder::run() {
  if (options_.input_height > 0 && options_.input_width > 0) {
    std::string err;
    if (!infer_sizes(graph_, options_.input_height, options_.input_width, &heights_, &widths_,
                     &err))
      throw BuildError(err);
    sizes_known_ = true;
  }
  layer_of_.assign(graph_.nodes.size(), -1);
  const std::string input_name = graph_.nodes[0].name.empty() ? "input" : graph_.nodes[0].name;
  names_.insert(input_name);
  net_.setInputsNames({input_name});
  layer_of_[0] = 0;
  for (size_t i = 1; i < graph_.nodes.size(); ++i) {
    const int id = static_cast<int>(i);
    const Node &n = graph_.nodes[i];
    std::vector<int> ins;
    for (int in : n.inputs) ins.push_back(layer_of_[in]);
    int layer = -1;
    cv::dnn::LayerParams p;
    switch (n.op) {
      case OpKind::kInput:
        fail(id, "a second input");
      case OpKind::kConvolution:
        layer = convolution(id);
        break;
      case OpKind::kChannelAffine:
        layer = channel_affine(id);
        break;
      case OpKind::kAdd:
        p.set("operation", "sum");
        layer = add_layer(n.name, "Eltwise", p, ins);
        break;
      case OpKind::kConcat:
        p.set("axis", 1);
        layer = add_layer(n.name, "Concat", p, ins);
        break;
      case OpKind::kResize:
        layer = resize(id);
        break;
      case OpKind::kMaxPool:
        layer = pooling(id, true);
        break;
      case OpKind::kAvgPool:
        layer = pooling(id, false);
        break;
      case OpKind::kMeanVarianceNorm:
        // MVN per channel with the node's epsilon, then the scale and shift
        // (OpenCV fuses the Scale into the MVN).
        p.set("eps", n.epsilon);
        p.set("normalize_variance", true);
        p.set("across_channels", false);
        layer = channel_affine(id, add_layer(n.name + "/mvn", "MVN", p, ins));
        break;
      case OpKind::kActivation:
        if (n.activation.kind == ActivationKind::kNone)
          layer = add_layer(n.name, "Identity", p, ins);
        break;
      case OpKind::kGlobalAvgPool:
        p.set("pool", "ave");
        p.set("global_pooling", true);
        layer = add_layer(n.name, "Pooling", p, ins);
        break;
      case OpKind::kPad: {
        const int v[] = {0,
                         0,
                         n.pad_channels_begin,
                         n.pad_channels_end,
                         n.pad_top,
                         n.pad_bottom,
                         n.pad_left,
                         n.pad_right};
        p.set("paddings", cv::dnn::DictValue::arrayInt(v, 8));
        p.set("value", 0.0f);
        layer = add_layer(n.name, "Padding", p, ins);
        break;
      }
    }
    if (n.op == OpKind::kActivation && layer < 0) layer = ins[0];
    layer = add_activation(n.name, n.activation, layer);
    layer = add_quantization(n.name, n.output_range, layer, n.channels);
    layer_of_[i] = layer;
  }
  const int out = layer_of_[graph_.output];
  if (out != last_layer_ || out == 0) {
    cv::dnn::LayerParams p;
    add_layer(graph_.nodes[graph_.output].name + "/output", "Identity", p, {out});
  }
  return net_;
}

}  // namespace

cv::dnn::Net build_opencv_net(const Graph &graph, const OpenCvNetOptions &options,
                              std::string *error) {
  try {
    Graph checked = graph;  // validate_graph fills derived channel counts
    std::string err;
    if (!validate_graph(checked, &err)) throw BuildError(err);
    Builder builder(checked, options);
    cv::dnn::Net net = builder.run();
    if (error) error->clear();
    return net;
  } catch (const BuildError &e) {
    if (error) *error = graph.source.empty() ? e.what() : graph.source + ": " + e.what();
  } catch (const cv::Exception &e) {
    if (error) *error = std::string("OpenCV DNN rejected the network: ") + e.what();
  } catch (const std::exception &e) {
    if (error) *error = std::string("building the OpenCV net failed: ") + e.what();
  }
  return cv::dnn::Net();
}

cv::dnn::Net build_opencv_net(const Graph &graph, std::string *error) {
  return build_opencv_net(graph, OpenCvNetOptions{}, error);
}

}  // namespace pose::net
