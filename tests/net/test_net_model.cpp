// posepaf's core with the real tf-pose MobileNetV2-small model (`fast`, the
// default model until 2026-12-15; its TensorFlow graph is what this tests) on the
// shared images. Exits 77 (skipped) when the model or ../shared/data is absent.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gst_pose_config.h"
#include "pose_test_paths.h"
#include "pose/models.h"
#include "pose/net/multiscale.h"
#include "pose/net/net_runner.h"
#include "pose_test_frames.h"

namespace {

namespace fs = std::filesystem;

std::string g_data_dir;
std::string g_model;

struct Peak {
  double x, y;  // frame pixels
  float v;
};

// 3x3 strict local maxima above `threshold` of one channel, in frame pixels.
std::vector<Peak> peaks(const pose::RunResult &r, int channel, float threshold) {
  std::vector<Peak> out;
  const int h = r.tensor.size[1], w = r.tensor.size[2];
  cv::Mat m(h, w, CV_32F, const_cast<float *>(r.tensor.ptr<float>(channel)));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = m.at<float>(y, x);
      if (v <= threshold) continue;
      bool is_max = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int yy = y + dy, xx = x + dx;
          if ((dx || dy) && yy >= 0 && yy < h && xx >= 0 && xx < w && m.at<float>(yy, xx) >= v)
            is_max = false;
        }
      if (is_max) out.push_back({r.transform.to_frame_x(x), r.transform.to_frame_y(y), v});
    }
  return out;
}

std::unique_ptr<pose::NetRunner> make_runner(const pose::RunnerConfig &cfg) {
  std::string e;
  auto r = pose::NetRunner::create(g_model, "", cfg, &e);
  EXPECT_TRUE(r) << e;
  return r;
}

cv::Mat image(const std::string &name) {
  cv::Mat m = cv::imread(g_data_dir + "/images/" + name, cv::IMREAD_COLOR);
  EXPECT_FALSE(m.empty()) << name;
  return m;
}

// Positions checked by eye on an overlay of the peaks on tfpose-p3.jpg
// (600x471): the three astronauts' necks and noses.
const std::vector<cv::Point2d> kP3Necks = {{294, 179}, {127, 261}, {450, 271}};
const std::vector<cv::Point2d> kP3Noses = {{294, 117}, {161, 199}, {427, 209}};

void expect_peaks_at(const std::vector<Peak> &found, const std::vector<cv::Point2d> &expected,
                     double tolerance, const char *what) {
  EXPECT_EQ(found.size(), expected.size()) << what;
  for (const auto &e : expected) {
    double best = 1e9;
    for (const auto &p : found) best = std::min(best, std::hypot(p.x - e.x, p.y - e.y));
    EXPECT_LT(best, tolerance) << what << " near (" << e.x << ", " << e.y << ")";
  }
}

TEST(TfModel, GraphPatchLoadsAndGives57x46x54) {
  auto r = make_runner(pose::RunnerConfig());
  ASSERT_TRUE(r);
  cv::Mat img = image("tfpose-p3.jpg");
  pose::RunResult res;
  std::string e;
  ASSERT_TRUE(r->run(pose_test_bgr_view(img), &res, &e)) << e;
  ASSERT_EQ(res.tensor.dims, 3);
  EXPECT_EQ(res.tensor.size[0], 57);
  EXPECT_EQ(res.tensor.size[1], 46);
  EXPECT_EQ(res.tensor.size[2], 54);
  EXPECT_EQ(pose::model_type_from_channels(res.tensor.size[0]), pose::ModelType::kCoco18);
  EXPECT_EQ(res.geometry.net_width, 432);
  EXPECT_FLOAT_EQ(res.stride, 8.0f);
  // Stretch: cell 0 centre (net 3.5) -> frame (4 * 600 / 432) - 0.5.
  EXPECT_NEAR(res.transform.to_frame_x(0), 4.0 * 600 / 432 - 0.5, 1e-9);
  // A bare forward of the same blob gives the same tensor (no hidden changes).
  cv::Mat bare;
  ASSERT_TRUE(r->forward_last_blob(&bare, &e)) << e;
  EXPECT_EQ(bare.total(), res.tensor.total());
  cv::Mat flat(1, static_cast<int>(bare.total()), CV_32F, bare.ptr<float>());
  cv::Mat flat2(1, static_cast<int>(res.tensor.total()), CV_32F, res.tensor.ptr<float>());
  EXPECT_EQ(cv::norm(flat, flat2, cv::NORM_INF), 0.0);
}

