// posepaf's network cost on frames of the shared video (1280x720 H.264):
//   BM_Forward   bare cv::dnn::Net::forward of a prepared blob
//   BM_Element   what posepaf does per frame: I420 frame -> preprocess ->
//                forward -> CHW copy -> GBytes + GstPoseTensorMeta on a buffer
//   BM_Overhead  both, alternated in the same iterations; reports
//                overhead_pct = element / forward - 1
// Args: device (0 cpu, 1 opencl), net width (432 or -1 = 656 for 16:9), threads.
// Run: build/tests/net/bench_net --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
// (see docs/PERFORMANCE.md). Needs the model and ../shared/data.
#include <benchmark/benchmark.h>
#include <gst/app/gstappsink.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <opencv2/core/ocl.hpp>

#include "gst/pose/pose_tensor_meta.h"
#include "gst_pose_config.h"
#include "pose_test_paths.h"
#include "pose/net/net_runner.h"

namespace {

struct Frame {
  std::vector<unsigned char> data;
  GstVideoInfo info;
  pose::FrameView view() const {
    pose::FrameView v;
    v.format = pose::PixelFormat::kI420;
    v.width = GST_VIDEO_INFO_WIDTH(&info);
    v.height = GST_VIDEO_INFO_HEIGHT(&info);
    for (int p = 0; p < 3; ++p) {
      v.planes[p] = data.data() + GST_VIDEO_INFO_PLANE_OFFSET(&info, p);
      v.strides[p] = static_cast<size_t>(GST_VIDEO_INFO_PLANE_STRIDE(&info, p));
    }
    return v;
  }
};

std::vector<Frame> g_frames;

std::string data_dir() { return pose_test_shared_data_dir(); }

// The first `n` frames of the video as I420, the decoder's own format.
bool load_frames(int n) {
  const std::string video = data_dir() + "/video/video.avi";
  gchar *desc = g_strdup_printf(
      "filesrc location=\"%s\" ! qtdemux ! h264parse ! avdec_h264 ! videoconvert ! "
      "video/x-raw,format=I420 ! appsink name=sink sync=false",
      video.c_str());
  GError *err = nullptr;
  GstElement *pipe = gst_parse_launch(desc, &err);
  g_free(desc);
  if (!pipe) {
    if (err) g_error_free(err);
    return false;
  }
  GstElement *sink = gst_bin_get_by_name(GST_BIN(pipe), "sink");
  gst_element_set_state(pipe, GST_STATE_PLAYING);
  for (int i = 0; i < n; ++i) {
    GstSample *s = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 10 * GST_SECOND);
    if (!s) break;
    Frame f;
    gst_video_info_from_caps(&f.info, gst_sample_get_caps(s));
    GstMapInfo map;
    GstBuffer *b = gst_sample_get_buffer(s);
    gst_buffer_map(b, &map, GST_MAP_READ);
    f.data.assign(map.data, map.data + map.size);
    gst_buffer_unmap(b, &map);
    gst_sample_unref(s);
    g_frames.push_back(std::move(f));
  }
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(sink);
  gst_object_unref(pipe);
  return !g_frames.empty();
}

std::unique_ptr<pose::NetRunner> make_runner(benchmark::State &state) {
  pose::RunnerConfig cfg;
  cfg.device = state.range(0) ? pose::DnnDevice::kOpenCL : pose::DnnDevice::kCpu;
  cfg.net_width = static_cast<int>(state.range(1));
  cv::setNumThreads(static_cast<int>(state.range(2)));
  std::string e;
  auto r = pose::NetRunner::create(pose::default_model_path(), "", cfg, &e);
  if (!r) state.SkipWithError(e.c_str());
  return r;
}

