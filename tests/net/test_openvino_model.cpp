// The Open Model Zoo's human-pose-estimation-0001 (Lightweight OpenPose, INT8
// OpenVINO IR) read by pose::net::read_openvino_ir and run through
// build_opencv_net / NetRunner: its graph, output shape at several sizes, and
// parse() on the shared images. Exits 77 (skipped) when the model or
// ../shared/data is absent (scripts/fetch-model.sh links the model).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>

#include "pose/net/model_presets.h"
#include "pose/models.h"
#include "pose/net/opencv_graph.h"
#include "pose/net/openvino_ir.h"
#include "pose/net/net_runner.h"
#include "pose/parse/parse.h"
#include "pose_test_frames.h"
#include "pose_test_paths.h"

namespace {

std::string g_data_dir;
std::string g_model;

pose::RunnerConfig config_for(int width, int height) {
  pose::RunnerConfig c;
  c.net_width = width;
  c.net_height = height;
  c.size_multiple = pose::net_size_multiple(pose::ModelFormat::kOpenVino);
  c.input = pose::default_input_spec(pose::ModelFormat::kOpenVino);
  return c;
}

bool run_image(const std::string &name, const pose::RunnerConfig &config, pose::RunResult *run,
               bool emulate = false) {
  const cv::Mat img = cv::imread(g_data_dir + "/images/" + name, cv::IMREAD_COLOR);
  EXPECT_FALSE(img.empty()) << name;
  std::string error;
  pose::LoadOptions load;
  load.emulate_quantization = emulate;
  auto runner = pose::NetRunner::create(g_model, "", config, &error, load);
  EXPECT_TRUE(runner) << error;
  if (!runner || img.empty()) return false;
  const pose::FrameView v = pose_test_bgr_view(img);
  const bool ok = runner->run(v, run, &error);
  EXPECT_TRUE(ok) << error;
  return ok;
}

// With the preset's settings (FakeQuantize emulation, parser thresholds), as
// posepaf model-file=<the .xml> runs it.
pose::ParseResult parse_image(const std::string &name, const pose::RunnerConfig &config) {
  const bool emulate = pose::find_model_preset_for_file(g_model)->emulate_quantization;
  pose::RunResult run;
  if (!run_image(name, config, &run, emulate)) return {};
  const pose::TensorView t = pose::TensorView::chw(run.tensor.ptr<float>(), run.tensor.size[0],
                                                   run.tensor.size[1], run.tensor.size[2]);
  const pose::ModelDef &m = pose::model_def(pose::ModelType::kCoco18);
  // The network's thresholds, as posepaf hands them to poseparse.
  pose::ParseParams params = pose::ParseParams::defaults_for(m.type);
  pose::apply_preset_parse(pose::find_model_preset_for_file(g_model)->parse, &params);
  return pose::parse(m, t, run.transform, params, run.stride);
}

TEST(OpenVinoModel, GraphOfTheFile) {
  pose::net::Graph g;
  pose::net::OpenVinoIrInfo info;
  std::string error;
  ASSERT_TRUE(pose::net::read_openvino_ir(g_model, "", &g, &error, &info)) << error;
  EXPECT_EQ(info.version, 10);
  EXPECT_EQ(info.name, "human-pose-estimation-0001");
  EXPECT_EQ(g.native_width, 456);
  EXPECT_EQ(g.native_height, 256);
  // Heatmaps first, then PAFs.
  EXPECT_EQ(g.output_names, (std::vector<std::string>{"Mconv7_stage2_L2", "Mconv7_stage2_L1"}));
  EXPECT_EQ(g.nodes[g.output].channels, 57);
  // 44 + 14 convolutions, every one with weights folded from u8.
  int convs = 0, quantized = 0, with_input_range = 0, affine = 0;
  for (const auto &n : g.nodes) {
    if (n.op == pose::net::OpKind::kConvolution) {
      ++convs;
      quantized += n.weights_were_quantized;
      with_input_range += n.input_range.valid;
    }
    affine += n.op == pose::net::OpKind::kChannelAffine;
  }
  EXPECT_EQ(convs, 58);
  EXPECT_EQ(quantized, 58);
  EXPECT_EQ(info.quantized_weights, 58);
  EXPECT_GE(with_input_range, 57);  // all but the one after the stage-2 concat
  EXPECT_EQ(affine, 1);             // the 1/255 and -0.502 preprocessing, one node
  // The preprocessing: x / 255 - 0.502 (f16 constants).
  const pose::net::Node &pre = g.nodes[1];
  ASSERT_EQ(pre.op, pose::net::OpKind::kChannelAffine);
  ASSERT_EQ(pre.scale.size(), 3u);
  EXPECT_NEAR(pre.scale[0], 1.0 / 255, 1e-6);
  EXPECT_NEAR(pre.shift[2], -0.502, 1e-3);
  // About 7.7 GMAC at 456x256 (the model README).
  EXPECT_NEAR(pose::net::count_macs(g, 256, 456) / 1e9, 7.7, 0.3);
}

TEST(OpenVinoModel, OutputIs57ChannelsAtStride8) {
  const int sizes[][2] = {{456, 256}, {328, 184}};  // multiples of 8, not of 16
  for (const auto &s : sizes) {
    pose::RunResult run;
    ASSERT_TRUE(run_image("tfpose-p3.jpg", config_for(s[0], s[1]), &run));
    ASSERT_EQ(run.tensor.dims, 3);
    EXPECT_EQ(run.tensor.size[0], 57);
    EXPECT_EQ(run.tensor.size[1], s[1] / 8);
    EXPECT_EQ(run.tensor.size[2], s[0] / 8);
    EXPECT_EQ(pose::model_type_from_channels(run.tensor.size[0]), pose::ModelType::kCoco18);
  }
}

TEST(OpenVinoModel, ThreePeopleOnP3) {
  const pose::ParseResult r = parse_image("tfpose-p3.jpg", config_for(-1, 368));
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.people.size(), 3u);
  // Necks checked by eye on tfpose-p3.jpg (600x471), as in tests/lib; every
  // person found must have its neck near one of them, each used once.
  const double necks[3][2] = {{294, 179}, {127, 261}, {450, 271}};
  bool used[3] = {false, false, false};
  for (const pose::Person &p : r.people) {
    EXPECT_GE(p.num_parts, 12) << "a whole astronaut, not a fragment";
    ASSERT_TRUE(p.keypoints[1].valid);
    bool matched = false;
    for (int i = 0; i < 3 && !matched; ++i) {
      if (used[i]) continue;
      const double d = std::hypot(p.keypoints[1].x - necks[i][0], p.keypoints[1].y - necks[i][1]);
      if (d < 15) used[i] = matched = true;
    }
    EXPECT_TRUE(matched) << "neck at " << p.keypoints[1].x << "," << p.keypoints[1].y;
  }
}

