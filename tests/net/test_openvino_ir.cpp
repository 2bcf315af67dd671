// The OpenVINO IR reader on small IR files written by the test (xml + bin):
// one per operation, run through build_opencv_net against outputs computed by
// hand, and every error case (unknown operation, .bin too short or missing,
// sizes that disagree, unsupported element types, XML that is not an IR).
// Needs no model.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <opencv2/core.hpp>

#include "pose/net/opencv_graph.h"
#include "pose/net/openvino_ir.h"

namespace {

using pose::net::Graph;
using pose::net::OpKind;

// Writes an IR layer by layer. Every layer's inputs are ports 0..n-1 and its
// output is port n.
class IrWriter {
 public:
  struct Out {
    int layer, port;
  };

  Out parameter(int c, int h, int w, const std::string &name = "data") {
    return add("Parameter", name,
               "element_type=\"f32\" shape=\"1," + std::to_string(c) + "," + std::to_string(h) +
                   "," + std::to_string(w) + "\"",
               {});
  }
  // A constant of `type` (f32, f16, u8, i8, i64) holding `values`.
  Out constant(const std::string &type, const std::vector<long> &shape,
               const std::vector<float> &values, const std::string &name = "") {
    const size_t offset = bin.size();
    for (float v : values) {
      if (type == "f32") {
        append(&v, 4);
      } else if (type == "f16") {
        const std::uint16_t h = cv::float16_t(v).bits();
        append(&h, 2);
      } else if (type == "u8") {
        const std::uint8_t b = static_cast<std::uint8_t>(v);
        append(&b, 1);
      } else if (type == "i8") {
        const std::int8_t b = static_cast<std::int8_t>(v);
        append(&b, 1);
      } else if (type == "i64") {
        const std::int64_t b = static_cast<std::int64_t>(v);
        append(&b, 8);
      }
    }
    std::string s;
    for (size_t i = 0; i < shape.size(); ++i) s += (i ? "," : "") + std::to_string(shape[i]);
    return add("Const", name.empty() ? "const" + std::to_string(next_id_) : name,
               "element_type=\"" + type + "\" shape=\"" + s + "\" offset=\"" +
                   std::to_string(offset) + "\" size=\"" + std::to_string(bin.size() - offset) +
                   "\"",
               {});
  }
  Out f32(const std::vector<long> &shape, const std::vector<float> &values) {
    return constant("f32", shape, values);
  }
  Out op(const std::string &type, const std::string &name, const std::string &data,
         const std::vector<Out> &inputs, const std::string &version = "opset1",
         const std::vector<std::vector<long>> &port_dims = {}) {
    return add(type, name, data, inputs, version, port_dims);
  }
  void result(Out from) { add("Result", "result" + std::to_string(next_id_), "", {from}); }

  std::string xml(int version = 10) const {
    return "<?xml version=\"1.0\" ?>\n<net name=\"tiny\" version=\"" + std::to_string(version) +
           "\">\n<layers>\n" + layers_ + "</layers>\n<edges>\n" + edges_ + "</edges>\n</net>\n";
  }

  std::vector<std::uint8_t> bin;

 private:
  void append(const void *p, size_t n) {
    const auto *b = static_cast<const std::uint8_t *>(p);
    bin.insert(bin.end(), b, b + n);
  }
  Out add(const std::string &type, const std::string &name, const std::string &data,
          const std::vector<Out> &inputs, const std::string &version = "opset1",
          const std::vector<std::vector<long>> &port_dims = {}) {
    const int id = next_id_++;
    auto dims = [&](size_t i) {
      std::string s;
      if (i < port_dims.size())
        for (long d : port_dims[i]) s += "<dim>" + std::to_string(d) + "</dim>";
      return s;
    };
    layers_ += "<layer id=\"" + std::to_string(id) + "\" name=\"" + name + "\" type=\"" + type +
               "\" version=\"" + version + "\">\n";
    if (!data.empty()) layers_ += "<data " + data + "/>\n";
    if (!inputs.empty()) {
      layers_ += "<input>";
      for (size_t i = 0; i < inputs.size(); ++i)
        layers_ += "<port id=\"" + std::to_string(i) + "\">" + dims(i) + "</port>";
      layers_ += "</input>\n";
    }
    if (type != "Result")
      layers_ += "<output><port id=\"" + std::to_string(inputs.size()) + "\">" +
                 dims(inputs.size()) + "</port></output>\n";
    layers_ += "</layer>\n";
    for (size_t i = 0; i < inputs.size(); ++i)
      edges_ += "<edge from-layer=\"" + std::to_string(inputs[i].layer) + "\" from-port=\"" +
                std::to_string(inputs[i].port) + "\" to-layer=\"" + std::to_string(id) +
                "\" to-port=\"" + std::to_string(i) + "\"/>\n";
    return {id, type == "Result" ? -1 : static_cast<int>(inputs.size())};
  }

