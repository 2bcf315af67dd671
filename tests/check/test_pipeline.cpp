// The full pipeline with the real model on the shared data:
//  - the video (205 frames) through decode ! posepaf ! poseparse ! posemeta !
//    poseoverlay ! x264enc ! mp4mux gives an MP4 that decodes back to 205
//    frames, and 205 JSON lines;
//  - tfpose-p3.jpg gives 3 people and the overlay changes pixels at them;
//    tfpose-cat.jpg gives 0 people and the overlay leaves the frame alone.
// Exit 77 when the model or the shared data are absent.
// First: gstcheck.h defines fail(), which breaks standard headers after it.
#include "pose_test_paths.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <glib/gstdio.h>
#include <gst/check/gstcheck.h>
#include <gst/video/video.h>

#include "gst/pose/pose_meta.h"
#include "gst_pose_config.h"

namespace {

std::string g_data_dir, g_tmp_dir;
// Joints are discs of about the base size t (sqrt(W*H)/75 at most) around
// keypoints: 24 px covers every size below 1800x1800 frames.
constexpr float kMargin = 24.f;

struct RunResult {
  std::string error;  // empty on EOS without error
};

RunResult run_to_eos(GstElement *pipeline, GstClockTime timeout = 300 * GST_SECOND) {
  RunResult r;
  if (gst_element_set_state(pipeline, GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE) {
    r.error = "state change to PLAYING failed";
  }
  GstBus *bus = gst_element_get_bus(pipeline);
  if (r.error.empty()) {
    GstMessage *msg = gst_bus_timed_pop_filtered(
        bus, timeout, static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
    if (!msg) {
      r.error = "timeout";
    } else {
      if (GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR) {
        GError *err = nullptr;
        gchar *dbg = nullptr;
        gst_message_parse_error(msg, &err, &dbg);
        r.error = std::string(err->message) + " (" + (dbg ? dbg : "") + ")";
        g_error_free(err);
        g_free(dbg);
      }
      gst_message_unref(msg);
    }
  }
  gst_object_unref(bus);
  gst_element_set_state(pipeline, GST_STATE_NULL);
  return r;
}

GstElement *parse(const std::string &desc) {
  GError *err = nullptr;
  GstElement *p = gst_parse_launch_full(desc.c_str(), nullptr, GST_PARSE_FLAG_FATAL_ERRORS, &err);
  fail_unless(p != nullptr && err == nullptr, "pipeline '%s' does not parse: %s", desc.c_str(),
              err ? err->message : "?");
  return p;
}

GstPadProbeReturn count_buffers(GstPad *, GstPadProbeInfo *, gpointer data) {
  ++*static_cast<guint *>(data);
  return GST_PAD_PROBE_OK;
}

void probe_counter(GstElement *pipeline, const char *name, guint *counter) {
  GstElement *e = gst_bin_get_by_name(GST_BIN(pipeline), name);
  fail_unless(e != nullptr);
  GstPad *pad = gst_element_get_static_pad(e, "sink");
  gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, count_buffers, counter, nullptr);
  gst_object_unref(pad);
  gst_object_unref(e);
}

// What one image gives: people from the meta, and how the overlay changed the
// frame (the sink-pad probe copies the frame before drawing, the src-pad probe
// compares).
struct ImageResult {
  int people = -1;
  int changed_pixels = 0;
  int changed_outside_people = 0;  // changed pixels outside every person's grown box
  int visible_keypoints = 0;
  std::vector<guint8> before;
  std::vector<std::array<float, 4>> boxes;  // per person: min x, min y, max x, max y
  int width = 0, height = 0, stride = 0;
};

GstPadProbeReturn before_overlay(GstPad *, GstPadProbeInfo *info, gpointer data) {
  auto *r = static_cast<ImageResult *>(data);
  GstBuffer *buf = GST_PAD_PROBE_INFO_BUFFER(info);
  GstMapInfo m;
  if (gst_buffer_map(buf, &m, GST_MAP_READ)) {
    r->before.assign(m.data, m.data + m.size);
    gst_buffer_unmap(buf, &m);
  }
  const GstPoseMeta *meta = gst_buffer_get_pose_meta(buf);
  r->people = meta ? static_cast<int>(gst_pose_meta_get_n_people(meta)) : -1;
  for (int p = 0; meta && p < r->people; ++p) {
    guint n = 0;
    const GstPoseKeypoint *k = gst_pose_meta_get_keypoints(meta, p, &n);
    std::array<float, 4> box{1e9f, 1e9f, -1e9f, -1e9f};
    for (guint i = 0; i < n; ++i) {
      if (!k[i].visible) continue;
      ++r->visible_keypoints;
      box = {std::min(box[0], k[i].x), std::min(box[1], k[i].y), std::max(box[2], k[i].x),
             std::max(box[3], k[i].y)};
    }
    r->boxes.push_back(box);
  }
  return GST_PAD_PROBE_OK;
}

GstPadProbeReturn after_overlay(GstPad *pad, GstPadProbeInfo *info, gpointer data) {
  auto *r = static_cast<ImageResult *>(data);
  GstBuffer *buf = GST_PAD_PROBE_INFO_BUFFER(info);
  GstCaps *caps = gst_pad_get_current_caps(pad);
  GstVideoInfo vi;
  gst_video_info_from_caps(&vi, caps);
  gst_caps_unref(caps);
  r->width = GST_VIDEO_INFO_WIDTH(&vi);
  r->height = GST_VIDEO_INFO_HEIGHT(&vi);
  r->stride = GST_VIDEO_INFO_PLANE_STRIDE(&vi, 0);
  GstMapInfo m;
  if (!gst_buffer_map(buf, &m, GST_MAP_READ)) return GST_PAD_PROBE_OK;
  if (m.size == r->before.size()) {
    for (int y = 0; y < r->height; ++y) {
      for (int x = 0; x < r->width; ++x) {
        const size_t o = static_cast<size_t>(y) * r->stride + 4 * x;  // BGRx
        if (memcmp(m.data + o, r->before.data() + o, 3) == 0) continue;
        ++r->changed_pixels;
        // Limbs join keypoints and joints sit on them, so every drawn pixel
        // lies inside a person's keypoint box grown by the drawing size.
        bool inside = false;
        for (const auto &b : r->boxes) {
          inside |= x >= b[0] - kMargin && x <= b[2] + kMargin && y >= b[1] - kMargin &&
                    y <= b[3] + kMargin;
        }
        r->changed_outside_people += !inside;
      }
    }
  }
  gst_buffer_unmap(buf, &m);
  return GST_PAD_PROBE_OK;
}

ImageResult run_image(const char *image) {
  const std::string desc = "filesrc location=\"" + g_data_dir + "/images/" + image +
                           "\" ! jpegdec ! videoconvert ! posepaf ! poseparse ! videoconvert ! "
                           "video/x-raw,format=BGRx ! poseoverlay name=overlay ! fakesink";
  GstElement *pipeline = parse(desc);
  ImageResult r;
  GstElement *overlay = gst_bin_get_by_name(GST_BIN(pipeline), "overlay");
  GstPad *sink = gst_element_get_static_pad(overlay, "sink");
  GstPad *src = gst_element_get_static_pad(overlay, "src");
  gst_pad_add_probe(sink, GST_PAD_PROBE_TYPE_BUFFER, before_overlay, &r, nullptr);
  gst_pad_add_probe(src, GST_PAD_PROBE_TYPE_BUFFER, after_overlay, &r, nullptr);
  gst_object_unref(sink);
  gst_object_unref(src);
  gst_object_unref(overlay);
  const RunResult rr = run_to_eos(pipeline);
  gst_object_unref(pipeline);
  fail_unless(rr.error.empty(), "%s: %s", image, rr.error.c_str());
  return r;
}

}  // namespace

GST_START_TEST(test_image_p3_three_people) {
  ImageResult r = run_image("tfpose-p3.jpg");
  fail_unless_equals_int(r.people, 3);
  // A skeleton on a 3-person image covers thousands of pixels.
  fail_unless(r.changed_pixels > 1000, "the overlay changed only %d pixels", r.changed_pixels);
  fail_unless(r.visible_keypoints >= 3 * 8, "only %d visible keypoints", r.visible_keypoints);
  fail_unless_equals_int(r.changed_outside_people, 0);
}
GST_END_TEST;

GST_START_TEST(test_image_cat_no_people) {
  ImageResult r = run_image("tfpose-cat.jpg");
  fail_unless_equals_int(r.people, 0);
  fail_unless_equals_int(r.changed_pixels, 0);
}
GST_END_TEST;

GST_START_TEST(test_video_full_pipeline) {
  const std::string video = g_data_dir + "/video/video.avi";
  const std::string mp4 = g_tmp_dir + "/video-pose.mp4";
  const std::string jsonl = g_tmp_dir + "/video-pose.jsonl";
  GstElement *pipeline =
      parse("filesrc location=\"" + video +
            "\" ! qtdemux ! h264parse ! avdec_h264 ! videoconvert ! "
            "posepaf ! poseparse ! posemeta location=\"" +
            jsonl +
            "\" ! poseoverlay name=overlay ! "
            "videoconvert ! x264enc speed-preset=ultrafast ! mp4mux ! filesink location=\"" +
            mp4 + "\"");
  guint overlaid = 0;
  probe_counter(pipeline, "overlay", &overlaid);
  RunResult rr = run_to_eos(pipeline);
  gst_object_unref(pipeline);
  fail_unless(rr.error.empty(), "full pipeline: %s", rr.error.c_str());
  fail_unless_equals_int(overlaid, 205);

  // 205 JSON lines, each an object.
  std::ifstream in(jsonl);
  std::string line;
  int lines = 0, with_people = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    ++lines;
    fail_unless(line.front() == '{' && line.back() == '}', "line %d is not a JSON object", lines);
    if (line.find("\"people\":[]") == std::string::npos &&
        line.find("\"people\": []") == std::string::npos)
      ++with_people;
  }
  fail_unless_equals_int(lines, 205);
  fail_unless(with_people > 0, "no frame of the video has people");

