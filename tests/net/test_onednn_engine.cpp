// The oneDNN engine, op by op, on small generated graphs against the plain-loop
// reference executor (graph_reference.h, written from graph.h alone): FP32 within 1e-4 (relative to the output's
// range), BF16 within 2 % of it; bad graphs and sizes give error strings.
// Skipped (77) when gst-pose was built without oneDNN.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "graph_reference.h"
#include "pose/net/graph.h"
#include "pose/net/onednn_engine.h"
#include "pose/net/opencv_graph.h"
#include "pose/net/net_runner.h"
#include "pose_test_frames.h"

namespace {

using namespace pose::net;
using pose_test::RefTensor;

std::mt19937 &rng() {
  static std::mt19937 r(1234);
  return r;
}

std::vector<float> uniform(size_t n, float lo, float hi) {
  std::uniform_real_distribution<float> d(lo, hi);
  std::vector<float> v(n);
  for (float &x : v) x = d(rng());
  return v;
}

Graph start(int channels) {
  Graph g;
  Node in;
  in.op = OpKind::kInput;
  in.name = "input";
  in.channels = channels;
  g.add(in);
  return g;
}

int channels_of(Graph &g, int id) {
  std::string e;
  Graph copy = g;
  copy.output = id;
  EXPECT_TRUE(validate_graph(copy, &e)) << e;
  return copy.nodes[id].channels;
}

// Positional so the cases read as one line each; trailing fields default.
struct ConvSpec {
  ConvSpec(int out_ = 8, int k_ = 3, int stride_ = 1, int dilation_ = 1, int groups_ = 1,
           int pad_ = -1, PadMode mode_ = PadMode::kExplicit, Activation act_ = {},
           bool bias_ = true)
      : out(out_),
        k(k_),
        stride(stride_),
        dilation(dilation_),
        groups(groups_),
        pad(pad_),
        mode(mode_),
        act(act_),
        bias(bias_) {}
  int out, k, stride, dilation, groups, pad;  // pad -1: same (k/2 * dilation)
  PadMode mode;
  Activation act;
  bool bias;
};

int conv(Graph &g, int in, ConvSpec s) {
  const int ic = channels_of(g, in);
  Node n;
  n.op = OpKind::kConvolution;
  n.name = "conv" + std::to_string(g.nodes.size());
  n.inputs = {in};
  n.channels = s.out;
  n.kernel_h = n.kernel_w = s.k;
  n.stride_h = n.stride_w = s.stride;
  n.dilation_h = n.dilation_w = s.dilation;
  n.groups = s.groups;
  n.pad_mode = s.mode;
  const int pad = s.pad < 0 ? (s.k / 2) * s.dilation : s.pad;
  n.pad_top = n.pad_left = n.pad_bottom = n.pad_right = pad;
  const size_t fan = static_cast<size_t>(ic / s.groups) * s.k * s.k;
  const float lim = 1.5f / std::sqrt(static_cast<float>(fan));
  n.weights = uniform(s.out * fan, -lim, lim);
  if (s.bias) n.bias = uniform(s.out, -0.2f, 0.2f);
  n.activation = s.act;
  return g.add(n);
}

int op(Graph &g, OpKind kind, std::vector<int> inputs, Activation act = {}) {
  Node n;
  n.op = kind;
  n.name = "op" + std::to_string(g.nodes.size());
  n.inputs = std::move(inputs);
  n.activation = act;
  return g.add(n);
}

int resize(Graph &g, int in, int zh, int zw, ResizeCoordinates mode, bool bilinear = true) {
  Node n;
  n.op = OpKind::kResize;
  n.name = "resize" + std::to_string(g.nodes.size());
  n.inputs = {in};
  n.zoom_h = zh;
  n.zoom_w = zw;
  n.coordinates = mode;
  n.bilinear = bilinear;
  return g.add(n);
}

int pool(Graph &g, int in, OpKind kind, int k, int stride, PadMode mode, int pad = 0) {
  Node n;
  n.op = kind;
  n.name = "pool" + std::to_string(g.nodes.size());
  n.inputs = {in};
  n.kernel_h = n.kernel_w = k;
  n.stride_h = n.stride_w = stride;
  n.pad_mode = mode;
  n.pad_top = n.pad_left = n.pad_bottom = n.pad_right = pad;
  return g.add(n);
}

int affine(Graph &g, int in, std::vector<float> scale, std::vector<float> shift,
           Activation act = {}) {
  Node n;
  n.op = OpKind::kChannelAffine;
  n.name = "affine" + std::to_string(g.nodes.size());
  n.inputs = {in};
  n.scale = std::move(scale);
  n.shift = std::move(shift);
  n.activation = act;
  return g.add(n);
}

// Runs the engine and the reference on one random input; returns the largest
// difference divided by max(1, the reference output's range).
double engine_error(Graph g, int out, int w, int h, Precision p = Precision::kFp32,
                    int threads = 0) {
  g.output = out;
  std::string e;
  EXPECT_TRUE(validate_graph(g, &e)) << e;
  RefTensor in;
  in.c = g.nodes[0].channels;
  in.h = h;
  in.w = w;
  in.data = uniform(static_cast<size_t>(in.c) * h * w, -1.f, 1.f);
  RefTensor ref;
  EXPECT_TRUE(pose_test::run_reference(g, in, &ref, &e)) << e;
  OneDnnEngine::Options opt;
  opt.precision = p;
  opt.threads = threads;
  auto eng = OneDnnEngine::create(g, w, h, opt, &e);
  EXPECT_TRUE(eng) << e;
  if (!eng) return 1e9;
  EXPECT_EQ(eng->output_channels(), ref.c);
  EXPECT_EQ(eng->output_height(), ref.h);
  EXPECT_EQ(eng->output_width(), ref.w);
  std::vector<float> got(ref.data.size(), -7.f);
  // Twice: the planned buffers must not carry state from one frame to the next.
  for (int pass = 0; pass < 2; ++pass)
    EXPECT_TRUE(eng->forward(in.data.data(), got.data(), &e)) << e;
  const auto [mn, mx] = std::minmax_element(ref.data.begin(), ref.data.end());
  double worst = 0;
  for (size_t i = 0; i < got.size(); ++i)
    worst = std::max(worst, std::abs(double(got[i]) - ref.data[i]));
  return worst / std::max(1.0, double(*mx - *mn));
}

constexpr double kFp32Tol = 1e-4;

TEST(OneDnnEngine, Convolutions) {
  struct Case {
    const char *what;
    ConvSpec spec;
    int in_c;
  };
  const Case cases[] = {
      {"1x1", {16, 1, 1, 1, 1, 0}, 24},
      {"3x3 pad 1 relu", {8, 3, 1, 1, 1, -1, PadMode::kExplicit, Activation::relu()}, 5},
      {"3x3 s2 same-upper relu6", {8, 3, 2, 1, 1, 0, PadMode::kSameUpper, Activation::relu6()}, 3},
      {"3x3 s2 same-lower", {8, 3, 2, 1, 1, 0, PadMode::kSameLower, Activation::none()}, 4},
      {"3x3 valid no bias", {8, 3, 1, 1, 1, 0, PadMode::kValid, Activation::none(), false}, 6},
      {"3x3 dilation 2", {8, 3, 1, 2, 1, -1, PadMode::kExplicit, Activation::elu(1.0f)}, 8},
      {"3x3 depthwise relu6", {32, 3, 1, 1, 32, -1, PadMode::kExplicit, Activation::relu6()}, 32},
      {"3x3 depthwise s2", {24, 3, 2, 1, 24, 0, PadMode::kSameUpper, Activation::relu()}, 24},
      {"3x3 grouped", {16, 3, 1, 1, 4, -1}, 8},
      {"7x7 elu", {8, 7, 1, 1, 1, -1, PadMode::kExplicit, Activation::elu(0.5f)}, 8},
      {"1x1 sigmoid",
       {19, 1, 1, 1, 1, 0, PadMode::kExplicit, Activation{ActivationKind::kSigmoid, 0.f, 0.f, 1.f}},
       16},
      {"1x1 tanh",
       {19, 1, 1, 1, 1, 0, PadMode::kExplicit, Activation{ActivationKind::kTanh, 0.f, 0.f, 1.f}},
       16},
  };
  for (const Case &c : cases) {
    Graph g = start(c.in_c);
    const int out = conv(g, 0, c.spec);
    EXPECT_LT(engine_error(g, out, 13, 11), kFp32Tol) << c.what;
  }
}

TEST(OneDnnEngine, ResidualAddFusedAndPlain) {
  Graph g = start(8);
  const int a = conv(g, 0, {16, 1, 1, 1, 1, 0, PadMode::kExplicit, Activation::relu6()});
  const int b = conv(g, a, {16, 3, 1, 1, 16, -1, PadMode::kExplicit, Activation::relu6()});
  const int c = conv(g, b, {16, 1, 1, 1, 1, 0});
  const int sum = op(g, OpKind::kAdd, {a, c}, Activation::relu());  // fused: sum post-op
  EXPECT_LT(engine_error(g, sum, 12, 10), kFp32Tol);
  // Both operands used elsewhere too: a plain binary add.
  Graph h = start(8);
  const int x = conv(h, 0, {8, 1, 1, 1, 1, 0});
  const int y = conv(h, 0, {8, 3, 1, 1, 1, -1});
  const int s = op(h, OpKind::kAdd, {x, y});
  const int cat = op(h, OpKind::kConcat, {s, x, y});
  EXPECT_LT(engine_error(h, cat, 12, 10), kFp32Tol);
  // An Add of the input with itself after an activation node.
  Graph k = start(3);
  const int r = op(k, OpKind::kActivation, {0}, Activation::relu());
  const int d = op(k, OpKind::kAdd, {r, r}, Activation::clip(-0.5f, 0.7f));
  EXPECT_LT(engine_error(k, d, 9, 7), kFp32Tol);
}

// Inverted residual blocks in a row, each Add clamped (what TFLite's uint8
// files carry) and feeding both the next block and the next Add.
TEST(OneDnnEngine, ChainedClampedResiduals) {
  Graph g = start(8);
  int x = conv(g, 0, {16, 1, 1, 1, 1, 0});
  for (int i = 0; i < 3; ++i) {
    const int e = conv(g, x, {48, 1, 1, 1, 1, 0, PadMode::kExplicit, Activation::relu6()});
    const int d = conv(g, e, {48, 3, 1, 1, 48, -1, PadMode::kExplicit, Activation::relu6()});
    // The projection clamped too, before the sum.
    const int p =
        conv(g, d, {16, 1, 1, 1, 1, 0, PadMode::kExplicit, Activation::clip(-0.5f, 0.6f)});
    x = op(g, OpKind::kAdd, {p, x}, Activation::clip(-0.8f, 0.9f));
  }
  EXPECT_LT(engine_error(g, x, 12, 10), kFp32Tol);
}

TEST(OneDnnEngine, ChannelAffineAtInputAndFolded) {
  Graph g = start(3);
  const int pre = affine(g, 0, {1 / 255.f, 2.f, 0.5f}, {-0.5f, 0.1f, 0.f});
  const int c = conv(g, pre, {8, 3, 2, 1, 1, 0, PadMode::kSameUpper});
  const int bn = affine(g, c, uniform(8, 0.5f, 2.f), uniform(8, -1.f, 1.f), Activation::relu());
  EXPECT_LT(engine_error(g, bn, 20, 16), kFp32Tol);
  Graph s = start(4);
  const int sc = affine(s, 0, {3.f}, {});
  const int sh = affine(s, sc, {}, {0.25f}, Activation::relu6());
  EXPECT_LT(engine_error(s, sh, 9, 9), kFp32Tol);
}

// Steps of one kind in a profiled forward of `g` (to see what was fused).
int steps_of_kind(Graph g, int out, int w, int h, const std::string &kind) {
  g.output = out;
  std::string e;
  EXPECT_TRUE(validate_graph(g, &e)) << e;
  auto eng = OneDnnEngine::create(g, w, h, {}, &e);
  EXPECT_TRUE(eng) << e;
  if (!eng) return -1;
  std::vector<float> in(static_cast<size_t>(g.nodes[0].channels) * w * h, 0.5f);
  std::vector<float> got(static_cast<size_t>(eng->output_channels()) * eng->output_height() *
                         eng->output_width());
  std::vector<StepProfile> profile;
  EXPECT_TRUE(eng->forward_profiled(in.data(), got.data(), &profile, &e)) << e;
  for (const StepProfile &p : profile)
    if (p.kind == kind) return p.count;
  return 0;
}

// The PINTO models' separable convolutions: a depthwise 1x1 (per-channel scale
// and shift) before a pointwise one is folded into it; a padded reader, a
// second reader or the graph's output keep it as a step of its own.
TEST(OneDnnEngine, DepthwiseScaleFoldedIntoItsReader) {
  // (Each graph starts with a convolution: the first one's step is "conv first".)
  Graph g = start(3);
  const int dw = conv(g, conv(g, 0, {8, 3, 1, 1, 1, -1}), {8, 3, 1, 1, 8, -1});
  const int pw = conv(g, dw, {16, 1, 1, 1, 1, 0, PadMode::kExplicit, Activation::relu()});
  const int scale = conv(g, pw, {16, 1, 1, 1, 16, 0});
  const int out = conv(g, scale, {12, 1, 1, 1, 1, 0});
  EXPECT_LT(engine_error(g, out, 13, 11), kFp32Tol);
  EXPECT_EQ(steps_of_kind(g, out, 13, 11, "conv 1x1 dw"), 0);

  // A strided unpadded reader: folded too.
  Graph s = start(3);
  const int ss = conv(s, conv(s, 0, {8, 3, 1, 1, 1, -1}), {8, 1, 1, 1, 8, 0});
  const int strided = conv(s, ss, {12, 3, 2, 1, 1, 0, PadMode::kValid});
  EXPECT_LT(engine_error(s, strided, 13, 11), kFp32Tol);
  EXPECT_EQ(steps_of_kind(s, strided, 13, 11, "conv 1x1 dw"), 0);

  // A padded reader keeps it: the padding must read 0, not the shift.
  Graph p = start(3);
  const int ps = conv(p, conv(p, 0, {8, 3, 1, 1, 1, -1}), {8, 1, 1, 1, 8, 0});
  const int padded = conv(p, ps, {6, 3, 1, 1, 1, -1});
  EXPECT_LT(engine_error(p, padded, 13, 11), kFp32Tol);
  EXPECT_EQ(steps_of_kind(p, padded, 13, 11, "conv 1x1 dw"), 1);

  // So do two readers, and the graph's output.
  Graph t = start(3);
  const int ts = conv(t, conv(t, 0, {8, 3, 1, 1, 1, -1}), {8, 1, 1, 1, 8, 0});
  const int cat =
      op(t, OpKind::kConcat, {conv(t, ts, {4, 1, 1, 1, 1, 0}), conv(t, ts, {4, 1, 1, 1, 1, 0})});
  EXPECT_LT(engine_error(t, cat, 13, 11), kFp32Tol);
  EXPECT_EQ(steps_of_kind(t, cat, 13, 11, "conv 1x1 dw"), 1);
  EXPECT_LT(engine_error(t, ts, 13, 11), kFp32Tol);
  EXPECT_EQ(steps_of_kind(t, ts, 13, 11, "conv 1x1 dw"), 1);

  // One-channel 1x1 convolutions in a row (each both a scale and a dense
  // reader of the one before): none is folded, and the result is right.
  Graph one = start(3);
  const int s1 = conv(one, conv(one, 0, {1, 3, 1, 1, 1, -1}), {1, 1, 1, 1, 1, 0});
  const int s2 = conv(one, s1, {1, 1, 1, 1, 1, 0});
  const int last = conv(one, s2, {4, 1, 1, 1, 1, 0});
  EXPECT_LT(engine_error(one, last, 13, 11), kFp32Tol);
}

TEST(OneDnnEngine, ConcatOfUnalignedChannelCounts) {
  Graph g = start(8);
  const int a = conv(g, 0, {19, 1, 1, 1, 1, 0});
  const int b = conv(g, 0, {38, 3, 1, 1, 1, -1, PadMode::kExplicit, Activation::relu()});
  const int c = conv(g, 0, {32, 1, 1, 1, 1, 0});
  const int cat = op(g, OpKind::kConcat, {a, b, c, 0});
  const int after = conv(g, cat, {16, 3, 1, 1, 1, -1});
  EXPECT_LT(engine_error(g, after, 15, 12), kFp32Tol);
  EXPECT_LT(engine_error(g, cat, 15, 12), kFp32Tol);
}

TEST(OneDnnEngine, ResizeEveryCoordinateMode) {
  const ResizeCoordinates modes[] = {ResizeCoordinates::kAsymmetric, ResizeCoordinates::kHalfPixel,
                                     ResizeCoordinates::kAlignCorners};
  for (ResizeCoordinates m : modes)
    for (bool bilinear : {true, false})
      for (auto [zh, zw] : {std::pair{2, 2}, std::pair{4, 4}, std::pair{2, 3}}) {
        Graph g = start(4);
        const int c = conv(g, 0, {20, 3, 1, 1, 1, -1});
        const int r = resize(g, c, zh, zw, m, bilinear);
        const int cat = op(g, OpKind::kConcat, {r, resize(g, 0, zh, zw, m, bilinear)});
        EXPECT_LT(engine_error(g, cat, 7, 5), kFp32Tol)
            << "mode " << static_cast<int>(m) << " bilinear " << bilinear << " zoom " << zh << "x"
            << zw;
      }
}

TEST(OneDnnEngine, Pooling) {
  for (OpKind k : {OpKind::kMaxPool, OpKind::kAvgPool}) {
    Graph g = start(6);
    const int c = conv(g, 0, {16, 3, 1, 1, 1, -1});
    const int p1 = pool(g, c, k, 3, 2, PadMode::kSameUpper);
    const int p2 = pool(g, p1, k, 2, 2, PadMode::kValid);
    const int p3 = pool(g, p2, k, 3, 1, PadMode::kExplicit, 1);
    EXPECT_LT(engine_error(g, p3, 23, 19), kFp32Tol) << static_cast<int>(k);
  }
}

// The ops of the TensorFlow.js landmark models (tfjs_graph.h): PReLU fused
// into a convolution, after a residual sum, and alone (one slope: LeakyRelu);
// zero padding of channels and of rows and columns; a global average pool and
// dense layers (1 x 1 convolutions of the pooled value) concatenated. Both
// engines against the reference.
double opencv_error(Graph g, int out, int w, int h) {
  g.output = out;
  std::string e;
  EXPECT_TRUE(validate_graph(g, &e)) << e;
  RefTensor in;
  in.c = g.nodes[0].channels;
  in.h = h;
  in.w = w;
  in.data = uniform(static_cast<size_t>(in.c) * h * w, -1.f, 1.f);
  RefTensor ref;
  EXPECT_TRUE(pose_test::run_reference(g, in, &ref, &e)) << e;
  OpenCvNetOptions options;
  options.input_height = h;
  options.input_width = w;
  cv::dnn::Net net = build_opencv_net(g, options, &e);
  EXPECT_FALSE(net.empty()) << e;
  if (net.empty()) return 1e9;
  const int dims[] = {1, in.c, h, w};
  net.setInput(cv::Mat(4, dims, CV_32F, in.data.data()));
  const cv::Mat got = net.forward();
  EXPECT_EQ(got.total(), ref.data.size());
  if (got.total() != ref.data.size()) return 1e9;
  const auto [mn, mx] = std::minmax_element(ref.data.begin(), ref.data.end());
  double worst = 0;
  for (size_t i = 0; i < ref.data.size(); ++i)
    worst = std::max(worst, std::abs(double(got.ptr<float>()[i]) - ref.data[i]));
  return worst / std::max(1.0, double(*mx - *mn));
}

int pad_node(Graph &g, int in, int top, int left, int bottom, int right, int c0, int c1) {
  Node n;
  n.op = OpKind::kPad;
  n.name = "pad" + std::to_string(g.nodes.size());
  n.inputs = {in};
  n.pad_top = top;
  n.pad_left = left;
  n.pad_bottom = bottom;
  n.pad_right = right;
  n.pad_channels_begin = c0;
  n.pad_channels_end = c1;
  return g.add(n);
}

TEST(OneDnnEngine, LandmarkModelOps) {
  Graph g = start(3);
  const int a =
      conv(g, 0, {16, 3, 2, 1, 1, 0, PadMode::kSameUpper, Activation::prelu(uniform(16, 0, 0.5f))});
  const int d = conv(g, a, {16, 3, 1, 1, 16, -1});
  const int p = conv(g, d, {16, 1, 1, 1, 1, 0});
  const int sum = op(g, OpKind::kAdd, {p, a}, Activation::prelu(uniform(16, -0.3f, 0.3f)));
  const int mp = pool(g, sum, OpKind::kMaxPool, 2, 2, PadMode::kValid);
  const int padded = pad_node(g, mp, 0, 0, 0, 0, 0, 8);  // facemesh's channel padding
  const int e = conv(g, padded, {24, 1, 1, 1, 1, 0});
  const int sum2 = op(g, OpKind::kAdd, {e, padded});
  const int leaky = op(g, OpKind::kActivation, {sum2}, Activation::prelu({0.1f}));
  const int spatial = pad_node(g, leaky, 1, 2, 3, 0, 2, 1);
  const int gap = op(g, OpKind::kGlobalAvgPool, {spatial});
  const int dense1 = conv(g, gap, {63, 1, 1, 1, 1, 0});
  const int dense2 =
      conv(g, gap, {1, 1, 1, 1, 1, 0, PadMode::kExplicit, Activation{ActivationKind::kSigmoid}});
  const int out = op(g, OpKind::kConcat, {dense1, dense2});
  for (int node : {a, sum, padded, leaky, spatial, gap, out}) {
    EXPECT_LT(engine_error(g, node, 21, 17), kFp32Tol) << "node " << node;
    EXPECT_LT(opencv_error(g, node, 21, 17), kFp32Tol) << "node " << node;
  }
}

TEST(OneDnnEngine, MeanVarianceNormPerFrame) {
  for (Activation act : {Activation::none(), Activation::relu(), Activation::relu6()}) {
    Graph g = start(5);
    const int c = conv(g, 0, {24, 3, 2, 1, 1, 0, PadMode::kSameUpper});
    Node n;
    n.op = OpKind::kMeanVarianceNorm;
    n.name = "mvn";
    n.inputs = {c};
    n.scale = uniform(24, 0.5f, 2.f);
    n.shift = uniform(24, -1.f, 1.f);
    n.epsilon = 1e-3f;
    n.activation = act;
    const int m = g.add(n);
    const int after = conv(g, m, {16, 1, 1, 1, 1, 0});
    EXPECT_LT(engine_error(g, after, 30, 22), kFp32Tol) << static_cast<int>(act.kind);
  }
}

// A mobilenet-v2-like PAF network: strided stem, inverted residuals,
// multi-scale features resized and concatenated, two stages whose outputs
// (heatmaps, PAFs) feed the next with the features.
Graph mobilenet_like(int width_mult = 16) {
  Graph g = start(3);
  const int pre = affine(g, 0, {1 / 128.f}, {-1.f});
  int x = conv(g, pre, {width_mult, 3, 2, 1, 1, 0, PadMode::kSameUpper, Activation::relu6()});
  auto block = [&](int in, int out, int stride, bool residual) {
    const int ic = channels_of(g, in);
    const int e = conv(g, in, {ic * 6, 1, 1, 1, 1, 0, PadMode::kExplicit, Activation::relu6()});
    const int d =
        conv(g, e, {ic * 6, 3, stride, 1, ic * 6, 0, PadMode::kSameUpper, Activation::relu6()});
    const int p = conv(g, d, {out, 1, 1, 1, 1, 0});
    return residual ? op(g, OpKind::kAdd, {in, p}) : p;
  };
  x = block(x, width_mult, 1, true);
  const int s4 = block(x, width_mult * 3 / 2, 2, false);
  const int s8 = block(block(s4, width_mult * 2, 2, false), width_mult * 2, 1, true);
  const int s16 = block(s8, width_mult * 4, 2, false);
  const int s4p = pool(g, s4, OpKind::kMaxPool, 2, 2, PadMode::kSameUpper);
  const int up = resize(g, s16, 2, 2, ResizeCoordinates::kAsymmetric);
  const int feat = op(g, OpKind::kConcat, {s4p, s8, up});
  int prev = -1;
  std::vector<int> outs;
  for (int stage = 0; stage < 2; ++stage) {
    const int in = prev < 0 ? feat : prev;
    const int h1 = conv(g, in, {32, 3, 1, 1, 1, -1, PadMode::kExplicit, Activation::relu()});
    const int heat = conv(g, h1, {19, 1, 1, 1, 1, 0});
    const int p1 = conv(g, in, {32, 3, 1, 1, 1, -1, PadMode::kExplicit, Activation::relu()});
    const int paf = conv(g, p1, {38, 1, 1, 1, 1, 0});
    outs = {heat, paf};
    if (stage == 0) prev = op(g, OpKind::kConcat, {heat, paf, feat});  // no dead ends
  }
  g.output = op(g, OpKind::kConcat, outs);
  return g;
}

TEST(OneDnnEngine, MobilenetLikeNetworkOneAndTwoThreads) {
  Graph g = mobilenet_like();
  EXPECT_LT(engine_error(g, g.output, 64, 48, Precision::kFp32, 1), kFp32Tol);
  EXPECT_LT(engine_error(g, g.output, 80, 48, Precision::kFp32, 2), kFp32Tol);
}

TEST(OneDnnEngine, Bf16WhereTheCpuHasIt) {
  std::string why;
  if (!onednn_supports(Precision::kBf16, &why)) GTEST_SKIP() << why;
  Graph g = mobilenet_like();
  EXPECT_LT(engine_error(g, g.output, 64, 48, Precision::kBf16), 0.03);
}

TEST(OneDnnEngine, AutoPrecisionFollowsQuantisation) {
  Graph g = mobilenet_like();
  EXPECT_EQ(auto_precision(g), Precision::kFp32);
  for (Node &n : g.nodes)
    if (n.op == OpKind::kConvolution) {
      n.input_range.valid = true;
      n.input_range.hi = 6.f;
    }
  EXPECT_TRUE(has_activation_ranges(g));
  EXPECT_EQ(auto_precision(g), Precision::kFp32);  // ranges kept, float arithmetic asked for
  g.emulate_quantization = true;
  EXPECT_EQ(auto_precision(g), Precision::kInt8);
}

// NetRunner's engine choice on a generated PAF-like graph: oneDNN and OpenCV
// DNN (build_opencv_net) on the same frame agree to 1e-4 of the output range;
// explicit precisions OpenCV DNN lacks are errors.
TEST(OneDnnEngine, NetRunnerEnginesAgree) {
  const Graph g = mobilenet_like();
  cv::Mat frame(96, 128, CV_8UC3);
  cv::randu(frame, 0, 255);
  const pose::FrameView view = pose_test_bgr_view(frame);
  pose::RunnerConfig cfg;
  cfg.net_width = 64;
  cfg.net_height = 48;
  cfg.threads = 1;
  std::string e;
  cfg.engine = pose::EngineChoice::kOpenCv;
  auto cv_runner = pose::NetRunner::create(g, cfg, &e);
  ASSERT_TRUE(cv_runner) << e;
  EXPECT_STREQ(cv_runner->engine_name(), "opencv");
  cfg.engine = pose::EngineChoice::kAuto;
  auto dnn_runner = pose::NetRunner::create(g, cfg, &e);
  ASSERT_TRUE(dnn_runner) << e;
  EXPECT_STREQ(dnn_runner->engine_name(), "onednn") << dnn_runner->engine_note();
  EXPECT_EQ(dnn_runner->precision(), Precision::kFp32);
  pose::RunResult a, b;
  ASSERT_TRUE(cv_runner->run(view, &a, &e)) << e;
  ASSERT_TRUE(dnn_runner->run(view, &b, &e)) << e;
  ASSERT_EQ(a.tensor.total(), b.tensor.total());
  ASSERT_EQ(a.tensor.size[0], 57);
  double lo, hi;
  cv::minMaxLoc(a.tensor.reshape(1, 1), &lo, &hi);
  EXPECT_LT(cv::norm(a.tensor.reshape(1, 1), b.tensor.reshape(1, 1), cv::NORM_INF) /
                std::max(1.0, hi - lo),
            1e-4);
  // A second frame size (net-width=-1 follows the frame): another oneDNN instance.
  cfg.net_width = -1;
  auto follow = pose::NetRunner::create(g, cfg, &e);
  ASSERT_TRUE(follow) << e;
  ASSERT_TRUE(follow->run(view, &b, &e)) << e;
  EXPECT_EQ(b.geometry.net_width, 64);
  cfg.net_width = 64;
  cfg.engine = pose::EngineChoice::kOpenCv;
  cfg.precision = Precision::kBf16;
  EXPECT_FALSE(pose::NetRunner::create(g, cfg, &e));
  EXPECT_NE(e.find("needs engine=onednn"), std::string::npos) << e;
}

TEST(OneDnnEngine, BadInputIsAClearError) {
  std::string e;
  // Wrong weight count: validate_graph's message, naming the node.
  Graph g = start(3);
  const int c = conv(g, 0, {8, 3, 1, 1, 1, -1});
  g.nodes[c].weights.pop_back();
  g.output = c;
  EXPECT_FALSE(OneDnnEngine::create(g, 16, 16, {}, &e));
  EXPECT_NE(e.find("conv1"), std::string::npos) << e;
  EXPECT_NE(e.find("weights"), std::string::npos) << e;
  // A window larger than the input.
  Graph h = start(3);
  h.output = conv(h, 0, {8, 7, 1, 1, 1, 0, PadMode::kValid});
  e.clear();
  EXPECT_FALSE(OneDnnEngine::create(h, 4, 4, {}, &e));
  EXPECT_NE(e.find("does not fit"), std::string::npos) << e;
  // A hostile dilation: refused by validate_graph, not an int overflow in the
  // size arithmetic (found by fuzz_tflite_import through the TFLite importer).
  Graph big = start(3);
  big.output = conv(big, 0, {8, 3, 1, 1, 1, 0, PadMode::kSameUpper});
  big.nodes[big.output].dilation_h = 1610612738;
  e.clear();
  EXPECT_FALSE(validate_graph(big, &e));
  EXPECT_NE(e.find("over 4096"), std::string::npos) << e;
  // Non-positive sizes and thread counts.
  e.clear();
  EXPECT_FALSE(OneDnnEngine::create(h, 0, 16, {}, &e));
  EXPECT_NE(e.find("not positive"), std::string::npos) << e;
  OneDnnEngine::Options bad;
  bad.threads = -2;
  e.clear();
  EXPECT_FALSE(OneDnnEngine::create(h, 16, 16, bad, &e));
  EXPECT_NE(e.find("threads"), std::string::npos) << e;
  // Concat of different sizes.
  Graph k = start(3);
  const int s2 = conv(k, 0, {4, 3, 2, 1, 1, 0, PadMode::kSameUpper});
  k.output = op(k, OpKind::kConcat, {0, s2});
  e.clear();
  EXPECT_FALSE(OneDnnEngine::create(k, 16, 16, {}, &e));
  EXPECT_NE(e.find("different sizes"), std::string::npos) << e;
}

}  // namespace

