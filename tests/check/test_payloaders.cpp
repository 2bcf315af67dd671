// Pose metas through RTP payloaders: payloaders split each frame into region
// copies (sub-buffers) of it, where our metas are not copied; that must be
// quiet. With GST_DEBUG=*:2 (the test environment's level, forced here too)
// `x264enc ! rtph264pay` and `rtpvrawpay` pipelines run frames carrying a
// GstPoseMeta and a GstPoseTensorMeta, and the test fails on any ERROR or
// WARNING line about our metas or from our debug categories. No model needed:
// a pad probe attaches the metas through the C API.
#include <gst/check/gstcheck.h>
#include <gst/pose/pose_meta.h>
#include <gst/pose/pose_tensor_meta.h>

#include <mutex>
#include <string>
#include <vector>

namespace {

std::mutex g_lock;
std::vector<std::string> g_complaints;  // ERROR/WARNING lines from or about our code
int g_frames_tagged = 0;
int g_frames_at_payloader = 0;  // frames that reached the payloader with both metas

bool is_ours(GstDebugCategory *category, const std::string &message) {
  const std::string cat = gst_debug_category_get_name(category);
  // Our categories: posepaf, poseparse, poseoverlay, posemeta, and libgstpose's.
  if (cat.rfind("pose", 0) == 0 || cat.rfind("gstpose", 0) == 0) return true;
  // GStreamer's own lines about our metas ("failed to copy meta ... of API
  // type GstPoseMetaAPI").
  return message.find("GstPose") != std::string::npos;
}

void record_log(GstDebugCategory *category, GstDebugLevel level, const gchar *file,
                const gchar *function, gint line, GObject *, GstDebugMessage *message, gpointer) {
  if (level > GST_LEVEL_WARNING) return;
  const gchar *text = gst_debug_message_get(message);
  const std::string msg = text ? text : "";
  if (!is_ours(category, msg)) return;
  std::lock_guard<std::mutex> g(g_lock);
  g_complaints.push_back(std::string(gst_debug_level_get_name(level)) + " " +
                         gst_debug_category_get_name(category) + " " + file + ":" +
                         std::to_string(line) + " " + function + ": " + msg);
}

// Attaches a one-person pose meta and a small tensor meta to every frame.
GstPadProbeReturn tag_frame(GstPad *, GstPadProbeInfo *info, gpointer) {
  GstBuffer *buf = GST_PAD_PROBE_INFO_BUFFER(info);
  buf = gst_buffer_make_writable(buf);
  GST_PAD_PROBE_INFO_DATA(info) = buf;
  GstPoseMeta *meta = gst_buffer_add_pose_meta_from_name(buf, "coco-18", 64, 48);
  const guint p = gst_pose_meta_add_person(meta, 1, 1.0f);
  GstPoseKeypoint nose{10.f, 12.f, 0.9f, TRUE};
  gst_pose_meta_set_keypoint(meta, p, 0, &nose);
  gst_pose_meta_update_person_bbox(meta, p);
  // 57 channels (COCO: 19 heatmaps + 38 PAF) of 6 x 8 cells, float32.
  const gsize n = 57 * 6 * 8 * sizeof(float);
  GBytes *bytes = g_bytes_new_take(g_malloc0(n), n);
  gst_buffer_add_pose_tensor_meta(buf, bytes, GST_POSE_MODEL_TYPE_COCO_18, 57, 6, 8);
  g_bytes_unref(bytes);
  std::lock_guard<std::mutex> g(g_lock);
  ++g_frames_tagged;
  return GST_PAD_PROBE_OK;
}

GstPadProbeReturn count_at_payloader(GstPad *, GstPadProbeInfo *info, gpointer) {
  GstBuffer *buf = GST_PAD_PROBE_INFO_BUFFER(info);
  if (gst_buffer_get_pose_meta(buf) && gst_buffer_get_pose_tensor_meta(buf)) {
    std::lock_guard<std::mutex> g(g_lock);
    ++g_frames_at_payloader;
  }
  return GST_PAD_PROBE_OK;
}

// Runs `videotestsrc ! <caps> ! identity name=tag ! <tail>` (tail holds an
// element named pay) to EOS and checks that nothing complained.
void run_and_check(const std::string &caps, const std::string &tail, int frames) {
  {
    std::lock_guard<std::mutex> g(g_lock);
    g_complaints.clear();
    g_frames_tagged = 0;
    g_frames_at_payloader = 0;
  }
  const std::string desc = "videotestsrc num-buffers=" + std::to_string(frames) + " ! " + caps +
                           " ! identity name=tag ! " + tail + " ! fakesink sync=false";
  GError *err = nullptr;
  GstElement *pipe =
      gst_parse_launch_full(desc.c_str(), nullptr, GST_PARSE_FLAG_FATAL_ERRORS, &err);
  fail_unless(pipe && !err, "pipeline '%s': %s", desc.c_str(), err ? err->message : "?");
  GstElement *tag = gst_bin_get_by_name(GST_BIN(pipe), "tag");
  GstPad *tag_src = gst_element_get_static_pad(tag, "src");
  gst_pad_add_probe(tag_src, GST_PAD_PROBE_TYPE_BUFFER, tag_frame, nullptr, nullptr);
  gst_object_unref(tag_src);
  gst_object_unref(tag);
  GstElement *pay = gst_bin_get_by_name(GST_BIN(pipe), "pay");
  GstPad *pay_sink = gst_element_get_static_pad(pay, "sink");
  gst_pad_add_probe(pay_sink, GST_PAD_PROBE_TYPE_BUFFER, count_at_payloader, nullptr, nullptr);
  gst_object_unref(pay_sink);
  gst_object_unref(pay);

  fail_unless(gst_element_set_state(pipe, GST_STATE_PLAYING) != GST_STATE_CHANGE_FAILURE);
  GstBus *bus = gst_element_get_bus(pipe);
  GstMessage *msg = gst_bus_timed_pop_filtered(
      bus, 30 * GST_SECOND, static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
  std::string error;
  if (!msg) {
    error = "no EOS within 30 s";
  } else if (GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR) {
    GError *e = nullptr;
    gst_message_parse_error(msg, &e, nullptr);
    error = e->message;
    g_error_free(e);
  }
  if (msg) gst_message_unref(msg);
  gst_object_unref(bus);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(pipe);
  fail_unless(error.empty(), "'%s': %s", desc.c_str(), error.c_str());

  std::lock_guard<std::mutex> g(g_lock);
  fail_unless_equals_int(g_frames_tagged, frames);
  // The metas are on the payloader's input (a whole-buffer copy keeps them),
  // so the payloader's region copies really met them.
  fail_unless(g_frames_at_payloader == frames,
              "%d of %d frames reached the payloader with both metas", g_frames_at_payloader,
              frames);
  std::string all;
  for (const std::string &c : g_complaints) all += "\n  " + c;
  fail_unless(g_complaints.empty(), "'%s' logged %zu ERROR/WARNING line(s) about our metas:%s",
              desc.c_str(), g_complaints.size(), all.c_str());
}

}  // namespace

GST_START_TEST(test_rtph264pay_quiet) {
  if (!gst_registry_check_feature_version(gst_registry_get(), "x264enc", 1, 0, 0)) {
    g_print("x264enc not installed: rtph264pay pipeline skipped\n");
    return;
  }
  // queue: x264enc's input is a whole-buffer copy path too (frame threads).
  run_and_check("video/x-raw,format=I420,width=64,height=48,framerate=25/1",
                "queue ! x264enc tune=zerolatency speed-preset=ultrafast key-int-max=5 ! "
                "h264parse ! rtph264pay name=pay mtu=200 config-interval=-1",
                10);
}
GST_END_TEST;

GST_START_TEST(test_rtpvrawpay_quiet) {
  // mtu=200: every 64 x 48 frame becomes many packets, each a region copy.
  run_and_check("video/x-raw,format=RGB,width=64,height=48,framerate=25/1",
                "rtpvrawpay name=pay mtu=200", 10);
}
GST_END_TEST;

static Suite *payloaders_suite() {
  Suite *s = suite_create("payloaders");
  TCase *tc = tcase_create("general");
  tcase_set_timeout(tc, 60);
  suite_add_tcase(s, tc);
  // GST_DEBUG=*:2 (meson's test environment sets it; run by hand, this does),
  // and collect the lines.
  if (!g_getenv("GST_DEBUG")) gst_debug_set_threshold_from_string("*:2", FALSE);
  gst_debug_set_active(TRUE);
  gst_debug_add_log_function(record_log, nullptr, nullptr);
  tcase_add_test(tc, test_rtph264pay_quiet);
  tcase_add_test(tc, test_rtpvrawpay_quiet);
  return s;
}

GST_CHECK_MAIN(payloaders)
