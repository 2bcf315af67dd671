// pose::InferencePool (posepaf's parallel-frames): frames through several
// runners at once give each frame the tensor one runner gives it, whatever
// order the workers finish in; jobs left when the pool stops fail with a
// reason instead of hanging. The tiny generated Caffe network always runs;
// the default model (INT8 Lightweight OpenPose on oneDNN, one thread per
// worker as posepaf runs it) on the shared images when they are present.
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "pose/net/inference_pool.h"
#include "net_test_hooks.h"
#include "pose/net/net_runner.h"
#include "pose_test_frames.h"
#include "pose_test_paths.h"
#include "pose_test_tempdir.h"
#include "tiny_models.h"

namespace {

// Frames that differ from each other (so that a result given to the wrong
// frame shows): a picture, its mirror image, shifted copies.
std::vector<cv::Mat> frames_of(const cv::Mat &img, int n) {
  std::vector<cv::Mat> out;
  for (int i = 0; i < n; ++i) {
    cv::Mat f;
    if (i % 2)
      cv::flip(img, f, 1);
    else
      f = img.clone();
    const int shift = 8 * (i / 2);
    cv::Mat moved = cv::Mat::zeros(f.size(), f.type());
    f(cv::Rect(0, 0, f.cols - shift, f.rows))
        .copyTo(moved(cv::Rect(shift, 0, f.cols - shift, f.rows)));
    out.push_back(moved);
  }
  return out;
}

double max_abs_diff(const cv::Mat &a, const cv::Mat &b) {
  if (a.total() != b.total() || a.type() != b.type()) return 1e9;
  return cv::norm(a.reshape(1, 1), b.reshape(1, 1), cv::NORM_INF);
}

std::unique_ptr<pose::NetRunner> make(const std::string &model, const pose::RunnerConfig &cfg) {
  std::string error;
  auto r = pose_test::make_runner(model, cfg, &error);
  EXPECT_TRUE(r) << error;
  return r;
}

// Each frame's result from the pool equals the one runner's, in order.
void expect_pool_matches_one_runner(const std::string &model, const pose::RunnerConfig &cfg,
                                    const std::vector<cv::Mat> &frames, size_t workers,
                                    double tolerance) {
  auto one = make(model, cfg);
  ASSERT_TRUE(one);
  std::vector<cv::Mat> want;
  std::string error;
  for (const cv::Mat &f : frames) {
    pose::RunResult r;
    ASSERT_TRUE(one->run(pose_test_bgr_view(f), &r, &error)) << error;
    want.push_back(r.tensor.clone());
  }
  // As posepaf makes them: one loaded, the others another() of it.
  std::vector<std::unique_ptr<pose::NetRunner>> runners;
  runners.push_back(make(model, cfg));
  ASSERT_TRUE(runners.back());
  for (size_t i = 1; i < workers; ++i) {
    runners.push_back(runners.front()->another(&error));
    ASSERT_TRUE(runners.back()) << error;
    EXPECT_STREQ(runners.back()->engine_name(), runners.front()->engine_name());
  }
  pose::InferencePool pool(std::move(runners));
  EXPECT_EQ(pool.workers(), workers);
  std::vector<pose::InferencePool::Job> jobs;
  for (const cv::Mat &f : frames) jobs.push_back(pool.submit(pose_test_bgr_view(f)));
  for (size_t i = 0; i < frames.size(); ++i) {
    const pose::InferencePool::Outcome &o = jobs[i].get();
    ASSERT_TRUE(o.ok) << o.error;
    EXPECT_GT(o.took.count(), 0);
    EXPECT_LE(max_abs_diff(o.result.tensor, want[i]), tolerance) << "frame " << i;
    // And not the tensor of its neighbour (the frames do differ).
    if (i > 0) {
      EXPECT_GT(max_abs_diff(want[i], want[i - 1]), 10 * tolerance) << "frame " << i;
    }
  }
}

TEST(InferencePool, TinyNetworkResultsStayWithTheirFrames) {
  PoseTestTempDir dir;
  ASSERT_TRUE(tiny::write_caffe(dir.path, "tiny", 78));
  const std::string model = dir.file("tiny.caffemodel");
  cv::Mat img(368, 432, CV_8UC3);
  cv::randu(img, 0, 255);
  pose::RunnerConfig cfg;
  cfg.input = pose::default_input_spec(pose::ModelFormat::kCaffe);
  expect_pool_matches_one_runner(model, cfg, frames_of(img, 9), 3, 0.0);
}

TEST(InferencePool, JobsLeftWhenThePoolStopsFailWithAReason) {
  PoseTestTempDir dir;
  ASSERT_TRUE(tiny::write_caffe(dir.path, "tiny", 78));
  pose::RunnerConfig cfg;
  cfg.input = pose::default_input_spec(pose::ModelFormat::kCaffe);
  std::vector<std::unique_ptr<pose::NetRunner>> runners;
  runners.push_back(make(dir.file("tiny.caffemodel"), cfg));
  ASSERT_TRUE(runners.back());
  cv::Mat img(736, 864, CV_8UC3, cv::Scalar(90, 120, 200));
  std::vector<pose::InferencePool::Job> jobs;
  {
    pose::InferencePool pool(std::move(runners));
    for (int i = 0; i < 50; ++i) jobs.push_back(pool.submit(pose_test_bgr_view(img)));
  }  // stopped with most of the 50 still queued behind the one worker
  int ran = 0, stopped = 0;
  for (auto &j : jobs) {
    // Every job is finished by the time the pool is gone.
    ASSERT_EQ(j.wait_for(std::chrono::seconds(0)), std::future_status::ready);
    const pose::InferencePool::Outcome &o = j.get();
    if (o.ok) {
      ++ran;
    } else {
      ++stopped;
      EXPECT_NE(o.error.find("stopped"), std::string::npos) << o.error;
    }
  }
  EXPECT_EQ(ran + stopped, 50);
  EXPECT_GT(stopped, 0);
}

TEST(InferencePool, DefaultModelOnRealFramesMatchesOneRunner) {
  const std::string data = pose_test_shared_data_dir();
  const std::string model = pose_test_model_file("lightweight-openpose");
  if (data.empty() || model.empty()) GTEST_SKIP() << "default model or shared data absent";
  const cv::Mat img = cv::imread(data + "/images/tfpose-p3.jpg");
  ASSERT_FALSE(img.empty());
  pose::RunnerConfig cfg;
  cfg.net_width = -1;
  cfg.size_multiple = pose::net_size_multiple(pose::ModelFormat::kOpenVino);
  cfg.input = pose::default_input_spec(pose::ModelFormat::kOpenVino);
  cfg.threads = 1;  // what posepaf gives each of 2 workers on 2 cores
  // oneDNN on one thread computes each frame the same way every time.
  expect_pool_matches_one_runner(model, cfg, frames_of(img, 6), 2, 0.0);
}

}  // namespace
