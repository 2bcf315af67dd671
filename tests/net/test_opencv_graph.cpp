// build_opencv_net(): every OpKind, fused activation, padding mode, resize
// coordinate mode and the quantisation emulation on tiny graphs, against
// outputs computed by hand (in the comments).
#include <gtest/gtest.h>

#include <cmath>

#include "pose/net/opencv_graph.h"

namespace {

using pose::net::Activation;
using pose::net::Graph;
using pose::net::Node;
using pose::net::OpKind;
using pose::net::PadMode;
using pose::net::ResizeCoordinates;

pose::net::QuantRange range(float lo, float hi, int levels) {
  pose::net::QuantRange r;
  r.valid = true;
  r.lo = lo;
  r.hi = hi;
  r.levels = levels;
  return r;
}

Graph with_input(int channels) {
  Graph g;
  Node in;
  in.op = OpKind::kInput;
  in.name = "image";
  in.channels = channels;
  g.add(in);
  return g;
}

Node conv(int input, int out_channels, int k, std::vector<float> weights, int stride = 1,
          int groups = 1) {
  Node n;
  n.op = OpKind::kConvolution;
  n.name = "conv" + std::to_string(input);
  n.inputs = {input};
  n.channels = out_channels;
  n.kernel_h = n.kernel_w = k;
  n.stride_h = n.stride_w = stride;
  n.groups = groups;
  n.weights = std::move(weights);
  return n;
}

// Runs the graph on a c x h x w input (values in CHW order), returns CHW values.
std::vector<float> run(const Graph &g, int c, int h, int w, const std::vector<float> &input,
                       std::vector<int> *out_shape = nullptr,
                       const pose::net::OpenCvNetOptions &options = {}) {
  std::string error;
  cv::dnn::Net net = pose::net::build_opencv_net(g, options, &error);
  EXPECT_FALSE(net.empty()) << error;
  if (net.empty()) return {};
  const int sizes[] = {1, c, h, w};
  cv::Mat blob(4, sizes, CV_32F);
  std::copy(input.begin(), input.end(), blob.ptr<float>());
  net.setInput(blob);
  cv::Mat out = net.forward();
  if (out_shape) out_shape->assign(out.size.p, out.size.p + out.dims);
  return std::vector<float>(out.ptr<float>(), out.ptr<float>() + out.total());
}

void expect_near(const std::vector<float> &got, const std::vector<float> &want, float tol = 1e-5f) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], tol) << "at " << i;
}

TEST(OpenCvGraph, PointwiseConvolutionWithBiasAndRelu) {
  Graph g = with_input(2);
  // out0 = x0 + 2 x1 - 5, out1 = -x0 + 1; then ReLU.
  Node c = conv(0, 2, 1, {1, 2, -1, 0});
  c.bias = {-5, 1};
  c.activation = Activation::relu();
  g.output = g.add(c);
  // x0 = [1 2; 3 4], x1 = [0 1; 1 2].
  const auto out = run(g, 2, 2, 2, {1, 2, 3, 4, 0, 1, 1, 2});
  expect_near(out, {0, 0, 0, 3, 0, 0, 0, 0});
}

TEST(OpenCvGraph, ExplicitSymmetricPaddingSumsNeighbours) {
  Graph g = with_input(1);
  Node c = conv(0, 1, 3, std::vector<float>(9, 1.0f));
  c.pad_top = c.pad_left = c.pad_bottom = c.pad_right = 1;
  g.output = g.add(c);
  // Ones 3x3: corners see 4 cells, edges 6, the centre 9.
  expect_near(run(g, 1, 3, 3, std::vector<float>(9, 1.0f)), {4, 6, 4, 6, 9, 6, 4, 6, 4});
}

TEST(OpenCvGraph, ExplicitAsymmetricPadding) {
  Graph g = with_input(1);
  Node c = conv(0, 1, 2, {1, 1, 1, 1});
  c.pad_bottom = c.pad_right = 1;  // zeros after the last row and column
  g.output = g.add(c);
  // [1 2; 3 4]: 1+2+3+4, 2+4, 3+4, 4.
  std::vector<int> shape;
  expect_near(run(g, 1, 2, 2, {1, 2, 3, 4}, &shape), {10, 6, 7, 4});
  EXPECT_EQ(shape, (std::vector<int>{1, 1, 2, 2}));
}

