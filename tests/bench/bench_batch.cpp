// Batching frames of several streams into one forward, measured (issue 22:
// "make it the default only if it pays on this CPU"). Frames per second of
//   - OpenCV DNN, one forward of a batch of N frames on every core
//     (BM_OpenCvBatch/N): what batching the streams of a shared instance gives;
//   - OpenCV DNN, N single-frame forwards, one per core, side by side
//     (BM_OpenCvSideBySide): the same engine without batching;
//   - the default engine as posepaf runs it (oneDNN, INT8 Lightweight OpenPose):
//     one forward on every core (BM_DefaultOneFrame) and one single-threaded
//     forward per core side by side (BM_DefaultSideBySide, the instance's pool).
// The oneDNN engine runs one frame per forward (its primitives are built for
// batch 1), so batching would also mean leaving the default engine: the
// comparison that decides is BM_OpenCvBatch against BM_DefaultSideBySide.
// Default model, the shared p3 image, 488x368 (a 4:3 frame at net-height 368).
//   GST_POSE_MODEL_DIR=models build/tests/bench/bench_batch --benchmark_repetitions=5
//     --benchmark_report_aggregates_only=true  (one command line)
#include <benchmark/benchmark.h>

#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>
#include <vector>

#include "pose/net/net_runner.h"
#include "pose_test_frames.h"
#include "pose_test_paths.h"

namespace {

constexpr int kW = 488, kH = 368;

cv::Mat frame() {
  cv::Mat img = cv::imread(pose_test_shared_data_dir() + "/images/tfpose-p3.jpg");
  if (img.empty()) img = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 120, 150));
  return img;
}

cv::dnn::Net opencv_net(std::string *error) {
  pose::LoadOptions load;
  load.emulate_quantization = true;  // what the INT8 IR computes
  return pose::load_network(pose_test_default_model(), "", error, load);
}

void BM_OpenCvBatch(benchmark::State &state) {
  const int n = static_cast<int>(state.range(0));
  cv::setNumThreads(static_cast<int>(std::thread::hardware_concurrency()));
  std::string error;
  cv::dnn::Net net = opencv_net(&error);
  if (net.empty()) {
    state.SkipWithError(error.c_str());
    return;
  }
  const std::vector<cv::Mat> frames(n, frame());
  const cv::Mat blob = cv::dnn::blobFromImages(frames, 1.0, cv::Size(kW, kH), cv::Scalar(), false);
  net.setInput(blob);
  net.forward();  // warm
  for (auto _ : state) {
    net.setInput(blob);
    benchmark::DoNotOptimize(net.forward());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_OpenCvBatch)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OpenCvSideBySide(benchmark::State &state) {
  const int n = static_cast<int>(std::thread::hardware_concurrency());
  cv::setNumThreads(1);
  std::string error;
  std::vector<cv::dnn::Net> nets;
  for (int i = 0; i < n; ++i) {
    nets.push_back(opencv_net(&error));
    if (nets.back().empty()) {
      state.SkipWithError(error.c_str());
      return;
    }
  }
  const cv::Mat blob = cv::dnn::blobFromImage(frame(), 1.0, cv::Size(kW, kH), cv::Scalar(), false);
  auto run_all = [&] {
    std::vector<std::thread> threads;
    for (auto &net : nets)
      threads.emplace_back([&net, &blob] {
        net.setInput(blob);
        net.forward();
      });
    for (auto &t : threads) t.join();
  };
  run_all();  // warm
  for (auto _ : state) run_all();
  state.SetItemsProcessed(state.iterations() * n);
  cv::setNumThreads(-1);
}
BENCHMARK(BM_OpenCvSideBySide)->Unit(benchmark::kMillisecond)->UseRealTime();

std::unique_ptr<pose::NetRunner> default_runner(int threads, std::string *error) {
  pose::RunnerConfig cfg;
  cfg.net_width = kW;
  cfg.net_height = kH;
  cfg.size_multiple = pose::net_size_multiple(pose::ModelFormat::kOpenVino);
  cfg.input = pose::default_input_spec(pose::ModelFormat::kOpenVino);
  cfg.threads = threads;
  pose::LoadOptions load;
  load.emulate_quantization = true;
  return pose::NetRunner::create(pose_test_default_model(), "", cfg, error, load);
}

void BM_DefaultOneFrame(benchmark::State &state) {
  std::string error;
  auto runner = default_runner(0, &error);
  if (!runner) {
    state.SkipWithError(error.c_str());
    return;
  }
  const cv::Mat img = frame();
  pose::RunResult r;
  runner->run(pose_test_bgr_view(img), &r, &error);  // warm
  for (auto _ : state) runner->run(pose_test_bgr_view(img), &r, &error);
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(runner->engine_description());
}
BENCHMARK(BM_DefaultOneFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DefaultSideBySide(benchmark::State &state) {
  const int n = static_cast<int>(std::thread::hardware_concurrency());
  std::string error;
  std::vector<std::unique_ptr<pose::NetRunner>> runners;
  runners.push_back(default_runner(1, &error));
  if (!runners.back()) {
    state.SkipWithError(error.c_str());
    return;
  }
  for (int i = 1; i < n; ++i) runners.push_back(runners.front()->another(&error));
  const cv::Mat img = frame();
  auto run_all = [&] {
    std::vector<std::thread> threads;
    for (auto &runner : runners)
      threads.emplace_back([&runner, &img] {
        pose::RunResult r;
        std::string e;
        runner->run(pose_test_bgr_view(img), &r, &e);
      });
    for (auto &t : threads) t.join();
  };
  run_all();  // warm (builds each engine)
  for (auto _ : state) run_all();
  state.SetItemsProcessed(state.iterations() * n);
  state.SetLabel(runners.front()->engine_description());
}
BENCHMARK(BM_DefaultSideBySide)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
