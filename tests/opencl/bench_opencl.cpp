// CPU against OpenCL post-processing in one run (docs/OPENCL.md has the
// figures and the command):
//   Parse/{cpu,opencl}/N     pose::parse vs OpenClPostprocessor::parse on a
//                            synthetic COCO-18 crowd of N people, 82x46 cells
//                            (a 656x368 net input, OpenPose's 16:9 default)
//   Peaks/..., Pairs/...     the two device steps alone, against the CPU steps
//   Image/{cpu,opencl}/...   the same on the default model's output for the
//                            shared images (when the model and data exist)
//   KernelBuild              OpenClPostprocessor::create() (context, queue,
//                            program build; PoCL caches binaries on disk, so
//                            run once with POCL_KERNEL_CACHE=0 for a cold build)
//   Net/{cpu,opencl}         cv::dnn forward of the default model with
//                            DNN_TARGET_CPU vs DNN_TARGET_OPENCL (PoCL, with
//                            opencl_environment_defaults()), when the model exists
// Run: build/tests/opencl/bench_opencl [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "crowd.h"
#include "field_renderer.h"
#include "gst_pose_config.h"
#include "pose_test_paths.h"
#include "pose/geometry.h"
#include "pose/net/net_runner.h"
#include "pose/parse/opencl_postprocess.h"
#include "pose/parse/parse.h"
#include "pose/parse/parse_steps.h"