int main(int argc, char **argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (!onednn_built()) {
    std::printf("SKIP: gst-pose was built without oneDNN\n");
    return 77;
  }
  return RUN_ALL_TESTS();
}

// --- INT8 -------------------------------------------------------------------

// Gives every convolution the input range its input has on `in` (as a
// calibration would): zero-based where the value is non-negative, per channel
// on depthwise convolutions (as OpenVINO's INT8 IRs have them).
void calibrate(Graph &g, const RefTensor &in) {
  for (size_t id = 1; id < g.nodes.size(); ++id) {
    Node &n = g.nodes[id];
    if (n.op != OpKind::kConvolution) continue;
    Graph probe = g;
    probe.output = n.inputs[0];
    RefTensor v;
    std::string e;
    ASSERT_TRUE(pose_test::run_reference(probe, in, &v, &e)) << e;
    const size_t plane = static_cast<size_t>(v.h) * v.w;
    QuantRange r;
    r.valid = true;
    r.lo = 1e30f;
    r.hi = -1e30f;
    const bool dw = n.groups > 1 && n.groups == v.c;
    for (int c = 0; c < v.c; ++c) {
      const auto [mn, mx] =
          std::minmax_element(v.data.begin() + c * plane, v.data.begin() + (c + 1) * plane);
      const float lo = *mn >= 0.f ? 0.f : *mn, hi = std::max(*mx, lo + 1e-3f);
      if (dw) {
        r.channel_lo.push_back(lo);
        r.channel_hi.push_back(hi);
      }
      r.lo = std::min(r.lo, lo);
      r.hi = std::max(r.hi, hi);
    }
    n.input_range = r;
    // Weights on a symmetric 8-bit grid per output channel (an INT8 file's
    // weights are on a grid; these the engine requantises losslessly).
    const size_t per = n.weights.size() / n.channels;
    for (int o = 0; o < n.channels; ++o) {
      float amax = 0.f;
      for (size_t k = 0; k < per; ++k) amax = std::max(amax, std::fabs(n.weights[o * per + k]));
      const float s = amax / 127.f;
      for (size_t k = 0; k < per; ++k)
        n.weights[o * per + k] = std::nearbyint(n.weights[o * per + k] / s) * s;
    }
    n.weights_were_quantized = true;
  }
  g.emulate_quantization = true;
}