  std::string layers_, edges_;
  int next_id_ = 0;
};

bool read(const IrWriter &w, Graph *g, std::string *error, int version = 10) {
  return pose::net::read_openvino_ir_from_memory(w.xml(version), w.bin, "tiny.xml", "tiny.bin", g,
                                                 error);
}

Graph read_ok(const IrWriter &w) {
  Graph g;
  std::string error;
  EXPECT_TRUE(read(w, &g, &error)) << error;
  return g;
}

std::string read_error(const IrWriter &w) {
  Graph g;
  std::string error;
  EXPECT_FALSE(read(w, &g, &error));
  return error;
}

std::vector<float> run(const Graph &g, int c, int h, int w, const std::vector<float> &input,
                       bool emulate = false) {
  Graph copy = g;
  copy.emulate_quantization = emulate;
  std::string error;
  cv::dnn::Net net = pose::net::build_opencv_net(copy, &error);
  EXPECT_FALSE(net.empty()) << error;
  if (net.empty()) return {};
  const int sizes[] = {1, c, h, w};
  cv::Mat blob(4, sizes, CV_32F);
  std::copy(input.begin(), input.end(), blob.ptr<float>());
  net.setInput(blob);
  cv::Mat out = net.forward();
  return std::vector<float>(out.ptr<float>(), out.ptr<float>() + out.total());
}

void expect_near(const std::vector<float> &got, const std::vector<float> &want, float tol = 1e-4f) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], tol) << "at " << i;
}

void expect_contains(const std::string &s, const std::string &part) {
  EXPECT_NE(s.find(part), std::string::npos) << "'" << part << "' not in: " << s;
}

const char *kConv11 =
    "strides=\"1,1\" dilations=\"1,1\" pads_begin=\"0,0\" pads_end=\"0,0\" auto_pad=\"explicit\"";

TEST(OpenVinoIr, PreprocessingMultiplyAddBecomeOneChannelAffine) {
  IrWriter w;
  auto x = w.parameter(2, 1, 2);
  auto m = w.op("Multiply", "scale", "", {x, w.f32({1, 2, 1, 1}, {2, 3})});
  auto a = w.op("Add", "mean", "", {m, w.f32({1, 2, 1, 1}, {1, -1})});
  w.result(a);
  Graph g = read_ok(w);
  ASSERT_EQ(g.nodes.size(), 2u);
  EXPECT_EQ(g.nodes[1].op, OpKind::kChannelAffine);
  EXPECT_EQ(g.native_width, 2);
  EXPECT_EQ(g.native_height, 1);
  // ch0: 2x + 1, ch1: 3x - 1.
  expect_near(run(g, 2, 1, 2, {1, 2, 1, 2}), {3, 5, 2, 5});
}

TEST(OpenVinoIr, SubtractEitherWay) {
  for (bool const_first : {false, true}) {
    IrWriter w;
    auto x = w.parameter(1, 1, 2);
    auto c = w.f32({}, {10});  // a scalar
    auto s =
        w.op("Subtract", "sub", "",
             const_first ? std::vector<IrWriter::Out>{c, x} : std::vector<IrWriter::Out>{x, c});
    w.result(s);
    Graph g = read_ok(w);
    expect_near(run(g, 1, 1, 2, {1, 4}),
                const_first ? std::vector<float>{9, 6} : std::vector<float>{-9, -6});
  }
}