namespace pose {
namespace {

using testing::FieldOptions;
using testing::Fields;

OpenClPostprocessor *processor() {
  static std::unique_ptr<OpenClPostprocessor> p = [] {
    std::string error;
    auto created = OpenClPostprocessor::create(&error);
    if (!created) std::fprintf(stderr, "OpenCL unavailable: %s\n", error.c_str());
    return created;
  }();
  return p.get();
}

const Fields &crowd(int n) {
  static std::map<int, Fields> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  const ModelDef &model = model_def(ModelType::kCoco18);
  FieldOptions o;
  o.grid_width = 82, o.grid_height = 46;
  return cache.emplace(n, render_fields(model, testing::make_crowd(model, n, 1000u + n, o), o))
      .first->second;
}

CellTransform transform() {
  NetGeometry g;
  g.frame_width = 1280, g.frame_height = 720;
  g.net_width = 656, g.net_height = 368;
  g.grid_width = 82, g.grid_height = 46;
  g.mode = ResizeMode::kLetterboxTopLeft;
  return compute_geometry(g);
}

void report(benchmark::State &state, const ParseResult &r, size_t peaks, size_t candidates) {
  state.counters["people"] = static_cast<double>(r.people.size());
  state.counters["peaks"] = static_cast<double>(peaks);
  state.counters["candidates"] = static_cast<double>(candidates);
}

void BM_ParseCpu(benchmark::State &state) {
  const ModelDef &model = model_def(ModelType::kCoco18);
  const TensorView t = crowd(static_cast<int>(state.range(0))).view();
  const ParseParams params = ParseParams::defaults_for(model.type);
  const CellTransform tr = transform();
  ParseResult r;
  for (auto _ : state) {
    r = parse(model, t, tr, params);
    benchmark::DoNotOptimize(r.people.data());
  }
  const auto peaks = steps::find_all_peaks(model, t, params);
  size_t np = 0;
  for (const auto &p : peaks) np += p.size();
  report(state, r, np, steps::score_all_candidates(model, t, peaks, params, 8.f).size());
}

void BM_ParseOpenCl(benchmark::State &state) {
  OpenClPostprocessor *cl = processor();
  if (!cl) {
    state.SkipWithError("no OpenCL device");
    return;
  }
  const ModelDef &model = model_def(ModelType::kCoco18);
  const TensorView t = crowd(static_cast<int>(state.range(0))).view();
  const ParseParams params = ParseParams::defaults_for(model.type);
  const CellTransform tr = transform();
  ParseResult r = cl->parse(model, t, tr, params);  // warm-up: buffers
  for (auto _ : state) {
    r = cl->parse(model, t, tr, params);
    benchmark::DoNotOptimize(r.people.data());
  }
  if (!cl->device_error().empty()) state.SkipWithError(cl->device_error().c_str());
  state.counters["people"] = static_cast<double>(r.people.size());
}

void BM_PeaksCpu(benchmark::State &state) {
  const ModelDef &model = model_def(ModelType::kCoco18);
  const TensorView t = crowd(static_cast<int>(state.range(0))).view();
  const ParseParams params = ParseParams::defaults_for(model.type);
  for (auto _ : state) benchmark::DoNotOptimize(steps::find_all_peaks(model, t, params));
}

void BM_PeaksOpenCl(benchmark::State &state) {
  OpenClPostprocessor *cl = processor();
  if (!cl) {
    state.SkipWithError("no OpenCL device");
    return;
  }
  const ModelDef &model = model_def(ModelType::kCoco18);
  const TensorView t = crowd(static_cast<int>(state.range(0))).view();
  const ParseParams params = ParseParams::defaults_for(model.type);
  std::vector<std::vector<Peak>> peaks;
  std::string error;
  for (auto _ : state) {
    if (!cl->find_peaks(model, t, params, &peaks, &error)) state.SkipWithError(error.c_str());
  }
}

void BM_PairsCpu(benchmark::State &state) {
  const ModelDef &model = model_def(ModelType::kCoco18);
  const TensorView t = crowd(static_cast<int>(state.range(0))).view();
  const ParseParams params = ParseParams::defaults_for(model.type);
  const auto peaks = steps::find_all_peaks(model, t, params);
  for (auto _ : state)
    benchmark::DoNotOptimize(steps::score_all_candidates(model, t, peaks, params, 8.f));
  size_t pairs = 0;
  for (const LimbDef &l : model.limbs)
    pairs +=
        peaks[static_cast<size_t>(l.part_a)].size() * peaks[static_cast<size_t>(l.part_b)].size();
  state.counters["pairs"] = static_cast<double>(pairs);
}

void BM_PairsOpenCl(benchmark::State &state) {
  OpenClPostprocessor *cl = processor();
  if (!cl) {
    state.SkipWithError("no OpenCL device");
    return;
  }
  const ModelDef &model = model_def(ModelType::kCoco18);
  const TensorView t = crowd(static_cast<int>(state.range(0))).view();
  const ParseParams params = ParseParams::defaults_for(model.type);
  const auto peaks = steps::find_all_peaks(model, t, params);
  std::vector<Connection> candidates;
  std::string error;
  for (auto _ : state) {
    if (!cl->score_candidates(model, t, peaks, params, 8.f, &candidates, &error))
      state.SkipWithError(error.c_str());
  }
}

// Includes the tensor upload and one blocking read: the fixed cost of a
// device round trip, whatever the kernels do.
void BM_RoundTripOpenCl(benchmark::State &state) {
  OpenClPostprocessor *cl = processor();
  if (!cl) {
    state.SkipWithError("no OpenCL device");
    return;
  }
  const ModelDef &model = model_def(ModelType::kCoco18);
  const TensorView t = crowd(0).view();
  ParseParams params;
  params.peak_threshold = 2.f;  // nothing passes: upload + kernel + count read only
  std::vector<std::vector<Peak>> peaks;
  std::string error;
  for (auto _ : state) {
    if (!cl->find_peaks(model, t, params, &peaks, &error)) state.SkipWithError(error.c_str());
  }
}

void BM_KernelBuild(benchmark::State &state) {
  std::string error;
  double build = 0;
  for (auto _ : state) {
    auto p = OpenClPostprocessor::create(&error);
    if (!p) {
      state.SkipWithError(error.c_str());
      return;
    }
    build = p->build_ms();
  }
  state.counters["build_ms"] = build;
}

// ---- Real network output -----------------------------------------------------

std::string images_dir() {
  const std::string shared = pose_test_shared_data_dir();
  return shared.empty() ? std::string() : shared + "/images";
}

std::unique_ptr<NetRunner> make_runner(DnnDevice device, std::string *error) {
  const std::string model = default_model_path();
  if (model.empty()) {
    *error = "default model not found (scripts/fetch-model.sh)";
    return nullptr;
  }
  cv::dnn::Net net = load_network(model, "", error);
  if (net.empty()) return nullptr;
  RunnerConfig config;
  config.device = device;
  // What posepaf device=opencl sets: PoCL's CPU device is the only one here.
  if (device == DnnDevice::kOpenCL)
    for (const auto &e : opencl_environment_defaults()) setenv(e.name, e.value, 0);
  return NetRunner::create(net, config, error);
}

bool load_frame(const std::string &name, cv::Mat *image, FrameView *frame) {
  const std::string dir = images_dir();
  if (dir.empty()) return false;
  *image = cv::imread(dir + "/" + name, cv::IMREAD_COLOR);
  if (image->empty()) return false;
  frame->format = PixelFormat::kBgr;
  frame->width = image->cols, frame->height = image->rows;
  frame->planes[0] = image->data;
  frame->strides[0] = image->step[0];
  return true;
}

const RunResult *network_output(const std::string &name) {
  static std::map<std::string, RunResult> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return &it->second;
  std::string error;
  static std::unique_ptr<NetRunner> runner = make_runner(DnnDevice::kCpu, &error);
  cv::Mat image;
  FrameView frame;
  if (!runner || !load_frame(name, &image, &frame)) return nullptr;
  RunResult r;
  if (!runner->run(frame, &r, &error)) return nullptr;
  r.tensor = r.tensor.clone();
  return &cache.emplace(name, std::move(r)).first->second;
}

void BM_Image(benchmark::State &state, const char *name, bool opencl) {
  const RunResult *out = network_output(name);
  if (!out) {
    state.SkipWithError("no model or shared images");
    return;
  }
  OpenClPostprocessor *cl = opencl ? processor() : nullptr;
  if (opencl && !cl) {
    state.SkipWithError("no OpenCL device");
    return;
  }
  const ModelDef &model = model_def(ModelType::kCoco18);
  const cv::Mat &m = out->tensor;
  const TensorView t = TensorView::chw(m.ptr<float>(), m.size[0], m.size[1], m.size[2]);
  const ParseParams params = ParseParams::defaults_for(model.type);
  ParseResult r;
  if (cl) r = cl->parse(model, t, out->transform, params, out->stride);
  for (auto _ : state) {
    r = cl ? cl->parse(model, t, out->transform, params, out->stride)
           : parse(model, t, out->transform, params, out->stride);
    benchmark::DoNotOptimize(r.people.data());
  }
  state.counters["people"] = static_cast<double>(r.people.size());
}

void BM_Net(benchmark::State &state, bool opencl) {
  std::string error;
  auto runner = make_runner(opencl ? DnnDevice::kOpenCL : DnnDevice::kCpu, &error);
  cv::Mat image;
  FrameView frame;
  if (!runner || !load_frame("tfpose-p3.jpg", &image, &frame)) {
    state.SkipWithError(runner ? "no shared images" : error.c_str());
    return;
  }
  RunResult r;
  // The first forward on the OpenCL target compiles OpenCV's kernels (tens of
  // seconds on PoCL): report it, keep it out of the timing.
  const auto t0 = std::chrono::steady_clock::now();
  if (!runner->run(frame, &r, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  const double first_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  for (auto _ : state) {
    if (!runner->run(frame, &r, &error)) state.SkipWithError(error.c_str());
  }
  state.counters["first_run_ms"] = first_ms;
  // Same output as the CPU target? (max abs difference on the tensor)
  if (opencl) {
    const RunResult *cpu = network_output("tfpose-p3.jpg");
    if (cpu) state.counters["max_abs_diff_vs_cpu"] = cv::norm(cpu->tensor, r.tensor, cv::NORM_INF);
  }
}

constexpr int kCrowds[] = {1, 5, 10, 20, 40};

void crowd_args(benchmark::internal::Benchmark *b) {
  for (int n : kCrowds) b->Arg(n);
  b->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_ParseCpu)->Name("Parse/cpu")->Apply(crowd_args);
BENCHMARK(BM_ParseOpenCl)->Name("Parse/opencl")->Apply(crowd_args);
BENCHMARK(BM_PeaksCpu)->Name("Peaks/cpu")->Apply(crowd_args);
BENCHMARK(BM_PeaksOpenCl)->Name("Peaks/opencl")->Apply(crowd_args);
BENCHMARK(BM_PairsCpu)->Name("Pairs/cpu")->Apply(crowd_args);
BENCHMARK(BM_PairsOpenCl)->Name("Pairs/opencl")->Apply(crowd_args);
BENCHMARK(BM_RoundTripOpenCl)->Name("RoundTrip/opencl")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KernelBuild)->Name("KernelBuild")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Image, p3_cpu, "tfpose-p3.jpg", false)
    ->Name("Image/cpu/p3")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Image, p3_opencl, "tfpose-p3.jpg", true)
    ->Name("Image/opencl/p3")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Image, ski_cpu, "tfpose-ski.jpg", false)
    ->Name("Image/cpu/ski")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Image, ski_opencl, "tfpose-ski.jpg", true)
    ->Name("Image/opencl/ski")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Net, cpu, false)
    ->Name("Net/cpu")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);
BENCHMARK_CAPTURE(BM_Net, opencl, true)
    ->Name("Net/opencl")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

}  // namespace
}  // namespace pose

BENCHMARK_MAIN();