TEST(OpenCvGraph, SameUpperAndSameLowerAtStrideTwo) {
  // 3x3 ones kernel, stride 2, on 4x4 ones: total padding 1.
  for (bool upper : {true, false}) {
    Graph g = with_input(1);
    Node c = conv(0, 1, 3, std::vector<float>(9, 1.0f), 2);
    c.pad_mode = upper ? PadMode::kSameUpper : PadMode::kSameLower;
    g.output = g.add(c);
    // Upper: the padding row/column at the end: windows of 9, 6 / 6, 4.
    // Lower: at the start: 4, 6 / 6, 9.
    const std::vector<float> want =
        upper ? std::vector<float>{9, 6, 6, 4} : std::vector<float>{4, 6, 6, 9};
    pose::net::OpenCvNetOptions sized;
    sized.input_height = sized.input_width = 4;
    expect_near(run(g, 1, 4, 4, std::vector<float>(16, 1.0f), nullptr, sized), want);
    if (upper) {
      // Without the size: OpenCV's own SAME rule at forward time.
      expect_near(run(g, 1, 4, 4, std::vector<float>(16, 1.0f)), want);
    } else {
      std::string error;
      EXPECT_TRUE(pose::net::build_opencv_net(g, &error).empty());
      EXPECT_NE(error.find("'conv0'"), std::string::npos) << error;
      EXPECT_NE(error.find("input size"), std::string::npos) << error;
    }
  }
}

TEST(OpenCvGraph, SamePaddingAtStrideOneNeedsNoSize) {
  Graph g = with_input(1);
  Node c = conv(0, 1, 3, std::vector<float>(9, 1.0f));
  c.pad_mode = PadMode::kSameLower;
  g.output = g.add(c);
  expect_near(run(g, 1, 3, 3, std::vector<float>(9, 1.0f)), {4, 6, 4, 6, 9, 6, 4, 6, 4});
}

TEST(OpenCvGraph, ValidPaddingAndDilation) {
  Graph g = with_input(1);
  // 2x2 kernel of ones dilated by 2 on a 3x3 ramp 1..9: the four corners.
  Node c = conv(0, 1, 2, {1, 1, 1, 1});
  c.dilation_h = c.dilation_w = 2;
  c.pad_mode = PadMode::kValid;
  g.output = g.add(c);
  expect_near(run(g, 1, 3, 3, {1, 2, 3, 4, 5, 6, 7, 8, 9}), {1 + 3 + 7 + 9});
}

TEST(OpenCvGraph, DepthwiseConvolution) {
  Graph g = with_input(2);
  // Channel 0 times 2, channel 1 times -1 (1x1 kernels, groups = channels).
  Node c = conv(0, 2, 1, {2, -1}, 1, 2);
  c.bias = {0.5f, 0};
  g.output = g.add(c);
  expect_near(run(g, 2, 1, 2, {1, 2, 3, 4}), {2.5f, 4.5f, -3, -4});
}

TEST(OpenCvGraph, ChannelAffinePerChannelAndBroadcast) {
  for (bool broadcast : {false, true}) {
    Graph g = with_input(3);
    Node a;
    a.op = OpKind::kChannelAffine;
    a.name = "preprocess";
    a.inputs = {0};
    a.scale = broadcast ? std::vector<float>{0.5f} : std::vector<float>{1, 2, 3};
    a.shift = broadcast ? std::vector<float>{-1} : std::vector<float>{0, -1, 10};
    g.output = g.add(a);
    const auto out = run(g, 3, 1, 1, {2, 4, 6});
    expect_near(out, broadcast ? std::vector<float>{0, 1, 2} : std::vector<float>{2, 7, 28});
  }
}

TEST(OpenCvGraph, AddWithFusedClip) {
  Graph g = with_input(1);
  const int a = g.add(conv(0, 1, 1, {2}));   // 2x
  const int b = g.add(conv(0, 1, 1, {-3}));  // -3x
  Node add;
  add.op = OpKind::kAdd;
  add.name = "sum";
  add.inputs = {a, b};
  add.activation = Activation::clip(-1.5f, 0.5f);
  g.output = g.add(add);
  // -x clipped to [-1.5, 0.5]: x = -2 -> 0.5, 1 -> -1, 3 -> -1.5.
  expect_near(run(g, 1, 1, 3, {-2, 1, 3}), {0.5f, -1, -1.5f});
}

