// parse() time against the number of people, on the paper's ground-truth
// fields (tests/lib/field_renderer) at the tf-pose grid of 54x46 cells
// (432x368 net input), COCO-18, single thread. Run directly:
//   build/tests/bench/bench_parse --benchmark_min_time=0.5
// or through meson: meson test -C build --benchmark bench_parse
// BM_ParseReal/<image>: parse() alone on the real network output of the
// shared images (the default model run once by pose::NetRunner before timing);
// registered only when the model and ../shared/data are found.
// The network's cost is tests/net/bench_net.cpp's; this one times the
// post-processing only.
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <random>

#include "field_renderer.h"
#include "gst_pose_config.h"
#include "pose/net/net_runner.h"
#include "pose_test_paths.h"
#include "pose/parse/parse.h"

namespace {

using pose::testing::TruthPerson;

// N people on the 8 x 5 layout of the 40-person test, spread over the slots.
pose::testing::Fields scene(const pose::ModelDef &m, int people) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> sub(0.f, 0.8f);
  std::vector<TruthPerson> truth;
  for (int i = 0; i < people; ++i) {
    const int slot = (i * 40) / people;
    const int row = slot / 8, col = slot % 8;
    truth.push_back(pose::testing::template_person(m, col * 6.75f + 1.0f + sub(rng),
                                                   row * 9.2f + 0.2f + sub(rng), 1.0f, 0.15f, rng));
  }
  return pose::testing::render_fields(m, truth);
}

// Args: people, thresholds (0: COCO-18's defaults, what poseparse uses;
// 1: OpenPose's values, a default-constructed ParseParams).
void BM_Parse(benchmark::State &state) {
  const pose::ModelDef &m = pose::model_def(pose::ModelType::kCoco18);
  const int n = static_cast<int>(state.range(0));
  const pose::testing::Fields f = scene(m, n);
  const pose::ParseParams params = state.range(1) == 0
                                       ? pose::ParseParams::defaults_for(pose::ModelType::kCoco18)
                                       : pose::ParseParams();
  const pose::CellTransform t;
  size_t found = 0;
  for (auto _ : state) {
    pose::ParseResult r = pose::parse(m, f.view(), t, params, 8.f);
    found = r.people.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["people_found"] = static_cast<double>(found);
  if (static_cast<int>(found) != n) state.SkipWithError("wrong number of people found");
}
BENCHMARK(BM_Parse)
    ->ArgsProduct({{1, 5, 10, 20, 40}, {0, 1}})
    ->ArgNames({"people", "openpose"})
    ->Unit(benchmark::kMicrosecond);

// The peak step alone (all 18 heatmaps), to see where the time goes.
void BM_FindPeaks(benchmark::State &state) {
  const pose::ModelDef &m = pose::model_def(pose::ModelType::kCoco18);
  const pose::testing::Fields f = scene(m, static_cast<int>(state.range(0)));
  const pose::TensorView v = f.view();
  for (auto _ : state) {
    for (int p = 0; p < m.num_parts(); ++p)
      benchmark::DoNotOptimize(pose::find_peaks(v.channel(p), v.height, v.width, v.row_stride,
                                                v.col_stride, 0.05f, 127));
  }
}
BENCHMARK(BM_FindPeaks)->Arg(1)->Arg(10)->Arg(40)->Unit(benchmark::kMicrosecond);

// The network output of one image, computed once.
bool real_output(const std::string &path, cv::Mat *tensor, pose::CellTransform *t) {
  const std::string model = pose::default_model_path();
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  if (model.empty() || img.empty()) return false;
  std::string error;
  auto runner = pose::NetRunner::create(model, "", pose::RunnerConfig{}, &error);
  if (!runner) return false;
  pose::FrameView v;
  v.format = pose::PixelFormat::kBgr;
  v.width = img.cols, v.height = img.rows;
  v.planes[0] = img.data;
  v.strides[0] = img.step[0];
  pose::RunResult run;
  if (!runner->run(v, &run, &error)) return false;
  *tensor = run.tensor.clone();
  *t = run.transform;
  return true;
}

void register_real(const std::string &data_dir, const char *name) {
  auto tensor = std::make_shared<cv::Mat>();
  auto t = std::make_shared<pose::CellTransform>();
  if (!real_output(data_dir + "/images/" + name, tensor.get(), t.get())) return;
  benchmark::RegisterBenchmark(
      (std::string("BM_ParseReal/") + name).c_str(),
      [tensor, t](benchmark::State &state) {
        const pose::ModelDef &m = pose::model_def(pose::ModelType::kCoco18);
        const pose::TensorView v = pose::TensorView::chw(tensor->ptr<float>(), tensor->size[0],
                                                         tensor->size[1], tensor->size[2]);
        const pose::ParseParams params = pose::ParseParams::defaults_for(pose::ModelType::kCoco18);
        size_t found = 0;
        for (auto _ : state) {
          pose::ParseResult r = pose::parse(m, v, *t, params, 8.f);
          found = r.people.size();
          benchmark::DoNotOptimize(r);
        }
        state.counters["people_found"] = static_cast<double>(found);
      })
      ->Unit(benchmark::kMicrosecond);
}

}  // namespace

int main(int argc, char **argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const std::string data = pose_test_shared_data_dir();
  if (!data.empty()) {
    register_real(data, "tfpose-p3.jpg");
    register_real(data, "tfpose-apink2.jpg");
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
