#include "pose/net/onednn_fusion.h"

#include <cstddef>

namespace pose::net::onednn {

namespace {

// How many nodes read each node's value (the graph's output counts as one).
std::vector<int> count_readers(const Graph &g) {
  std::vector<int> readers(g.nodes.size(), 0);
  for (const Node &n : g.nodes)
    for (int in : n.inputs) ++readers[in];
  ++readers[g.output];
  return readers;
}

// For each convolution that runs at an Add with a sum post-op: that Add
// (else -1).
std::vector<int> residual_adds(const Graph &g, const std::vector<int> &readers) {
  const int n_nodes = static_cast<int>(g.nodes.size());
  std::vector<int> add_of_conv(n_nodes, -1);
  for (int id = 0; id < n_nodes; ++id) {
    const Node &n = g.nodes[id];
    if (n.op != OpKind::kAdd || n.inputs[0] == n.inputs[1]) continue;
    for (int k = 1; k >= 0; --k) {  // prefer the second operand (the later branch)
      const int c = n.inputs[k];
      // Only without an activation of its own: oneDNN 2.6 computes an
      // eltwise post-op in front of a sum wrongly (a large part of the range
      // off on clamped projections; test ChainedClampedResiduals).
      if (g.nodes[c].op == OpKind::kConvolution && readers[c] == 1 && add_of_conv[c] < 0 &&
          g.nodes[c].activation.kind == ActivationKind::kNone) {
        add_of_conv[c] = id;
        break;
      }
    }
  }
  return add_of_conv;
}

bool unpadded(const Node &n, int in_h, int in_w) {
  int t, l, b, r;
  resolve_padding(n, in_h, in_w, &t, &l, &b, &r);
  return !(t || l || b || r);
}

// A depthwise 1x1 convolution (a per-channel scale and shift: the PINTO
// models' separable convolutions end with one before each pointwise
// convolution) whose only reader is an unpadded convolution: folded into
// that reader, exactly, since sum_i w_oi (s_i x_i + b_i) + c_o =
// sum_i (w_oi s_i) x_i + (c_o + sum_i w_oi b_i). Padding would read the
// scaled value as 0, not b_i, so padded readers keep it. Returns, per reader
// convolution, the scale folded into it (else -1).
std::vector<int> foldable_scales(const Graph &g, const std::vector<int> &hs,
                                 const std::vector<int> &ws, const std::vector<int> &readers) {
  const int n_nodes = static_cast<int>(g.nodes.size());
  std::vector<int> scale_of_reader(n_nodes, -1);
  for (int id = 0; id < n_nodes; ++id) {
    const Node &m = g.nodes[id];
    if (m.op != OpKind::kConvolution || m.groups != 1) continue;
    const int sid = m.inputs[0];
    const Node &sn = g.nodes[sid];
    const int c = sn.channels;
    // (c > 1: a one-channel scale would also count as a reader of another.)
    if (sn.op != OpKind::kConvolution || sid == g.output || readers[sid] != 1 || c < 2 ||
        sn.groups != c || g.nodes[sn.inputs[0]].channels != c || sn.kernel_h != 1 ||
        sn.kernel_w != 1 || sn.stride_h != 1 || sn.stride_w != 1 ||
        sn.activation.kind != ActivationKind::kNone || sn.weights.size() != static_cast<size_t>(c))
      continue;
    if (!unpadded(sn, hs[sn.inputs[0]], ws[sn.inputs[0]]) || !unpadded(m, hs[sid], ws[sid]))
      continue;
    scale_of_reader[id] = sid;
  }
  return scale_of_reader;
}

// Folds the depthwise scale `sn` (s_i, b_i) into the weights and bias of op
// (the reader convolution `conv`).
void fold_scale_into(FusedOp *op, const Node &conv, const Node &sn) {
  const int c = sn.channels, oc = conv.channels;
  const size_t k_hw = static_cast<size_t>(conv.kernel_h) * conv.kernel_w;
  if (op->bias.empty()) op->bias.assign(oc, 0.f);
  for (int o = 0; o < oc; ++o) {
    double shift = 0.0;
    for (int i = 0; i < c; ++i)
      for (size_t k = 0; k < k_hw; ++k) {
        float &w = op->weights[(static_cast<size_t>(o) * c + i) * k_hw + k];
        if (!sn.bias.empty()) shift += static_cast<double>(w) * sn.bias[i];
        w *= sn.weights[i];
      }
    op->bias[o] += static_cast<float>(shift);
  }
  op->src_node = sn.inputs[0];
}

// Folds the channel affine `n` (y = s_o x + b_o) into the weights and bias of
// op, a convolution of oc output channels.
void fold_affine_into(FusedOp *op, const Node &n, int oc) {
  const size_t per = op->weights.size() / oc;
  if (op->bias.empty()) op->bias.assign(oc, 0.f);
  for (int o = 0; o < oc; ++o) {
    const float s = n.scale.empty() ? 1.f : n.scale[n.scale.size() == 1 ? 0 : o];
    const float b = n.shift.empty() ? 0.f : n.shift[n.shift.size() == 1 ? 0 : o];
    for (size_t k = 0; k < per; ++k) op->weights[o * per + k] *= s;
    op->bias[o] = op->bias[o] * s + b;
  }
}

bool takes_post_ops(OpKind k) {
  return k == OpKind::kConvolution || k == OpKind::kChannelAffine || k == OpKind::kAdd ||
         k == OpKind::kMeanVarianceNorm;
}

// Builds the plan node by node (kept as one loop over the graph: each case
// looks at what the earlier nodes became).
class Planner {
 public:
  Planner(const Graph &g, const std::vector<int> &hs, const std::vector<int> &ws, bool int8)
      : g_(g), readers_(count_readers(g)), add_of_conv_(residual_adds(g, readers_)) {
    const int n_nodes = static_cast<int>(g.nodes.size());
    scale_of_reader_ = int8 ? std::vector<int>(n_nodes, -1) : foldable_scales(g, hs, ws, readers_);
    folded_forward_.assign(n_nodes, false);
    for (int sid : scale_of_reader_)
      if (sid >= 0) folded_forward_[sid] = true;
    plan_.op_of.assign(n_nodes, -1);
  }

