// State cycles and seeks through the whole chain (issue 17, "fault tests that
// stay"): NULL -> PLAYING -> NULL many times, PAUSED <-> PLAYING toggles, and
// flushing seeks in PLAYING and in PAUSED with inference-interval > 1. After
// every change the output must go on as a user expects: frames in increasing
// order within a segment, the first frame after a seek at the seek target,
// its poses inferred on that frame (not carried over from before the seek),
// and no ERROR on the bus.
#include <cstdlib>
#include <string>
#include <vector>

#include "pose_test_paths.h"

#include <gst/app/gstappsink.h>
#include <gst/check/gstcheck.h>
#include <gst/pose/pose_meta.h>
#include <gst/pose/pose_tensor_meta.h>

namespace {

std::string g_video;

// NULL -> PLAYING -> NULL cycles: 200 (about 0.4 s each here: posepaf loads
// the network in every start()), 50 under the sanitizers (meson's
// "sanitized" setup sets ASAN_OPTIONS; each cycle is ~4x slower there);
// GST_POSE_TEST_CYCLES overrides both.
int cycles_wanted() {
  const char *env = std::getenv("GST_POSE_TEST_CYCLES");
  if (env && std::atoi(env) > 0) return std::atoi(env);
  return std::getenv("ASAN_OPTIONS") ? 50 : 200;
}

struct Pipe {
  GstElement *pipeline = nullptr;
  GstElement *sink = nullptr;
  GstBus *bus = nullptr;
  explicit Pipe(const std::string &desc) {
    GError *err = nullptr;
    pipeline = gst_parse_launch(desc.c_str(), &err);
    fail_unless(pipeline && !err, "%s: %s", desc.c_str(), err ? err->message : "");
    sink = gst_bin_get_by_name(GST_BIN(pipeline), "sink");
    bus = gst_element_get_bus(pipeline);
  }
  ~Pipe() {
    gst_element_set_state(pipeline, GST_STATE_NULL);
    gst_object_unref(bus);
    gst_object_unref(sink);
    gst_object_unref(pipeline);
  }
  void fail_on_error() {
    if (GstMessage *m = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR)) {
      GError *e = nullptr;
      gchar *dbg = nullptr;
      gst_message_parse_error(m, &e, &dbg);
      fail("ERROR from %s: %s (%s)", GST_OBJECT_NAME(GST_MESSAGE_SRC(m)), e->message,
           dbg ? dbg : "");
    }
  }
  void set(GstState s) {
    fail_if(gst_element_set_state(pipeline, s) == GST_STATE_CHANGE_FAILURE, "state %s",
            gst_element_state_get_name(s));
    fail_unless(gst_element_get_state(pipeline, nullptr, nullptr, 60 * GST_SECOND) ==
                    GST_STATE_CHANGE_SUCCESS,
                "state %s not reached", gst_element_state_get_name(s));
    fail_on_error();
  }
};

struct Frame {
  GstClockTime pts = GST_CLOCK_TIME_NONE;
  bool fresh = false;  // the tensor was inferred on this frame
  guint people = 0;
};

Frame frame_of(GstSample *sample) {
  fail_unless(sample != nullptr, "no sample within the wait");
  GstBuffer *b = gst_sample_get_buffer(sample);
  Frame f;
  f.pts = GST_BUFFER_PTS(b);
  const GstPoseTensorMeta *t = gst_buffer_get_pose_tensor_meta(b);
  fail_unless(t != nullptr, "a frame without the tensor meta");
  f.fresh = !t->stale;
  GstPoseMeta *m = gst_buffer_get_pose_meta(b);
  fail_unless(m != nullptr, "a frame without GstPoseMeta");
  f.people = gst_pose_meta_get_n_people(m);
  gst_sample_unref(sample);
  return f;
}

Frame pull(Pipe &p) {
  GstSample *s = gst_app_sink_try_pull_sample(GST_APP_SINK(p.sink), 60 * GST_SECOND);
  p.fail_on_error();
  return frame_of(s);
}

// The video, decoded and scaled small so that a forward pass is cheap, then
// the whole chain. drop-tensor=false keeps the tensor meta for the checks.
std::string chain(guint interval) {
  return "filesrc location=\"" + g_video +
         "\" ! qtdemux ! h264parse ! avdec_h264 ! videoscale ! videoconvert ! "
         "video/x-raw,format=BGR,width=320,height=180 ! posepaf net-height=192 "
         "inference-interval=" +
         std::to_string(interval) +
         " ! poseparse drop-tensor=false ! poseoverlay ! posemeta ! "
         "appsink name=sink sync=false max-buffers=4";
}

}  // namespace