TEST(OpenCvGraph, ConcatAlongChannelsInOrder) {
  Graph g = with_input(1);
  const int a = g.add(conv(0, 1, 1, {10}));
  const int b = g.add(conv(0, 2, 1, {1, -1}));
  Node cat;
  cat.op = OpKind::kConcat;
  cat.name = "cat";
  cat.inputs = {b, a};
  g.output = g.add(cat);
  std::vector<int> shape;
  expect_near(run(g, 1, 1, 2, {1, 2}, &shape), {1, 2, -1, -2, 10, 20});
  EXPECT_EQ(shape, (std::vector<int>{1, 3, 1, 2}));
}

TEST(OpenCvGraph, ResizeCoordinateModes) {
  // 1x2 input [0, 1] zoomed by 2 to 2x4; each output row is the same.
  struct Case {
    bool bilinear;
    ResizeCoordinates coords;
    std::vector<float> row;
  };
  const Case cases[] = {
      // x_in = x / 2, clamped at the last pixel.
      {true, ResizeCoordinates::kAsymmetric, {0, 0.5f, 1, 1}},
      // x_in = (x + 0.5) / 2 - 0.5: -0.25 (-> 0), 0.25, 0.75, 1.25 (-> 1).
      {true, ResizeCoordinates::kHalfPixel, {0, 0.25f, 0.75f, 1}},
      // x_in = x * (2 - 1) / (4 - 1).
      {true, ResizeCoordinates::kAlignCorners, {0, 1.0f / 3, 2.0f / 3, 1}},
      // nearest: floor(x / 2).
      {false, ResizeCoordinates::kAsymmetric, {0, 0, 1, 1}},
  };
  for (const Case &c : cases) {
    Graph g = with_input(1);
    Node r;
    r.op = OpKind::kResize;
    r.name = "up";
    r.inputs = {0};
    r.bilinear = c.bilinear;
    r.zoom_h = r.zoom_w = 2;
    r.coordinates = c.coords;
    g.output = g.add(r);
    std::vector<float> want = c.row;
    want.insert(want.end(), c.row.begin(), c.row.end());
    std::vector<int> shape;
    SCOPED_TRACE(static_cast<int>(c.coords) + 10 * c.bilinear);
    expect_near(run(g, 1, 1, 2, {0, 1}, &shape), want);
    EXPECT_EQ(shape, (std::vector<int>{1, 1, 2, 4}));
  }
}

TEST(OpenCvGraph, MaxPoolRoundsDown) {
  Graph g = with_input(1);
  Node p;
  p.op = OpKind::kMaxPool;
  p.name = "pool";
  p.inputs = {0};
  p.kernel_h = p.kernel_w = 2;
  p.stride_h = p.stride_w = 2;
  g.output = g.add(p);
  // 3x3 ramp: one 2x2 window fits (floor), its max is 5.
  std::vector<int> shape;
  expect_near(run(g, 1, 3, 3, {1, 2, 3, 4, 5, 6, 7, 8, 9}, &shape), {5});
  EXPECT_EQ(shape, (std::vector<int>{1, 1, 1, 1}));
}

TEST(OpenCvGraph, AvgPoolIgnoresPaddedCells) {
  Graph g = with_input(1);
  Node p;
  p.op = OpKind::kAvgPool;
  p.name = "pool";
  p.inputs = {0};
  p.kernel_h = p.kernel_w = 3;
  p.pad_top = p.pad_left = p.pad_bottom = p.pad_right = 1;
  g.output = g.add(p);
  // Corner (0,0) averages 1, 2, 4, 5 -> 3; the centre all nine -> 5.
  const auto out = run(g, 1, 3, 3, {1, 2, 3, 4, 5, 6, 7, 8, 9});
  ASSERT_EQ(out.size(), 9u);
  EXPECT_NEAR(out[0], 3.0f, 1e-5);
  EXPECT_NEAR(out[1], (1 + 2 + 3 + 4 + 5 + 6) / 6.0f, 1e-5);
  EXPECT_NEAR(out[4], 5.0f, 1e-5);
}