  // The MP4 decodes back to 205 frames.
  GstElement *decode = parse("filesrc location=\"" + mp4 +
                             "\" ! qtdemux ! h264parse ! avdec_h264 ! fakesink name=sink");
  guint decoded = 0;
  probe_counter(decode, "sink", &decoded);
  rr = run_to_eos(decode);
  gst_object_unref(decode);
  fail_unless(rr.error.empty(), "decoding the output: %s", rr.error.c_str());
  fail_unless_equals_int(decoded, 205);
}
GST_END_TEST;

static Suite *pipeline_suite(void) {
  Suite *s = suite_create("pipeline");
  TCase *tc = tcase_create("real-data");
  tcase_set_timeout(tc, 600);
  tcase_add_test(tc, test_image_p3_three_people);
  tcase_add_test(tc, test_image_cat_no_people);
  tcase_add_test(tc, test_video_full_pipeline);
  suite_add_tcase(s, tc);
  return s;
}

int main(int argc, char **argv) {
  // No fork per test (see test_poseoverlay.cpp): a forked child of a process
  // with OpenCV threads can deadlock under AddressSanitizer.
  g_setenv("CK_FORK", "no", FALSE);
  gst_check_init(&argc, &argv);
  g_data_dir = pose_test_shared_data_dir();
  if (g_data_dir.empty() ||
      !g_file_test((g_data_dir + "/video/video.avi").c_str(), G_FILE_TEST_EXISTS)) {
    g_print("SKIP: shared data (../shared/data/video/video.avi) not found\n");
    return 77;
  }
  if (pose_test_default_model().empty()) {
    g_print("SKIP: default model not found (run scripts/fetch-model.sh)\n");
    return 77;
  }
  gchar *tmp = g_dir_make_tmp("pose-pipeline-XXXXXX", nullptr);
  g_tmp_dir = tmp;
  g_free(tmp);
  const int failed = gst_check_run_suite(pipeline_suite(), "pipeline", __FILE__);
  if (failed == 0) {
    g_remove((g_tmp_dir + "/video-pose.mp4").c_str());
    g_remove((g_tmp_dir + "/video-pose.jsonl").c_str());
    g_rmdir(g_tmp_dir.c_str());
  }
  return failed == 0 ? 0 : 1;
}
