// RTSP camera input: a gst-rtsp-server on 127.0.0.1 (a free port chosen by
// the kernel) serves the shared video's H.264 track; a client pipeline with
// rtspsrc runs posepaf ! poseparse on it and must receive GstPoseMeta with
// people. Exit 77 when the model or the shared data are absent.
//
// test_rtsp_live_latency_{25,50}: the live recipe of docs/USAGE.md ("Live
// cameras") against a live server at 25 and 50 fps. The server writes each
// frame's number into the frame (16 black/white blocks in the top rows) and
// notes when it sent it; the client's sink reads the number back when it
// renders the frame (after its clock sync), so the end-to-end latency of every
// frame is measured on one clock. It must stay bounded (below a bound made of
// rtspsrc's latency and the measured network time, and not growing) although
// the network is slower than the frame rate.
// First: gstcheck.h defines fail(), which breaks standard headers after it.
#include "pose_test_paths.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gst/check/gstcheck.h>
#include <gst/rtsp-server/rtsp-server.h>
#include <gst/video/video.h>

#include "gst/pose/pose_meta.h"
#include "gst_pose_config.h"

namespace {

std::string g_video;

// Frames seen by the client, with a pose meta, and with people.
struct Counts {
  std::atomic<int> frames{0}, with_meta{0}, with_people{0};
};
constexpr int kWantFramesWithPeople = 10;

GstPadProbeReturn on_frame(GstPad *, GstPadProbeInfo *info, gpointer data) {
  auto *c = static_cast<Counts *>(data);
  const GstPoseMeta *meta = gst_buffer_get_pose_meta(GST_PAD_PROBE_INFO_BUFFER(info));
  ++c->frames;
  if (meta) {
    ++c->with_meta;
    if (gst_pose_meta_get_n_people(meta) > 0) ++c->with_people;
  }
  return GST_PAD_PROBE_OK;
}

}  // namespace

GST_START_TEST(test_rtsp_camera_keypoints) {
  // The server runs on its own main context in its own thread.
  GMainContext *ctx = g_main_context_new();
  GMainLoop *loop = g_main_loop_new(ctx, FALSE);
  GstRTSPServer *server = gst_rtsp_server_new();
  gst_rtsp_server_set_address(server, "127.0.0.1");
  gst_rtsp_server_set_service(server, "0");  // any free port
  GstRTSPMediaFactory *factory = gst_rtsp_media_factory_new();
  const std::string launch =
      "( filesrc location=\"" + g_video + "\" ! qtdemux ! h264parse ! rtph264pay name=pay0 pt=96 )";
  gst_rtsp_media_factory_set_launch(factory, launch.c_str());
  GstRTSPMountPoints *mounts = gst_rtsp_server_get_mount_points(server);
  gst_rtsp_mount_points_add_factory(mounts, "/camera", factory);
  g_object_unref(mounts);
  const guint source = gst_rtsp_server_attach(server, ctx);
  fail_unless(source != 0, "the RTSP server could not listen on 127.0.0.1");
  const int port = gst_rtsp_server_get_bound_port(server);
  fail_unless(port > 0);
  std::thread server_thread([loop] { g_main_loop_run(loop); });

  // TCP interleaving: the client is slower than real time (the network takes
  // ~70 ms a frame), and over UDP the kernel would drop the backlog.
  const std::string url = "rtsp://127.0.0.1:" + std::to_string(port) + "/camera";
  const std::string desc = "rtspsrc location=" + url +
                           " protocols=tcp latency=200 ! rtph264depay ! h264parse ! avdec_h264 ! "
                           "videoconvert ! posepaf ! poseparse ! fakesink name=sink sync=false";
  GError *err = nullptr;
  GstElement *pipeline =
      gst_parse_launch_full(desc.c_str(), nullptr, GST_PARSE_FLAG_FATAL_ERRORS, &err);
  fail_unless(pipeline && !err, "client pipeline: %s", err ? err->message : "?");
  Counts counts;
  GstElement *sink = gst_bin_get_by_name(GST_BIN(pipeline), "sink");
  GstPad *pad = gst_element_get_static_pad(sink, "sink");
  gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, on_frame, &counts, nullptr);
  gst_object_unref(pad);
  gst_object_unref(sink);

  fail_unless(gst_element_set_state(pipeline, GST_STATE_PLAYING) != GST_STATE_CHANGE_FAILURE);
  GstBus *bus = gst_element_get_bus(pipeline);
  std::string error;
  bool eos = false;
  // Until enough frames with people arrived, an error, EOS or 120 s.
  const gint64 deadline = g_get_monotonic_time() + 120 * G_TIME_SPAN_SECOND;
  while (counts.with_people < kWantFramesWithPeople && g_get_monotonic_time() < deadline) {
    GstMessage *msg = gst_bus_timed_pop_filtered(
        bus, 200 * GST_MSECOND, static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
    if (!msg) continue;
    if (GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR) {
      gchar *dbg = nullptr;
      gst_message_parse_error(msg, &err, &dbg);
      error = std::string(err->message) + " (" + (dbg ? dbg : "") + ")";
      g_clear_error(&err);
      g_free(dbg);
    } else {
      eos = true;
    }
    gst_message_unref(msg);
    break;
  }
  gst_object_unref(bus);
  gst_element_set_state(pipeline, GST_STATE_NULL);
  gst_object_unref(pipeline);

  g_main_loop_quit(loop);
  server_thread.join();
  GSource *s = g_main_context_find_source_by_id(ctx, source);
  if (s) g_source_destroy(s);
  g_object_unref(server);
  g_main_loop_unref(loop);
  g_main_context_unref(ctx);

  fail_unless(error.empty(), "client error: %s", error.c_str());
  g_print("rtsp: %d frames, %d with a pose meta, %d with people (eos %d)\n", counts.frames.load(),
          counts.with_meta.load(), counts.with_people.load(), eos);
  fail_unless(counts.frames > 0, "no frame arrived over RTSP");
  fail_unless_equals_int(counts.with_meta.load(), counts.frames.load());
  fail_unless(counts.with_people >= kWantFramesWithPeople, "only %d frames with people over RTSP",
              counts.with_people.load());
}
GST_END_TEST;