TEST(OpenCvGraph, StandaloneActivations) {
  const float x[] = {-1.0f, 0.5f};
  struct Case {
    Activation act;
    float want0, want1;
  };
  Activation sigmoid, tanh_act;
  sigmoid.kind = pose::net::ActivationKind::kSigmoid;
  tanh_act.kind = pose::net::ActivationKind::kTanh;
  const Case cases[] = {
      {Activation::relu(), 0, 0.5f},
      {Activation::relu6(), 0, 0.5f},
      {Activation::clip(-0.5f, 0.25f), -0.5f, 0.25f},
      {Activation::elu(0.5f), 0.5f * (std::exp(-1.0f) - 1), 0.5f},
      {sigmoid, 1 / (1 + std::exp(1.0f)), 1 / (1 + std::exp(-0.5f))},
      {tanh_act, std::tanh(-1.0f), std::tanh(0.5f)},
      {Activation::none(), -1, 0.5f},
  };
  for (const Case &c : cases) {
    Graph g = with_input(1);
    Node a;
    a.op = OpKind::kActivation;
    a.name = "act";
    a.inputs = {0};
    a.activation = c.act;
    g.output = g.add(a);
    SCOPED_TRACE(static_cast<int>(c.act.kind));
    expect_near(run(g, 1, 1, 2, {x[0], x[1]}), {c.want0, c.want1});
  }
}

TEST(OpenCvGraph, QuantisationRangesEmulatedOrIgnored) {
  for (bool emulate : {false, true}) {
    Graph g = with_input(1);
    g.emulate_quantization = emulate;
    // input_range [0, 1] in 3 levels (0, 0.5, 1) on the conv's input, output
    // range [-2, 2] in 5 levels (steps of 1) on its output; weight 1.
    Node c = conv(0, 1, 1, {1});
    c.input_range = range(0.0f, 1.0f, 3);
    c.output_range = range(-2.0f, 2.0f, 5);
    c.bias = {0.3f};
    g.output = g.add(c);
    const auto out = run(g, 1, 1, 4, {-1, 0.2f, 0.3f, 3});
    if (emulate)
      // Inputs -> 0, 0, 0.5, 1; + 0.3 -> 0.3, 0.3, 0.8, 1.3 -> steps 0, 0, 1, 1.
      expect_near(out, {0, 0, 1, 1});
    else
      expect_near(out, {-0.7f, 0.5f, 0.6f, 3.3f});
  }
}

TEST(OpenCvGraph, PerChannelQuantisationRanges) {
  Graph g = with_input(2);
  g.emulate_quantization = true;
  // Depthwise identity; channel 0 in [0, 1] (3 levels), channel 1 in [-4, 4]
  // (3 levels: -4, 0, 4).
  Node c = conv(0, 2, 1, {1, 1}, 1, 2);
  c.input_range.valid = true;
  c.input_range.levels = 3;
  c.input_range.lo = -4;
  c.input_range.hi = 4;
  c.input_range.channel_lo = {0, -4};
  c.input_range.channel_hi = {1, 4};
  g.output = g.add(c);
  expect_near(run(g, 2, 1, 3, {0.2f, 0.3f, 7, -3, 1.9f, 2.1f}), {0, 0.5f, 1, -4, 0, 4});
}

TEST(OpenCvGraph, SharedQuantisedInputAndOutputNotLast) {
  Graph g = with_input(1);
  g.emulate_quantization = true;
  Node a = conv(0, 1, 1, {1});
  a.input_range = range(0.0f, 2.0f, 3);
  Node b = a;
  b.name = "second";
  b.weights = {-1};
  const int ia = g.add(a);
  g.add(b);
  g.output = ia;  // not the last node: the net still returns it
  expect_near(run(g, 1, 1, 3, {0.4f, 0.6f, 5}), {0, 1, 2});
}

TEST(OpenCvGraph, InvalidGraphIsAnErrorNamingTheNode) {
  Graph g = with_input(2);
  g.source = "test graph";
  Node c = conv(0, 2, 3, {1, 2, 3});  // needs 36 weights
  g.output = g.add(c);
  std::string error;
  EXPECT_TRUE(pose::net::build_opencv_net(g, &error).empty());
  EXPECT_NE(error.find("conv0"), std::string::npos) << error;
  EXPECT_NE(error.find("36"), std::string::npos) << error;
  EXPECT_NE(error.find("test graph"), std::string::npos) << error;
}

}  // namespace

int main(int argc, char **argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
