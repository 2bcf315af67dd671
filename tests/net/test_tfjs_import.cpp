// The TensorFlow.js graph-model importer (lib/pose/net/tfjs_graph.h):
// - small generated models: each weight encoding (float32, float16, uint8 and
//   uint16 with min/scale, int32) decoded to the values the manifest means,
//   the op mapping shared with the binary GraphDef (Conv2D, _FusedConv2D with
//   Prelu, Mean, _FusedMatMul, Pad, Reshape, AddN), outputs ordered by name;
// - hostile files: a clear error each (truncated and oversized shards, shapes
//   that overflow, paths out of the model's folder, deep JSON, bad types);
// - the real MediaPipe models (skipped when models/mediapipe-tfjs or
//   ../shared/data is absent): on a hand and a face crop of a shared image,
//   oneDNN and OpenCV DNN against TensorFlow.js's own outputs
//   (tests/net/data/tfjs-reference.json, written by tests/tfjs-reference/
//   run-reference.js with npm @tensorflow/tfjs, not by gst-pose), within 1e-4
//   of each output's range (ranges under 1 count as 1).
#include <gtest/gtest.h>
#include <json-glib/json-glib.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "graph_reference.h"
#include "pose/net/model_presets.h"
#include "pose/net/import.h"
#include "pose/net/onednn_engine.h"
#include "pose/net/opencv_graph.h"
#include "pose/net/tfjs_graph.h"
#include "pose_test_paths.h"

#ifndef POSE_TEST_SOURCE_DIR
#error "POSE_TEST_SOURCE_DIR must name tests/net"
#endif

