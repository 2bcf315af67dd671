// The oneDNN engine's decisions without oneDNN (lib/pose/net/onednn_fusion.h,
// onednn_int8.h): which nodes fold into which, with the folded weights
// checked against the arithmetic they replace; the INT8 zero-point algebra
// (a u8 convolution on the grid computes what the float one does, up to the
// s8 weight rounding); and, where oneDNN is built, the hand kernels
// (onednn_kernels.h) against the formulas they implement.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pose/net/graph.h"
#include "pose/net/onednn_fusion.h"
#include "pose/net/onednn_int8.h"
#include "pose/net/onednn_kernels.h"

namespace {

using namespace pose::net;
using namespace pose::net::onednn;

Graph start(int channels) {
  Graph g;
  Node in;
  in.op = OpKind::kInput;
  in.name = "input";
  in.channels = channels;
  g.add(in);
  return g;
}

std::vector<float> ramp(size_t n, float from, float step) {
  std::vector<float> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = from + step * static_cast<float>(i);
  return v;
}

// A convolution k x k of `out` filters, padded k / 2, with deterministic weights.
int conv(Graph &g, int in, int out, int k, Activation act = {}, int groups = 1) {
  const int ic = g.nodes[in].channels;
  Node n;
  n.op = OpKind::kConvolution;
  n.name = "conv" + std::to_string(g.nodes.size());
  n.inputs = {in};
  n.channels = out;
  n.kernel_h = n.kernel_w = k;
  n.groups = groups;
  n.pad_top = n.pad_left = n.pad_bottom = n.pad_right = k / 2;
  n.weights = ramp(static_cast<size_t>(out) * (ic / groups) * k * k, -0.5f, 0.01f);
  n.bias = ramp(out, 0.1f, 0.05f);
  n.activation = act;
  return g.add(n);
}

int node(Graph &g, OpKind kind, std::vector<int> inputs, Activation act = {}) {
  Node n;
  n.op = kind;
  n.name = "op" + std::to_string(g.nodes.size());
  n.inputs = std::move(inputs);
  n.activation = act;
  n.channels = g.nodes[n.inputs[0]].channels;
  return g.add(n);
}

FusionPlan plan_of(Graph &g, int output, bool int8 = false, int size = 8) {
  g.output = output;
  std::string e;
  EXPECT_TRUE(validate_graph(g, &e)) << e;
  std::vector<int> hs, ws;
  EXPECT_TRUE(infer_sizes(g, size, size, &hs, &ws, &e)) << e;
  return plan_fusion(g, hs, ws, int8);
}

TEST(OneDnnFusion, ActivationBecomesAPostOpOfItsOnlyProducer) {
  Graph g = start(3);
  const int c = conv(g, 0, 4, 3);
  const int a = node(g, OpKind::kActivation, {c}, Activation::relu6());
  const FusionPlan p = plan_of(g, a);
  ASSERT_EQ(p.ops.size(), 2u);  // the input, the convolution
  EXPECT_EQ(p.op_of[c], p.op_of[a]);
  const FusedOp &op = p.ops[p.op_of[a]];
  ASSERT_EQ(op.post.size(), 1u);
  EXPECT_FALSE(op.post[0].sum);
  EXPECT_EQ(op.post[0].act.kind, ActivationKind::kClip);
  EXPECT_EQ(op.post[0].act.hi, 6.f);
}

TEST(OneDnnFusion, ActivationOfAValueWithTwoReadersStaysAStep) {
  Graph g = start(3);
  const int c = conv(g, 0, 4, 3);
  const int a = node(g, OpKind::kActivation, {c}, Activation::relu());
  const int sum = node(g, OpKind::kAdd, {c, a});
  const FusionPlan p = plan_of(g, sum);
  EXPECT_NE(p.op_of[c], p.op_of[a]);
  EXPECT_TRUE(p.ops[p.op_of[c]].post.empty());
}

TEST(OneDnnFusion, ResidualAddRunsAsTheConvolutionsSum) {
  Graph g = start(3);
  const int x = conv(g, 0, 4, 3, Activation::relu());
  const int proj = conv(g, x, 4, 1);
  const int add = node(g, OpKind::kAdd, {proj, x}, Activation::relu());
  const FusionPlan p = plan_of(g, add);
  ASSERT_EQ(p.op_of[proj], p.op_of[add]);
  const FusedOp &op = p.ops[p.op_of[add]];
  EXPECT_EQ(op.node, proj);
  EXPECT_EQ(op.sum_value, x);  // copied into the output before the convolution adds to it
  ASSERT_EQ(op.post.size(), 2u);
  EXPECT_TRUE(op.post[0].sum);
  EXPECT_EQ(op.post[1].act.kind, ActivationKind::kRelu);
}

TEST(OneDnnFusion, ClampedConvolutionIsNotSummed) {
  // oneDNN 2.6 computes an eltwise post-op in front of a sum wrongly: the Add
  // stays a step of its own (test_onednn_engine ChainedClampedResiduals).
  Graph g = start(3);
  const int x = conv(g, 0, 4, 3);
  const int proj = conv(g, x, 4, 1, Activation::clip(-0.5f, 0.6f));
  const int add = node(g, OpKind::kAdd, {proj, x});
  const FusionPlan p = plan_of(g, add);
  EXPECT_NE(p.op_of[proj], p.op_of[add]);
  EXPECT_EQ(p.ops[p.op_of[add]].node, add);
  for (const FusedOp &op : p.ops) EXPECT_EQ(op.sum_value, -1);
}

TEST(OneDnnFusion, ChannelAffineFoldsIntoTheConvolutionsWeights) {
  Graph g = start(2);
  const int c = conv(g, 0, 3, 1);
  Node affine;
  affine.op = OpKind::kChannelAffine;
  affine.name = "bn";
  affine.inputs = {c};
  affine.scale = {2.f, -1.f, 0.5f};
  affine.shift = {0.25f, 0.f, -1.f};
  const int a = g.add(affine);
  const FusionPlan p = plan_of(g, a);
  ASSERT_EQ(p.op_of[a], p.op_of[c]);
  const FusedOp &op = p.ops[p.op_of[a]];
  const Node &cn = g.nodes[c];
  ASSERT_EQ(op.weights.size(), cn.weights.size());
  for (int o = 0; o < 3; ++o) {
    for (int i = 0; i < 2; ++i)
      EXPECT_FLOAT_EQ(op.weights[o * 2 + i], cn.weights[o * 2 + i] * affine.scale[o]);
    EXPECT_FLOAT_EQ(op.bias[o], cn.bias[o] * affine.scale[o] + affine.shift[o]);
  }
  // The graph's own weights are left as they were.
  EXPECT_FLOAT_EQ(g.nodes[c].weights[0], -0.5f);
}

// input -> 1x1 conv (4) -> depthwise 1x1 scale (4) -> reader 1x1 conv (3)
struct ScaleGraph {
  Graph g = start(2);
  int first, scale, reader;
  explicit ScaleGraph(int reader_k) {
    first = conv(g, 0, 4, 1);
    Node s;
    s.op = OpKind::kConvolution;
    s.name = "dw-scale";
    s.inputs = {first};
    s.channels = 4;
    s.groups = 4;
    s.weights = {0.5f, 2.f, -1.f, 3.f};
    s.bias = {0.1f, -0.2f, 0.3f, 0.f};
    scale = g.add(s);
    reader = conv(g, scale, 3, reader_k);
  }
};

TEST(OneDnnFusion, DepthwiseScaleFoldsIntoAnUnpaddedReader) {
  ScaleGraph s(1);
  const FusionPlan p = plan_of(s.g, s.reader);
  EXPECT_EQ(p.op_of[s.scale], -1);  // no step of its own
  const FusedOp &op = p.ops[p.op_of[s.reader]];
  EXPECT_EQ(op.src_node, s.first);  // the reader reads the scale's input
  const Node &r = s.g.nodes[s.reader], &sc = s.g.nodes[s.scale];
  // sum_i w_oi (s_i x_i + b_i) + c_o = sum_i (w_oi s_i) x_i + (c_o + sum_i w_oi b_i)
  for (int o = 0; o < 3; ++o) {
    double shift = 0;
    for (int i = 0; i < 4; ++i) {
      EXPECT_FLOAT_EQ(op.weights[o * 4 + i], r.weights[o * 4 + i] * sc.weights[i]);
      shift += static_cast<double>(r.weights[o * 4 + i]) * sc.bias[i];
    }
    EXPECT_FLOAT_EQ(op.bias[o], r.bias[o] + static_cast<float>(shift));
  }
}

TEST(OneDnnFusion, DepthwiseScaleStaysBeforeAPaddedReaderAndInInt8) {
  {
    ScaleGraph s(3);  // padding would read the scaled value as 0, not b_i
    const FusionPlan p = plan_of(s.g, s.reader);
    EXPECT_GE(p.op_of[s.scale], 0);
    EXPECT_EQ(p.ops[p.op_of[s.reader]].src_node, -1);
  }
  {
    ScaleGraph s(1);  // INT8: the reader quantises the scaled value with its own range
    const FusionPlan p = plan_of(s.g, s.reader, true);
    EXPECT_GE(p.op_of[s.scale], 0);
    EXPECT_EQ(p.ops[p.op_of[s.reader]].weights, s.g.nodes[s.reader].weights);
  }
}

QuantRange range(float lo, float hi, int levels = 256) {
  QuantRange r;
  r.valid = true;
  r.lo = lo;
  r.hi = hi;
  r.levels = levels;
  return r;
}

TEST(OneDnnFusion, ReadersRangeIsTheOneZeroBasedRangeAllReadersShare) {
  Graph g = start(3);
  const int x = conv(g, 0, 4, 1, Activation::relu());
  const int r1 = conv(g, x, 4, 3), r2 = conv(g, x, 4, 1);
  const int cat = node(g, OpKind::kConcat, {r1, r2});
  g.nodes[r1].input_range = g.nodes[r2].input_range = range(0.f, 2.55f);
  {
    const FusionPlan p = plan_of(g, cat, true);
    const QuantRange *r = readers_range(g, p, p.op_of[x]);
    ASSERT_NE(r, nullptr);
    EXPECT_EQ(r->hi, 2.55f);
    EXPECT_EQ(readers_range(g, p, p.op_of[cat]), nullptr);  // the output
  }
  g.nodes[r2].input_range = range(0.f, 5.1f);  // two grids: no single u8 value
  {
    const FusionPlan p = plan_of(g, cat, true);
    EXPECT_EQ(readers_range(g, p, p.op_of[x]), nullptr);
  }
  g.nodes[r2].input_range = range(-1.28f, 1.27f);  // not zero-based
  {
    const FusionPlan p = plan_of(g, cat, true);
    EXPECT_EQ(readers_range(g, p, p.op_of[x]), nullptr);
  }
}

TEST(OneDnnInt8, ConvolutionPlanFollowsTheRangeAndPadding) {
  // Zero-based: u8, padded or not, no zero point.
  Int8Conv c = plan_int8_conv(range(0.f, 6.f), true, 16, true);
  EXPECT_TRUE(c.quantize && c.u8);
  EXPECT_EQ(c.src_zero_point, 0);
  // Not zero-based and padded: the zero point that puts 0 on the grid,
  // zp = round(-lo / step) = round(1.28 / 0.01) = 128.
  c = plan_int8_conv(range(-1.28f, 1.27f), true, 16, true);
  EXPECT_TRUE(c.u8);
  EXPECT_EQ(c.src_zero_point, 128);
  // ... unpadded: u8 with lo in the bias, no zero point.
  c = plan_int8_conv(range(-1.28f, 1.27f), true, 16, false);
  EXPECT_TRUE(c.u8);
  EXPECT_EQ(c.src_zero_point, 0);
  // The first convolution (3 channels): f32 on the rounded input.
  c = plan_int8_conv(range(-1.28f, 1.27f), true, 3, true);
  EXPECT_TRUE(c.quantize);
  EXPECT_FALSE(c.u8);
  // More levels than u8 holds, or fp32: no u8.
  EXPECT_FALSE(plan_int8_conv(range(0.f, 6.f, 1024), true, 16, false).u8);
  EXPECT_FALSE(plan_int8_conv(range(0.f, 6.f), false, 16, false).quantize);
}

// The u8 x s8 arithmetic oneDNN runs with the requantised weights, for the
// input x = lo + step q, against the float convolution on the same x: equal up
// to the s8 rounding of the weights (half a weight step per tap).
TEST(OneDnnInt8, RequantisedWeightsComputeTheFloatConvolutionOnTheGrid) {
  const int oc = 3, ic = 8;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> wd(-0.8f, 0.8f);
  std::uniform_int_distribution<int> qd(0, 255);
  std::vector<float> w(oc * ic), bias = {0.3f, -0.1f, 0.f};  // 1x1, 8 -> 3
  for (float &v : w) v = wd(rng);
  for (const QuantRange &r : {range(0.f, 2.55f), range(-1.28f, 1.27f)}) {
    for (bool padded : {false, true}) {
      const Int8Conv c = plan_int8_conv(r, true, ic, padded);
      ASSERT_TRUE(c.u8);
      const Int8Weights q = requantise_weights(w, bias, r, c.src_zero_point, oc, ic, 1, 1, 1);
      const float step = (r.hi - r.lo) / 255.f;
      for (int trial = 0; trial < 20; ++trial) {
        std::vector<int> qin(ic);
        for (int &v : qin) v = qd(rng);
        for (int o = 0; o < oc; ++o) {
          double want = bias[o], acc = 0, bound = 0;
          for (int i = 0; i < ic; ++i) {
            want += w[o * ic + i] * (r.lo + step * qin[i]);
            acc += q.weights[o * ic + i] * (qin[i] - c.src_zero_point);
            bound += 0.5 * q.out_scales[o] * std::abs(qin[i] - c.src_zero_point);
          }
          // oneDNN 2.x: (acc + bias) * output scale.
          const double got = (acc + q.bias[o]) * q.out_scales[o];
          EXPECT_NEAR(got, want, bound + 1e-5) << "lo " << r.lo << " o " << o;
        }
      }
    }
  }
}

TEST(OneDnnInt8, U8OutputOnlyForClampChainsAndWholeSteps) {
  const QuantRange r = range(0.f, 2.55f);
  const std::vector<PostOp> relu = {{false, Activation::relu()}};
  U8Output out = plan_u8_output(&r, relu, 2);
  ASSERT_EQ(out.range, &r);
  ASSERT_EQ(out.steps.size(), 2u);
  EXPECT_FLOAT_EQ(out.steps[0], 0.01f);
  EXPECT_FALSE(out.per_channel);
  EXPECT_EQ(plan_u8_output(nullptr, relu, 2).range, nullptr);
  EXPECT_EQ(plan_u8_output(&r, {{false, Activation::elu(1.f)}}, 2).range, nullptr);
  EXPECT_EQ(plan_u8_output(&r, {{true, {}}}, 2).range, nullptr);  // a residual sum
  const QuantRange r16 = range(0.f, 2.55f, 16);
  EXPECT_EQ(plan_u8_output(&r16, relu, 2).range, nullptr);
  // Per channel: a clip below a channel's top has no single scaled bound.
  QuantRange pc = range(0.f, 4.f);
  pc.channel_lo = {0.f, 0.f};
  pc.channel_hi = {2.f, 4.f};
  out = plan_u8_output(&pc, {{false, Activation::clip(0.f, 6.f)}}, 2);
  ASSERT_EQ(out.range, &pc);
  EXPECT_TRUE(out.per_channel);
  EXPECT_FLOAT_EQ(out.steps[1], 4.f / 255.f);
  EXPECT_EQ(plan_u8_output(&pc, {{false, Activation::clip(0.f, 3.f)}}, 2).range, nullptr);
}

// --- The hand kernels (built with oneDNN only) ---
#ifdef POSE_HAVE_ONEDNN

TEST(OneDnnKernels, QuantizeRoundsToTheGridAsFakeQuantize) {
  // 3 channels (the repeated-factor path) x 37 pixels, channels last.
  const int c = 3, h = 1, w = 37;
  QuantRange r = range(-1.f, 1.f);
  r.channel_lo = {-1.f, 0.f, -2.f};
  r.channel_hi = {1.f, 2.55f, 2.f};
  std::vector<float> x(c * h * w);
  for (size_t i = 0; i < x.size(); ++i) x[i] = -2.5f + 0.047f * static_cast<float>(i);
  std::vector<std::uint8_t> q(x.size());
  std::vector<float> f(x.size());
  QuantizeKernel(r, c, h, w, true).run(x.data(), q.data());
  QuantizeKernel(r, c, h, w, false).run(x.data(), f.data());
  for (size_t i = 0; i < x.size(); ++i) {
    const int k = static_cast<int>(i % c);
    const double lo = r.channel_lo[k], step = (r.channel_hi[k] - lo) / 255.0;
    const double v = (std::min<double>(std::max<double>(x[i], lo), r.channel_hi[k]) - lo) / step;
    // (Exactly half a step apart, float and double may round apart.)
    if (std::fabs(v - std::floor(v) - 0.5) > 1e-3) {
      EXPECT_EQ(q[i], std::round(v)) << i;
    }
    EXPECT_NEAR(f[i], lo + step * q[i], 1e-5) << i;
  }
}

TEST(OneDnnKernels, ResizeAlignCornersKeepsTheCorners) {
  const std::vector<float> in = {0.f, 1.f, 2.f, 3.f};  // one 2 x 2 plane
  std::vector<float> out(9);
  ResizeKernel(1, 2, 2, 3, 3, ResizeCoordinates::kAlignCorners, true).run(in.data(), out.data());
  const std::vector<float> want = {0.f, 0.5f, 1.f, 1.f, 1.5f, 2.f, 2.f, 2.5f, 3.f};
  for (int i = 0; i < 9; ++i) EXPECT_FLOAT_EQ(out[i], want[i]) << i;
  // Nearest: the cell that holds the sample position (0, 0.5, 1 -> cells 0, 0, 1).
  ResizeKernel(1, 2, 2, 3, 3, ResizeCoordinates::kAlignCorners, false).run(in.data(), out.data());
  const std::vector<float> nearest = {0.f, 0.f, 1.f, 0.f, 0.f, 1.f, 2.f, 2.f, 3.f};
  for (int i = 0; i < 9; ++i) EXPECT_EQ(out[i], nearest[i]) << i;
}

TEST(OneDnnKernels, MeanVarianceNormGivesZeroMeanUnitVariancePerChannel) {
  const int c = 5, h = 7, w = 9;
  Node n;
  n.op = OpKind::kMeanVarianceNorm;
  n.epsilon = 0.f;
  for (bool channels_last : {true, false}) {
    std::vector<float> x(c * h * w), y(x.size());
    for (size_t i = 0; i < x.size(); ++i) x[i] = std::sin(0.37f * i) * (1 + i % c) + i % 3;
    MeanVarianceNormKernel(c, h, w, channels_last, n, {}, 2).run(x.data(), y.data());
    for (int k = 0; k < c; ++k) {
      double s1 = 0, s2 = 0;
      for (int p = 0; p < h * w; ++p) {
        const float v = channels_last ? y[p * c + k] : y[k * h * w + p];
        s1 += v;
        s2 += v * v;
      }
      EXPECT_NEAR(s1 / (h * w), 0.0, 1e-5) << k;
      EXPECT_NEAR(s2 / (h * w), 1.0, 1e-4) << k;
    }
  }
}

#endif  // POSE_HAVE_ONEDNN

}  // namespace
