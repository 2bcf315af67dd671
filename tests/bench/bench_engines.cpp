// posepaf's engines side by side: every shipped model, per engine and precision
// (OpenCV DNN fp32; oneDNN fp32, bf16), at 432x368 and 656x368, on 1 and 2
// threads, against the machine's FP32 FMA peak measured here.
//
//   BM_FmaPeak/<threads>      512-bit FMA on 12 independent accumulator chains
//                             per thread (registers only): FLOP per CPU-second
//   BM_Forward/<model>/<engine>/<w>/<threads>
//                             one forward of a real frame (tfpose-p3.jpg);
//                             gflops_per_cpu_s = 2 * MACs / process CPU time,
//                             pct_peak = that / BM_FmaPeak/1's per-core rate
//   BM_Layers/<model>/<w>     oneDNN fp32, 1 thread, time per step kind
//                             (<kind>_ms; conv kinds also <kind>_pct_peak)
//
// Run (docs/PERFORMANCE.md):
//   build/tests/bench/bench_engines --benchmark_repetitions=3
//     --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
// Needs the models (scripts/fetch-model.sh) and ../shared/data; models that
// are absent are left out.
#include <benchmark/benchmark.h>
#include <immintrin.h>
#include <time.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "pose/net/model_presets.h"
#include "pose/net/import.h"
#include "pose/net/onednn_engine.h"
#include "pose/net/net_runner.h"
#include "pose_test_paths.h"

namespace {

using pose::net::Precision;

double process_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

// 12 independent chains of 16-wide FMAs: enough to cover the FMA latency on
// two pipes, all in zmm registers (no loads or stores in the loop).
__attribute__((target("avx512f"), noinline)) float fma_loop(long iterations) {
  __m512 a0 = _mm512_set1_ps(1.0f), a1 = a0, a2 = a0, a3 = a0, a4 = a0, a5 = a0, a6 = a0, a7 = a0,
         a8 = a0, a9 = a0, a10 = a0, a11 = a0;
  const __m512 m = _mm512_set1_ps(0.999999f), c = _mm512_set1_ps(1e-7f);
  for (long i = 0; i < iterations; ++i) {
    a0 = _mm512_fmadd_ps(a0, m, c);
    a1 = _mm512_fmadd_ps(a1, m, c);
    a2 = _mm512_fmadd_ps(a2, m, c);
    a3 = _mm512_fmadd_ps(a3, m, c);
    a4 = _mm512_fmadd_ps(a4, m, c);
    a5 = _mm512_fmadd_ps(a5, m, c);
    a6 = _mm512_fmadd_ps(a6, m, c);
    a7 = _mm512_fmadd_ps(a7, m, c);
    a8 = _mm512_fmadd_ps(a8, m, c);
    a9 = _mm512_fmadd_ps(a9, m, c);
    a10 = _mm512_fmadd_ps(a10, m, c);
    a11 = _mm512_fmadd_ps(a11, m, c);
    __asm__ volatile("" : "+v"(a0), "+v"(a1), "+v"(a2), "+v"(a3), "+v"(a4), "+v"(a5));
    __asm__ volatile("" : "+v"(a6), "+v"(a7), "+v"(a8), "+v"(a9), "+v"(a10), "+v"(a11));
  }
  const __m512 s =
      _mm512_add_ps(_mm512_add_ps(_mm512_add_ps(a0, a1), _mm512_add_ps(a2, a3)),
                    _mm512_add_ps(_mm512_add_ps(_mm512_add_ps(a4, a5), _mm512_add_ps(a6, a7)),
                                  _mm512_add_ps(_mm512_add_ps(a8, a9), _mm512_add_ps(a10, a11))));
  alignas(64) float lanes[16];
  _mm512_store_ps(lanes, s);
  float sum = 0;
  for (float v : lanes) sum += v;
  return sum;
}

double g_peak_per_core = 0;  // FLOP per CPU-second, measured once in main()

void BM_FmaPeak(benchmark::State &state) {
  const int threads = static_cast<int>(state.range(0));
  const long iters = 20'000'000;
  double flops = 0, cpu = 0;
  volatile float sink = 0;
  for (auto _ : state) {
    const double c0 = process_cpu_seconds();
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back([&] { sink = sink + fma_loop(iters); });
    for (auto &t : pool) t.join();
    cpu += process_cpu_seconds() - c0;
    flops += 2.0 * 16 * 12 * iters * threads;
  }
  const double per_cpu = flops / cpu;
  state.counters["gflops_per_cpu_s"] = per_cpu * 1e-9;
  state.counters["gflops_wall"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsRate);
}

struct Model {
  std::string preset, path;
  bool real_input = false;
  bool emulate = false;  // the INT8 IR: OpenCV DNN emulates its FakeQuantize, oneDNN runs int8
  pose::net::Graph graph;
};

std::vector<Model> &models() {
  static std::vector<Model> m;
  return m;
}

cv::Mat frame_blob(int w, int h) {
  cv::Mat img = cv::imread(pose_test_shared_data_dir() + "/images/tfpose-p3.jpg");
  if (img.empty()) img = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 120, 150));
  return cv::dnn::blobFromImage(img, 1.0, cv::Size(w, h), cv::Scalar(), false, false);
}