GST_START_TEST(test_null_playing_null_cycles) {
  const int cycles = cycles_wanted();
  // A synthetic source: the cycle, not the decoder, is under test (and the
  // network at 64x48 costs little per cycle).
  Pipe p(
      "videotestsrc is-live=false ! video/x-raw,format=BGR,width=128,height=96 ! "
      "posepaf net-height=64 ! poseparse drop-tensor=false ! poseoverlay ! posemeta ! "
      "appsink name=sink sync=false max-buffers=2");
  for (int i = 0; i < cycles; ++i) {
    fail_if(gst_element_set_state(p.pipeline, GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE,
            "cycle %d: PLAYING failed", i);
    // Three frames each time, from frame 0 again, each inferred.
    GstClockTime last = GST_CLOCK_TIME_NONE;
    for (int k = 0; k < 3; ++k) {
      Frame f = pull(p);
      fail_unless(f.fresh, "cycle %d frame %d: stale tensor", i, k);
      if (k == 0) fail_unless_equals_uint64(f.pts, 0);
      if (GST_CLOCK_TIME_IS_VALID(last)) fail_unless(f.pts > last, "cycle %d: pts went back", i);
      last = f.pts;
    }
    fail_if(gst_element_set_state(p.pipeline, GST_STATE_NULL) == GST_STATE_CHANGE_FAILURE);
    p.fail_on_error();
  }
}
GST_END_TEST;

GST_START_TEST(test_paused_playing_toggles) {
  Pipe p(chain(3));
  p.set(GST_STATE_PLAYING);
  GstClockTime last = GST_CLOCK_TIME_NONE;
  for (int i = 0; i < 20; ++i) {
    for (int k = 0; k < 2; ++k) {
      Frame f = pull(p);
      if (GST_CLOCK_TIME_IS_VALID(last))
        fail_unless(f.pts > last, "toggle %d: pts %" GST_TIME_FORMAT " after %" GST_TIME_FORMAT, i,
                    GST_TIME_ARGS(f.pts), GST_TIME_ARGS(last));
      last = f.pts;
    }
    p.set(GST_STATE_PAUSED);
    p.set(GST_STATE_PLAYING);
  }
}
GST_END_TEST;

// Flushing seeks with inference-interval=50: without a reset on FLUSH_STOP the
// frames after a seek carried the tensor (and people) of the frame before it.
static void seeks_in(GstState state) {
  Pipe p(chain(50));
  p.set(GST_STATE_PLAYING);
  // Frame 0 is inferred, then 1.. are stale copies of it.
  Frame first = pull(p);
  fail_unless(first.fresh);
  fail_if(pull(p).fresh);
  if (state == GST_STATE_PAUSED) p.set(GST_STATE_PAUSED);
  const double targets_s[] = {2.0, 0.5, 3.5, 1.0, 3.0};
  for (double t : targets_s) {
    const GstClockTime target = static_cast<GstClockTime>(t * GST_SECOND);
    fail_unless(
        gst_element_seek_simple(
            p.pipeline, GST_FORMAT_TIME,
            static_cast<GstSeekFlags>(GST_SEEK_FLAG_FLUSH | GST_SEEK_FLAG_ACCURATE), target),
        "seek to %.1f s", t);
    p.fail_on_error();
    Frame f;
    if (state == GST_STATE_PAUSED) {
      fail_unless(gst_element_get_state(p.pipeline, nullptr, nullptr, 60 * GST_SECOND) ==
                  GST_STATE_CHANGE_SUCCESS);
      f = frame_of(gst_app_sink_try_pull_preroll(GST_APP_SINK(p.sink), 60 * GST_SECOND));
    } else {
      f = pull(p);
    }
    // 50 fps: the first frame is within a few frames of the target (the
    // file's timestamps are not on the 20 ms grid exactly).
    fail_unless(f.pts >= target && f.pts < target + 100 * GST_MSECOND,
                "after the seek to %.1f s the first frame is at %" GST_TIME_FORMAT, t,
                GST_TIME_ARGS(f.pts));
    fail_unless(f.fresh, "the first frame after the seek to %.1f s carries a pre-seek tensor", t);
    if (state == GST_STATE_PAUSED) {
      p.set(GST_STATE_PLAYING);
      // The prerolled frame comes again as the first sample in PLAYING.
      Frame again = pull(p);
      fail_unless_equals_uint64(again.pts, f.pts);
      fail_unless_equals_int(again.people, f.people);
    }
    // Then frames go on in order, with the interval applied again.
    Frame next = pull(p);
    fail_unless(next.pts > f.pts, "pts went back after the seek to %.1f s", t);
    fail_if(next.fresh, "inference-interval not applied after the seek");
    fail_unless_equals_int(next.people, f.people);
    if (state == GST_STATE_PAUSED) p.set(GST_STATE_PAUSED);
  }
}

GST_START_TEST(test_flushing_seeks_playing) { seeks_in(GST_STATE_PLAYING); }
GST_END_TEST;

GST_START_TEST(test_flushing_seeks_paused) { seeks_in(GST_STATE_PAUSED); }
GST_END_TEST;

static Suite *cycles_suite() {
  Suite *s = suite_create("state-cycles");
  TCase *tc = tcase_create("general");
  tcase_set_timeout(tc, 1200);
  suite_add_tcase(s, tc);
  tcase_add_test(tc, test_null_playing_null_cycles);
  tcase_add_test(tc, test_paused_playing_toggles);
  tcase_add_test(tc, test_flushing_seeks_playing);
  tcase_add_test(tc, test_flushing_seeks_paused);
  return s;
}

int main(int argc, char **argv) {
  gst_check_init(&argc, &argv);
  if (const char *missing = pose_test_missing_data_or_model()) {
    g_print("SKIP: %s\n", missing);
    return 77;
  }
  g_video = pose_test_shared_data_dir() + "/video/video.avi";
  if (!g_file_test(g_video.c_str(), G_FILE_TEST_EXISTS)) {
    g_print("SKIP: %s not found\n", g_video.c_str());
    return 77;
  }
  Suite *s = cycles_suite();
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  const int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed == 0 ? 0 : 1;
}
