// One builder per op kind for the oneDNN engine (onednn_impl.h): each turns a
// fused op (onednn_fusion.h) into oneDNN primitives or hand-written kernels
// (onednn_kernels.h), as steps of OneDnnEngine::Impl. Built only with oneDNN.
#ifdef POSE_HAVE_ONEDNN

#include <omp.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pose/net/onednn_impl.h"
#include "pose/net/onednn_int8.h"
#include "pose/net/onednn_kernels.h"

namespace pose::net {

namespace {

using dnnl::memory;
using tag = dnnl::memory::format_tag;
using dt = dnnl::memory::data_type;
using onednn::BuildContext;
using onednn::FusedOp;
using onednn::PostOp;

memory::dims dims4(int c, int h, int w) { return memory::dims{1, c, h, w}; }

memory::desc f32_plain(int c, int h, int w) {
  return memory::desc(dims4(c, h, w), dt::f32, tag::nchw);
}

// PReLU's slopes for a post-op, and where they go at execution: oneDNN takes
// them as DNNL_ARG_ATTR_MULTIPLE_POST_OP(index) | DNNL_ARG_WEIGHTS, f32 plain
// (one value, or one per channel: mask 1 << 1).
memory prelu_slopes(const dnnl::engine &eng, const Activation &a, int channels) {
  const bool one = a.slope.size() == 1;
  memory m(memory::desc({1, one ? 1 : channels, 1, 1}, dt::f32, tag::nchw), eng);
  std::memcpy(m.get_data_handle(), a.slope.data(), a.slope.size() * sizeof(float));
  return m;
}

// Appends activation `a` to the post-ops; a PReLU's slopes are added to
// *args (the step's constant arguments).
bool append_eltwise(dnnl::post_ops &po, const Activation &a, const dnnl::engine *eng = nullptr,
                    int channels = 0, std::vector<std::pair<int, memory> > *args = nullptr) {
  switch (a.kind) {
    case ActivationKind::kPrelu: {
      if (!eng || !args) return false;
      const int index = po.len();
      po.append_prelu(a.slope.size() == 1 ? 0 : 1 << 1);
      args->emplace_back(DNNL_ARG_ATTR_MULTIPLE_POST_OP(index) | DNNL_ARG_WEIGHTS,
                         prelu_slopes(*eng, a, channels));
      return true;
    }
    case ActivationKind::kNone:
      return true;
    case ActivationKind::kRelu:
      po.append_eltwise(1.f, dnnl::algorithm::eltwise_relu, 0.f, 0.f);
      return true;
    case ActivationKind::kClip:
      po.append_eltwise(1.f, dnnl::algorithm::eltwise_clip, a.lo, a.hi);
      return true;
    case ActivationKind::kElu:
      po.append_eltwise(1.f, dnnl::algorithm::eltwise_elu, a.alpha, 0.f);
      return true;
    case ActivationKind::kSigmoid:
      po.append_eltwise(1.f, dnnl::algorithm::eltwise_logistic, 0.f, 0.f);
      return true;
    case ActivationKind::kTanh:
      po.append_eltwise(1.f, dnnl::algorithm::eltwise_tanh, 0.f, 0.f);
      return true;
  }
  return false;
}

void eltwise_of(const Activation &a, dnnl::algorithm *alg, float *alpha, float *beta) {
  *alpha = 0.f;
  *beta = 0.f;
  switch (a.kind) {
    case ActivationKind::kNone:
      *alg = dnnl::algorithm::eltwise_linear;
      *alpha = 1.f;
      break;
    case ActivationKind::kRelu:
      *alg = dnnl::algorithm::eltwise_relu;
      break;
    case ActivationKind::kClip:
      *alg = dnnl::algorithm::eltwise_clip;
      *alpha = a.lo;
      *beta = a.hi;
      break;
    case ActivationKind::kElu:
      *alg = dnnl::algorithm::eltwise_elu;
      *alpha = a.alpha;
      break;
    case ActivationKind::kSigmoid:
      *alg = dnnl::algorithm::eltwise_logistic;
      break;
    case ActivationKind::kTanh:
      *alg = dnnl::algorithm::eltwise_tanh;
      break;
    case ActivationKind::kPrelu:  // a prelu primitive, not an eltwise (the caller's)
      *alg = dnnl::algorithm::eltwise_linear;
      *alpha = 1.f;
      break;
  }
}

// What a convolution primitive is made of, before oneDNN picks its layouts.
struct ConvShape {
  memory::desc src, weights, bias, dst;
  memory::dims strides, dilates, pad_begin, pad_end;
};

// The convolution with the post-ops post[0, n_post): the INT8 output scales
// (with the readers' steps when it writes u8) and source zero point where it
// runs u8. A PReLU's slopes go to *post_args.
dnnl::convolution_forward::primitive_desc convolution_pd(
    const dnnl::engine &eng, const ConvShape &shape, const std::vector<PostOp> &post, size_t n_post,
    const onednn::Int8Weights *q, int src_zero_point, const onednn::U8Output &out, int oc,
    std::vector<std::pair<int, memory> > *post_args) {
  dnnl::primitive_attr attr = onednn::fresh_attr();
  if (q) {
    std::vector<float> sc = q->out_scales;
    if (out.range)
      for (int o = 0; o < oc; ++o) sc[o] /= out.steps[o];
    attr.set_output_scales(1 << 1, sc);
    if (src_zero_point > 0) attr.set_zero_points(DNNL_ARG_SRC, 0, {src_zero_point});
  }
  dnnl::post_ops po;
  post_args->clear();
  for (size_t k = 0; k < n_post; ++k) {
    const PostOp &p = post[k];
    if (p.sum) {
      po.append_sum(1.f);
    } else if (out.range && p.act.kind == ActivationKind::kClip) {
      // Scaled with the steps; per channel there is no single bound (one that
      // keeps every channel's range changes nothing after the saturation:
      // plan_u8_output).
      if (!out.per_channel)
        append_eltwise(po, Activation::clip(p.act.lo / out.steps[0], p.act.hi / out.steps[0]));
    } else {
      append_eltwise(po, p.act, &eng, oc, post_args);
    }
  }
  attr.set_post_ops(po);
  dnnl::convolution_forward::desc d(dnnl::prop_kind::forward_inference,
                                    dnnl::algorithm::convolution_direct, shape.src, shape.weights,
                                    shape.bias, shape.dst, shape.strides, shape.dilates,
                                    shape.pad_begin, shape.pad_end);
  return dnnl::convolution_forward::primitive_desc(d, attr, eng);
}

// The step kind a convolution is profiled under ("conv 3x3 dw s2 u8").
std::string convolution_kind(const Node &n, int id, int ic, int oc, bool u8, int src_zero_point,
                             bool to_u8) {
  const bool dw = n.groups == ic && n.groups == oc && n.groups > 1;
  std::string kind = "conv " + std::to_string(n.kernel_h) + "x" + std::to_string(n.kernel_w);
  if (dw)
    kind += " dw";
  else if (n.groups > 1)
    kind += " grouped";
  if (n.stride_h > 1 || n.stride_w > 1) kind += " s" + std::to_string(n.stride_h);
  if (n.dilation_h > 1 || n.dilation_w > 1) kind += " dil";
  if (id == 1 || ic <= 4) kind = "conv first";
  if (u8) kind += src_zero_point > 0 ? " u8 zp" : " u8";
  if (to_u8) kind += " to u8";
  return kind;
}

}  // namespace

int OneDnnEngine::Impl::build_op(BuildContext &ctx, int oi) {
  switch (ctx.graph.nodes[ctx.plan.ops[oi].node].op) {
    case OpKind::kInput:
      return build_input(ctx, oi);
    case OpKind::kConvolution:
      return build_convolution(ctx, oi);
    case OpKind::kChannelAffine:
    case OpKind::kAdd:
      return build_binary(ctx, oi);
    case OpKind::kConcat:
      return build_concat(ctx, oi);
    case OpKind::kResize:
      return build_resize(ctx, oi);
    case OpKind::kMaxPool:
    case OpKind::kAvgPool:
      return build_pooling(ctx, oi);
    case OpKind::kGlobalAvgPool:
      return build_global_pool(ctx, oi);
    case OpKind::kPad:
      return build_pad(ctx, oi);
    case OpKind::kMeanVarianceNorm:
      return build_mean_variance_norm(ctx, oi);
    case OpKind::kActivation: {
      const Node &n = ctx.graph.nodes[ctx.plan.ops[oi].node];
      return activation_step(ctx.value(n.inputs[0]), n.activation, n.channels);
    }
  }
  return -1;
}

int OneDnnEngine::Impl::build_input(BuildContext &ctx, int oi) {
  const Node &n = ctx.graph.nodes[ctx.plan.ops[oi].node];
  in_c = n.channels;
  input_tensor = add_tensor(f32_plain(n.channels, ctx.in_h, ctx.in_w), true);
  return input_tensor;
}

// The convolution (grouped, depthwise, dilated; FP32/BF16, or INT8 as
// onednn_int8.h says) with its fused post-ops and residual sum.
int OneDnnEngine::Impl::build_convolution(BuildContext &ctx, int oi) {
  const FusedOp &op = ctx.plan.ops[oi];
  const int id = op.node;
  const Node &n = ctx.graph.nodes[id];
  const int oh = ctx.heights[id], ow = ctx.widths[id], oc = n.channels;
  const int in = op.src_node >= 0 ? op.src_node : n.inputs[0];
  const int ic = ctx.graph.nodes[in].channels;
  const int ih = ctx.heights[in], iw = ctx.widths[in];
  int t, l, b, r;
  resolve_padding(n, ih, iw, &t, &l, &b, &r);
  const bool grouped = n.groups > 1;
  const memory::dims wdims =
      grouped ? memory::dims{n.groups, oc / n.groups, ic / n.groups, n.kernel_h, n.kernel_w}
              : memory::dims{oc, ic, n.kernel_h, n.kernel_w};
  const QuantRange &range = n.input_range;
  const onednn::Int8Conv q8 =
      onednn::plan_int8_conv(range, int8, ic, t > 0 || l > 0 || b > 0 || r > 0);
  const bool u8 = q8.u8;
  int src_value = ctx.value(in);
  if (q8.quantize && !u8) src_value = quantized(src_value, range, ic, ih, iw, false);

  ConvShape shape;
  shape.src = memory::desc(dims4(ic, ih, iw), u8 ? dt::u8 : act, u8 ? tag::nhwc : tag::any);
  shape.weights = memory::desc(wdims, u8 ? dt::s8 : act, tag::any);
  shape.bias = memory::desc({oc}, dt::f32, tag::a);
  shape.strides = {n.stride_h, n.stride_w};
  shape.dilates = {n.dilation_h - 1, n.dilation_w - 1};
  shape.pad_begin = {t, l};
  shape.pad_end = {b, r};
  std::vector<float> bias = op.bias.empty() ? std::vector<float>(oc, 0.f) : op.bias;
  onednn::Int8Weights qw;
  if (u8)
    qw = onednn::requantise_weights(op.weights, std::move(bias), range, q8.src_zero_point, oc, ic,
                                    n.groups, n.kernel_h, n.kernel_w);
  const onednn::U8Output out =
      u8 ? onednn::plan_u8_output(onednn::readers_range(ctx.graph, ctx.plan, oi), op.post, oc)
         : onednn::U8Output{};
  shape.dst = out.range ? memory::desc(dims4(oc, oh, ow), dt::u8, tag::nhwc)
                        : memory::desc(dims4(oc, oh, ow), u8 ? dt::f32 : act, tag::any);

  std::vector<std::pair<int, memory> > post_args;  // PReLU slopes
  size_t n_post = op.post.size();
  const onednn::Int8Weights *qp = u8 ? &qw : nullptr;
  auto pd = convolution_pd(eng, shape, op.post, n_post, qp, q8.src_zero_point, out, oc, &post_args);
  // oneDNN 2.6's jit convolutions take no PReLU post-op: with one, its
  // reference convolution runs, many times slower (docs/TFJS.md). The PReLU and
  // what follows it then run as steps of their own (a sum never follows it:
  // see residual_adds in onednn_fusion.cpp).
  const auto first_prelu = std::find_if(op.post.begin(), op.post.end(), [](const PostOp &p) {
    return !p.sum && p.act.kind == ActivationKind::kPrelu;
  });
  if (first_prelu != op.post.end() && std::string(pd.impl_info_str()).rfind("ref", 0) == 0) {
    n_post = static_cast<size_t>(first_prelu - op.post.begin());
    for (size_t k = n_post; k < op.post.size(); ++k)
      if (op.post[k].sum) throw std::runtime_error("a residual sum after a PReLU");
    pd = convolution_pd(eng, shape, op.post, n_post, qp, q8.src_zero_point, out, oc, &post_args);
  }
  note_scratch(pd.scratchpad_desc());
  // Weights: reordered once into the layout the kernel wants.
  const memory::desc w_user(wdims, u8 ? dt::s8 : dt::f32, grouped ? tag::goihw : tag::oihw);
  memory w_src(
      w_user, eng,
      u8 ? static_cast<void *>(qw.weights.data()) : const_cast<float *>(op.weights.data()));
  memory w(pd.weights_desc(), eng);
  dnnl::reorder(w_src, w).execute(strm, w_src, w);
  memory bm = const_memory(shape.bias, u8 ? qw.bias.data() : bias.data());
  strm.wait();

  const int src = u8 ? quantized(src_value, range, ic, ih, iw, true) : as(src_value, pd.src_desc());
  if (!(tensors[src].md == pd.src_desc()))
    throw std::runtime_error("the u8 convolution wants " + onednn::md_string(pd.src_desc()));
  const int dst = add_tensor(pd.dst_desc());
  if (op.sum_value >= 0) add_reorder(ctx.value(op.sum_value), dst, "residual copy");
  // Its readers find it already quantised with their range.
  if (out.range) quantized_cache.push_back({dst, *out.range, true, dst});
  Step &s = add_step(dnnl::convolution_forward(pd),
                     convolution_kind(n, id, ic, oc, u8, q8.src_zero_point, out.range != nullptr));
  s.macs = static_cast<std::int64_t>(oh) * ow * static_cast<std::int64_t>(op.weights.size());
  use(s, DNNL_ARG_SRC, src, false);
  s.const_args.emplace_back(DNNL_ARG_WEIGHTS, w);
  s.const_args.emplace_back(DNNL_ARG_BIAS, bm);
  for (auto &a : post_args) s.const_args.push_back(a);
  use(s, DNNL_ARG_DST, dst, true);
  int out_value = dst;
  for (size_t k = n_post; k < op.post.size(); ++k)
    out_value = activation_step(out_value, op.post[k].act, oc);
  return out_value;
}

// Add (two tensors) and ChannelAffine (y = s_c x + b_c): a binary primitive,
// the affine's shift as a binary post-op, then the fused activations.
int OneDnnEngine::Impl::build_binary(BuildContext &ctx, int oi) {
  const FusedOp &op = ctx.plan.ops[oi];
  const Node &n = ctx.graph.nodes[op.node];
  const int oh = ctx.heights[op.node], ow = ctx.widths[op.node], oc = n.channels;
  const int a = ctx.value(n.inputs[0]);
  const memory::desc a_md = tensors[a].md;
  std::vector<float> scale = n.scale, shift = n.shift;
  const bool add = n.op == OpKind::kAdd;
  int b = -1;
  memory::desc b_md;
  if (add) {
    b = as(ctx.value(n.inputs[1]), a_md);
    b_md = tensors[b].md;
  } else {
    if (scale.empty() && shift.empty()) scale = {1.f};
    if (scale.empty()) std::swap(scale, shift);  // shift only: one binary add
    b_md = memory::desc({1, scale.size() == 1 ? 1 : oc, 1, 1}, dt::f32, tag::nchw);
  }
  dnnl::primitive_attr attr = onednn::fresh_attr();
  dnnl::post_ops po;
  memory shift_mem;
  const bool affine_shift = !add && !shift.empty() && !n.scale.empty();
  if (affine_shift) {
    const memory::desc s_md({1, shift.size() == 1 ? 1 : oc, 1, 1}, dt::f32, tag::nchw);
    po.append_binary(dnnl::algorithm::binary_add, s_md);
    shift_mem = const_memory(s_md, shift.data());
  }
  std::vector<std::pair<int, memory> > post_args;  // PReLU slopes
  for (const PostOp &p : op.post) append_eltwise(po, p.act, &eng, oc, &post_args);
  attr.set_post_ops(po);
  const memory::desc dst_any(dims4(oc, oh, ow), act, tag::any);
  const auto alg =
      add || n.scale.empty() ? dnnl::algorithm::binary_add : dnnl::algorithm::binary_mul;
  dnnl::binary::desc d(alg, a_md, b_md, dst_any);
  dnnl::binary::primitive_desc pd(d, attr, eng);
  note_scratch(pd.scratchpad_desc());
  const int dst = add_tensor(pd.dst_desc());
  Step &s = add_step(dnnl::binary(pd), add ? "add" : "channel affine");
  use(s, DNNL_ARG_SRC_0, a, false);
  if (add)
    use(s, DNNL_ARG_SRC_1, b, false);
  else
    s.const_args.emplace_back(DNNL_ARG_SRC_1, const_memory(b_md, scale.data()));
  if (affine_shift)
    s.const_args.emplace_back(DNNL_ARG_ATTR_MULTIPLE_POST_OP(0) | DNNL_ARG_SRC_1, shift_mem);
  for (auto &arg : post_args) s.const_args.push_back(arg);
  use(s, DNNL_ARG_DST, dst, true);
  return dst;
}

int OneDnnEngine::Impl::build_concat(BuildContext &ctx, int oi) {
  const Node &n = ctx.graph.nodes[ctx.plan.ops[oi].node];
  const int id = ctx.plan.ops[oi].node;
  std::vector<int> srcs;
  std::vector<memory::desc> mds;
  for (int in : n.inputs) {
    int t = ctx.value(in);
    // Concat wants one data type; a custom op's f32 output is converted.
    if (tensors[t].md.data_type() != act)
      t = as(t, memory::desc(tensors[t].md.dims(), act, tag::nchw));
    srcs.push_back(t);
    mds.push_back(tensors[t].md);
  }
  const memory::desc dst_any(dims4(n.channels, ctx.heights[id], ctx.widths[id]), act, tag::any);
  dnnl::concat::primitive_desc pd(dst_any, 1, mds, eng, base_attr);
  note_scratch(pd.scratchpad_desc());
  const int dst = add_tensor(pd.dst_desc());
  Step &s = add_step(dnnl::concat(pd), "concat");
  for (size_t k = 0; k < srcs.size(); ++k)
    use(s, DNNL_ARG_MULTIPLE_SRC + static_cast<int>(k), srcs[k], false);
  use(s, DNNL_ARG_DST, dst, true);
  return dst;
}

int OneDnnEngine::Impl::build_resize(BuildContext &ctx, int oi) {
  const int id = ctx.plan.ops[oi].node;
  const Node &n = ctx.graph.nodes[id];
  const int oh = ctx.heights[id], ow = ctx.widths[id], oc = n.channels;
  const int in = n.inputs[0];
  const int ih = ctx.heights[in], iw = ctx.widths[in];
  const bool native = n.bilinear ? n.coordinates == ResizeCoordinates::kHalfPixel
                                 : n.coordinates == ResizeCoordinates::kAsymmetric;
  if (native) {
    // oneDNN's linear resampling is half-pixel with edge clamping, and its
    // nearest picks floor(x_out / zoom) for integer zooms: what the graph
    // means by those two.
    const int src = ctx.value(in);
    const memory::desc dst_any(dims4(oc, oh, ow), act, tag::any);
    dnnl::resampling_forward::desc d(
        dnnl::prop_kind::forward_inference,
        n.bilinear ? dnnl::algorithm::resampling_linear : dnnl::algorithm::resampling_nearest,
        tensors[src].md, dst_any);
    dnnl::resampling_forward::primitive_desc pd(d, base_attr, eng);
    note_scratch(pd.scratchpad_desc());
    const int dst = add_tensor(pd.dst_desc());
    Step &s = add_step(dnnl::resampling_forward(pd), "resize");
    use(s, DNNL_ARG_SRC, src, false);
    use(s, DNNL_ARG_DST, dst, true);
    return dst;
  }
  // The other modes: our own loop on plain f32.
  const int src = as(ctx.value(in), f32_plain(oc, ih, iw));
  const int dst = add_tensor(f32_plain(oc, oh, ow));
  Step &s = add_custom_step("resize");
  use(s, 0, src, false);
  use(s, 0, dst, true);
  auto kernel =
      std::make_shared<onednn::ResizeKernel>(oc, ih, iw, oh, ow, n.coordinates, n.bilinear);
  memory src_mem = tensors[src].mem, dst_mem = tensors[dst].mem;
  s.custom = [kernel, src_mem, dst_mem]() {
    kernel->run(static_cast<const float *>(src_mem.get_data_handle()),
                static_cast<float *>(dst_mem.get_data_handle()));
  };
  return dst;
}

int OneDnnEngine::Impl::build_pooling(BuildContext &ctx, int oi) {
  const int id = ctx.plan.ops[oi].node;
  const Node &n = ctx.graph.nodes[id];
  const int in = n.inputs[0];
  int t, l, b, r;
  resolve_padding(n, ctx.heights[in], ctx.widths[in], &t, &l, &b, &r);
  const int src = ctx.value(in);
  const memory::desc dst_any(dims4(n.channels, ctx.heights[id], ctx.widths[id]),
                             tensors[src].md.data_type(), tag::any);
  dnnl::pooling_forward::desc d(
      dnnl::prop_kind::forward_inference,
      n.op == OpKind::kMaxPool ? dnnl::algorithm::pooling_max
                               : dnnl::algorithm::pooling_avg_exclude_padding,
      tensors[src].md, dst_any, {n.stride_h, n.stride_w}, {n.kernel_h, n.kernel_w}, {t, l}, {b, r});
  dnnl::pooling_forward::primitive_desc pd(d, base_attr, eng);
  note_scratch(pd.scratchpad_desc());
  const int dst = add_tensor(pd.dst_desc());
  Step &s = add_step(dnnl::pooling_forward(pd), "pool");
  use(s, DNNL_ARG_SRC, src, false);
  use(s, DNNL_ARG_DST, dst, true);
  return dst;
}

// An average pool whose window is the whole input.
int OneDnnEngine::Impl::build_global_pool(BuildContext &ctx, int oi) {
  const Node &n = ctx.graph.nodes[ctx.plan.ops[oi].node];
  const int in = n.inputs[0];
  const int src = ctx.value(in);
  const memory::desc dst_any(dims4(n.channels, 1, 1), tensors[src].md.data_type(), tag::any);
  dnnl::pooling_forward::desc d(dnnl::prop_kind::forward_inference,
                                dnnl::algorithm::pooling_avg_exclude_padding, tensors[src].md,
                                dst_any, {1, 1}, {ctx.heights[in], ctx.widths[in]}, {0, 0}, {0, 0});
  dnnl::pooling_forward::primitive_desc pd(d, base_attr, eng);
  note_scratch(pd.scratchpad_desc());
  const int dst = add_tensor(pd.dst_desc());
  Step &s = add_step(dnnl::pooling_forward(pd), "global pool");
  use(s, DNNL_ARG_SRC, src, false);
  use(s, DNNL_ARG_DST, dst, true);
  return dst;
}

// Our own loop on plain f32 (facemesh pads channels only, on small tensors).
int OneDnnEngine::Impl::build_pad(BuildContext &ctx, int oi) {
  const int id = ctx.plan.ops[oi].node;
  const Node &n = ctx.graph.nodes[id];
  const int oh = ctx.heights[id], ow = ctx.widths[id], oc = n.channels;
  const int in = n.inputs[0];
  const int ic = ctx.graph.nodes[in].channels, ih = ctx.heights[in], iw = ctx.widths[in];
  const int src = as(ctx.value(in), f32_plain(ic, ih, iw));
  const int dst = add_tensor(f32_plain(oc, oh, ow));
  Step &s = add_custom_step("pad");
  use(s, 0, src, false);
  use(s, 0, dst, true);
  auto kernel = std::make_shared<onednn::PadKernel>(ic, ih, iw, oc, oh, ow, n.pad_channels_begin,
                                                    n.pad_top, n.pad_left);
  memory src_mem = tensors[src].mem, dst_mem = tensors[dst].mem;
  s.custom = [kernel, src_mem, dst_mem]() {
    kernel->run(static_cast<const float *>(src_mem.get_data_handle()),
                static_cast<float *>(dst_mem.get_data_handle()));
  };
  return dst;
}

// Our own loop (MeanVarianceNormKernel): oneDNN 2.6's batch normalisation
// with the frame's statistics was measured much less accurate than OpenCV DNN
// against a double-precision reference on the default model (docs/PERFORMANCE.md,
// "Where the time goes"), which the per-frame normalisation of every backbone
// layer amplifies. It runs in the
// producer's layout when that is NHWC (what oneDNN's AVX-512 f32 convolutions
// pick here), else NCHW.
int OneDnnEngine::Impl::build_mean_variance_norm(BuildContext &ctx, int oi) {
  const FusedOp &op = ctx.plan.ops[oi];
  const Node &n = ctx.graph.nodes[op.node];
  const int oh = ctx.heights[op.node], ow = ctx.widths[op.node], oc = n.channels;
  const int in = n.inputs[0];
  const memory::desc nhwc(dims4(oc, oh, ow), dt::f32, tag::nhwc);
  const memory::desc nchw = f32_plain(oc, oh, ow);
  const memory::desc &have = tensors[ctx.value(in)].md;
  const bool channels_last = !(have == nchw);
  const int src = as(ctx.value(in), channels_last ? nhwc : nchw);
  const int dst = add_tensor(channels_last ? nhwc : nchw);
  Step &s = add_custom_step("mean-variance norm");
  use(s, 0, src, false);
  use(s, 0, dst, true);
  std::vector<Activation> acts;
  for (const PostOp &p : op.post) acts.push_back(p.act);
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  auto kernel = std::make_shared<onednn::MeanVarianceNormKernel>(oc, oh, ow, channels_last, n,
                                                                 std::move(acts), threads);
  memory src_mem = tensors[src].mem, dst_mem = tensors[dst].mem;
  s.custom = [kernel, src_mem, dst_mem]() {
    kernel->run(static_cast<const float *>(src_mem.get_data_handle()),
                static_cast<float *>(dst_mem.get_data_handle()));
  };
  return dst;
}

int OneDnnEngine::Impl::activation_step(int src, const Activation &a, int c) {
  if (a.kind == ActivationKind::kPrelu) {
    memory slopes = prelu_slopes(eng, a, c);
    const memory::desc w_md = slopes.get_desc();
    dnnl::prelu_forward::desc d(dnnl::prop_kind::forward_inference, tensors[src].md, w_md);
    dnnl::prelu_forward::primitive_desc pd(d, base_attr, eng);
    note_scratch(pd.scratchpad_desc());
    memory w = slopes;
    if (!(pd.weights_desc() == w_md)) {
      w = memory(pd.weights_desc(), eng);
      dnnl::reorder(slopes, w).execute(strm, slopes, w);
      strm.wait();
    }
    const int dst = add_tensor(pd.dst_desc());
    Step &s = add_step(dnnl::prelu_forward(pd), "prelu");
    use(s, DNNL_ARG_SRC, src, false);
    s.const_args.emplace_back(DNNL_ARG_WEIGHTS, w);
    use(s, DNNL_ARG_DST, dst, true);
    return dst;
  }
  dnnl::algorithm alg = dnnl::algorithm::eltwise_linear;
  float alpha, beta;
  eltwise_of(a, &alg, &alpha, &beta);
  dnnl::eltwise_forward::desc d(dnnl::prop_kind::forward_inference, alg, tensors[src].md, alpha,
                                beta);
  dnnl::eltwise_forward::primitive_desc pd(d, base_attr, eng);
  note_scratch(pd.scratchpad_desc());
  const int dst = add_tensor(pd.dst_desc());
  Step &s = add_step(dnnl::eltwise_forward(pd), "activation");
  use(s, DNNL_ARG_SRC, src, false);
  use(s, DNNL_ARG_DST, dst, true);
  return dst;
}

}  // namespace pose::net

#endif  // POSE_HAVE_ONEDNN