TEST(OpenVinoIr, ConvolutionBiasAndReluFoldIntoOneNode) {
  IrWriter w;
  auto x = w.parameter(2, 1, 2);
  // out0 = x0 - x1, out1 = 2 x1; bias (-1, 0.5); ReLU.
  auto c = w.op("Convolution", "conv", kConv11, {x, w.f32({2, 2, 1, 1}, {1, -1, 0, 2})});
  auto b = w.op("Add", "conv/bias", "", {c, w.f32({1, 2, 1, 1}, {-1, 0.5f})});
  auto r = w.op("ReLU", "relu", "", {b});
  w.result(r);
  Graph g = read_ok(w);
  ASSERT_EQ(g.nodes.size(), 2u);
  EXPECT_EQ(g.nodes[1].activation.kind, pose::net::ActivationKind::kRelu);
  EXPECT_FALSE(g.nodes[1].weights_were_quantized);
  // x0 = (3, 1), x1 = (1, 2): out0 = (2-1, -1-1) -> (1, 0); out1 = (2.5, 4.5).
  expect_near(run(g, 2, 1, 2, {3, 1, 1, 2}), {1, 0, 2.5f, 4.5f});
}

TEST(OpenVinoIr, Float16WeightsAndPadding) {
  IrWriter w;
  auto x = w.parameter(1, 2, 2);
  auto c = w.op("Convolution", "conv",
                "strides=\"1,1\" dilations=\"1,1\" pads_begin=\"0,0\" pads_end=\"1,1\"",
                {x, w.constant("f16", {1, 1, 2, 2}, {1, 1, 1, 0.5f})});
  w.result(c);
  Graph g = read_ok(w);
  // Kernel [1 1; 1 0.5] over [1 2; 3 4] with zeros after: 1+2+3+2, 2+4, 3+4, 4.
  expect_near(run(g, 1, 2, 2, {1, 2, 3, 4}), {8, 6, 7, 4});
}

TEST(OpenVinoIr, SameUpperAutoPad) {
  IrWriter w;
  auto x = w.parameter(1, 4, 4);
  auto c = w.op("Convolution", "conv",
                "strides=\"2,2\" dilations=\"1,1\" pads_begin=\"0,0\" pads_end=\"0,0\" "
                "auto_pad=\"same_upper\"",
                {x, w.f32({1, 1, 3, 3}, std::vector<float>(9, 1))});
  w.result(c);
  Graph g = read_ok(w);
  EXPECT_EQ(g.nodes[1].pad_mode, pose::net::PadMode::kSameUpper);
  expect_near(run(g, 1, 4, 4, std::vector<float>(16, 1)), {9, 6, 6, 4});
}

TEST(OpenVinoIr, U8WeightsFakeQuantizedPerChannelFoldToFloat) {
  IrWriter w;
  auto x = w.parameter(1, 1, 1);
  // Two output channels, u8 values 0..254 over 255 levels, per-channel output
  // ranges [-1, 1] and [0, 2.54]: w = q / 254 * (hi - lo) + lo.
  auto q = w.constant("u8", {2, 1, 1, 1}, {254, 100});
  auto f = w.op("Convert", "cvt", "destination_type=\"f16\"", {q});
  auto fq = w.op("FakeQuantize", "conv/fq_weights_1", "levels=\"255\"",
                 {f, w.f32({1}, {0}), w.f32({1}, {254}), w.f32({2, 1, 1, 1}, {-1, 0}),
                  w.f32({2, 1, 1, 1}, {1, 2.54f})});
  auto c = w.op("Convolution", "conv", kConv11, {x, fq});
  w.result(c);
  Graph g = read_ok(w);
  ASSERT_EQ(g.nodes.size(), 2u);
  EXPECT_TRUE(g.nodes[1].weights_were_quantized);
  expect_near(g.nodes[1].weights, {1.0f, 1.0f});
  expect_near(run(g, 1, 1, 1, {3}), {3, 3});
}