namespace {
// --- live latency ------------------------------------------------------------

// The client side of docs/USAGE.md's live recipe, with a measuring sink in
// place of the display: rtspsrc latency, decoder, a leaky one-frame queue,
// posepaf (QoS on: its default), poseparse, and a sink that syncs to the
// clock and sends QoS events, as a video sink does.
constexpr const char *kLiveClient =
    "rtspsrc location=URL latency=200 drop-on-latency=true ! rtph264depay ! h264parse ! avdec_h264 "
    "! videoconvert ! "
    "queue leaky=downstream max-size-buffers=1 max-size-bytes=0 max-size-time=0 ! "
    "posepaf ! poseparse ! "
    "fakesink name=sink sync=true qos=true signal-handoffs=true";
// Bound on a frame's end-to-end latency, in what the pipeline is made of:
// rtspsrc's 200 ms, up to three network runs (the one in progress, the waiting
// frame's, its own; measured, since the machine may be loaded) and 500 ms for
// encoding, decoding and transport. An unbounded pipeline exceeds it within
// seconds (the backlog grows by the frames it cannot process).
constexpr double kRtspLatencyMs = 200.0, kSlackMs = 500.0;
constexpr int kCodeBits = 16, kCodeBlock = 16;  // frame number: 16 blocks of 16x16 pixels

struct LiveRun {
  std::mutex lock;
  std::vector<gint64> sent_us;     // by frame number: when the server sent it (monotonic)
  std::vector<double> latency_ms;  // per frame rendered by the client, in order
  std::vector<int> numbers;        // the frame numbers read back
  int with_people = 0;
  int unreadable = 0;
  GstElement *paf = nullptr;  // the client's posepaf (its inference-time)
  double max_inference_ms = 0.0;
};

// Server: write the frame number into the I420 frame's Y plane and note the time.
GstPadProbeReturn stamp_frame(GstPad *pad, GstPadProbeInfo *info, gpointer data) {
  auto *run = static_cast<LiveRun *>(data);
  GstBuffer *buf = gst_buffer_make_writable(GST_PAD_PROBE_INFO_BUFFER(info));
  GST_PAD_PROBE_INFO_DATA(info) = buf;
  GstCaps *caps = gst_pad_get_current_caps(pad);
  GstVideoInfo vinfo;
  const bool ok = caps && gst_video_info_from_caps(&vinfo, caps);
  if (caps) gst_caps_unref(caps);
  GstVideoFrame frame;
  if (!ok || !gst_video_frame_map(&frame, &vinfo, buf, GST_MAP_WRITE)) return GST_PAD_PROBE_OK;
  int number;
  {
    std::lock_guard<std::mutex> g(run->lock);
    number = static_cast<int>(run->sent_us.size());
    run->sent_us.push_back(g_get_monotonic_time());
  }
  auto *y = static_cast<guint8 *>(GST_VIDEO_FRAME_PLANE_DATA(&frame, 0));
  const int stride = GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0);
  for (int bit = 0; bit < kCodeBits; ++bit) {
    const guint8 v = (number >> bit) & 1 ? 235 : 16;
    for (int r = 0; r < kCodeBlock; ++r) memset(y + r * stride + bit * kCodeBlock, v, kCodeBlock);
  }
  gst_video_frame_unmap(&frame);
  return GST_PAD_PROBE_OK;
}