// OpenCV 4.6 DNN gets wrong answers when one Net sees two input sizes in turn;
// the runner must not (it keeps an instance per size).
TEST(TfModel, ChangingFrameSizeKeepsOutputsCorrect) {
  pose::RunnerConfig cfg;
  cfg.net_width = -1;
  auto changing = make_runner(cfg);
  ASSERT_TRUE(changing);
  cv::Mat img = image("tfpose-p3.jpg"), wide;
  cv::resize(img, wide, cv::Size(800, 400));
  pose::RunResult r1, r2, r3;
  std::string e;
  ASSERT_TRUE(changing->run(pose_test_bgr_view(img), &r1, &e)) << e;
  ASSERT_TRUE(changing->run(pose_test_bgr_view(wide), &r2, &e)) << e;
  ASSERT_TRUE(changing->run(pose_test_bgr_view(img), &r3, &e)) << e;
  EXPECT_EQ(r2.geometry.net_width, 736);
  auto fresh = make_runner(cfg);
  pose::RunResult ref;
  ASSERT_TRUE(fresh->run(pose_test_bgr_view(wide), &ref, &e)) << e;
  auto flat = [](const cv::Mat &m) {
    return cv::Mat(1, static_cast<int>(m.total()), CV_32F, const_cast<float *>(m.ptr<float>()));
  };
  EXPECT_EQ(cv::norm(flat(r2.tensor), flat(ref.tensor), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(flat(r1.tensor), flat(r3.tensor), cv::NORM_INF), 0.0);
}

TEST(TfModel, TruncatedGraphIsAClearError) {
  const std::string path = (fs::temp_directory_path() / "gst-pose-truncated.pb").string();
  {
    std::ifstream in(g_model, std::ios::binary);
    std::string data(200000, '\0');
    in.read(&data[0], static_cast<std::streamsize>(data.size()));
    std::ofstream out(path, std::ios::binary);
    out.write(data.data(), in.gcount());
  }
  std::string e;
  EXPECT_TRUE(pose::load_network(path, "", &e).empty());
  EXPECT_NE(e.find("gst-pose-truncated.pb"), std::string::npos) << e;
  std::remove(path.c_str());
}

TEST(TfModel, P3HeatmapPeaksLandOnThePeople) {
  for (int net_width : {432, -1}) {
    pose::RunnerConfig cfg;
    cfg.net_width = net_width;
    auto r = make_runner(cfg);
    ASSERT_TRUE(r);
    cv::Mat img = image("tfpose-p3.jpg");
    pose::RunResult res;
    std::string e;
    ASSERT_TRUE(r->run(pose_test_bgr_view(img), &res, &e)) << e;
    if (net_width == -1) {
      EXPECT_EQ(res.geometry.net_width, 464);  // 368 * 600 / 471 = 468.8
    }
    const float thr = 0.1f;
    expect_peaks_at(peaks(res, 1, thr), kP3Necks, 15.0, "neck");
    expect_peaks_at(peaks(res, 0, thr), kP3Noses, 15.0, "nose");
  }
}

TEST(TfModel, CatHasNoPeaksForMostParts) {
  auto r = make_runner(pose::RunnerConfig());
  ASSERT_TRUE(r);
  cv::Mat img = image("tfpose-cat.jpg");
  pose::RunResult res;
  std::string e;
  ASSERT_TRUE(r->run(pose_test_bgr_view(img), &res, &e)) << e;
  const auto &def = pose::model_def(pose::ModelType::kCoco18);
  const float thr = def.defaults.peak_threshold;
  int parts_with_peaks = 0;
  for (int c = 0; c < def.num_parts(); ++c)
    if (!peaks(res, c, thr).empty()) ++parts_with_peaks;
  EXPECT_LE(parts_with_peaks, def.num_parts() / 3) << "threshold " << thr;
}

TEST(TfModel, MultiScaleAveragesContentAlignedScales) {
  cv::Mat img = image("tfpose-p3.jpg");
  std::string e;
  pose::RunnerConfig one;
  auto r1 = make_runner(one);
  ASSERT_TRUE(r1);
  pose::RunResult single;
  ASSERT_TRUE(r1->run(pose_test_bgr_view(img), &single, &e)) << e;

  // scale-number=1 is the plain single-scale output (merger identity).
  pose::ScaleMerger m;
  m.reset(single.tensor, single.transform);
  cv::Mat merged1 = m.result();
  cv::Mat a(1, static_cast<int>(merged1.total()), CV_32F, merged1.ptr<float>());
  cv::Mat b(1, static_cast<int>(single.tensor.total()), CV_32F, single.tensor.ptr<float>());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);

  // Scale 0.75 on its own: net 320x272 (OpenPose's rounding).
  pose::RunnerConfig small;
  small.net_width = 320;
  small.net_height = 272;
  auto r075 = make_runner(small);
  ASSERT_TRUE(r075);
  pose::RunResult low;
  ASSERT_TRUE(r075->run(pose_test_bgr_view(img), &low, &e)) << e;
  EXPECT_EQ(low.tensor.size[2], 40);
  EXPECT_EQ(low.tensor.size[1], 34);

  pose::RunnerConfig two;
  two.scale_number = 2;
  auto r2 = make_runner(two);
  ASSERT_TRUE(r2);
  pose::RunResult multi;
  ASSERT_TRUE(r2->run(pose_test_bgr_view(img), &multi, &e)) << e;
  ASSERT_EQ(multi.tensor.size[1], 46);
  ASSERT_EQ(multi.tensor.size[2], 54);
  // Exactly the average of the base output and the 0.75 output resampled by content.
  ASSERT_TRUE(m.add(low.tensor, low.transform, &e)) << e;
  cv::Mat expect = m.result();
  cv::Mat c(1, static_cast<int>(expect.total()), CV_32F, expect.ptr<float>());
  cv::Mat d(1, static_cast<int>(multi.tensor.total()), CV_32F, multi.tensor.ptr<float>());
  EXPECT_LT(cv::norm(c, d, cv::NORM_INF), 1e-5);
  // It differs from one scale, but the people stay where they are.
  EXPECT_GT(cv::norm(b, d, cv::NORM_INF), 0.05);
  expect_peaks_at(peaks(multi, 1, 0.1f), kP3Necks, 15.0, "neck, 2 scales");
  expect_peaks_at(peaks(low, 1, 0.1f), kP3Necks, 20.0, "neck, scale 0.75");
}

}  // namespace

int main(int argc, char **argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (const char *missing = pose_test_missing_data_or_model()) {
    std::fprintf(stderr, "SKIP: %s\n", missing);
    return 77;
  }
  g_data_dir = pose_test_shared_data_dir();
  g_model = pose_test_model_file("mobilenet-v2-small");
  if (g_model.empty()) {
    std::fprintf(stderr, "SKIP: mobilenet-v2-small not installed (run scripts/fetch-model.sh)\n");
    return 77;
  }
  return RUN_ALL_TESTS();
}
