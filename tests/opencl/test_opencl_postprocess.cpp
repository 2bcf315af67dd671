// The OpenCL post-processing against the CPU reference on synthetic fields:
// the same peaks, the same limb candidates and the same people (keypoints
// within 1e-3, scores within 1e-5), for all three models, both memory layouts,
// plateaus, the peak cap, the close-peak rule and every validation error.
// Exits 77 (skipped) when no OpenCL device exists.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "crowd.h"
#include "field_renderer.h"
#include "opencl_compare.h"
#include "pose/geometry.h"
#include "pose/parse/opencl_postprocess.h"
#include "pose/parse/parse.h"

namespace pose {
namespace {

using testing::FieldOptions;
using testing::Fields;

// One processor for all tests: creating it builds the kernels.
OpenClPostprocessor &processor() {
  static std::unique_ptr<OpenClPostprocessor> p = [] {
    std::string error;
    auto created = OpenClPostprocessor::create(&error);
    if (!created) ADD_FAILURE() << "create failed: " << error;
    return created;
  }();
  if (!p) std::abort();
  return *p;
}

// 640x360 frame letterboxed into 656x368: a transform with offsets.
CellTransform frame_transform(int grid_w, int grid_h) {
  NetGeometry g;
  g.frame_width = 640, g.frame_height = 360;
  g.net_width = grid_w * 8, g.net_height = grid_h * 8;
  g.grid_width = grid_w, g.grid_height = grid_h;
  g.mode = ResizeMode::kLetterboxCenter;
  return compute_geometry(g);
}

// Compares the steps and the whole parse on one tensor.
void expect_same(const ModelDef &model, const TensorView &t, const ParseParams &params,
                 float stride = 8.f) {
  const auto peaks = steps::find_all_peaks(model, t, params);
  std::vector<std::vector<Peak>> cl_peaks;
  std::string error;
  ASSERT_TRUE(processor().find_peaks(model, t, params, &cl_peaks, &error)) << error;
  EXPECT_TRUE(testing::same_peaks(peaks, cl_peaks));

  const auto candidates = steps::score_all_candidates(model, t, peaks, params, stride);
  std::vector<Connection> cl_candidates;
  ASSERT_TRUE(processor().score_candidates(model, t, peaks, params, stride, &cl_candidates, &error))
      << error;
  EXPECT_TRUE(testing::same_candidates(candidates, cl_candidates));

  const CellTransform tr = frame_transform(t.width, t.height);
  const ParseResult cpu = parse(model, t, tr, params, stride);
  const ParseResult cl = processor().parse(model, t, tr, params, stride);
  EXPECT_TRUE(testing::same_result(cpu, cl));
  EXPECT_EQ(processor().device_error(), "");
}

TEST(OpenClPostprocess, DeviceIsDescribed) {
  EXPECT_FALSE(processor().device_name().empty());
  // PoCL (every machine here) is a CPU device.
  if (processor().device_name().find("Portable Computing Language") != std::string::npos) {
    EXPECT_FALSE(processor().device_is_gpu());
  }
  EXPECT_GT(processor().build_ms(), 0.0);
  std::string why = "unchanged";
  EXPECT_TRUE(opencl_available(&why));
}

TEST(OpenClPostprocess, CrowdsOfEveryModelMatchCpu) {
  for (const ModelDef *model : all_models()) {
    for (int n : {1, 5, 20, 40}) {
      SCOPED_TRACE(std::string(model->name) + ", " + std::to_string(n) + " people");
      FieldOptions o;
      o.grid_width = 82, o.grid_height = 46;
      const auto people = testing::make_crowd(*model, n, 1000u + static_cast<unsigned>(n), o);
      const Fields f = render_fields(*model, people, o);
      const ParseParams params = ParseParams::defaults_for(model->type);
      expect_same(*model, f.view(), params);
      // The crowd must really be found, or the comparison proves little (how
      // well the CPU algorithm does on dense crowds is tests/lib's business).
      const ParseResult cl = processor().parse(*model, f.view(), frame_transform(82, 46), params);
      EXPECT_NEAR(static_cast<double>(cl.people.size()), n, n / 10);
    }
  }
}

// Same data as HWC (TFLite's layout): strides reach the kernels unchanged.
TEST(OpenClPostprocess, HwcLayoutMatchesCpu) {
  const ModelDef &model = model_def(ModelType::kCoco18);
  FieldOptions o;
  o.grid_width = 54, o.grid_height = 46;
  const Fields f = render_fields(model, testing::make_crowd(model, 12, 7u, o), o);
  std::vector<float> hwc(f.data.size());
  for (int c = 0; c < f.channels; ++c)
    for (int y = 0; y < f.height; ++y)
      for (int x = 0; x < f.width; ++x)
        hwc[(static_cast<size_t>(y) * f.width + x) * f.channels + c] =
            f.data[(static_cast<size_t>(c) * f.height + y) * f.width + x];
  const TensorView t = TensorView::hwc(hwc.data(), f.channels, f.height, f.width);
  expect_same(model, t, ParseParams::defaults_for(model.type));
  const CellTransform tr = frame_transform(54, 46);
  EXPECT_TRUE(testing::same_result(parse(model, f.view(), tr, ParseParams{}),
                                   processor().parse(model, t, tr, ParseParams{})));
}

// Quantised noise: many peaks per part (the cap of 127 and a small cap both
// bite), plateaus and exact ties everywhere, tens of thousands of pairs.
TEST(OpenClPostprocess, QuantisedNoiseMatchesCpu) {
  const ModelDef &model = model_def(ModelType::kCoco18);
  std::mt19937 rng(42);
  const int h = 40, w = 48;
  std::vector<float> data(static_cast<size_t>(model.layout.num_channels) * h * w);
  std::uniform_int_distribution<int> level(0, 8);
  for (float &v : data) v = static_cast<float>(level(rng)) / 8.f - 0.25f;
  const TensorView t = TensorView::chw(data.data(), model.layout.num_channels, h, w);
  ParseParams params;
  params.min_above_fraction = 0.5f;  // let many noisy limbs through
  params.paf_threshold = 0.0f;
  expect_same(model, t, params);
  params.max_peaks_per_part = 4;
  expect_same(model, t, params);
  params.refine_radius = 3;
  params.max_peaks_per_part = 127;
  expect_same(model, t, params);
}

// Flat-topped and saturated maps: one peak per plateau, at its first cell,
// and none for a plateau touching a higher cell.
TEST(OpenClPostprocess, PlateausMatchCpu) {
  const ModelDef &model = model_def(ModelType::kMpi15);
  const int h = 20, w = 24;
  std::vector<float> data(static_cast<size_t>(model.layout.num_channels) * h * w, 0.f);
  auto heat = [&](int part, int y, int x) -> float & {
    return data[(static_cast<size_t>(model.layout.heatmap_offset + part) * h + y) * w + x];
  };
  // Part 0: a saturated map (one peak at (0, 0)).
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) heat(0, y, x) = 1.f;
  // Part 1 (threshold 0.05): an L-shaped plateau (first cell is its top-right arm), a 2x2
  // plateau with a higher neighbour (no peak), an isolated peak.
  for (int x = 5; x <= 9; ++x) heat(1, 8, x) = 0.7f;
  for (int y = 3; y <= 8; ++y) heat(1, y, 9) = 0.7f;
  heat(1, 14, 3) = heat(1, 14, 4) = heat(1, 15, 3) = heat(1, 15, 4) = 0.6f;
  heat(1, 16, 5) = 0.65f;
  heat(1, 2, 20) = 0.9f;
  heat(1, 2, 21) = 0.3f;
  const TensorView t = TensorView::chw(data.data(), model.layout.num_channels, h, w);
  const ParseParams params;  // threshold 0.05, so the 0.3 cell is a dominated candidate
  expect_same(model, t, params);
  std::vector<std::vector<Peak>> peaks;
  std::string error;
  ASSERT_TRUE(processor().find_peaks(model, t, params, &peaks, &error)) << error;
  ASSERT_EQ(peaks[0].size(), 1u);
  // Part 1: (9, 3) for the L, (5, 16), (20, 2); the 2x2 plateau is dominated.
  ASSERT_EQ(peaks[1].size(), 3u);
  EXPECT_NEAR(peaks[1][0].score, 0.9f, 1e-6f);
  EXPECT_NEAR(peaks[1][1].score, 0.7f, 1e-6f);
  EXPECT_NEAR(peaks[1][2].score, 0.65f, 1e-6f);
}

// Two peaks closer than sqrt(W*H)/150 net pixels with no PAF between them
// connect with the close-peak score; slightly farther ones do not.
TEST(OpenClPostprocess, ClosePeakRuleMatchesCpu) {
  const ModelDef &model = model_def(ModelType::kCoco18);
  const int h = 46, w = 82;
  std::vector<float> data(static_cast<size_t>(model.layout.num_channels) * h * w, 0.f);
  const TensorView t = TensorView::chw(data.data(), model.layout.num_channels, h, w);
  // Limit: sqrt(656 * 368) / 150 = 3.27555 net px = 0.409444 cells at stride 8.
  std::vector<std::vector<Peak>> peaks(static_cast<size_t>(model.num_parts()));
  const LimbDef &l = model.limbs[0];
  peaks[static_cast<size_t>(l.part_a)] = {{10.f, 10.f, 0.9f, 0}, {30.f, 20.f, 0.9f, 1}};
  peaks[static_cast<size_t>(l.part_b)] = {{10.3f, 10.2f, 0.8f, 0},
                                          {30.35f, 20.25f, 0.8f, 1},
                                          {10.f, 10.4094f, 0.8f, 2},
                                          {10.f, 10.4095f, 0.8f, 3}};
  const ParseParams params;
  const auto cpu = steps::score_all_candidates(model, t, peaks, params, 8.f);
  std::vector<Connection> cl;
  std::string error;
  ASSERT_TRUE(processor().score_candidates(model, t, peaks, params, 8.f, &cl, &error)) << error;
  EXPECT_TRUE(testing::same_candidates(cpu, cl));
  // (0,0) at 0.36 cells and (0,2) at 0.40940 connect; (0,3) at 0.40950 and
  // (1,1) at 0.43 do not.
  ASSERT_EQ(cl.size(), 2u);
  EXPECT_EQ(cl[0].peak_b, 0);
  EXPECT_EQ(cl[1].peak_b, 2);
  EXPECT_NEAR(cl[0].score, 0.050001f, 1e-7f);
}

// Frames of different sizes and models in turn: the reused device buffers
// grow and shrink their use without stale data.
TEST(OpenClPostprocess, BufferReuseAcrossSizes) {
  struct Case {
    ModelType type;
    int w, h, n;
  };
  for (const Case &c : {Case{ModelType::kCoco18, 82, 46, 30}, Case{ModelType::kBody25, 20, 16, 1},
                        Case{ModelType::kCoco18, 54, 46, 8}, Case{ModelType::kMpi15, 82, 46, 40},
                        Case{ModelType::kCoco18, 82, 46, 30}}) {
    const ModelDef &model = model_def(c.type);
    FieldOptions o;
    o.grid_width = c.w, o.grid_height = c.h;
    const Fields f = render_fields(model, testing::make_crowd(model, c.n, 5u, o), o);
    SCOPED_TRACE(std::string(model.name) + " " + std::to_string(c.w) + "x" + std::to_string(c.h));
    const CellTransform tr = frame_transform(c.w, c.h);
    const ParseParams params = ParseParams::defaults_for(c.type);
    EXPECT_TRUE(testing::same_result(parse(model, f.view(), tr, params),
                                     processor().parse(model, f.view(), tr, params)));
  }
}

// An empty frame (no people) and a frame whose maps are all below threshold.
TEST(OpenClPostprocess, EmptyFramesGiveNoPeople) {
  const ModelDef &model = model_def(ModelType::kBody25);
  std::vector<float> data(static_cast<size_t>(model.layout.num_channels) * 46 * 54, 0.01f);
  const TensorView t = TensorView::chw(data.data(), model.layout.num_channels, 46, 54);
  const ParseResult r = processor().parse(model, t, CellTransform{}, ParseParams{});
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(r.people.empty());
  expect_same(model, t, ParseParams{});
}

// Every bad input gives the CPU's status and message, and no device work.
TEST(OpenClPostprocess, ValidationErrorsMatchCpu) {
  const ModelDef &model = model_def(ModelType::kCoco18);
  std::vector<float> data(static_cast<size_t>(model.layout.num_channels) * 10 * 12, 0.f);
  const TensorView good = TensorView::chw(data.data(), model.layout.num_channels, 10, 12);
  const CellTransform tr;
  auto check = [&](const TensorView &t, const CellTransform &transform, const ParseParams &p,
                   float stride, ParseStatus want) {
    const ParseResult cpu = parse(model, t, transform, p, stride);
    const ParseResult cl = processor().parse(model, t, transform, p, stride);
    EXPECT_EQ(cpu.status, want) << cpu.error;
    EXPECT_TRUE(testing::same_result(cpu, cl));
    EXPECT_FALSE(cl.error.empty());
  };
  TensorView t = good;
  t.data = nullptr;
  check(t, tr, ParseParams{}, 8.f, ParseStatus::kEmptyTensor);
  t = good;
  t.height = 0;
  check(t, tr, ParseParams{}, 8.f, ParseStatus::kEmptyTensor);
  t = good;
  t.channels = 44;
  check(t, tr, ParseParams{}, 8.f, ParseStatus::kChannelMismatch);
  ParseParams p;
  p.peak_threshold = std::numeric_limits<float>::quiet_NaN();
  check(good, tr, p, 8.f, ParseStatus::kBadParams);
  p = {};
  p.min_above_fraction = 1.5f;
  check(good, tr, p, 8.f, ParseStatus::kBadParams);
  p = {};
  p.max_peaks_per_part = 0;
  check(good, tr, p, 8.f, ParseStatus::kBadParams);
  p = {};
  p.refine_radius = 9;
  check(good, tr, p, 8.f, ParseStatus::kBadParams);
  check(good, tr, ParseParams{}, 0.f, ParseStatus::kBadParams);
  CellTransform bad_tr;
  bad_tr.scale_x = 0;
  check(good, bad_tr, ParseParams{}, 8.f, ParseStatus::kBadParams);
  data[5 * 120 + 7] = std::numeric_limits<float>::infinity();
  check(good, tr, ParseParams{}, 8.f, ParseStatus::kNonFinite);
  data[5 * 120 + 7] = std::numeric_limits<float>::quiet_NaN();
  check(good, tr, ParseParams{}, 8.f, ParseStatus::kNonFinite);

  // The step functions refuse bad input with a message instead of touching
  // the device.
  std::vector<std::vector<Peak>> peaks;
  std::string error;
  t = good;
  t.channels = 44;
  EXPECT_FALSE(processor().find_peaks(model, t, ParseParams{}, &peaks, &error));
  EXPECT_NE(error.find("expects"), std::string::npos) << error;
  data[5 * 120 + 7] = 0.f;
  std::vector<Connection> candidates;
  EXPECT_FALSE(
      processor().score_candidates(model, good, {}, ParseParams{}, 8.f, &candidates, &error));
  EXPECT_NE(error.find("peak list per part"), std::string::npos) << error;
}

// Device selection by name: a name that matches nothing is a clear error.
TEST(OpenClPostprocess, UnknownDeviceNameIsAnError) {
  setenv("GST_POSE_OPENCL_DEVICE", "no-such-device-xyz", 1);
  std::string error;
  auto p = OpenClPostprocessor::create(&error);
  std::string why;
  const bool available = opencl_available(&why);
  unsetenv("GST_POSE_OPENCL_DEVICE");
  EXPECT_EQ(p, nullptr);
  EXPECT_FALSE(available);
  EXPECT_NE(error.find("no-such-device-xyz"), std::string::npos) << error;
  EXPECT_NE(error.find("available:"), std::string::npos) << error;
  EXPECT_EQ(why, error);
}

}  // namespace
}  // namespace pose

int main(int argc, char **argv) { return pose::testing::run_opencl_tests(argc, argv); }
