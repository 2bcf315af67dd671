#include "pose/net/graph.h"

#include <algorithm>
#include <cstdint>
#include <limits>

namespace pose::net {
namespace {

// The largest kernel, stride, dilation or padding a node may have: network
// inputs are at most pose::kMaxNetSide (4096) on a side, so anything larger is
// a broken file, refused with a message rather than computed with.
constexpr int kMaxWindowParam = 4096;

const char *op_name(OpKind op) {
  switch (op) {
    case OpKind::kInput:
      return "Input";
    case OpKind::kConvolution:
      return "Convolution";
    case OpKind::kChannelAffine:
      return "ChannelAffine";
    case OpKind::kAdd:
      return "Add";
    case OpKind::kConcat:
      return "Concat";
    case OpKind::kResize:
      return "Resize";
    case OpKind::kMaxPool:
      return "MaxPool";
    case OpKind::kAvgPool:
      return "AvgPool";
    case OpKind::kActivation:
      return "Activation";
    case OpKind::kMeanVarianceNorm:
      return "MeanVarianceNorm";
    case OpKind::kGlobalAvgPool:
      return "GlobalAvgPool";
    case OpKind::kPad:
      return "Pad";
  }
  return "?";
}

bool fail(std::string *error, size_t id, const Node &node, const std::string &what) {
  if (error)
    *error = std::string(op_name(node.op)) + " node " + std::to_string(id) + " '" + node.name +
             "': " + what;
  return false;
}

bool is_windowed(OpKind op) {
  return op == OpKind::kConvolution || op == OpKind::kMaxPool || op == OpKind::kAvgPool;
}

// Output size of a window op along one axis; -1 when the window does not fit.
// 64-bit arithmetic: validate() bounds each parameter by kMaxWindowParam, but
// sizes may grow through the graph (a hostile file's int overflowed here;
// found by fuzz_tflite_import).
int window_out(int in, int k, int stride, int dilation, int pad_begin, int pad_end) {
  const std::int64_t span = static_cast<std::int64_t>(k - 1) * dilation + 1;
  const std::int64_t padded = static_cast<std::int64_t>(in) + pad_begin + pad_end;
  if (padded < span) return -1;
  const std::int64_t out = (padded - span) / stride + 1;
  return out > std::numeric_limits<int>::max() ? -1 : static_cast<int>(out);
}

void same_padding(int in, int k, int stride, int dilation, bool upper, int *begin, int *end) {
  const std::int64_t out = (static_cast<std::int64_t>(in) + stride - 1) / stride;
  std::int64_t total = std::max<std::int64_t>(
      (out - 1) * stride + static_cast<std::int64_t>(k - 1) * dilation + 1 - in, 0);
  // A padding that does not fit an int cannot give a usable size anyway.
  total = std::min<std::int64_t>(total, std::numeric_limits<int>::max() / 2);
  *begin = static_cast<int>(upper ? total / 2 : total - total / 2);
  *end = static_cast<int>(total) - *begin;
}

}  // namespace

void resolve_padding(const Node &node, int in_h, int in_w, int *top, int *left, int *bottom,
                     int *right) {
  switch (node.pad_mode) {
    case PadMode::kExplicit:
      *top = node.pad_top;
      *left = node.pad_left;
      *bottom = node.pad_bottom;
      *right = node.pad_right;
      return;
    case PadMode::kValid:
      *top = *left = *bottom = *right = 0;
      return;
    case PadMode::kSameUpper:
    case PadMode::kSameLower: {
      const bool upper = node.pad_mode == PadMode::kSameUpper;
      same_padding(in_h, node.kernel_h, node.stride_h, node.dilation_h, upper, top, bottom);
      same_padding(in_w, node.kernel_w, node.stride_w, node.dilation_w, upper, left, right);
      return;
    }
  }
}

bool validate_graph(Graph &graph, std::string *error) {
  if (graph.nodes.empty()) {
    if (error) *error = "the graph has no nodes";
    return false;
  }
  for (size_t id = 0; id < graph.nodes.size(); ++id) {
    Node &n = graph.nodes[id];
    if ((id == 0) != (n.op == OpKind::kInput))
      return fail(error, id, n, id == 0 ? "the first node must be the input" : "a second input");
    for (int in : n.inputs)
      if (in < 0 || static_cast<size_t>(in) >= id)
        return fail(error, id, n, "input " + std::to_string(in) + " is not an earlier node");
    auto need_inputs = [&](size_t lo, size_t hi) {
      return n.inputs.size() >= lo && n.inputs.size() <= hi;
    };
    auto in_ch = [&](size_t i) { return graph.nodes[n.inputs[i]].channels; };
    switch (n.op) {
      case OpKind::kInput:
        if (!n.inputs.empty() || n.channels <= 0)
          return fail(error, id, n, "the input needs a positive channel count and no inputs");
        break;
      case OpKind::kConvolution: {
        if (!need_inputs(1, 1)) return fail(error, id, n, "needs one input");
        if (n.channels <= 0 || n.groups <= 0 || n.kernel_h <= 0 || n.kernel_w <= 0)
          return fail(error, id, n, "non-positive channels, groups or kernel");
        if (in_ch(0) % n.groups || n.channels % n.groups)
          return fail(error, id, n,
                      std::to_string(n.groups) + " groups do not divide " +
                          std::to_string(in_ch(0)) + " input / " + std::to_string(n.channels) +
                          " output channels");
        const size_t want =
            static_cast<size_t>(n.channels) * (in_ch(0) / n.groups) * n.kernel_h * n.kernel_w;
        if (n.weights.size() != want)
          return fail(error, id, n,
                      "has " + std::to_string(n.weights.size()) + " weights, expected " +
                          std::to_string(want));
        if (!n.bias.empty() && n.bias.size() != static_cast<size_t>(n.channels))
          return fail(error, id, n, "bias size differs from the output channels");
        break;
      }
      case OpKind::kChannelAffine:
      case OpKind::kMeanVarianceNorm: {
        if (!need_inputs(1, 1)) return fail(error, id, n, "needs one input");
        if (n.op == OpKind::kMeanVarianceNorm && !(n.epsilon >= 0.0f))
          return fail(error, id, n, "negative or NaN epsilon");
        n.channels = in_ch(0);
        auto ok = [&](const std::vector<float> &v) {
          return v.empty() || v.size() == 1 || v.size() == static_cast<size_t>(n.channels);
        };
        if (!ok(n.scale) || !ok(n.shift))
          return fail(error, id, n, "scale/shift must have 1 or one per channel");
        break;
      }
      case OpKind::kAdd:
        if (!need_inputs(2, 2)) return fail(error, id, n, "needs two inputs");
        if (in_ch(0) != in_ch(1))
          return fail(error, id, n,
                      "adds " + std::to_string(in_ch(0)) + " and " + std::to_string(in_ch(1)) +
                          " channels");
        n.channels = in_ch(0);
        break;
      case OpKind::kConcat:
        if (n.inputs.empty()) return fail(error, id, n, "needs inputs");
        n.channels = 0;
        for (size_t i = 0; i < n.inputs.size(); ++i) n.channels += in_ch(i);
        break;
      case OpKind::kResize:
        if (!need_inputs(1, 1)) return fail(error, id, n, "needs one input");
        if (n.out_h > 0 || n.out_w > 0) {
          if (n.out_h <= 0 || n.out_w <= 0) return fail(error, id, n, "non-positive output size");
        } else if (n.zoom_h <= 0 || n.zoom_w <= 0) {
          return fail(error, id, n, "non-positive zoom");
        }
        n.channels = in_ch(0);
        break;
      case OpKind::kMaxPool:
      case OpKind::kAvgPool:
      case OpKind::kActivation:
      case OpKind::kGlobalAvgPool:
        if (!need_inputs(1, 1)) return fail(error, id, n, "needs one input");
        n.channels = in_ch(0);
        break;
      case OpKind::kPad: {
        if (!need_inputs(1, 1)) return fail(error, id, n, "needs one input");
        const int pads[] = {n.pad_top,   n.pad_left,           n.pad_bottom,
                            n.pad_right, n.pad_channels_begin, n.pad_channels_end};
        for (int p : pads)
          if (p < 0 || p > kMaxWindowParam)
            return fail(error, id, n,
                        "padding " + std::to_string(p) + " is negative or over " +
                            std::to_string(kMaxWindowParam));
        n.channels = in_ch(0) + n.pad_channels_begin + n.pad_channels_end;
        break;
      }
    }
    // A fused PReLU: one slope, or one per channel of the value it applies to.
    if (n.activation.kind == ActivationKind::kPrelu && n.activation.slope.size() != 1 &&
        n.activation.slope.size() != static_cast<size_t>(n.channels))
      return fail(error, id, n,
                  "PReLU with " + std::to_string(n.activation.slope.size()) + " slopes for " +
                      std::to_string(n.channels) + " channels");
    if (is_windowed(n.op) &&
        (n.stride_h <= 0 || n.stride_w <= 0 || n.dilation_h <= 0 || n.dilation_w <= 0 ||
         n.kernel_h <= 0 || n.kernel_w <= 0 || n.pad_top < 0 || n.pad_left < 0 ||
         n.pad_bottom < 0 || n.pad_right < 0))
      return fail(error, id, n, "non-positive stride, dilation or kernel, or negative padding");
    if (is_windowed(n.op) &&
        std::max({n.stride_h, n.stride_w, n.dilation_h, n.dilation_w, n.kernel_h, n.kernel_w,
                  n.pad_top, n.pad_left, n.pad_bottom, n.pad_right}) > kMaxWindowParam)
      return fail(error, id, n,
                  "stride, dilation, kernel or padding over " + std::to_string(kMaxWindowParam));
  }
  if (graph.output < 0 || static_cast<size_t>(graph.output) >= graph.nodes.size()) {
    if (error) *error = "the graph has no output node";
    return false;
  }
  return true;
}

bool infer_sizes(const Graph &graph, int in_h, int in_w, std::vector<int> *heights,
                 std::vector<int> *widths, std::string *error) {
  heights->assign(graph.nodes.size(), 0);
  widths->assign(graph.nodes.size(), 0);
  for (size_t id = 0; id < graph.nodes.size(); ++id) {
    const Node &n = graph.nodes[id];
    int h = in_h, w = in_w;
    if (!n.inputs.empty()) {
      h = (*heights)[n.inputs[0]];
      w = (*widths)[n.inputs[0]];
    }
    if (is_windowed(n.op)) {
      int t, l, b, r;
      resolve_padding(n, h, w, &t, &l, &b, &r);
      const int oh = window_out(h, n.kernel_h, n.stride_h, n.dilation_h, t, b);
      const int ow = window_out(w, n.kernel_w, n.stride_w, n.dilation_w, l, r);
      if (oh <= 0 || ow <= 0)
        return fail(
            error, id, n,
            "window does not fit an input of " + std::to_string(w) + "x" + std::to_string(h));
      h = oh;
      w = ow;
    } else if (n.op == OpKind::kResize) {
      h = n.out_h > 0 ? n.out_h : h * n.zoom_h;
      w = n.out_w > 0 ? n.out_w : w * n.zoom_w;
    } else if (n.op == OpKind::kGlobalAvgPool) {
      h = w = 1;
    } else if (n.op == OpKind::kPad) {
      // (validate_graph bounds each pad by 4096; sizes stay far below INT_MAX.)
      const std::int64_t ph = static_cast<std::int64_t>(h) + n.pad_top + n.pad_bottom;
      const std::int64_t pw = static_cast<std::int64_t>(w) + n.pad_left + n.pad_right;
      if (ph > std::numeric_limits<int>::max() / 2 || pw > std::numeric_limits<int>::max() / 2)
        return fail(error, id, n, "padded size overflows");
      h = static_cast<int>(ph);
      w = static_cast<int>(pw);
    }
    for (size_t i = 1; i < n.inputs.size(); ++i) {
      if ((*heights)[n.inputs[i]] != h || (*widths)[n.inputs[i]] != w)
        return fail(error, id, n,
                    "inputs of different sizes (" + std::to_string(w) + "x" + std::to_string(h) +
                        " and " + std::to_string((*widths)[n.inputs[i]]) + "x" +
                        std::to_string((*heights)[n.inputs[i]]) + ")");
    }
    (*heights)[id] = h;
    (*widths)[id] = w;
  }
  return true;
}

std::int64_t count_macs(const Graph &graph, int in_h, int in_w) {
  std::vector<int> hs, ws;
  if (!infer_sizes(graph, in_h, in_w, &hs, &ws, nullptr)) return 0;
  std::int64_t macs = 0;
  for (size_t id = 0; id < graph.nodes.size(); ++id) {
    const Node &n = graph.nodes[id];
    if (n.op != OpKind::kConvolution) continue;
    macs +=
        static_cast<std::int64_t>(hs[id]) * ws[id] * static_cast<std::int64_t>(n.weights.size());
  }
  return macs;
}

int output_offset(const Graph &graph, const std::string &name) {
  if (graph.output_channels.size() != graph.output_names.size()) return -1;
  int offset = 0;
  for (size_t k = 0; k < graph.output_names.size(); ++k) {
    if (graph.output_names[k] == name) return offset;
    offset += graph.output_channels[k];
  }
  return -1;
}

}  // namespace pose::net