namespace {

using namespace pose::net;

// --- A small model written the way tfjs-converter writes one ----------------

std::string b64(const std::string &s) {
  gchar *e = g_base64_encode(reinterpret_cast<const guchar *>(s.data()), s.size());
  std::string out = e;
  g_free(e);
  return out;
}

std::uint16_t to_half(float f) {
  // Round to nearest for the normal range the tests use.
  std::uint32_t x;
  std::memcpy(&x, &f, 4);
  const std::uint32_t sign = (x >> 16) & 0x8000;
  const int exp = static_cast<int>((x >> 23) & 0xff) - 127 + 15;
  std::uint32_t mant = x & 0x7fffff;
  if (exp <= 0) return static_cast<std::uint16_t>(sign);
  std::uint32_t h = sign | (static_cast<std::uint32_t>(exp) << 10) | (mant >> 13);
  if (mant & 0x1000) ++h;
  return static_cast<std::uint16_t>(h);
}

float from_half(std::uint16_t h) {
  const int exp = (h >> 10) & 0x1f, mant = h & 0x3ff;
  const float v = exp == 0 ? std::ldexp(static_cast<float>(mant), -24)
                           : std::ldexp(static_cast<float>(mant | 0x400), exp - 25);
  return (h & 0x8000) ? -v : v;
}

std::string exact(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

struct Weight {
  std::string name;
  std::vector<int> shape;
  std::string dtype = "float32";  // of the value
  std::string stored;             // "", "float16", "uint8", "uint16"
  double scale = 1, min = 0;      // uint8 / uint16
  std::vector<float> values;      // what the model means (after dequantisation)
};

struct Model {
  std::vector<std::string> nodes;  // JSON objects
  std::vector<Weight> weights;
  std::vector<std::string> outputs = {"out:0"};
  std::string shard = "model.bin";

  void node(const std::string &name, const std::string &op, std::vector<std::string> inputs,
            const std::string &attrs = "") {
    std::string in;
    for (const auto &i : inputs) in += (in.empty() ? "\"" : ",\"") + i + "\"";
    nodes.push_back("{\"name\":\"" + name + "\",\"op\":\"" + op + "\",\"input\":[" + in +
                    "],\"attr\":{" + attrs + "}}");
  }
  // A constant whose value is weight w (the Const node holds dtype and shape only).
  void constant(Weight w) {
    std::string dims;
    for (int d : w.shape)
      dims += (dims.empty() ? "" : ",") + std::string("{\"size\":\"") + std::to_string(d) + "\"}";
    const std::string dt = w.dtype == "int32" ? "DT_INT32" : "DT_FLOAT";
    node(w.name, "Const", {},
         "\"dtype\":{\"type\":\"" + dt + "\"},\"value\":{\"tensor\":{\"dtype\":\"" + dt +
             "\",\"tensorShape\":{\"dim\":[" + dims + "]}}}");
    weights.push_back(std::move(w));
  }
  std::string json() const {
    std::string n, ws, outs;
    for (const auto &x : nodes) n += (n.empty() ? "" : ",") + x;
    for (const auto &w : weights) {
      std::string shape;
      for (int d : w.shape) shape += (shape.empty() ? "" : ",") + std::to_string(d);
      std::string q;
      if (w.stored == "float16")
        q = ",\"quantization\":{\"dtype\":\"float16\",\"original_dtype\":\"float32\"}";
      else if (!w.stored.empty())
        q = ",\"quantization\":{\"dtype\":\"" + w.stored + "\",\"scale\":" + exact(w.scale) +
            ",\"min\":" + exact(w.min) + ",\"original_dtype\":\"" + w.dtype + "\"}";
      ws += (ws.empty() ? "" : ",") + std::string("{\"name\":\"") + w.name + "\",\"shape\":[" +
            shape + "],\"dtype\":\"" + w.dtype + "\"" + q + "}";
    }
    for (const auto &o : outputs)
      outs += (outs.empty() ? "" : ",") + std::string("\"") + o + "\":{\"name\":\"" + o + "\"}";
    return "{\"format\":\"graph-model\",\"generatedBy\":\"test\",\"modelTopology\":{\"node\":[" +
           n + "]},\"signature\":{\"outputs\":{" + outs + "}},\"weightsManifest\":[{\"paths\":[\"" +
           shard + "\"],\"weights\":[" + ws + "]}]}";
  }
  std::string bin() const {
    std::string b;
    for (const auto &w : weights) {
      for (float v : w.values) {
        if (w.stored == "float16") {
          const std::uint16_t h = to_half(v);
          b.append(reinterpret_cast<const char *>(&h), 2);
        } else if (w.stored == "uint8") {
          b.push_back(static_cast<char>(std::lround((v - w.min) / w.scale)));
        } else if (w.stored == "uint16") {
          const auto q = static_cast<std::uint16_t>(std::lround((v - w.min) / w.scale));
          b.append(reinterpret_cast<const char *>(&q), 2);
        } else if (w.dtype == "int32") {
          const auto i = static_cast<std::int32_t>(v);
          b.append(reinterpret_cast<const char *>(&i), 4);
        } else {
          b.append(reinterpret_cast<const char *>(&v), 4);
        }
      }
    }
    return b;
  }
};

std::string placeholder_attrs(int h, int w, int c) {
  return "\"dtype\":{\"type\":\"DT_FLOAT\"},\"shape\":{\"shape\":{\"dim\":[{\"size\":\"-1\"},"
         "{\"size\":\"" +
         std::to_string(h) + "\"},{\"size\":\"" + std::to_string(w) + "\"},{\"size\":\"" +
         std::to_string(c) + "\"}]}}";
}

std::string conv_attrs(int stride, const std::string &padding) {
  return "\"strides\":{\"list\":{\"i\":[\"1\",\"" + std::to_string(stride) + "\",\"" +
         std::to_string(stride) + "\",\"1\"]}},\"padding\":{\"s\":\"" + b64(padding) +
         "\"},\"data_format\":{\"s\":\"" + b64("NHWC") + "\"}";
}

std::vector<float> ramp(size_t n, float lo, float hi, unsigned seed) {
  std::vector<float> v(n);
  for (size_t i = 0; i < n; ++i) {
    const double t = std::fmod((i * 0.6180339887 + seed * 0.137), 1.0);
    v[i] = static_cast<float>(lo + (hi - lo) * t);
  }
  return v;
}

bool import(const Model &m, Graph *g, std::string *error, const std::string *bin = nullptr) {
  const std::string shard = bin ? *bin : m.bin();
  auto reader = [&](const std::string &path, std::size_t max_bytes, std::string *bytes,
                    std::string *err) {
    if (path != m.shard) {
      *err = "no such shard";
      return false;
    }
    if (shard.size() > max_bytes) {
      *err = "too large";
      return false;
    }
    *bytes = shard;
    return true;
  };
  return tfjs_graph_from_buffers(m.json(), reader, g, error);
}

// A landmark-model-like network: every operator the MediaPipe models use.
Model landmark_like() {
  Model m;
  m.node("input_1", "Placeholder", {}, placeholder_attrs(8, 8, 3));
  m.constant({"conv/filter", {3, 3, 3, 8}, "float32", "float16", 1, 0, ramp(216, -0.4f, 0.4f, 1)});
  m.constant({"conv/bias", {8}, "float32", "uint8", 0.01, -0.5, {}});
  for (int i = 0; i < 8; ++i) m.weights.back().values.push_back(-0.5f + 0.01f * (i * 13 % 100));
  m.constant({"conv/alpha", {1, 1, 8}, "float32", "", 1, 0, ramp(8, 0.05f, 0.3f, 2)});
  m.node("conv", "_FusedConv2D", {"input_1", "conv/filter", "conv/bias", "conv/alpha"},
         conv_attrs(2, "SAME") + ",\"fused_ops\":{\"list\":{\"s\":[\"" + b64("BiasAdd") + "\",\"" +
             b64("Prelu") + "\"]}},\"num_args\":{\"i\":\"2\"}");
  m.constant({"dw/filter", {3, 3, 8, 1}, "float32", "uint16", 1.0 / 4096, -1.0, {}});
  for (int i = 0; i < 72; ++i)
    m.weights.back().values.push_back(static_cast<float>(-1.0 + (i * 37 % 8192) / 4096.0));
  m.node("dw", "DepthwiseConv2dNative", {"conv", "dw/filter"}, conv_attrs(1, "SAME"));
  m.node("sum", "AddN", {"dw", "conv"}, "\"N\":{\"i\":\"2\"}");
  m.constant({"pool/pad", {4, 2}, "int32", "", 1, 0, {0, 0, 0, 0, 0, 0, 0, 4}});
  m.node("padded", "Pad", {"sum", "pool/pad"});
  m.node("relu", "Relu6", {"padded"});
  m.constant({"mean/axes", {2}, "int32", "", 1, 0, {1, 2}});
  m.node("mean", "Mean", {"relu", "mean/axes"}, "\"keep_dims\":{\"b\":false}");
  m.constant({"dense/kernel", {12, 5}, "float32", "float16", 1, 0, ramp(60, -1, 1, 3)});
  m.constant({"dense/bias", {5}, "float32", "", 1, 0, {0.1f, -0.2f, 0.3f, 0, 0.05f}});
  m.node("dense", "_FusedMatMul", {"mean", "dense/kernel", "dense/bias"},
         "\"fused_ops\":{\"list\":{\"s\":[\"" + b64("BiasAdd") +
             "\"]}},\"num_args\":{\"i\":\"1\"},\"transpose_a\":{\"b\":false},\"transpose_b\":{"
             "\"b\":false}");
  m.node("Identity", "Identity", {"dense"});
  m.constant({"flag/kernel", {12, 1}, "float32", "", 1, 0, ramp(12, -1, 1, 4)});
  m.constant({"flag/bias", {1}, "float32", "", 1, 0, {0.2f}});
  m.node(
      "flag", "_FusedMatMul", {"mean", "flag/kernel", "flag/bias"},
      "\"fused_ops\":{\"list\":{\"s\":[\"" + b64("BiasAdd") + "\"]}},\"num_args\":{\"i\":\"1\"}");
  m.node("Identity_1", "Sigmoid", {"flag"});
  m.constant({"shape", {2}, "int32", "", 1, 0, {-1, 1}});
  m.node("Identity_10", "Reshape", {"Identity_1", "shape"});
  // The signature's order is not the output order: names in natural order are.
  m.outputs = {"Identity_10:0", "Identity_1:0", "Identity:0"};
  return m;
}

TEST(TfjsImport, EveryWeightEncodingAndTheLandmarkOps) {
  const Model m = landmark_like();
  Graph g;
  std::string e;
  ASSERT_TRUE(import(m, &g, &e)) << e;
  EXPECT_EQ(g.output_names, (std::vector<std::string>{"Identity", "Identity_1", "Identity_10"}));
  EXPECT_EQ(g.output_channels, (std::vector<int>{5, 1, 1}));
  EXPECT_EQ(output_offset(g, "Identity"), 0);
  EXPECT_EQ(output_offset(g, "Identity_1"), 5);
  EXPECT_EQ(output_offset(g, "Identity_10"), 6);
  EXPECT_EQ(output_offset(g, "dense"), -1);
  EXPECT_EQ(g.native_height, 8);
  EXPECT_EQ(g.native_width, 8);
  EXPECT_EQ(g.output_stride, 0);  // pooled: no grid
  // The weights as the manifest means them: the float16 filter rounded to
  // half, the uint8 bias min + q * scale, the uint16 depthwise filter likewise.
  const Node *conv = nullptr, *dw = nullptr;
  for (const Node &n : g.nodes) {
    if (n.name == "conv") conv = &n;
    if (n.name == "dw") dw = &n;
  }
  ASSERT_TRUE(conv && dw);
  ASSERT_EQ(conv->weights.size(), 216u);
  // HWIO (3, 3, 3, 8) -> OIHW: out 5, in 2, y 1, x 0 is HWIO index ((1 * 3 + 0) * 3 + 2) * 8 + 5.
  const float want_w = from_half(to_half(m.weights[0].values[((1 * 3 + 0) * 3 + 2) * 8 + 5]));
  EXPECT_FLOAT_EQ(conv->weights[((5 * 3 + 2) * 3 + 1) * 3 + 0], want_w);
  ASSERT_EQ(conv->bias.size(), 8u);
  for (int i = 0; i < 8; ++i)
    EXPECT_NEAR(conv->bias[i], m.weights[1].values[i], 1e-6) << "uint8 bias " << i;
  EXPECT_EQ(conv->activation.kind, ActivationKind::kPrelu);
  EXPECT_EQ(conv->activation.slope, m.weights[2].values);
  ASSERT_EQ(dw->weights.size(), 72u);
  // HWCM (3, 3, 8, 1): channel 3, y 2, x 1 is index (2 * 3 + 1) * 8 + 3.
  EXPECT_NEAR(dw->weights[(3 * 3 + 2) * 3 + 1], m.weights[3].values[(2 * 3 + 1) * 8 + 3], 1e-6);

  // The whole network: both engines against the reference executor.
  pose_test::RefTensor in;
  in.c = 3;
  in.h = in.w = 8;
  in.data = ramp(192, 0, 1, 5);
  pose_test::RefTensor ref;
  ASSERT_TRUE(pose_test::run_reference(g, in, &ref, &e)) << e;
  ASSERT_EQ(ref.data.size(), 7u);
  EXPECT_EQ(ref.data[5], ref.data[6]);  // Identity_10 is Identity_1 reshaped
  EXPECT_GT(ref.data[5], 0.0f);
  EXPECT_LT(ref.data[5], 1.0f);
  const int dims[] = {1, 3, 8, 8};
  cv::dnn::Net net = build_opencv_net(g, &e);
  ASSERT_FALSE(net.empty()) << e;
  net.setInput(cv::Mat(4, dims, CV_32F, in.data.data()));
  const cv::Mat cv_out = net.forward();
  ASSERT_EQ(cv_out.total(), 7u);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(cv_out.ptr<float>()[i], ref.data[i], 1e-5) << i;
  if (onednn_built()) {
    auto eng = OneDnnEngine::create(g, 8, 8, {}, &e);
    ASSERT_TRUE(eng) << e;
    std::vector<float> got(7);
    ASSERT_TRUE(eng->forward(in.data.data(), got.data(), &e)) << e;
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(got[i], ref.data[i], 1e-5) << i;
  }
}

// One error per hostile change, each naming what is wrong.
TEST(TfjsImport, HostileFilesGetClearErrors) {
  struct Case {
    const char *what;
    std::function<void(Model &, std::string &bin)> change;
    const char *message;  // a part of the error
  };
  const std::vector<Case> cases = {
      {"truncated shard", [](Model &, std::string &b) { b.resize(b.size() - 3); },
       "runs past the end of its shards"},
      {"trailing bytes", [](Model &, std::string &b) { b += "xx"; }, "a mismatched .bin"},
      {"shape overflow",
       [](Model &m, std::string &) {
         m.weights[0].shape = {1 << 20, 1 << 20, 1 << 20, 8};
       },
       "over 2^24 elements"},
      {"negative dim",
       [](Model &m, std::string &) {
         m.weights[0].shape = {3, -3, 3, 8};
       },
       "negative dimension"},
      {"path out of the folder", [](Model &m, std::string &) { m.shard = "../model.bin"; },
       "not a plain file name"},
      {"unknown quantization", [](Model &m, std::string &) { m.weights[0].stored = "int4"; },
       "is not supported"},
      {"missing weight",
       [](Model &m, std::string &b) {
         b = b.substr(216 * 2);
         m.weights.erase(m.weights.begin());
       },
       "has no value in the weights manifest"},
      {"unknown op",
       [](Model &m, std::string &) {
         m.nodes.back() =
             "{\"name\":\"Identity_10\",\"op\":\"Softmax\",\"input\":[\"Identity_1\"]}";
       },
       "operator 'Softmax' is not supported"},
      {"manifest shape differs from the graph's",
       [](Model &m, std::string &) {
         m.weights[0].shape = {3, 3, 4, 6};
       },
       "another shape than the graph"},
      {"unknown output", [](Model &m, std::string &) { m.outputs = {"nothing:0"}; },
       "output 'nothing:0' is not a node"},
  };
  for (const Case &c : cases) {
    Model m = landmark_like();
    std::string bin = m.bin();
    c.change(m, bin);
    Graph g;
    std::string e;
    EXPECT_FALSE(import(m, &g, &e, &bin)) << c.what;
    EXPECT_NE(e.find(c.message), std::string::npos) << c.what << ": " << e;
  }
  // Text that is not a model.
  auto none = [](const std::string &, std::size_t, std::string *, std::string *) { return false; };
  for (const auto &[text, message] : std::vector<std::pair<std::string, std::string>>{
           {"", "invalid JSON"},
           {std::string(100000, '['), "nesting deeper than 64"},
           {"{\"modelTopology\":{\"node\":[]},\"weightsManifest\":[]}", "no nodes"},
           {"{\"format\":\"layers-model\"}", "not a TensorFlow.js graph model"},
           {"{\"modelTopology\":{\"node\":[{\"name\":1}]},\"weightsManifest\":[]}",
            "must be a string"},
           {"[1] [2]", "invalid JSON"},
       }) {
    Graph g;
    std::string e;
    EXPECT_FALSE(tfjs_graph_from_buffers(text, none, &g, &e)) << text.substr(0, 40);
    EXPECT_NE(e.find(message), std::string::npos) << e;
  }
  // A shard the reader refuses (too large, absent).
  Graph g;
  std::string e;
  const Model m = landmark_like();
  auto refuse = [](const std::string &, std::size_t, std::string *, std::string *err) {
    *err = "'model.bin' is larger than 67108864 bytes";
    return false;
  };
  EXPECT_FALSE(tfjs_graph_from_buffers(m.json(), refuse, &g, &e));
  EXPECT_NE(e.find("weight shard 'model.bin': 'model.bin' is larger"), std::string::npos) << e;
  EXPECT_FALSE(read_tfjs_graph("/nonexistent/model.json", &g, &e));
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
}

// --- The real models against TensorFlow.js ----------------------------------

std::uint64_t fnv1a(const std::vector<unsigned char> &bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char b : bytes) {
    h ^= b;
    h *= 0x100000001b3ull;
  }
  return h;
}

// The crop of a shared image that run-reference.js fed TensorFlow.js: RGB
// bytes, `size` x `size`, HWC.
std::vector<unsigned char> crop_rgb(const std::string &image, cv::Rect rect, int size) {
  const std::string dir = pose_test_shared_data_dir();
  if (dir.empty()) return {};
  cv::Mat img = cv::imread(dir + "/images/" + image);
  if (img.empty()) return {};
  cv::Mat crop, rgb;
  cv::resize(img(rect), crop, cv::Size(size, size), 0, 0, cv::INTER_AREA);
  cv::cvtColor(crop, rgb, cv::COLOR_BGR2RGB);
  return std::vector<unsigned char>(rgb.data, rgb.data + rgb.total() * 3);
}

struct Reference {
  std::string model, image;
  cv::Rect rect;
  int size = 0;
  std::uint64_t input_fnv = 0;
  std::map<std::string, std::vector<float>> outputs;
};

std::vector<Reference> load_references() {
  std::vector<Reference> refs;
  JsonParser *parser = json_parser_new();
  GError *err = nullptr;
  const std::string path = std::string(POSE_TEST_SOURCE_DIR) + "/data/tfjs-reference.json";
  if (!json_parser_load_from_file(parser, path.c_str(), &err)) {
    ADD_FAILURE() << "cannot read " << path << ": " << (err ? err->message : "");
    g_clear_error(&err);
    g_object_unref(parser);
    return refs;
  }
  JsonObject *root = json_node_get_object(json_parser_get_root(parser));
  JsonArray *cases = json_object_get_array_member(root, "cases");
  for (guint i = 0; i < json_array_get_length(cases); ++i) {
    JsonObject *c = json_array_get_object_element(cases, i);
    Reference r;
    r.model = json_object_get_string_member(c, "model");
    JsonObject *in = json_object_get_object_member(c, "input");
    r.image = json_object_get_string_member(in, "image");
    JsonArray *rect = json_object_get_array_member(in, "rect");
    r.rect = cv::Rect(json_array_get_int_element(rect, 0), json_array_get_int_element(rect, 1),
                      json_array_get_int_element(rect, 2), json_array_get_int_element(rect, 3));
    r.size = static_cast<int>(json_object_get_int_member(in, "size"));
    r.input_fnv = std::strtoull(json_object_get_string_member(in, "fnv1a64"), nullptr, 16);
    if (!json_object_has_member(c, "outputs")) {  // not yet run through TensorFlow.js
      refs.push_back(std::move(r));
      continue;
    }
    JsonObject *outs = json_object_get_object_member(c, "outputs");
    GList *names = json_object_get_members(outs);
    for (GList *n = names; n; n = n->next) {
      JsonArray *v = json_object_get_array_member(outs, static_cast<const char *>(n->data));
      auto &dst = r.outputs[static_cast<const char *>(n->data)];
      for (guint k = 0; k < json_array_get_length(v); ++k)
        dst.push_back(static_cast<float>(json_array_get_double_element(v, k)));
    }
    g_list_free(names);
    refs.push_back(std::move(r));
  }
  g_object_unref(parser);
  return refs;
}

// Largest |ours - tfjs| of one output over max(1, the output's range in tfjs).
double output_error(const std::vector<float> &want, const float *got) {
  const auto [lo, hi] = std::minmax_element(want.begin(), want.end());
  double err = 0;
  for (size_t i = 0; i < want.size(); ++i)
    err = std::max(err, std::abs(static_cast<double>(got[i]) - want[i]));
  return err / std::max(1.0, static_cast<double>(*hi - *lo));
}

TEST(TfjsImport, RealModelsAgreeWithTensorFlowJs) {
  const std::vector<Reference> refs = load_references();
  ASSERT_EQ(refs.size(), 3u);
  int ran = 0;
  for (const Reference &r : refs) {
    const std::string path = pose::find_model_file("mediapipe-tfjs/" + r.model + ".json");
    const std::vector<unsigned char> rgb = crop_rgb(r.image, r.rect, r.size);
    if (path.empty() || rgb.empty()) continue;
    // The crops for run-reference.js (GST_POSE_TFJS_DUMP_DIR, tests/tfjs-reference/README.md).
    if (const char *dump = std::getenv("GST_POSE_TFJS_DUMP_DIR")) {
      std::ofstream(std::string(dump) + "/" + r.model + ".rgb", std::ios::binary)
          .write(reinterpret_cast<const char *>(rgb.data()), rgb.size());
      ++ran;
      continue;
    }
    ASSERT_EQ(fnv1a(rgb), r.input_fnv)
        << r.model << ": the crop differs from the one TensorFlow.js ran on (another OpenCV?)";
    Graph g;
    std::string e;
    ASSERT_TRUE(import_graph(path, "", {}, &g, &e)) << e;
    EXPECT_EQ(g.native_width, r.size);
    EXPECT_EQ(g.native_height, r.size);
    ASSERT_EQ(g.output_names.size(), r.outputs.size());
    // RGB float in [0, 1], NCHW.
    std::vector<float> input(rgb.size());
    const size_t plane = static_cast<size_t>(r.size) * r.size;
    for (size_t p = 0; p < plane; ++p)
      for (int c = 0; c < 3; ++c) input[c * plane + p] = rgb[p * 3 + c] / 255.0f;
    const int dims[] = {1, 3, r.size, r.size};
    cv::dnn::Net net = build_opencv_net(g, &e);
    ASSERT_FALSE(net.empty()) << e;
    net.setInput(cv::Mat(4, dims, CV_32F, input.data()));
    const cv::Mat cv_out = net.forward().clone();
    std::vector<float> dnnl_out;
    if (onednn_built()) {
      auto eng = OneDnnEngine::create(g, r.size, r.size, {}, &e);
      ASSERT_TRUE(eng) << e;
      ASSERT_EQ(eng->output_height(), 1);
      ASSERT_EQ(eng->output_width(), 1);
      dnnl_out.resize(eng->output_channels());
      ASSERT_TRUE(eng->forward(input.data(), dnnl_out.data(), &e)) << e;
    }
    size_t offset = 0;
    for (size_t k = 0; k < g.output_names.size(); ++k) {
      const std::string &name = g.output_names[k];
      auto it = r.outputs.find(name);
      ASSERT_NE(it, r.outputs.end()) << r.model << ": no reference for " << name;
      ASSERT_EQ(static_cast<size_t>(g.output_channels[k]), it->second.size()) << name;
      ASSERT_LE(offset + it->second.size(), cv_out.total());
      const double cv_err = output_error(it->second, cv_out.ptr<float>() + offset);
      EXPECT_LT(cv_err, 1e-4) << r.model << " " << name << " on OpenCV DNN";
      std::printf("%s %s: OpenCV DNN within %.2g of the range", r.model.c_str(), name.c_str(),
                  cv_err);
      if (!dnnl_out.empty()) {
        const double dn_err = output_error(it->second, dnnl_out.data() + offset);
        EXPECT_LT(dn_err, 1e-4) << r.model << " " << name << " on oneDNN";
        std::printf(", oneDNN %.2g", dn_err);
      }
      std::printf("\n");
      offset += it->second.size();
    }
    // What the crops are, read from gst-pose's own output: the raised right
    // hand of the man in the middle (upright: the wrist below the middle
    // fingertip), and his face.
    const float *out = dnnl_out.empty() ? cv_out.ptr<float>() : dnnl_out.data();
    const int presence = output_offset(g, "Identity_1");
    ASSERT_GE(presence, 0);
    EXPECT_GT(out[presence], 0.9f) << r.model << ": presence";
    if (r.model != "facemesh") {
      EXPECT_GT(out[output_offset(g, "Identity_2")], 0.5f) << r.model << ": a right hand";
      const float *points = out + output_offset(g, "Identity");
      EXPECT_GT(points[0 * 3 + 1], points[12 * 3 + 1] + 50) << r.model << ": wrist below fingertip";
    }
    ++ran;
  }
  if (ran == 0) GTEST_SKIP() << "models/mediapipe-tfjs or ../shared/data absent";
  if (std::getenv("GST_POSE_TFJS_DUMP_DIR")) GTEST_SKIP() << "crops written, nothing compared";
}

}  // namespace