// posepaf's per-frame work after the frame is mapped.
bool element_step(pose::NetRunner &r, const Frame &f, GstBuffer *buf) {
  pose::RunResult res;
  std::string e;
  if (!r.run(f.view(), &res, &e)) return false;
  auto *keep = new cv::Mat(res.tensor);
  GBytes *bytes = g_bytes_new_with_free_func(
      keep->data, keep->total() * keep->elemSize(),
      [](gpointer p) { delete static_cast<cv::Mat *>(p); }, keep);
  GstPoseTensorMeta *m =
      gst_buffer_add_pose_tensor_meta(buf, bytes, GST_POSE_MODEL_TYPE_COCO_18, res.tensor.size[0],
                                      res.tensor.size[1], res.tensor.size[2]);
  m->scale_x = res.transform.scale_x;
  g_bytes_unref(bytes);
  gst_buffer_remove_meta(buf, &m->meta);
  return true;
}

void label(benchmark::State &state, pose::NetRunner &r) {
  pose::RunResult res;
  std::string e;
  r.run(g_frames[0].view(), &res, &e);
  state.SetLabel(
      std::string(state.range(0) ? "opencl " : "cpu ") + std::to_string(res.geometry.net_width) +
      "x" + std::to_string(res.geometry.net_height) + " threads=" + std::to_string(state.range(2)));
}

void BM_Forward(benchmark::State &state) {
  auto r = make_runner(state);
  if (!r) return;
  label(state, *r);  // also prepares the blob and warms up
  cv::Mat out;
  std::string e;
  for (auto _ : state) {
    if (!r->forward_last_blob(&out, &e)) state.SkipWithError(e.c_str());
    benchmark::DoNotOptimize(out.data);
  }
}

void BM_Element(benchmark::State &state) {
  auto r = make_runner(state);
  if (!r) return;
  label(state, *r);
  GstBuffer *buf = gst_buffer_new();
  size_t i = 0;
  for (auto _ : state) {
    if (!element_step(*r, g_frames[i++ % g_frames.size()], buf)) state.SkipWithError("run failed");
  }
  gst_buffer_unref(buf);
}

void BM_Overhead(benchmark::State &state) {
  auto r = make_runner(state);
  if (!r) return;
  label(state, *r);
  GstBuffer *buf = gst_buffer_new();
  double t_forward = 0, t_element = 0;
  size_t i = 0;
  cv::Mat out;
  std::string e;
  using clock = std::chrono::steady_clock;
  for (auto _ : state) {
    const auto t0 = clock::now();
    element_step(*r, g_frames[i++ % g_frames.size()], buf);
    const auto t1 = clock::now();
    r->forward_last_blob(&out, &e);
    const auto t2 = clock::now();
    t_element += std::chrono::duration<double, std::milli>(t1 - t0).count();
    t_forward += std::chrono::duration<double, std::milli>(t2 - t1).count();
  }
  gst_buffer_unref(buf);
  const double n = static_cast<double>(state.iterations());
  state.counters["forward_ms"] = t_forward / n;
  state.counters["element_ms"] = t_element / n;
  state.counters["overhead_pct"] = 100.0 * (t_element / t_forward - 1.0);
}

void cpu_args(benchmark::internal::Benchmark *b) {
  for (int w : {432, -1})
    for (int t : {1, 2}) b->Args({0, w, t});
  b->Unit(benchmark::kMillisecond)->MinTime(2.0);
}

void opencl_args(benchmark::internal::Benchmark *b) {
  for (int w : {432, -1}) b->Args({1, w, 2});
  b->Unit(benchmark::kMillisecond)->Iterations(3);
}

BENCHMARK(BM_Forward)->Apply(cpu_args);
BENCHMARK(BM_Element)->Apply(cpu_args);
BENCHMARK(BM_Overhead)->Apply(cpu_args);
BENCHMARK(BM_Forward)->Apply(opencl_args);
BENCHMARK(BM_Element)->Apply(opencl_args);

}  // namespace

int main(int argc, char **argv) {
  gst_init(&argc, &argv);
  // What posepaf device=opencl sets: PoCL's CPU device is the only one here.
  for (const auto &e : pose::opencl_environment_defaults()) setenv(e.name, e.value, 0);
  if (pose::default_model_path().empty() || !load_frames(8)) {
    fprintf(stderr,
            "SKIP: needs the default model (scripts/fetch-model.sh) and ../shared/data/video\n");
    return 77;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