TEST(OpenVinoIr, I8WeightsTimesScale) {
  IrWriter w;
  auto x = w.parameter(1, 1, 1);
  auto q = w.constant("i8", {2, 1, 1, 1}, {-128, 64});
  auto f = w.op("Convert", "cvt", "destination_type=\"f32\"", {q});
  auto s = w.op("Multiply", "dequant", "", {f, w.f32({2, 1, 1, 1}, {0.5f, 0.25f})});
  auto c = w.op("Convolution", "conv", kConv11, {x, s});
  w.result(c);
  Graph g = read_ok(w);
  expect_near(run(g, 1, 1, 1, {2}), {-128, 32});
}

TEST(OpenVinoIr, GroupConvolutionWithReshapedWeights) {
  IrWriter w;
  auto x = w.parameter(2, 1, 2);
  auto wt = w.f32({2, 1, 1, 1}, {3, -2});
  auto r = w.op("Reshape", "reshape", "special_zero=\"true\"",
                {wt, w.constant("i64", {5}, {2, 1, 1, 1, 1})});
  auto c = w.op("GroupConvolution", "dw", kConv11, {x, r});
  w.result(c);
  Graph g = read_ok(w);
  EXPECT_EQ(g.nodes[1].groups, 2);
  expect_near(run(g, 2, 1, 2, {1, 2, 3, 4}), {3, 6, -6, -8});
}

TEST(OpenVinoIr, EluClipSigmoidTanh) {
  struct Case {
    std::string type, data;
    float want0, want1;  // for inputs -1 and 2
  };
  const Case cases[] = {
      {"Elu", "alpha=\"0.5\"", 0.5f * (std::exp(-1.0f) - 1), 2},
      {"Clip", "min=\"-0.5\" max=\"1.5\"", -0.5f, 1.5f},
      {"Sigmoid", "", 1 / (1 + std::exp(1.0f)), 1 / (1 + std::exp(-2.0f))},
      {"Tanh", "", std::tanh(-1.0f), std::tanh(2.0f)},
      {"ReLU", "", 0, 2},
  };
  for (const Case &c : cases) {
    SCOPED_TRACE(c.type);
    IrWriter w;
    auto x = w.parameter(1, 1, 2);
    w.result(w.op(c.type, "act", c.data, {x}));
    Graph g = read_ok(w);
    ASSERT_EQ(g.nodes.size(), 2u);
    EXPECT_EQ(g.nodes[1].op, OpKind::kActivation);  // nothing to fuse into
    expect_near(run(g, 1, 1, 2, {-1, 2}), {c.want0, c.want1});
  }
}

TEST(OpenVinoIr, TwoResultsBecomeOneOutputFewerChannelsFirst) {
  IrWriter w;
  auto x = w.parameter(1, 1, 1);
  auto pafs = w.op("Convolution", "pafs", kConv11, {x, w.f32({2, 1, 1, 1}, {1, 2})});
  auto heat = w.op("Convolution", "heatmaps", kConv11, {x, w.f32({1, 1, 1, 1}, {-1})});
  w.result(pafs);
  w.result(heat);
  Graph g = read_ok(w);
  EXPECT_EQ(g.output_names, (std::vector<std::string>{"heatmaps", "pafs"}));
  EXPECT_EQ(g.nodes[g.output].op, OpKind::kConcat);
  expect_near(run(g, 1, 1, 1, {3}), {-3, 3, 6});
}

TEST(OpenVinoIr, ConcatAlongChannels) {
  IrWriter w;
  auto x = w.parameter(1, 1, 1);
  auto a = w.op("Multiply", "a", "", {x, w.f32({}, {2})});
  auto b = w.op("Add", "b", "", {x, w.f32({}, {1})});
  w.result(w.op("Concat", "cat", "axis=\"1\"", {b, a, x}));
  Graph g = read_ok(w);
  expect_near(run(g, 1, 1, 1, {5}), {6, 10, 5});
}