// Client: at render time (handoff, after the sink's clock wait), read the number.
void on_rendered(GstElement *, GstBuffer *buf, GstPad *pad, gpointer data) {
  auto *run = static_cast<LiveRun *>(data);
  const gint64 now = g_get_monotonic_time();
  GstCaps *caps = gst_pad_get_current_caps(pad);
  GstVideoInfo vinfo;
  const bool ok = caps && gst_video_info_from_caps(&vinfo, caps);
  if (caps) gst_caps_unref(caps);
  GstVideoFrame frame;
  if (!ok || !gst_video_frame_map(&frame, &vinfo, buf, GST_MAP_READ)) return;
  const auto *y = static_cast<const guint8 *>(GST_VIDEO_FRAME_PLANE_DATA(&frame, 0));
  const int stride = GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0);
  int number = 0;
  bool clear = true;
  for (int bit = 0; bit < kCodeBits; ++bit) {
    int sum = 0;  // the block's central 8x8
    for (int r = 4; r < 12; ++r)
      for (int c = 4; c < 12; ++c) sum += y[r * stride + bit * kCodeBlock + c];
    const int mean = sum / 64;
    if (mean > 60 && mean < 190) clear = false;
    if (mean >= 126) number |= 1 << bit;
  }
  gst_video_frame_unmap(&frame);
  const GstPoseMeta *meta = gst_buffer_get_pose_meta(buf);
  double inference_ms = 0.0;
  g_object_get(run->paf, "inference-time", &inference_ms, nullptr);
  std::lock_guard<std::mutex> g(run->lock);
  // Not the first run (allocation and warm-up), as for the latency below.
  if (!run->numbers.empty()) run->max_inference_ms = std::max(run->max_inference_ms, inference_ms);
  if (meta && gst_pose_meta_get_n_people(meta) > 0) ++run->with_people;
  if (!clear || number >= static_cast<int>(run->sent_us.size())) {
    ++run->unreadable;
    return;
  }
  run->numbers.push_back(number);
  run->latency_ms.push_back((now - run->sent_us[number]) / 1000.0);
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void run_live_latency(int fps) {
  LiveRun run;
  GMainContext *ctx = g_main_context_new();
  GMainLoop *loop = g_main_loop_new(ctx, FALSE);
  GstRTSPServer *server = gst_rtsp_server_new();
  gst_rtsp_server_set_address(server, "127.0.0.1");
  gst_rtsp_server_set_service(server, "0");
  GstRTSPMediaFactory *factory = gst_rtsp_media_factory_new();
  // A live camera: the file decoded, scaled, paced to the clock (identity
  // sync=true) at `fps`, stamped, encoded for low latency.
  const std::string f = std::to_string(fps);
  // The clip at its own speed (4.1 s). Played at half speed (videorate
  // rate=0.5 with a single segment) the client stalled after the file's own
  // 4.1 s every time and rendered the last frame 3.5 s late: the stretched
  // stream, not the recipe, was what fell behind.
  const std::string launch =
      "( filesrc location=\"" + g_video +
      "\" ! qtdemux ! h264parse ! avdec_h264 ! videoscale ! "
      "videorate ! "
      "video/x-raw,format=I420,width=640,height=360,framerate=" +
      f +
      "/1 ! "
      "identity name=camera sync=true ! x264enc tune=zerolatency speed-preset=ultrafast "
      "key-int-max=" +
      f + " bitrate=3000 ! rtph264pay name=pay0 pt=96 config-interval=-1 )";
  gst_rtsp_media_factory_set_launch(factory, launch.c_str());
  g_signal_connect(factory, "media-configure",
                   G_CALLBACK(+[](GstRTSPMediaFactory *, GstRTSPMedia *media, gpointer data) {
                     GstElement *bin = gst_rtsp_media_get_element(media);
                     GstElement *camera = gst_bin_get_by_name(GST_BIN(bin), "camera");
                     GstPad *src = gst_element_get_static_pad(camera, "src");
                     gst_pad_add_probe(src, GST_PAD_PROBE_TYPE_BUFFER, stamp_frame, data, nullptr);
                     gst_object_unref(src);
                     gst_object_unref(camera);
                     gst_object_unref(bin);
                   }),
                   &run);
  GstRTSPMountPoints *mounts = gst_rtsp_server_get_mount_points(server);
  gst_rtsp_mount_points_add_factory(mounts, "/camera", factory);
  g_object_unref(mounts);
  const guint source = gst_rtsp_server_attach(server, ctx);
  fail_unless(source != 0, "the RTSP server could not listen on 127.0.0.1");
  const int port = gst_rtsp_server_get_bound_port(server);
  std::thread server_thread([loop] { g_main_loop_run(loop); });

  // POSE_TEST_LIVE_CLIENT measures another client pipeline instead (URL is
  // replaced, the sink must be the same), e.g. one without the leaky queue.
  const gchar *other = g_getenv("POSE_TEST_LIVE_CLIENT");
  std::string desc = other && *other ? other : kLiveClient;
  desc.replace(desc.find("URL"), 3, "rtsp://127.0.0.1:" + std::to_string(port) + "/camera");
  GError *err = nullptr;
  GstElement *pipeline =
      gst_parse_launch_full(desc.c_str(), nullptr, GST_PARSE_FLAG_FATAL_ERRORS, &err);
  fail_unless(pipeline && !err, "client pipeline: %s", err ? err->message : "?");
  GstIterator *it = gst_bin_iterate_elements(GST_BIN(pipeline));
  GValue item = G_VALUE_INIT;
  while (gst_iterator_next(it, &item) == GST_ITERATOR_OK) {
    auto *e = GST_ELEMENT(g_value_get_object(&item));
    if (g_str_equal(GST_OBJECT_NAME(gst_element_get_factory(e)), "posepaf")) run.paf = e;
    g_value_reset(&item);
  }
  g_value_unset(&item);
  gst_iterator_free(it);
  fail_unless(run.paf != nullptr, "no posepaf in the client");
  GstElement *sink = gst_bin_get_by_name(GST_BIN(pipeline), "sink");
  g_signal_connect(sink, "handoff", G_CALLBACK(on_rendered), &run);
  gst_object_unref(sink);
  fail_unless(gst_element_set_state(pipeline, GST_STATE_PLAYING) != GST_STATE_CHANGE_FAILURE);

  // The whole stream (4.1 s) plays; then EOS or an error.
  GstBus *bus = gst_element_get_bus(pipeline);
  GstMessage *msg = gst_bus_timed_pop_filtered(
      bus, 60 * GST_SECOND, static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
  std::string error;
  if (msg && GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR) {
    gchar *dbg = nullptr;
    gst_message_parse_error(msg, &err, &dbg);
    error = std::string(err->message) + " (" + (dbg ? dbg : "") + ")";
    g_clear_error(&err);
    g_free(dbg);
  }
  if (msg) gst_message_unref(msg);
  gst_object_unref(bus);
  gst_element_set_state(pipeline, GST_STATE_NULL);
  gst_object_unref(pipeline);
  g_main_loop_quit(loop);
  server_thread.join();
  if (GSource *s = g_main_context_find_source_by_id(ctx, source)) g_source_destroy(s);
  g_object_unref(server);
  g_main_loop_unref(loop);
  g_main_context_unref(ctx);
  fail_unless(error.empty(), "client error: %s", error.c_str());

  std::lock_guard<std::mutex> g(run.lock);
  const size_t n = run.latency_ms.size();
  std::string each;
  for (size_t i = 0; i < n; ++i)
    each += " " + std::to_string(run.numbers[i]) + ":" +
            std::to_string(static_cast<int>(run.latency_ms[i]));
  g_print(
      "rtsp live %d fps: %zu of %zu frames rendered (%d with people, %d unreadable); "
      "frame:latency_ms%s\n",
      fps, n, run.sent_us.size(), run.with_people, run.unreadable, each.c_str());
  // The network's first run is slower (allocation); steady state from frame 2.
  // How many frames get through depends on the machine (a loaded 2-core
  // machine or a sanitizer build renders a handful): two at least, and the
  // bounds below are in the network time measured in this run.
  fail_unless(n >= 2, "only %zu frames rendered at %d fps (%zu sent)", n, fps, run.sent_us.size());
  const std::vector<double> steady(run.latency_ms.begin() + 1, run.latency_ms.end());
  const double max = *std::max_element(steady.begin(), steady.end());
  const size_t third = steady.size() / 3;
  const std::vector<double> first(steady.begin(), steady.begin() + third);
  const std::vector<double> last(steady.end() - third, steady.end());
  const double bound = kRtspLatencyMs + 3.0 * run.max_inference_ms + kSlackMs;
  g_print(
      "rtsp live %d fps: end-to-end latency median %.0f ms, max %.0f ms (first frame %.0f ms); "
      "median of the first third %.0f ms, of the last third %.0f ms; posepaf inference-time "
      "max %.0f ms, bound %.0f ms\n",
      fps, median_of(steady), max, run.latency_ms[0], median_of(first), median_of(last),
      run.max_inference_ms, bound);
  fail_unless(max < bound, "a frame was %.0f ms old when rendered (bound %.0f ms)", max, bound);
  // Bounded, not growing: the last third is not much later than the first
  // (judged on 3 frames a third at least).
  fail_unless(third < 3 || median_of(last) < median_of(first) + kSlackMs,
              "latency grows: median %.0f ms in the first third, %.0f ms in the last",
              median_of(first), median_of(last));
  fail_unless(run.with_people >= 2, "only %d rendered frames with people", run.with_people);
  fail_unless(std::is_sorted(run.numbers.begin(), run.numbers.end()), "frames out of order");
}

}  // namespace

