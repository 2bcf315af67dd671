// pose_print: runs pose estimation on a video and prints the people of each
// frame, read from the GstPoseMeta in a pad probe.
//
//   build/examples/pose_print [VIDEO] [MAX_FRAMES]
//     (MAX_FRAMES: at most that many frames; 0 or none: every frame)
//
// The pipeline is filesrc ! decodebin ! videoconvert ! posepaf ! poseparse !
// fakesink; the probe sits on the fakesink's sink pad, so it sees every frame
// after poseparse has attached its meta. MAX_FRAMES (> 0) is exact: a probe on
// videoconvert's output lets that many frames through, then sends EOS
// (identity eos-after lets a few more through once decodebin has queued them).
#include <gst/gst.h>
#include <gst/pose/pose_meta.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

struct Counters {
  guint64 frames = 0;
  guint64 people = 0;
};

GstPadProbeReturn on_buffer(GstPad * /*pad*/, GstPadProbeInfo *info, gpointer user_data) {
  auto *counters = static_cast<Counters *>(user_data);
  GstBuffer *buffer = GST_PAD_PROBE_INFO_BUFFER(info);
  const GstPoseMeta *meta = gst_buffer_get_pose_meta(buffer);
  const guint n = meta ? gst_pose_meta_get_n_people(meta) : 0;
  std::printf("frame %llu pts %.3f s: %u %s\n", static_cast<unsigned long long>(counters->frames),
              GST_BUFFER_PTS_IS_VALID(buffer) ? GST_BUFFER_PTS(buffer) / 1e9 : -1.0, n,
              n == 1 ? "person" : "people");
  for (guint p = 0; p < n; ++p) {
    guint nk = 0;
    const GstPoseKeypoint *kps = gst_pose_meta_get_keypoints(meta, p, &nk);
    // The neck (COCO / BODY_25 keypoint "Neck") is a handy single position.
    const gint neck = gst_pose_layout_find_keypoint(gst_pose_meta_get_layout(meta), "Neck");
    std::printf("  person %u: id %d, score %.2f, %u/%u keypoints", p,
                gst_pose_meta_get_person_id(meta, p), gst_pose_meta_get_person_score(meta, p),
                gst_pose_meta_get_n_visible_keypoints(meta, p), nk);
    if (kps && neck >= 0 && static_cast<guint>(neck) < nk && kps[neck].visible)
      std::printf(", neck at (%.1f, %.1f)", kps[neck].x, kps[neck].y);
    std::printf("\n");
  }
  counters->frames++;
  counters->people += n;
  return GST_PAD_PROBE_OK;
}

// Lets `*remaining` frames through, then ends the stream: EOS downstream once,
// every later buffer dropped (the pipeline stops at the EOS message).
GstPadProbeReturn limit_frames(GstPad *pad, GstPadProbeInfo * /*info*/, gpointer user_data) {
  auto *remaining = static_cast<long *>(user_data);
  if (*remaining > 0) {
    --*remaining;
    return GST_PAD_PROBE_OK;
  }
  if (*remaining == 0) {
    *remaining = -1;
    gst_pad_push_event(pad, gst_event_new_eos());
  }
  return GST_PAD_PROBE_DROP;
}

}  // namespace

int main(int argc, char **argv) {
  gst_init(&argc, &argv);
#ifdef POSE_PLUGIN_DIR
  // Lets the example run from the build tree without GST_PLUGIN_PATH.
  gst_registry_scan_path(gst_registry_get(), POSE_PLUGIN_DIR);
#endif
#ifdef POSE_SOURCE_MODEL_DIR
  {  // built, not installed: the source tree's models/ too
    const gchar *dirs = g_getenv("GST_POSE_MODEL_DIR");
    gchar *path = dirs && *dirs ? g_strconcat(dirs, ":", POSE_SOURCE_MODEL_DIR, nullptr)
                                : g_strdup(POSE_SOURCE_MODEL_DIR);
    g_setenv("GST_POSE_MODEL_DIR", path, TRUE);
    g_free(path);
  }
#endif
  std::string video = argc > 1 ? argv[1] : "";
#ifdef POSE_DEFAULT_VIDEO
  if (video.empty()) video = POSE_DEFAULT_VIDEO;
#endif
  if (video.empty()) {
    std::fprintf(stderr, "usage: %s VIDEO [MAX_FRAMES]\n", argv[0]);
    return 2;
  }
  // MAX_FRAMES: at most that many frames; 0 or none: the whole video.
  char *end = nullptr;
  const long max_frames = argc > 2 ? std::strtol(argv[2], &end, 10) : 0;
  if (argc > 2 && (end == argv[2] || *end != '\0' || max_frames < 0)) {
    std::fprintf(stderr, "MAX_FRAMES must be a whole number (0: every frame), not '%s'\n", argv[2]);
    return 2;
  }

  gchar *location = g_strescape(video.c_str(), nullptr);
  const std::string desc = std::string("filesrc location=\"") + location +
                           "\" ! decodebin ! videoconvert name=convert ! "
                           "posepaf ! poseparse ! fakesink name=sink sync=false";
  g_free(location);
  GError *error = nullptr;
  GstElement *pipeline = gst_parse_launch(desc.c_str(), &error);
  if (error) {  // also for a "recoverable" error, e.g. a missing element
    std::fprintf(stderr,
                 "could not build the pipeline: %s\n"
                 "(the pose plugin of the build tree did not load? `gst-inspect-1.0 -b` lists\n"
                 "the plugins that failed to load; docs/USAGE.md, \"Installing\")\n",
                 error->message);
    g_clear_error(&error);
    if (pipeline) gst_object_unref(pipeline);
    return 1;
  }
  Counters counters;
  GstElement *sink = gst_bin_get_by_name(GST_BIN(pipeline), "sink");
  GstPad *pad = gst_element_get_static_pad(sink, "sink");
  gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, on_buffer, &counters, nullptr);
  gst_object_unref(pad);
  gst_object_unref(sink);
  long remaining = max_frames;
  if (max_frames > 0) {
    GstElement *convert = gst_bin_get_by_name(GST_BIN(pipeline), "convert");
    GstPad *out = gst_element_get_static_pad(convert, "src");
    gst_pad_add_probe(out, GST_PAD_PROBE_TYPE_BUFFER, limit_frames, &remaining, nullptr);
    gst_object_unref(out);
    gst_object_unref(convert);
  }

  gst_element_set_state(pipeline, GST_STATE_PLAYING);
  GstBus *bus = gst_element_get_bus(pipeline);
  GstMessage *msg = gst_bus_timed_pop_filtered(
      bus, GST_CLOCK_TIME_NONE, static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
  int rc = 0;
  if (GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR) {
    gchar *dbg = nullptr;
    gst_message_parse_error(msg, &error, &dbg);
    std::fprintf(stderr, "error: %s (%s)\n", error->message, dbg ? dbg : "");
    g_clear_error(&error);
    g_free(dbg);
    rc = 1;
  }
  gst_message_unref(msg);
  gst_object_unref(bus);
  gst_element_set_state(pipeline, GST_STATE_NULL);
  gst_object_unref(pipeline);
  std::printf("%llu frames, %.2f people per frame\n",
              static_cast<unsigned long long>(counters.frames),
              counters.frames ? double(counters.people) / counters.frames : 0.0);
  return rc;
}
