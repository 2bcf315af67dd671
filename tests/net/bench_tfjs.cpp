// The bare forward of the TensorFlow.js landmark models (docs/TFJS.md) on each
// engine, one thread, at their native input size (a constant mid-grey input:
// the cost does not depend on the values).
//   BM_TfjsForward/<model>/<engine>   model 0 handlandmark-full, 1 -lite,
//                                     2 facemesh; engine 0 oneDNN, 1 OpenCV DNN
// Run: build/tests/net/bench_tfjs --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Needs models/mediapipe-tfjs (scripts/fetch-model.sh).
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "pose/net/model_presets.h"
#include "pose/net/import.h"
#include "pose/net/onednn_engine.h"
#include "pose/net/opencv_graph.h"
#include "pose_test_paths.h"

namespace {

const char *const kModels[] = {"handlandmark-full", "handlandmark-lite", "facemesh"};

void BM_TfjsForward(benchmark::State &state) {
  const char *model = kModels[state.range(0)];
  const bool onednn = state.range(1) == 0;
  const std::string path = pose::find_model_file(std::string("mediapipe-tfjs/") + model + ".json");
  if (path.empty()) {
    state.SkipWithError("models/mediapipe-tfjs absent (scripts/fetch-model.sh)");
    return;
  }
  pose::net::Graph g;
  std::string e;
  if (!pose::net::import_graph(path, "", {}, &g, &e)) {
    state.SkipWithError(e.c_str());
    return;
  }
  const int s = g.native_height;
  std::vector<float> input(static_cast<size_t>(3) * s * s, 0.5f), out;
  std::unique_ptr<pose::net::OneDnnEngine> eng;
  cv::dnn::Net net;
  if (onednn) {
    pose::net::OneDnnEngine::Options opt;
    opt.threads = 1;
    eng = pose::net::OneDnnEngine::create(g, s, s, opt, &e);
    if (!eng) {
      state.SkipWithError(e.c_str());
      return;
    }
    out.resize(eng->output_channels());
  } else {
    cv::setNumThreads(1);
    net = pose::net::build_opencv_net(g, &e);
    if (net.empty()) {
      state.SkipWithError(e.c_str());
      return;
    }
  }
  const int dims[] = {1, 3, s, s};
  const cv::Mat blob(4, dims, CV_32F, input.data());
  for (auto _ : state) {
    if (onednn) {
      eng->forward(input.data(), out.data(), &e);
    } else {
      net.setInput(blob);
      benchmark::DoNotOptimize(net.forward());
    }
  }
  state.SetLabel(std::string(model) + (onednn ? " oneDNN" : " OpenCV DNN"));
  state.counters["MMAC"] = static_cast<double>(pose::net::count_macs(g, s, s)) / 1e6;
}

BENCHMARK(BM_TfjsForward)
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