TEST(OpenVinoModel, FakeQuantizeEmulationKeepsTheHeatmaps) {
  // The INT8 arithmetic emulated: the same people's heatmap peaks within a
  // few hundredths (measured: max difference of the 19 channels' maxima).
  pose::RunResult plain, emulated;
  ASSERT_TRUE(run_image("tfpose-p3.jpg", config_for(456, 256), &plain, false));
  ASSERT_TRUE(run_image("tfpose-p3.jpg", config_for(456, 256), &emulated, true));
  ASSERT_EQ(plain.tensor.total(), emulated.tensor.total());
  const int hw = plain.tensor.size[1] * plain.tensor.size[2];
  double worst = 0, any_difference = 0;
  for (int c = 0; c < 18; ++c) {
    cv::Mat a(1, hw, CV_32F, plain.tensor.ptr<float>() + c * hw);
    cv::Mat b(1, hw, CV_32F, emulated.tensor.ptr<float>() + c * hw);
    double amax, bmax;
    cv::minMaxLoc(a, nullptr, &amax);
    cv::minMaxLoc(b, nullptr, &bmax);
    worst = std::max(worst, std::abs(amax - bmax));
    any_difference = std::max(any_difference, cv::norm(a, b, cv::NORM_INF));
  }
  EXPECT_LT(worst, 0.1);
  EXPECT_GT(any_difference, 0.0);  // the emulation does change the values
}

TEST(OpenVinoModel, PresetByFile) {
  const auto p = pose::find_model_preset_for_file(g_model);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->name, "lightweight-openpose");
  EXPECT_TRUE(p->emulate_quantization);
  EXPECT_FALSE(pose::find_model_preset("lightweight-openpose-float")->emulate_quantization);
  EXPECT_TRUE(p->parse.any());
  EXPECT_FALSE(pose::find_model_preset_for_file("/x/other-human-pose-estimation-0001.xml"));
}

TEST(OpenVinoModel, NobodyOnTheCat) {
  const pose::ParseResult r = parse_image("tfpose-cat.jpg", config_for(-1, 368));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(r.people.empty());
}

}  // namespace

int main(int argc, char **argv) {
  ::testing::InitGoogleTest(&argc, argv);
  g_data_dir = pose_test_shared_data_dir();
  g_model = pose_test_model_file("lightweight-openpose");
  if (g_data_dir.empty() || g_model.empty()) {
    std::fprintf(stderr, "SKIP: %s\n",
                 g_data_dir.empty()
                     ? "shared data (../shared/data/images) not found"
                     : "lightweight-openpose not installed; run scripts/fetch-model.sh");
    return 77;
  }
  return RUN_ALL_TESTS();
}