TEST(OpenVinoIr, ActivationFakeQuantizeBecomesTheConvolutionsInputRange) {
  IrWriter w;
  auto x = w.parameter(1, 1, 4);
  // [0, 1] in 3 levels on the input of a 1x1 convolution of weight 1.
  auto fq = w.op("FakeQuantize", "conv/fq_input_0", "levels=\"3\"",
                 {x, w.f32({}, {0}), w.f32({}, {1}), w.f32({}, {0}), w.f32({}, {1})});
  w.result(w.op("Convolution", "conv", kConv11, {fq, w.f32({1, 1, 1, 1}, {1})}));
  Graph g = read_ok(w);
  ASSERT_EQ(g.nodes.size(), 2u);
  const auto &r = g.nodes[1].input_range;
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.levels, 3);
  EXPECT_EQ(r.lo, 0);
  EXPECT_EQ(r.hi, 1);
  EXPECT_TRUE(r.channel_lo.empty());
  const std::vector<float> in = {-1, 0.2f, 0.3f, 3};
  expect_near(run(g, 1, 1, 4, in), in);                     // ranges ignored
  expect_near(run(g, 1, 1, 4, in, true), {0, 0, 0.5f, 1});  // emulated
}

TEST(OpenVinoIr, PerChannelActivationRanges) {
  IrWriter w;
  auto x = w.parameter(2, 1, 2);
  auto lo = w.f32({1, 2, 1, 1}, {0, -4}), hi = w.f32({1, 2, 1, 1}, {1, 4});
  auto fq = w.op("FakeQuantize", "dw/fq_input_0", "levels=\"3\"", {x, lo, hi, lo, hi});
  auto r = w.op("Reshape", "reshape", "special_zero=\"false\"",
                {w.f32({2, 1, 1, 1}, {1, 1}), w.constant("i64", {5}, {2, 1, 1, 1, 1})});
  w.result(w.op("GroupConvolution", "dw", kConv11, {fq, r}));
  Graph g = read_ok(w);
  const auto &range = g.nodes[1].input_range;
  EXPECT_EQ(range.channel_lo, (std::vector<float>{0, -4}));
  EXPECT_EQ(range.channel_hi, (std::vector<float>{1, 4}));
  EXPECT_EQ(range.lo, -4);
  EXPECT_EQ(range.hi, 4);
  expect_near(run(g, 2, 1, 2, {0.3f, 7, 1.9f, -3}, true), {0.5f, 1, 0, -4});
}

TEST(OpenVinoIr, ResidualAddOfQuantisedValuesSetsTheirOutputRanges) {
  IrWriter w;
  auto x = w.parameter(1, 1, 2);
  auto a = w.op("Convolution", "a", kConv11, {x, w.f32({1, 1, 1, 1}, {1})});
  auto b = w.op("Convolution", "b", kConv11, {x, w.f32({1, 1, 1, 1}, {-1})});
  auto range = [&](IrWriter::Out v, const std::string &name) {
    auto lo = w.f32({}, {-2}), hi = w.f32({}, {2});
    return w.op("FakeQuantize", name, "levels=\"5\"", {v, lo, hi, lo, hi});
  };
  w.result(w.op("Add", "res", "", {range(a, "fq_a"), range(b, "fq_b")}));
  Graph g = read_ok(w);
  ASSERT_EQ(g.nodes.size(), 4u);
  EXPECT_EQ(g.nodes[3].op, OpKind::kAdd);
  EXPECT_TRUE(g.nodes[1].output_range.valid);
  EXPECT_TRUE(g.nodes[2].output_range.valid);
  // x = 0.6 -> a = 1 (step 1), b = -1: 0. x = 3 -> 2 + -2 = 0. Float: 0 both.
  expect_near(run(g, 1, 1, 2, {0.6f, 3}, true), {0, 0});
  // x = 0.4: a -> 0, b -> 0.
  expect_near(run(g, 1, 1, 2, {0.4f, 1.4f}, true), {0, 0});
}