enum EngineId { kOpenCv = 0, kOneDnnFp32 = 1, kOneDnnBf16 = 2, kOneDnnInt8 = 3 };
const char *const kEngineNames[] = {"opencv_fp32", "onednn_fp32", "onednn_bf16", "onednn_int8"};

int height_of(int) { return 368; }

void BM_Forward(benchmark::State &state, const Model *model, int engine, int w, int threads) {
  const int h = height_of(w);
  const cv::Mat blob = frame_blob(w, h);
  std::string error;
  cv::dnn::Net net;
  std::unique_ptr<pose::net::OneDnnEngine> onednn;
  std::vector<float> out;
  if (engine == kOpenCv) {
    cv::setNumThreads(threads);
    pose::LoadOptions load;
    load.tflite_real_input = model->real_input;
    load.emulate_quantization = model->emulate;
    net = pose::load_network(model->path, "", &error, load);
    if (net.empty()) {
      state.SkipWithError(error.c_str());
      return;
    }
    net.setInput(blob);
    net.forward();
  } else {
    pose::net::OneDnnEngine::Options opt;
    opt.threads = threads;
    opt.precision = engine == kOneDnnBf16   ? Precision::kBf16
                    : engine == kOneDnnInt8 ? Precision::kInt8
                                            : Precision::kFp32;
    onednn = pose::net::OneDnnEngine::create(model->graph, w, h, opt, &error);
    if (!onednn) {
      state.SkipWithError(error.c_str());
      return;
    }
    out.resize(static_cast<size_t>(onednn->output_channels()) * onednn->output_height() *
               onednn->output_width());
    onednn->forward(blob.ptr<float>(), out.data(), &error);
  }
  double cpu = 0;
  for (auto _ : state) {
    const double c0 = process_cpu_seconds();
    if (engine == kOpenCv) {
      net.setInput(blob);
      benchmark::DoNotOptimize(net.forward());
    } else if (!onednn->forward(blob.ptr<float>(), out.data(), &error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    cpu += process_cpu_seconds() - c0;
  }
  const double flops = 2.0 * pose::net::count_macs(model->graph, h, w) * state.iterations();
  state.counters["gflops_per_cpu_s"] = flops / cpu * 1e-9;
  if (g_peak_per_core > 0) state.counters["pct_peak"] = 100.0 * flops / cpu / g_peak_per_core;
  state.counters["cpu_ms"] = cpu / state.iterations() * 1e3;
  state.counters["gmac"] = pose::net::count_macs(model->graph, h, w) * 1e-9;
  if (engine == kOpenCv) cv::setNumThreads(-1);
}

void BM_Layers(benchmark::State &state, const Model *model, int w) {
  const int h = height_of(w);
  const cv::Mat blob = frame_blob(w, h);
  std::string error;
  pose::net::OneDnnEngine::Options opt;
  opt.threads = 1;
  opt.precision = model->emulate ? Precision::kInt8 : Precision::kFp32;
  auto engine = pose::net::OneDnnEngine::create(model->graph, w, h, opt, &error);
  if (!engine) {
    state.SkipWithError(error.c_str());
    return;
  }
  std::vector<float> out(static_cast<size_t>(engine->output_channels()) * engine->output_height() *
                         engine->output_width());
  engine->forward(blob.ptr<float>(), out.data(), &error);
  std::vector<pose::net::StepProfile> profile;
  for (auto _ : state) engine->forward_profiled(blob.ptr<float>(), out.data(), &profile, &error);
  const double n = static_cast<double>(state.iterations());
  for (const auto &p : profile) {
    std::string key = p.kind;
    for (char &c : key)
      if (c == ' ') c = '_';
    state.counters[key + "_ms"] = p.seconds / n * 1e3;
    if (p.macs > 0 && g_peak_per_core > 0)
      state.counters[key + "_pct_peak"] = 100.0 * 2.0 * p.macs / p.seconds / g_peak_per_core;
  }
}

}  // namespace

int main(int argc, char **argv) {
  {
    // The per-core peak every pct_peak refers to (BM_FmaPeak reports it too).
    const long iters = 50'000'000;
    const double c0 = process_cpu_seconds();
    volatile float sink = fma_loop(iters);
    (void)sink;
    g_peak_per_core = 2.0 * 16 * 12 * iters / (process_cpu_seconds() - c0);
    std::fprintf(stderr, "FP32 FMA peak: %.1f GFLOP/s per CPU-second\n", g_peak_per_core * 1e-9);
  }
  for (const char *preset : {"mobilenet-v2-small", "mobilenet-v2-0.5", "mobilenet-v2-0.75",
                             "mobilenet-v2-1.0", "mobilenet-v2-1.4", "mobilenet-v2-1.4-uint8",
                             "lightweight-openpose-float", "lightweight-openpose"}) {
    const auto p = pose::find_model_preset(preset);
    if (!p) continue;
    Model m;
    m.preset = preset;
    m.path = pose::find_model_file(p->relative_path);
    m.real_input = p->tflite_real_input;
    m.emulate = p->emulate_quantization;
    if (m.path.empty()) continue;
    pose::net::ImportOptions io;
    io.tflite_real_input = m.real_input;
    io.emulate_quantization = m.emulate;
    std::string error;
    if (!pose::net::import_graph(m.path, "", io, &m.graph, &error)) {
      std::fprintf(stderr, "%s: %s (left out)\n", preset, error.c_str());
      continue;
    }
    models().push_back(std::move(m));
  }
  benchmark::RegisterBenchmark("BM_FmaPeak", BM_FmaPeak)->Arg(1)->Arg(2)->UseRealTime();
  std::string why;
  const bool bf16 = pose::net::onednn_supports(Precision::kBf16, &why);
  const bool int8 = pose::net::onednn_supports(Precision::kInt8, &why);
  for (const Model &m : models())
    for (int w : {432, 656})
      for (int t : {1, 2})
        for (int e : {kOpenCv, kOneDnnFp32, kOneDnnBf16, kOneDnnInt8}) {
          if (e != kOpenCv && !pose::net::onednn_built()) continue;
          if (e == kOneDnnBf16 && !bf16) continue;
          // The INT8 IR runs int8 on oneDNN (its float arithmetic would not be
          // the model's), the others fp32/bf16.
          if ((e == kOneDnnInt8) != (m.emulate && e != kOpenCv)) continue;
          if (e == kOneDnnInt8 && !int8) continue;
          const std::string name = "BM_Forward/" + m.preset + "/" + kEngineNames[e] + "/" +
                                   std::to_string(w) + "x368/threads:" + std::to_string(t);
          benchmark::RegisterBenchmark(name.c_str(), BM_Forward, &m, e, w, t)
              ->Unit(benchmark::kMillisecond)
              ->UseRealTime()
              ->MinTime(0.3);
        }
  if (pose::net::onednn_built())
    for (const Model &m : models())
      benchmark::RegisterBenchmark(("BM_Layers/" + m.preset + "/656x368").c_str(), BM_Layers, &m,
                                   656)
          ->Unit(benchmark::kMillisecond)
          ->MinTime(0.5);
  // The threads:2 cases depend on it (libgomp's default spins at barriers:
  // 6-9x the CPU time of threads:1 on a loaded machine; docs/PERFORMANCE.md).
  const char *policy = std::getenv("OMP_WAIT_POLICY");
  benchmark::AddCustomContext("OMP_WAIT_POLICY", policy ? policy : "(unset: libgomp spins)");
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
