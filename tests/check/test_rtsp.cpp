// RTSP camera input: a gst-rtsp-server on 127.0.0.1 (a free port chosen by
// the kernel) serves the shared video's H.264 track; a client pipeline with
// rtspsrc runs posepaf ! poseparse on it and must receive GstPoseMeta with
// people. Exit 77 when the model or the shared data are absent.
// First: gstcheck.h defines fail(), which breaks standard headers after it.
#include "pose_test_paths.h"

#include <atomic>
#include <string>
#include <thread>

#include <gst/check/gstcheck.h>
#include <gst/rtsp-server/rtsp-server.h>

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
  const std::string launch = "( filesrc location=\"" + g_video +
                             "\" ! qtdemux ! h264parse ! rtph264pay name=pay0 pt=96 )";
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
  fail_unless(counts.with_people >= kWantFramesWithPeople,
              "only %d frames with people over RTSP", counts.with_people.load());
}
GST_END_TEST;

static Suite *rtsp_suite(void) {
  Suite *s = suite_create("rtsp");
  TCase *tc = tcase_create("rtsp");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, test_rtsp_camera_keypoints);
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
