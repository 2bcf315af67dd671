// Cost of one hand and one face: crop extraction (cv::warpAffine), the
// MediaPipe network and the mapping back, per crop, on the oneDNN and OpenCV
// DNN engines, on a real photo (tfpose-handsup1.jpg, a raised hand and a face
// at fixed boxes). The figures and the command are in docs/HANDS_FACES.md.
//
//   build/tests/bench/bench_landmarks --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <memory>
#include <string>

#include "pose/landmarks/landmark_net.h"
#include "pose_test_paths.h"

namespace {

using pose::landmarks::CropBox;
using pose::landmarks::LandmarkKind;
using pose::landmarks::LandmarkNet;

const cv::Mat &photo() {
  static const cv::Mat img = [] {
    const std::string dir = pose_test_shared_data_dir();
    return dir.empty() ? cv::Mat() : cv::imread(dir + "/images/tfpose-handsup1.jpg");
  }();
  return img;
}

void run(benchmark::State &state, const char *model, LandmarkKind kind, const char *engine) {
  const std::string path = pose::find_model_file(model);
  if (path.empty() || photo().empty()) {
    state.SkipWithError("models/mediapipe-tfjs or ../shared/data missing");
    return;
  }
  std::string error;
  auto net = LandmarkNet::load(path, kind, engine, 0, &error);
  if (!net) {
    state.SkipWithError(error.c_str());
    return;
  }
  // The raised right hand of the man on the left, and his face (the boxes
  // posehand and poseface place there, rounded).
  const CropBox box =
      kind == LandmarkKind::kHand ? CropBox{214, 150, 110, 0.3} : CropBox{156, 275, 95, 0.0};
  const int crops = static_cast<int>(state.range(0));
  const std::vector<CropBox> boxes(static_cast<size_t>(crops), box);
  std::vector<pose::landmarks::LandmarkResult> results;
  for (auto _ : state) {
    if (!net->run(photo(), cv::COLOR_BGR2RGB, boxes, &results, &error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    benchmark::DoNotOptimize(results.data());
  }
  state.SetItemsProcessed(state.iterations() * crops);
  state.counters["presence"] = results.empty() ? 0 : results[0].presence;
  state.SetLabel(net->describe());
}

void BM_HandLite(benchmark::State &s, const char *engine) {
  run(s, "mediapipe-tfjs/handlandmark-lite.json", LandmarkKind::kHand, engine);
}
void BM_HandFull(benchmark::State &s, const char *engine) {
  run(s, "mediapipe-tfjs/handlandmark-full.json", LandmarkKind::kHand, engine);
}
void BM_Face(benchmark::State &s, const char *engine) {
  run(s, "mediapipe-tfjs/facemesh.json", LandmarkKind::kFace, engine);
}

}  // namespace

BENCHMARK_CAPTURE(BM_HandLite, onednn, "onednn")->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_HandFull, onednn, "onednn")->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Face, onednn, "onednn")->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_HandLite, opencv, "opencv")->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_HandFull, opencv, "opencv")->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Face, opencv, "opencv")->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
