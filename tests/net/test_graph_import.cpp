// The graph importers (lib/pose/net/tflite_graph.h, tf_graph.h, import.h) on the
// shipped models: each Graph, run by the plain-loop reference executor
// (graph_reference.h) on a real frame, equals what today's loader
// (load_network, OpenCV DNN) computes from the same file. Small inputs keep the
// reference fast. Skipped (77) when the models or ../shared/data are absent.
#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>

#include "graph_reference.h"
#include "pose/net/model_presets.h"
#include "pose/net/import.h"
#include "pose/net/opencv_graph.h"
#include "pose/net/net_runner.h"
#include "pose_test_paths.h"

namespace {

using pose::net::Graph;
using pose_test::RefTensor;

struct ShippedModel {
  const char *preset;  // model_presets() name, or a file under models/ for files with no preset
  const char *file;
};

// Every file the project ships (models/), the preset that names it.
const ShippedModel kModels[] = {
    {"mobilenet-v2-small", nullptr},
    {"mobilenet-v2-0.5", nullptr},
    {"mobilenet-v2-0.75", nullptr},
    {"mobilenet-v2-1.0", nullptr},
    {"mobilenet-v2-1.4", nullptr},
    {"mobilenet-v2-1.4-uint8", nullptr},
    {nullptr, "pinto-mobilenetv2-pose/mobilenet_v2_1.0_224_uint8.tflite"},
};

std::string model_path(const ShippedModel &m, bool *real_input) {
  *real_input = false;
  if (m.preset) {
    const auto p = pose::find_model_preset(m.preset);
    if (!p) return {};
    *real_input = p->tflite_real_input;
    return pose::find_model_file(p->relative_path);
  }
  // Not a preset (docs/TFLITE.md: its calibration empties the heatmaps), so
  // not linked into models/: the shared copy.
  std::string path = pose::find_model_file(m.file);
  if (path.empty() && !pose_test_shared_data_dir().empty()) {
    path = pose_test_shared_data_dir() + "/../models/" + m.file;
    std::FILE *f = std::fopen(path.c_str(), "rb");
    if (!f) return {};
    std::fclose(f);
  }
  return path;
}

// The frame as tf-pose-estimation feeds it: BGR 0..255, stretched to w x h.
cv::Mat frame_blob(int w, int h) {
  const std::string dir = pose_test_shared_data_dir();
  if (dir.empty()) return {};
  cv::Mat img = cv::imread(dir + "/images/tfpose-p3.jpg");
  if (img.empty()) return {};
  return cv::dnn::blobFromImage(img, 1.0, cv::Size(w, h), cv::Scalar(), false, false);
}

RefTensor to_ref(const cv::Mat &blob) {
  RefTensor t;
  t.c = blob.size[1];
  t.h = blob.size[2];
  t.w = blob.size[3];
  t.data.assign(blob.ptr<float>(), blob.ptr<float>() + blob.total());
  return t;
}

// Largest |a - b| in a channel over that channel's range in `want`. Ranges
// under 1 count as 1: heatmaps and PAFs have a full scale of 1 (a confidence, a
// unit vector's component), and a channel that barely varies on this frame
// (a part nobody shows, the 1.0 uint8 file's empty maps) is judged on that
// scale rather than on its own float noise: the default graph normalises each
// backbone layer by the frame's own statistics, which lifts OpenCV's float
// rounding to about 1e-5 absolute at the output (measured: 9e-6 on a channel
// of range 0.03 at 432x368).
double max_rel_error(const cv::Mat &want, const RefTensor &got, int *worst_channel,
                     double *worst_abs = nullptr, double *worst_range = nullptr) {
  const int c = want.size[1], plane = want.size[2] * want.size[3];
  double worst = 0;
  for (int ch = 0; ch < c; ++ch) {
    const float *w = want.ptr<float>() + static_cast<size_t>(ch) * plane;
    const float *g = got.data.data() + static_cast<size_t>(ch) * plane;
    float lo = w[0], hi = w[0];
    double err = 0;
    for (int i = 0; i < plane; ++i) {
      lo = std::min(lo, w[i]);
      hi = std::max(hi, w[i]);
      err = std::max(err, static_cast<double>(std::fabs(w[i] - g[i])));
    }
    const double rel = err / std::max(static_cast<double>(hi - lo), 1.0);
    if (rel > worst) {
      worst = rel;
      *worst_channel = ch;
      if (worst_abs) *worst_abs = err;
      if (worst_range) *worst_range = hi - lo;
    }
  }
  return worst;
}

class ShippedModelGraph : public ::testing::TestWithParam<ShippedModel> {};

// Graph (reference executor) == load_network (OpenCV DNN) on tfpose-p3.jpg at
// 128x96, within 1e-4 of each channel's range.
TEST_P(ShippedModelGraph, MatchesTodaysLoaderOnARealFrame) {
  bool real_input = false;
  const std::string path = model_path(GetParam(), &real_input);
  const cv::Mat blob = frame_blob(128, 96);
  if (path.empty() || blob.empty()) GTEST_SKIP() << "model or shared data absent";

  pose::LoadOptions load;
  load.tflite_real_input = real_input;
  std::string error;
  cv::dnn::Net net = pose::load_network(path, "", &error, load);
  ASSERT_FALSE(net.empty()) << error;
  net.setInput(blob);
  const cv::Mat want = net.forward().clone();

  pose::net::ImportOptions options;
  options.tflite_real_input = real_input;
  Graph graph;
  ASSERT_TRUE(pose::net::import_graph(path, "", options, &graph, &error)) << error;
  EXPECT_EQ(graph.output_stride, 8);
  RefTensor got;
  ASSERT_TRUE(pose_test::run_reference(graph, to_ref(blob), &got, &error)) << error;
  ASSERT_EQ(want.dims, 4);
  ASSERT_EQ(got.c, want.size[1]);
  ASSERT_EQ(got.h, want.size[2]);
  ASSERT_EQ(got.w, want.size[3]);
  EXPECT_EQ(got.c, 57);
  int channel = -1;
  double abs_error = 0, range = 0;
  const double rel = max_rel_error(want, got, &channel, &abs_error, &range);
  EXPECT_LT(rel, 1e-4) << "channel " << channel << " of " << path;
  std::printf("%s: %zu nodes, max error %.2e of the channel range (channel %d: %.2e of %.3g)\n",
              path.c_str(), graph.nodes.size(), rel, channel, abs_error, range);
}

// The Graph built into OpenCV DNN by build_opencv_net() == load_network's net,
// on tfpose-p3.jpg at posepaf's default 432x368 (and 656x368 for the default
// model, a size the file was not made for): engine against engine, each with
// OpenCV's own kernels.
TEST_P(ShippedModelGraph, OpenCvNetOfTheGraphMatchesTodaysLoader) {
  bool real_input = false;
  const std::string path = model_path(GetParam(), &real_input);
  if (path.empty() || pose_test_shared_data_dir().empty())
    GTEST_SKIP() << "model or shared data absent";
  pose::net::ImportOptions options;
  options.tflite_real_input = real_input;
  Graph graph;
  std::string error;
  ASSERT_TRUE(pose::net::import_graph(path, "", options, &graph, &error)) << error;
  pose::LoadOptions load;
  load.tflite_real_input = real_input;
  const bool is_default =
      GetParam().preset && std::string(GetParam().preset) == "mobilenet-v2-small";
  for (const cv::Size size : {cv::Size(432, 368), cv::Size(656, 368)}) {
    if (size.width != 432 && !is_default) continue;
    const cv::Mat blob = frame_blob(size.width, size.height);
    ASSERT_FALSE(blob.empty());
    cv::dnn::Net want_net = pose::load_network(path, "", &error, load);
    ASSERT_FALSE(want_net.empty()) << error;
    want_net.setInput(blob);
    const cv::Mat want = want_net.forward().clone();
    cv::dnn::Net got_net = pose::net::build_opencv_net(graph, &error);
    ASSERT_FALSE(got_net.empty()) << error;
    got_net.setInput(blob);
    const cv::Mat out = got_net.forward();
    ASSERT_EQ(out.total(), want.total());
    RefTensor got = to_ref(out);
    int channel = -1;
    double abs_error = 0, range = 0;
    const double rel = max_rel_error(want, got, &channel, &abs_error, &range);
    EXPECT_LT(rel, 1e-4) << "channel " << channel << " of " << path << " at " << size;
    std::printf(
        "%s at %dx%d through build_opencv_net: max error %.2e of the channel range "
        "(channel %d: %.2e of %.3g)\n",
        path.c_str(), size.width, size.height, rel, channel, abs_error, range);
  }
}

std::string model_name(const ::testing::TestParamInfo<ShippedModel> &info) {
  std::string n = info.param.preset ? info.param.preset : info.param.file;
  for (char &c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Shipped, ShippedModelGraph, ::testing::ValuesIn(kModels), model_name);

}  // namespace