// mobilenet_like with an ELU branch: convolutions whose input range is not
// zero-based, padded (f32 on the rounded input) and 1x1 (u8 with the range's
// low end in the bias).
Graph quantized_net(RefTensor *input, int w, int h) {
  Graph g = mobilenet_like();
  const int heads = g.output;
  const int elu = conv(g, heads, {24, 3, 1, 1, 1, -1, PadMode::kExplicit, Activation::elu(1.f)});
  const int e2 = conv(g, elu, {24, 3, 1, 1, 1, -1, PadMode::kExplicit, Activation::relu()});
  const int e3 = conv(g, elu, {16, 1, 1, 1, 1, 0});
  g.output = op(g, OpKind::kConcat, {heads, e2, e3});
  std::string e;
  EXPECT_TRUE(validate_graph(g, &e)) << e;
  input->c = 3;
  input->h = h;
  input->w = w;
  input->data = uniform(static_cast<size_t>(3) * h * w, 0.f, 255.f);
  calibrate(g, *input);
  return g;
}

TEST(OneDnnEngine, Int8WithinTheQuantisationStepOfTheEmulation) {
  std::string e;
  if (!onednn_supports(Precision::kInt8, &e)) GTEST_SKIP() << e;
  const int w = 64, h = 48;
  OneDnnEngine::Options opt;
  opt.threads = 1;
  Graph g;
  // Several draws of weights and input. Mostly the two agree to float
  // rounding (1e-4 steps), but a value within a float ulp of a rounding
  // boundary (the producers differ by 1e-7) lands one input step apart in the
  // two, and that travels through the layers after it (measured per node: a
  // depthwise convolution 0.0016 off on a 0.19 output from one such input).
  // Measured over draws: up to 1.3 output steps, mean up to 0.14.
  for (int draw = 0; draw < 3; ++draw) {
    RefTensor in;
    g = quantized_net(&in, w, h);
    EXPECT_EQ(auto_precision(g), Precision::kInt8);
    cv::dnn::Net net = build_opencv_net(g, &e);
    ASSERT_FALSE(net.empty()) << e;
    const int dims[] = {1, 3, h, w};
    cv::Mat blob(4, dims, CV_32F, in.data.data());
    net.setInput(blob);
    const cv::Mat want = net.forward().clone();
    opt.precision = Precision::kInt8;
    auto eng = OneDnnEngine::create(g, w, h, opt, &e);
    ASSERT_TRUE(eng) << e;
    ASSERT_EQ(
        static_cast<size_t>(eng->output_channels()) * eng->output_height() * eng->output_width(),
        want.total());
    std::vector<float> got(want.total());
    for (int pass = 0; pass < 2; ++pass)
      ASSERT_TRUE(eng->forward(in.data.data(), got.data(), &e)) << e;
    // In steps of a 256-level range over the whole output.
    const float *wp = want.ptr<float>();
    const auto [mn, mx] = std::minmax_element(wp, wp + want.total());
    const double step = double(*mx - *mn) / 255.0;
    double worst = 0, mean = 0;
    for (size_t i = 0; i < got.size(); ++i) {
      const double d = std::abs(double(got[i]) - wp[i]) / step;
      worst = std::max(worst, d);
      mean += d;
    }
    mean /= got.size();
    std::printf("int8 vs emulated float: max %.4f, mean %.5f output steps\n", worst, mean);
    EXPECT_LT(worst, 3.0);
    EXPECT_LT(mean, 0.25);
  }
  // The float engine refuses the emulation; int8 on a graph without ranges is an error.
  opt.precision = Precision::kFp32;
  EXPECT_FALSE(OneDnnEngine::create(g, w, h, opt, &e));
  opt.precision = Precision::kInt8;
  EXPECT_FALSE(OneDnnEngine::create(mobilenet_like(), w, h, opt, &e));
  EXPECT_NE(e.find("needs a quantized model"), std::string::npos) << e;
}