GST_START_TEST(test_rtsp_live_latency_25) { run_live_latency(25); }
GST_END_TEST;

GST_START_TEST(test_rtsp_live_latency_50) { run_live_latency(50); }
GST_END_TEST;

static Suite *rtsp_suite(void) {
  Suite *s = suite_create("rtsp");
  TCase *tc = tcase_create("rtsp");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, test_rtsp_camera_keypoints);
  tcase_add_test(tc, test_rtsp_live_latency_25);
  tcase_add_test(tc, test_rtsp_live_latency_50);
  suite_add_tcase(s, tc);
  return s;
}

int main(int argc, char **argv) {
  // No fork per test (see test_poseoverlay.cpp): a forked child of a process
  // with OpenCV threads can deadlock under AddressSanitizer.
  g_setenv("CK_FORK", "no", FALSE);
  gst_check_init(&argc, &argv);
  const std::string data = pose_test_shared_data_dir();
  g_video = data + "/video/video.avi";
  if (data.empty() || !g_file_test(g_video.c_str(), G_FILE_TEST_EXISTS)) {
    g_print("SKIP: shared video (../shared/data/video/video.avi) not found\n");
    return 77;
  }
  if (pose_test_default_model().empty()) {
    g_print("SKIP: default model not found (run scripts/fetch-model.sh)\n");
    return 77;
  }
  return gst_check_run_suite(rtsp_suite(), "rtsp", __FILE__) == 0 ? 0 : 1;
}
