// The oneDNN engine's INT8 path on the Open Model Zoo's INT8 Lightweight
// OpenPose (preset lightweight-openpose): its output against OpenCV DNN's
// float forward with the FakeQuantize emulated (build_opencv_net with
// emulate_quantization, what engine=opencv runs for this preset) on a real
// frame, and parse() on the shared images with engine=onednn precision=int8.
// Exits 77 when the model or ../shared/data is absent, gst-pose was built
// without oneDNN, or the CPU lacks AVX512-VNNI.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>

#include "pose/net/model_presets.h"
#include "pose/models.h"
#include "pose/net/import.h"
#include "pose/net/onednn_engine.h"
#include "pose/net/opencv_graph.h"
#include "pose/net/net_runner.h"
#include "pose/parse/parse.h"
#include "pose_test_frames.h"
#include "pose_test_paths.h"

namespace {

std::string g_data_dir;
std::string g_model;

using pose::net::Precision;

pose::net::Graph emulated_graph() {
  pose::net::ImportOptions io;
  io.emulate_quantization = true;
  pose::net::Graph g;
  std::string error;
  EXPECT_TRUE(pose::net::import_graph(g_model, "", io, &g, &error)) << error;
  return g;
}

// |a - b| per value in units of its channel's range in `want` (heatmaps and
// PAFs span about 1 and 2; at least 0.1): the largest, the mean, and the
// fraction over 0.02.
struct Deviation {
  double max = 0, mean = 0, over = 0;
};
Deviation deviation(const cv::Mat &want, const std::vector<float> &got) {
  const int c = want.size[1];
  const size_t plane = want.total() / c;
  Deviation d;
  for (int ch = 0; ch < c; ++ch) {
    const float *wp = want.ptr<float>() + ch * plane;
    const auto [mn, mx] = std::minmax_element(wp, wp + plane);
    const double range = std::max(double(*mx - *mn), 0.1);
    for (size_t i = 0; i < plane; ++i) {
      const double e = std::abs(double(got[ch * plane + i]) - wp[i]) / range;
      d.max = std::max(d.max, e);
      d.mean += e;
      d.over += e > 0.02;
    }
  }
  d.mean /= want.total();
  d.over /= want.total();
  return d;
}

TEST(OneDnnInt8Model, MatchesTheEmulatedQuantisation) {
  const pose::net::Graph g = emulated_graph();
  EXPECT_EQ(pose::net::auto_precision(g), Precision::kInt8);
  std::string error;
  cv::dnn::Net net = pose::net::build_opencv_net(g, &error);
  ASSERT_FALSE(net.empty()) << error;
  const cv::Mat img = cv::imread(g_data_dir + "/images/tfpose-p3.jpg");
  ASSERT_FALSE(img.empty());
  const int w = 432, h = 368;
  // The IR's own preprocessing is in the graph: raw BGR 0..255.
  const cv::Mat blob = cv::dnn::blobFromImage(img, 1.0, cv::Size(w, h), cv::Scalar(), false, false);
  net.setInput(blob);
  const cv::Mat want = net.forward().clone();
  pose::net::OneDnnEngine::Options opt;
  opt.precision = Precision::kInt8;
  opt.threads = 1;
  auto engine = pose::net::OneDnnEngine::create(g, w, h, opt, &error);
  ASSERT_TRUE(engine) << error;
  EXPECT_EQ(engine->precision(), Precision::kInt8);
  std::vector<float> got(want.total());
  ASSERT_EQ(static_cast<size_t>(engine->output_channels()) * engine->output_height() *
                engine->output_width(),
            want.total());
  ASSERT_TRUE(engine->forward(blob.ptr<float>(), got.data(), &error)) << error;
  // The same network in float (the ranges ignored): how far plain float
  // arithmetic is from the emulation, the scale INT8's own deviation is judged on.
  pose::net::Graph plain = g;
  plain.emulate_quantization = false;
  opt.precision = Precision::kFp32;
  auto fp32 = pose::net::OneDnnEngine::create(plain, w, h, opt, &error);
  ASSERT_TRUE(fp32) << error;
  std::vector<float> flt(want.total());
  ASSERT_TRUE(fp32->forward(blob.ptr<float>(), flt.data(), &error)) << error;
  const Deviation int8_dev = deviation(want, got), float_dev = deviation(want, flt);
  std::printf(
      "int8 vs OpenCV DNN emulated: max %.4f, mean %.6f, over 0.02: %.5f of the values "
      "(channel ranges)\n",
      int8_dev.max, int8_dev.mean, int8_dev.over);
  std::printf("fp32 (no emulation) vs emulated: max %.4f, mean %.6f, over 0.02: %.5f\n",
              float_dev.max, float_dev.mean, float_dev.over);
  // Measured at 432x368: int8 mean 5.7e-4, 0.58 % of the values over 0.02,
  // max 0.19 (0.32 before u8 destinations, which round the accumulator times
  // one combined scale instead of the f32 value); float 7.5e-4, 0.85 %, max 0.36. Two float implementations of
  // the emulation (the engine's f32 path on the rounded inputs) differ as much
  // (mean 5.2e-4, max 0.38): a value near a rounding boundary flips one step
  // and the flip travels. So the bound is that level, and INT8 must be closer
  // to the quantized model than float arithmetic is.
  EXPECT_LT(int8_dev.mean, 0.001);
  EXPECT_LT(int8_dev.over, 0.01);
  EXPECT_LT(int8_dev.mean, float_dev.mean);
}

pose::ParseResult parse_image(const std::string &name) {
  const cv::Mat img = cv::imread(g_data_dir + "/images/" + name, cv::IMREAD_COLOR);
  EXPECT_FALSE(img.empty()) << name;
  pose::RunnerConfig config;
  config.net_width = -1;
  config.net_height = 368;
  config.size_multiple = pose::net_size_multiple(pose::ModelFormat::kOpenVino);
  config.input = pose::default_input_spec(pose::ModelFormat::kOpenVino);
  config.engine = pose::EngineChoice::kOneDnn;
  config.precision = Precision::kInt8;
  config.threads = 1;
  pose::LoadOptions load;
  load.emulate_quantization = true;
  std::string error;
  auto runner = pose::NetRunner::create(g_model, "", config, &error, load);
  EXPECT_TRUE(runner) << error;
  if (!runner || img.empty()) return {};
  EXPECT_STREQ(runner->engine_name(), "onednn");
  EXPECT_EQ(runner->precision(), Precision::kInt8);
  const pose::FrameView v = pose_test_bgr_view(img);
  pose::RunResult run;
  EXPECT_TRUE(runner->run(v, &run, &error)) << error;
  const pose::TensorView t = pose::TensorView::chw(run.tensor.ptr<float>(), run.tensor.size[0],
                                                   run.tensor.size[1], run.tensor.size[2]);
  const pose::ModelDef &m = pose::model_def(pose::ModelType::kCoco18);
  pose::ParseParams params = pose::ParseParams::defaults_for(m.type);
  pose::apply_preset_parse(pose::find_model_preset_for_file(g_model)->parse, &params);
  return pose::parse(m, t, run.transform, params, run.stride);
}

TEST(OneDnnInt8Model, ThreePeopleOnP3) {
  const pose::ParseResult r = parse_image("tfpose-p3.jpg");
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.people.size(), 3u);
  // The necks as in test_openvino_model (checked by eye), each used once.
  const double necks[3][2] = {{294, 179}, {127, 261}, {450, 271}};
  bool used[3] = {false, false, false};
  for (const pose::Person &p : r.people) {
    EXPECT_GE(p.num_parts, 12);
    ASSERT_TRUE(p.keypoints[1].valid);
    bool matched = false;
    for (int i = 0; i < 3 && !matched; ++i) {
      if (used[i]) continue;
      if (std::hypot(p.keypoints[1].x - necks[i][0], p.keypoints[1].y - necks[i][1]) < 15)
        used[i] = matched = true;
    }
    EXPECT_TRUE(matched) << "neck at " << p.keypoints[1].x << "," << p.keypoints[1].y;
  }
}

TEST(OneDnnInt8Model, NobodyOnTheCat) {
  const pose::ParseResult r = parse_image("tfpose-cat.jpg");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(r.people.empty());
}

}  // namespace

int main(int argc, char **argv) {
  ::testing::InitGoogleTest(&argc, argv);
  std::string why;
  if (!pose::net::onednn_supports(Precision::kInt8, &why)) {
    std::printf("SKIP: %s\n", why.c_str());
    return 77;
  }
  g_data_dir = pose_test_shared_data_dir();
  g_model = pose_test_model_file("lightweight-openpose");
  if (g_data_dir.empty() || g_model.empty()) {
    std::printf(
        "SKIP: model lightweight-openpose or shared data absent (scripts/fetch-model.sh)\n");
    return 77;
  }
  return RUN_ALL_TESTS();
}