TEST(OpenVinoIr, InterpolateIntegerZoom) {
  struct Case {
    std::string data, version;
    std::vector<float> row;
  };
  const Case cases[] = {
      {"mode=\"linear\" coordinate_transformation_mode=\"half_pixel\" "
       "shape_calculation_mode=\"scales\"",
       "opset4",
       {0, 0.25f, 0.75f, 1}},
      {"mode=\"linear\" coordinate_transformation_mode=\"align_corners\" "
       "shape_calculation_mode=\"scales\"",
       "opset4",
       {0, 1.0f / 3, 2.0f / 3, 1}},
      {"mode=\"nearest\" coordinate_transformation_mode=\"asymmetric\" nearest_mode=\"floor\" "
       "shape_calculation_mode=\"scales\"",
       "opset4",
       {0, 0, 1, 1}},
  };
  for (const Case &c : cases) {
    SCOPED_TRACE(c.data);
    IrWriter w;
    auto x = w.parameter(1, 1, 2);
    auto sizes = w.constant("i64", {2}, {2, 4});
    auto scales = w.f32({2}, {2, 2});
    auto axes = w.constant("i64", {2}, {2, 3});
    w.result(w.op("Interpolate", "up", c.data, {x, sizes, scales, axes}, c.version,
                  {{1, 1, 1, 2}, {2}, {2}, {2}, {1, 1, 2, 4}}));
    Graph g = read_ok(w);
    std::vector<float> want = c.row;
    want.insert(want.end(), c.row.begin(), c.row.end());
    expect_near(run(g, 1, 1, 2, {0, 1}), want);
  }
}

TEST(OpenVinoIr, MaxAndAvgPool) {
  for (bool max : {true, false}) {
    IrWriter w;
    auto x = w.parameter(1, 2, 2);
    w.result(w.op(max ? "MaxPool" : "AvgPool", "pool",
                  "strides=\"2,2\" pads_begin=\"0,0\" pads_end=\"0,0\" kernel=\"2,2\" "
                  "rounding_type=\"floor\" exclude-pad=\"true\"",
                  {x}));
    Graph g = read_ok(w);
    expect_near(run(g, 1, 2, 2, {1, 2, 3, 6}), {max ? 6.0f : 3.0f});
  }
}

// --- errors: each names the file and the layer ---

TEST(OpenVinoIr, UnknownOperation) {
  IrWriter w;
  auto x = w.parameter(1, 1, 1);
  w.result(w.op("Softmax", "prob", "axis=\"1\"", {x}));
  const std::string e = read_error(w);
  expect_contains(e, "tiny.xml");
  expect_contains(e, "'prob'");
  expect_contains(e, "'Softmax' is not supported");
}

TEST(OpenVinoIr, ConstantPastTheEndOfTheBin) {
  IrWriter w;
  auto x = w.parameter(1, 1, 1);
  auto c = w.f32({1, 1, 1, 1}, {1});
  w.result(w.op("Convolution", "conv", kConv11, {x, c}));
  w.bin.resize(2);  // truncated
  const std::string e = read_error(w);
  expect_contains(e, "tiny.xml");
  expect_contains(e, "'const1'");
  expect_contains(e, "past the end of 'tiny.bin'");
}

TEST(OpenVinoIr, ConstantSizeDisagreesWithItsShape) {
  IrWriter w;
  auto x = w.parameter(1, 1, 1);
  auto c = w.f32({1, 1, 1, 1}, {1, 2});  // 8 bytes for a 1-element shape
  w.result(w.op("Convolution", "conv", kConv11, {x, c}));
  const std::string e = read_error(w);
  expect_contains(e, "'const1'");
  expect_contains(e, "size=8 bytes, but 1 f32 values need 4");
}

TEST(OpenVinoIr, UnsupportedElementType) {
  IrWriter w;
  auto x = w.parameter(1, 1, 1);
  w.result(x);
  std::string xml = w.xml();
  // A bf16 constant nobody reads is still refused, naming the type.
  xml.replace(xml.find("</layers>"), 0,
              "<layer id=\"9\" name=\"odd\" type=\"Const\" version=\"opset1\"><data "
              "element_type=\"bf16\" shape=\"1\" offset=\"0\" size=\"2\"/><output><port "
              "id=\"0\"/></output></layer>\n");
  Graph g;
  std::string e;
  EXPECT_FALSE(pose::net::read_openvino_ir_from_memory(xml, std::vector<std::uint8_t>(2),
                                                       "tiny.xml", "tiny.bin", &g, &e));
  expect_contains(e, "'odd'");
  expect_contains(e, "element type 'bf16' is not supported");
}

