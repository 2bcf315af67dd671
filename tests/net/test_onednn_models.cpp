// The oneDNN engine on every shipped model, against OpenCV DNN (what posepaf
// ran before: load_network) on a real frame at posepaf's default 432x368: FP32
// within 1e-4 of each channel's range (ranges under 1 count as 1, as in
// test_graph_import), BF16 reported and bounded loosely (its accuracy is judged
// by gst-pose-eval, docs/ACCURACY.md); and NetRunner's engine=auto picking
// oneDNN for these files. Skipped (77) when the models or ../shared/data are
// absent, or gst-pose was built without oneDNN.
#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>

#include "pose/net/model_presets.h"
#include "pose/net/import.h"
#include "pose/net/onednn_engine.h"
#include "pose/net/net_runner.h"
#include "pose_test_paths.h"

namespace {

using pose::net::Graph;
using pose::net::OneDnnEngine;
using pose::net::Precision;

const char *const kPresets[] = {
    "mobilenet-v2-small", "mobilenet-v2-0.5",       "mobilenet-v2-0.75",         "mobilenet-v2-1.0",
    "mobilenet-v2-1.4",   "mobilenet-v2-1.4-uint8", "lightweight-openpose-float"};

cv::Mat frame_blob(int w, int h) {
  const std::string dir = pose_test_shared_data_dir();
  if (dir.empty()) return {};
  cv::Mat img = cv::imread(dir + "/images/tfpose-p3.jpg");
  if (img.empty()) return {};
  return cv::dnn::blobFromImage(img, 1.0, cv::Size(w, h), cv::Scalar(), false, false);
}

// Largest |a - b| in a channel over max(1, that channel's range in `want`).
double max_rel_error(const cv::Mat &want, const std::vector<float> &got, int *worst_channel) {
  const int c = want.size[1], plane = want.size[2] * want.size[3];
  double worst = 0;
  for (int ch = 0; ch < c; ++ch) {
    const float *w = want.ptr<float>() + static_cast<size_t>(ch) * plane;
    const float *g = got.data() + static_cast<size_t>(ch) * plane;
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
    }
  }
  return worst;
}

class ShippedModelOneDnn : public ::testing::TestWithParam<const char *> {};

TEST_P(ShippedModelOneDnn, MatchesOpenCvDnnOnARealFrame) {
  const auto preset = pose::find_model_preset(GetParam());
  const std::string path = preset ? pose::find_model_file(preset->relative_path) : "";
  const int w = 432, h = 368;
  const cv::Mat blob = frame_blob(w, h);
  if (path.empty() || blob.empty()) GTEST_SKIP() << "model or shared data absent";
  pose::LoadOptions load;
  load.tflite_real_input = preset->tflite_real_input;
  std::string error;
  cv::dnn::Net net = pose::load_network(path, "", &error, load);
  ASSERT_FALSE(net.empty()) << error;
  net.setInput(blob);
  const cv::Mat want = net.forward().clone();

  pose::net::ImportOptions io;
  io.tflite_real_input = preset->tflite_real_input;
  Graph graph;
  ASSERT_TRUE(pose::net::import_graph(path, "", io, &graph, &error)) << error;
  for (Precision p : {Precision::kFp32, Precision::kBf16}) {
    if (!pose::net::onednn_supports(p, &error)) continue;
    OneDnnEngine::Options opt;
    opt.precision = p;
    auto engine = OneDnnEngine::create(graph, w, h, opt, &error);
    ASSERT_TRUE(engine) << error;
    ASSERT_EQ(engine->output_channels(), want.size[1]);
    ASSERT_EQ(engine->output_height(), want.size[2]);
    ASSERT_EQ(engine->output_width(), want.size[3]);
    std::vector<float> got(want.total());
    ASSERT_TRUE(engine->forward(blob.ptr<float>(), got.data(), &error)) << error;
    int channel = -1;
    const double rel = max_rel_error(want, got, &channel);
    std::printf("%s %s: max error %.2e of the channel range (channel %d)\n", GetParam(),
                pose::net::precision_name(p), rel, channel);
    EXPECT_LT(rel, p == Precision::kFp32 ? 1e-4 : 0.25) << GetParam() << " channel " << channel;
  }
}

TEST_P(ShippedModelOneDnn, AutoEngineIsOneDnn) {
  const auto preset = pose::find_model_preset(GetParam());
  const std::string path = preset ? pose::find_model_file(preset->relative_path) : "";
  if (path.empty()) GTEST_SKIP() << "model absent";
  pose::RunnerConfig cfg;
  cfg.threads = 1;
  pose::LoadOptions load;
  load.tflite_real_input = preset->tflite_real_input;
  std::string error;
  auto r = pose::NetRunner::create(path, "", cfg, &error, load);
  ASSERT_TRUE(r) << error;
  EXPECT_STREQ(r->engine_name(), "onednn") << r->engine_note();
  EXPECT_NE(r->engine_description().find("1 threads"), std::string::npos)
      << r->engine_description();
  auto channels = r->probe(640, 480, &error);
  ASSERT_TRUE(channels) << error;
  EXPECT_EQ(*channels, 57);
}

std::string model_name(const ::testing::TestParamInfo<const char *> &info) {
  std::string n = info.param;
  for (char &c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Shipped, ShippedModelOneDnn, ::testing::ValuesIn(kPresets), model_name);

}  // namespace

int main(int argc, char **argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (!pose::net::onednn_built()) {
    std::printf("SKIP: gst-pose was built without oneDNN\n");
    return 77;
  }
  if (pose_test_shared_data_dir().empty()) {
    std::printf("SKIP: shared data (../shared/data/images) not found\n");
    return 77;
  }
  return RUN_ALL_TESTS();
}