  FusionPlan run() {
    for (int id = 0; id < static_cast<int>(g_.nodes.size()); ++id) place(id);
    return std::move(plan_);
  }

 private:
  // A new op for `node`, its weights copied and its own activation fused.
  int emit(int node) {
    FusedOp op;
    op.node = node;
    const Node &src = g_.nodes[node];
    if (src.op == OpKind::kConvolution) {
      op.weights = src.weights;
      op.bias = src.bias;
      if (const int sid = scale_of_reader_[node]; sid >= 0)
        fold_scale_into(&op, src, g_.nodes[sid]);
    }
    if (takes_post_ops(src.op) && src.activation.kind != ActivationKind::kNone)
      op.post.push_back({false, src.activation});
    plan_.ops.push_back(std::move(op));
    return static_cast<int>(plan_.ops.size()) - 1;
  }

  void place(int id) {
    const Node &n = g_.nodes[id];
    std::vector<int> &op_of = plan_.op_of;
    switch (n.op) {
      case OpKind::kConvolution:
        if (add_of_conv_[id] >= 0 || folded_forward_[id]) return;  // placed at its Add / reader
        op_of[id] = emit(id);
        return;
      case OpKind::kAdd: {
        int conv = -1;
        for (int in : n.inputs)
          if (add_of_conv_[in] == id) conv = in;
        if (conv < 0) {
          op_of[id] = emit(id);
          return;
        }
        const int o = emit(conv);
        FusedOp &op = plan_.ops[o];
        op.sum_value = n.inputs[0] == conv ? n.inputs[1] : n.inputs[0];
        op.post.push_back({true, {}});
        if (n.activation.kind != ActivationKind::kNone) op.post.push_back({false, n.activation});
        op_of[conv] = op_of[id] = o;
        return;
      }
      case OpKind::kChannelAffine: {
        // After a convolution with nothing fused: folded into its weights.
        const int in = n.inputs[0];
        const int p = op_of[in];
        if (p >= 0 && readers_[in] == 1 && in != g_.output &&
            g_.nodes[plan_.ops[p].node].op == OpKind::kConvolution && plan_.ops[p].post.empty()) {
          FusedOp &op = plan_.ops[p];
          fold_affine_into(&op, n, g_.nodes[op.node].channels);
          if (n.activation.kind != ActivationKind::kNone) op.post.push_back({false, n.activation});
          op_of[id] = p;
          return;
        }
        op_of[id] = emit(id);
        return;
      }
      case OpKind::kActivation: {
        const int in = n.inputs[0];
        const int p = op_of[in];
        if (p >= 0 && readers_[in] == 1 && takes_post_ops(g_.nodes[plan_.ops[p].node].op)) {
          plan_.ops[p].post.push_back({false, n.activation});
          op_of[id] = p;
          return;
        }
        op_of[id] = emit(id);
        return;
      }
      default:
        op_of[id] = emit(id);
        return;
    }
  }

  const Graph &g_;
  const std::vector<int> readers_;
  const std::vector<int> add_of_conv_;  // convolution -> the Add it runs at
  std::vector<int> scale_of_reader_;    // reader convolution -> the scale folded into it
  std::vector<bool> folded_forward_;    // scales folded into their reader
  FusionPlan plan_;
};

}  // namespace

FusionPlan plan_fusion(const Graph &graph, const std::vector<int> &heights,
                       const std::vector<int> &widths, bool int8) {
  return Planner(graph, heights, widths, int8).run();
}

const QuantRange *readers_range(const Graph &g, const FusionPlan &plan, int op) {
  const std::vector<int> &op_of = plan.op_of;
  if (op_of[g.output] == op) return nullptr;
  const QuantRange *r = nullptr;
  for (size_t m = 0; m < g.nodes.size(); ++m) {
    if (op_of[m] == op) continue;  // fused into the op itself
    const Node &mn = g.nodes[m];
    for (int in : mn.inputs) {
      if (op_of[in] != op) continue;
      if (mn.op != OpKind::kConvolution || in != mn.inputs[0] || !mn.input_range.valid)
        return nullptr;
      if (mn.input_range.channel_lo.empty()
              ? mn.input_range.lo != 0.f
              : mn.input_range.lo != 0.f ||
                    mn.input_range.channel_lo.size() != static_cast<size_t>(g.nodes[in].channels))
        return nullptr;  // (per channel, lo is the smallest channel_lo)
      if (r && !same_range(*r, mn.input_range)) return nullptr;
      r = &mn.input_range;
    }
  }
  return r;
}

}  // namespace pose::net::onednn