TEST(OpenVinoIr, NotAnIr) {
  const std::pair<std::string, std::string> cases[] = {
      {"<html><body/></html>", "the root element is <html>"},
      {"<net version=\"10\"><layers><layer", "not well-formed XML"},
      {"<net name=\"x\" version=\"7\"><layers/></net>", "version 7 is not supported"},
      {"<net name=\"x\"><layers/></net>", "no version"},
      {"", "not well-formed XML"},
      {"<?xml version=\"1.0\"?><!DOCTYPE net [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b "
       "\"&a;&a;&a;&a;&a;&a;\">]><net version=\"10\" name=\"&b;\"><layers/></net>",
       "document type declaration"},
  };
  for (const auto &c : cases) {
    Graph g;
    std::string e;
    EXPECT_FALSE(
        pose::net::read_openvino_ir_from_memory(c.first, {}, "bad.xml", "bad.bin", &g, &e));
    expect_contains(e, "bad.xml");
    expect_contains(e, c.second);
  }
}

TEST(OpenVinoIr, StructuralErrors) {
  {
    IrWriter w;  // a Multiply of two computed values
    auto x = w.parameter(1, 1, 1);
    w.result(w.op("Multiply", "mul", "", {x, x}));
    expect_contains(read_error(w), "'mul' (id 1, Multiply): Multiply of two computed values");
  }
  {
    IrWriter w;  // weights for 3 input channels on a 1-channel input
    auto x = w.parameter(1, 1, 1);
    w.result(w.op("Convolution", "conv", kConv11, {x, w.f32({1, 3, 1, 1}, {1, 1, 1})}));
    expect_contains(read_error(w), "expect 3 input channels, the input has 1");
  }
  {
    IrWriter w;  // no Result
    w.parameter(1, 1, 1);
    expect_contains(read_error(w), "no Result");
  }
}

TEST(OpenVinoIr, FilesOnDisk) {
  namespace fs = std::filesystem;
  char templ[] = "/tmp/gst-pose-test-ir-XXXXXX";
  ASSERT_NE(mkdtemp(templ), nullptr);
  const fs::path dir = templ;
  IrWriter w;
  auto x = w.parameter(1, 1, 1);
  w.result(w.op("Multiply", "twice", "", {x, w.f32({}, {2})}));
  const std::string xml = (dir / "tiny.xml").string();
  std::ofstream(xml) << w.xml();
  Graph g;
  std::string e;
  // No .bin next to it.
  EXPECT_FALSE(pose::net::read_openvino_ir(xml, "", &g, &e));
  expect_contains(
      e, "cannot open the OpenVINO IR weights file (.bin) '" + (dir / "tiny.bin").string());
  expect_contains(e, xml);
  // With it.
  std::ofstream(dir / "tiny.bin", std::ios::binary)
      .write(reinterpret_cast<const char *>(w.bin.data()),
             static_cast<std::streamsize>(w.bin.size()));
  EXPECT_TRUE(pose::net::read_openvino_ir(xml, "", &g, &e)) << e;
  expect_contains(g.source, "OpenVINO IR v10 '" + xml + "'");
  // An explicit .bin that is missing.
  EXPECT_FALSE(pose::net::read_openvino_ir(xml, (dir / "other.bin").string(), &g, &e));
  expect_contains(e, "other.bin");
  // No .xml.
  EXPECT_FALSE(pose::net::read_openvino_ir((dir / "none.xml").string(), "", &g, &e));
  expect_contains(e, "none.xml");
  fs::remove_all(dir);
}

TEST(OpenVinoIr, Version11IsRead) {
  IrWriter w;
  auto x = w.parameter(1, 1, 1);
  w.result(w.op("Add", "plus", "", {x, w.f32({}, {1})}));
  Graph g;
  std::string e;
  EXPECT_TRUE(read(w, &g, &e, 11)) << e;
  expect_contains(g.source, "v11");
}

}  // namespace

int main(int argc, char **argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
