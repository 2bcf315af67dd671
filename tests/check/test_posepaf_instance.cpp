// posepaf's `instance` (one network shared by several elements), its
// statistics, its LATENCY messages, and the negotiation error posted once.
//   - two elements with the same instance give each frame the tensor an
//     unshared element gives it, and only one network is loaded;
//   - an element whose settings differ fails to start, naming both settings;
//   - an element leaving the instance leaves the others running; the last
//     one out frees it;
//   - a live stream that floods the instance drops frames (counted, a QoS
//     message each) and never queues them;
//   - a steady run posts a bounded number of LATENCY messages;
//   - a frame size the network refuses posts its error once, and the pipeline
//     stops, however often it is run (the race of issue 26, item 9).
// The default model (the real network) is needed by the first four; the tiny
// generated network runs the others. Exits 77 when the model or
// ../shared/data is absent and the others passed.
// First: gstcheck.h defines fail(), which breaks standard headers after it.
#include "pose_test_paths.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "../net/tiny_models.h"

#include <gst/check/gstcheck.h>
#include <gst/check/gstharness.h>
#include <gst/video/video.h>
#include "pose_test_buffers.h"  // after gstcheck.h, whose macros other headers must not see

#include "gst/pose/pose_tensor_meta.h"

namespace {

std::string g_tmp;
cv::Mat g_p3;  // BGR 600x471

GstHarness *harness(const std::string &launch, int w, int h) {
  GstHarness *hr = gst_harness_new_parse(launch.c_str());
  gchar *caps = g_strdup_printf("video/x-raw,format=BGR,width=%d,height=%d,framerate=25/1", w, h);
  gst_harness_set_src_caps_str(hr, caps);
  g_free(caps);
  return hr;
}

// Frames that differ (a result given to the wrong frame shows).
std::vector<cv::Mat> test_frames() {
  std::vector<cv::Mat> out;
  cv::Mat flipped;
  cv::flip(g_p3, flipped, 1);
  out.push_back(g_p3);
  out.push_back(flipped);
  cv::Mat moved = cv::Mat::zeros(g_p3.size(), g_p3.type());
  g_p3(cv::Rect(0, 0, g_p3.cols - 40, g_p3.rows))
      .copyTo(moved(cv::Rect(40, 0, g_p3.cols - 40, g_p3.rows)));
  out.push_back(moved);
  return out;
}

std::vector<float> tensor_of(GstBuffer *out) {
  const GstPoseTensorMeta *m = gst_buffer_get_pose_tensor_meta(out);
  fail_unless(m != nullptr, "no tensor meta");
  return std::vector<float>(m->data, m->data + m->channels * m->channel_stride);
}

double max_abs_diff(const std::vector<float> &a, const std::vector<float> &b) {
  if (a.size() != b.size()) return 1e9;
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i)
    d = std::max(d, static_cast<double>(std::fabs(a[i] - b[i])));
  return d;
}

GstElement *paf_of(GstHarness *h) { return gst_harness_find_element(h, "posepaf"); }

guint64 stat_u64(GstElement *paf, const char *field) {
  GstStructure *s = nullptr;
  g_object_get(paf, "stats", &s, nullptr);
  fail_unless(s != nullptr);
  guint64 v = 0;
  guint u = 0;
  if (!gst_structure_get_uint64(s, field, &v)) {
    fail_unless(gst_structure_get_uint(s, field, &u), "stats have no %s", field);
    v = u;
  }
  gst_structure_free(s);
  return v;
}

double stat_double(GstElement *paf, const char *field) {
  GstStructure *s = nullptr;
  g_object_get(paf, "stats", &s, nullptr);
  double v = -1;
  fail_unless(gst_structure_get_double(s, field, &v), "stats have no %s", field);
  gst_structure_free(s);
  return v;
}

// The generated BODY_25 Caffe network, written once.
std::string tiny_caffe() {
  const std::string dir = g_tmp + "/caffe";
  const std::string file = dir + "/pose_iter.caffemodel";
  if (!g_file_test(file.c_str(), G_FILE_TEST_EXISTS)) {
    mkdir(dir.c_str(), 0700);
    fail_unless(tiny::write_caffe(dir, "pose_iter", 78));
  }
  return file;
}

std::string error_text(GstMessage *msg) {
  GError *err = nullptr;
  gchar *dbg = nullptr;
  gst_message_parse_error(msg, &err, &dbg);
  std::string text = std::string(err->message) + " | " + (dbg ? dbg : "");
  g_error_free(err);
  g_free(dbg);
  return text;
}

void expect_contains(const std::string &text, const char *needle) {
  fail_unless(text.find(needle) != std::string::npos, "'%s' not in '%s'", needle, text.c_str());
}

}  // namespace

// Two elements of one instance, fed different frames in turn, give each
// frame the tensor that an element of its own gives it, and load one network.
GST_START_TEST(test_shared_instance_matches_an_unshared_element) {
  const std::vector<cv::Mat> frames = test_frames();
  std::vector<std::vector<float>> want;
  {
    GstHarness *own = harness("posepaf", g_p3.cols, g_p3.rows);
    for (const cv::Mat &f : frames) {
      GstBuffer *out = gst_harness_push_and_pull(own, pose_test_bgr_buffer(f));
      want.push_back(tensor_of(out));
      gst_buffer_unref(out);
    }
    GstElement *paf = paf_of(own);
    fail_unless_equals_uint64(stat_u64(paf, "networks-loaded"), 1);
    gst_object_unref(paf);
    gst_harness_teardown(own);
  }
  fail_unless(max_abs_diff(want[0], want[1]) > 1e-2, "the test frames give the same tensor");
  GstHarness *a = harness("posepaf instance=equal name=a", g_p3.cols, g_p3.rows);
  GstHarness *b = harness("posepaf instance=equal name=b", g_p3.cols, g_p3.rows);
  GstElement *pa = paf_of(a), *pb = paf_of(b);
  // a gets the frames in order, b in reverse order, interleaved.
  for (size_t i = 0; i < frames.size(); ++i) {
    const size_t j = frames.size() - 1 - i;
    gst_harness_push(a, pose_test_bgr_buffer(frames[i]));
    gst_harness_push(b, pose_test_bgr_buffer(frames[j]));
    GstBuffer *out_a = gst_harness_pull(a);
    GstBuffer *out_b = gst_harness_pull(b);
    fail_unless(out_a && out_b);
    const double da = max_abs_diff(tensor_of(out_a), want[i]);
    const double db = max_abs_diff(tensor_of(out_b), want[j]);
    fail_unless(da <= 1e-4, "a, frame %zu: differs by %g from the unshared element", i, da);
    fail_unless(db <= 1e-4, "b, frame %zu: differs by %g from the unshared element", j, db);
    gst_buffer_unref(out_a);
    gst_buffer_unref(out_b);
  }
  // One network loaded, by the first element; both see two streams.
  fail_unless_equals_uint64(stat_u64(pa, "networks-loaded") + stat_u64(pb, "networks-loaded"), 1);
  fail_unless_equals_uint64(stat_u64(pa, "instance-streams"), 2);
  for (GstElement *p : {pa, pb}) {
    fail_unless_equals_uint64(stat_u64(p, "frames-in"), frames.size());
    fail_unless_equals_uint64(stat_u64(p, "frames-processed"), frames.size());
    fail_unless_equals_uint64(stat_u64(p, "frames-inferred"), frames.size());
    fail_unless_equals_uint64(stat_u64(p, "frames-dropped"), 0);
    fail_unless(stat_double(p, "inference-time-p50") > 0.0);
    fail_unless(stat_double(p, "inference-time-p95") >= stat_double(p, "inference-time-p50"));
  }
  gst_object_unref(pa);
  gst_object_unref(pb);
  gst_harness_teardown(a);
  gst_harness_teardown(b);
}
GST_END_TEST;

// A later element whose settings differ fails to start; its error names the
// instance, both elements and both values.
GST_START_TEST(test_conflicting_settings_are_an_error_naming_both) {
  GstHarness *a = harness("posepaf instance=conflict name=first", g_p3.cols, g_p3.rows);
  gst_buffer_unref(gst_harness_push_and_pull(a, pose_test_bgr_buffer(g_p3)));
  GstElement *pipe = gst_parse_launch(
      "videotestsrc num-buffers=1 ! posepaf instance=conflict name=second net-height=256 "
      "precision=fp32 ! fakesink",
      nullptr);
  fail_unless(pipe != nullptr);
  GstStateChangeReturn r = gst_element_set_state(pipe, GST_STATE_PAUSED);
  if (r == GST_STATE_CHANGE_ASYNC)
    r = gst_element_get_state(pipe, nullptr, nullptr, 30 * GST_SECOND);
  fail_unless_equals_int(r, GST_STATE_CHANGE_FAILURE);
  GstBus *bus = gst_element_get_bus(pipe);
  GstMessage *msg = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR);
  fail_unless(msg != nullptr, "no ERROR message");
  const std::string text = error_text(msg);
  gst_message_unref(msg);
  expect_contains(text, "instance 'conflict' was created by first with");
  expect_contains(text, "precision=auto");
  expect_contains(text, "net-height=368");
  expect_contains(text, "second asks for");
  expect_contains(text, "precision=fp32");
  expect_contains(text, "net-height=256");
  gst_object_unref(bus);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(pipe);
  // The first element was not disturbed.
  GstBuffer *out = gst_harness_push_and_pull(a, pose_test_bgr_buffer(g_p3));
  fail_unless(gst_buffer_get_pose_tensor_meta(out) != nullptr);
  gst_buffer_unref(out);
  gst_harness_teardown(a);
}
GST_END_TEST;

// An element leaving (READY) leaves the others running; a new one joins the
// same network; the last one out frees it, and the next one loads it again.
GST_START_TEST(test_leaving_the_instance_and_the_last_one_out) {
  GstHarness *a = harness("posepaf instance=leave", g_p3.cols, g_p3.rows);
  GstHarness *b = harness("posepaf instance=leave", g_p3.cols, g_p3.rows);
  GstElement *pa = paf_of(a);
  gst_buffer_unref(gst_harness_push_and_pull(a, pose_test_bgr_buffer(g_p3)));
  gst_buffer_unref(gst_harness_push_and_pull(b, pose_test_bgr_buffer(g_p3)));
  const guint64 made = stat_u64(pa, "instance-networks-made");
  gst_harness_teardown(b);  // b leaves
  fail_unless_equals_uint64(stat_u64(pa, "instance-streams"), 1);
  GstBuffer *out = gst_harness_push_and_pull(a, pose_test_bgr_buffer(g_p3));
  fail_unless(gst_buffer_get_pose_tensor_meta(out) != nullptr, "a stopped with b");
  gst_buffer_unref(out);
  GstHarness *c = harness("posepaf instance=leave", g_p3.cols, g_p3.rows);
  gst_buffer_unref(gst_harness_push_and_pull(c, pose_test_bgr_buffer(g_p3)));
  GstElement *pc = paf_of(c);
  fail_unless_equals_uint64(stat_u64(pc, "networks-loaded"), 0);
  fail_unless_equals_uint64(stat_u64(pc, "instance-networks-made"), made);
  gst_object_unref(pc);
  gst_object_unref(pa);
  gst_harness_teardown(a);
  gst_harness_teardown(c);
  // Everyone left: the next element loads a new network.
  GstHarness *d = harness("posepaf instance=leave", g_p3.cols, g_p3.rows);
  gst_buffer_unref(gst_harness_push_and_pull(d, pose_test_bgr_buffer(g_p3)));
  GstElement *pd = paf_of(d);
  fail_unless_equals_uint64(stat_u64(pd, "networks-loaded"), 1);
  fail_unless_equals_uint64(stat_u64(pd, "instance-networks-made"), made + 1);
  gst_object_unref(pd);
  gst_harness_teardown(d);
}
GST_END_TEST;

// A live stream (the harness answers LATENCY queries as live) pushing faster
// than the network runs: only its newest frame waits, the others are dropped,
// counted and posted as QoS; every frame is either pushed on or counted.
GST_START_TEST(test_live_stream_drops_frames_instead_of_queueing) {
  GstHarness *h = harness("posepaf instance=flood", g_p3.cols, g_p3.rows);
  GstElement *paf = paf_of(h);
  GstBus *bus = gst_bus_new();
  gst_element_set_bus(paf, bus);
  gst_buffer_unref(gst_harness_push_and_pull(h, pose_test_bgr_buffer(g_p3)));  // warm
  const int kFrames = 30;
  for (int i = 0; i < kFrames; ++i) {
    GstBuffer *b = pose_test_bgr_buffer(g_p3);
    GST_BUFFER_PTS(b) = (i + 1) * 40 * GST_MSECOND;
    GST_BUFFER_DURATION(b) = 40 * GST_MSECOND;
    fail_unless_equals_int(gst_harness_push(h, b), GST_FLOW_OK);
  }
  // EOS waits for every frame before it.
  fail_unless(gst_harness_push_event(h, gst_event_new_eos()));
  const guint64 processed = stat_u64(paf, "frames-processed");
  const guint64 dropped = stat_u64(paf, "frames-dropped-deadline");
  fail_unless_equals_uint64(stat_u64(paf, "frames-in"), kFrames + 1);
  fail_unless_equals_uint64(processed + dropped, kFrames + 1);
  fail_unless(dropped > 0, "30 frames pushed at once, none dropped");
  fail_unless_equals_uint64(gst_harness_buffers_in_queue(h), processed - 1);
  guint qos = 0;
  while (GstMessage *m = gst_bus_pop_filtered(bus, GST_MESSAGE_QOS)) {
    GstFormat format;
    guint64 proc = 0, drop = 0;
    gst_message_parse_qos_stats(m, &format, &proc, &drop);
    fail_unless_equals_int(format, GST_FORMAT_BUFFERS);
    ++qos;
    fail_unless_equals_uint64(drop, qos);
    gst_message_unref(m);
  }
  fail_unless_equals_uint64(qos, dropped);
  gst_element_set_bus(paf, nullptr);
  gst_object_unref(bus);
  gst_object_unref(paf);
  gst_harness_teardown(h);
}
GST_END_TEST;

// A steady run posts one LATENCY message, or two (issue 23, item 4: one
// every 4 frames before); never more than one per 30 frames.
GST_START_TEST(test_steady_run_posts_few_latency_messages) {
  for (const char *extra : {"parallel-frames=1", "parallel-frames=2"}) {
    const std::string launch = "posepaf net-width=432 model-file=" + tiny_caffe() + " " + extra;
    GstHarness *h = harness(launch, 320, 240);
    GstElement *paf = paf_of(h);
    GstBus *bus = gst_bus_new();
    gst_element_set_bus(paf, bus);
    cv::Mat frame(240, 320, CV_8UC3, cv::Scalar(200, 100, 50));
    const int kFrames = 150;
    for (int i = 0; i < kFrames; ++i)
      gst_buffer_unref(gst_harness_push_and_pull(h, pose_test_bgr_buffer(frame)));
    guint messages = 0;
    while (GstMessage *m = gst_bus_pop_filtered(bus, GST_MESSAGE_LATENCY)) {
      ++messages;
      gst_message_unref(m);
    }
    fail_unless(messages >= 1, "%s: no LATENCY message at all", extra);
    fail_unless(messages <= 2, "%s: %u LATENCY messages in %d steady frames", extra, messages,
                kFrames);
    fail_unless_equals_uint64(stat_u64(paf, "frames-inferred"), kFrames);
    gst_element_set_bus(paf, nullptr);
    gst_object_unref(bus);
    gst_object_unref(paf);
    gst_harness_teardown(h);
  }
}
GST_END_TEST;

// Issue 26, item 9: a frame size the network refuses, with frames in
// parallel. The source retries negotiation (2 to 8 times measured); the
// error is posted once, and the pipeline goes to NULL every time. Repeated
// (the hang was seen once in 75 runs; gst-launch-1.0 1.22 itself loses an
// error posted before its main loop runs, so this drives the bus directly).
static void run_refused_size(const std::string &paf, int runs) {
  for (int i = 0; i < runs; ++i) {
    const std::string launch = "videotestsrc num-buffers=2 ! video/x-raw,width=4096,height=1 ! " +
                               paf + " name=paf ! poseparse ! fakesink";
    GstElement *pipe = gst_parse_launch(launch.c_str(), nullptr);
    fail_unless(pipe != nullptr);
    GstBus *bus = gst_element_get_bus(pipe);
    gst_element_set_state(pipe, GST_STATE_PLAYING);
    GstMessage *msg = gst_bus_timed_pop_filtered(
        bus, 30 * GST_SECOND, static_cast<GstMessageType>(GST_MESSAGE_ERROR | GST_MESSAGE_EOS));
    fail_unless(msg != nullptr, "run %d: neither ERROR nor EOS in 30 s", i);
    fail_unless_equals_int(GST_MESSAGE_TYPE(msg), GST_MESSAGE_ERROR);
    expect_contains(error_text(msg), "over the limit");
    gst_message_unref(msg);
    fail_unless_equals_int(gst_element_set_state(pipe, GST_STATE_NULL), GST_STATE_CHANGE_SUCCESS);
    // Everything posted until the streaming thread stopped is on the bus now.
    int more = 0;
    while ((msg = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR))) {
      if (std::strcmp(GST_OBJECT_NAME(GST_MESSAGE_SRC(msg)), "paf") == 0) ++more;
      gst_message_unref(msg);
    }
    fail_unless_equals_int(more, 0);
    gst_object_unref(bus);
    gst_object_unref(pipe);
  }
}

GST_START_TEST(test_refused_frame_size_error_posted_once_and_the_pipeline_stops) {
  run_refused_size("posepaf parallel-frames=2 model-file=" + tiny_caffe(), 25);
  run_refused_size("posepaf parallel-frames=1 model-file=" + tiny_caffe(), 10);
}
GST_END_TEST;

GST_START_TEST(test_refused_frame_size_default_model) {
  run_refused_size("posepaf", 3);  // parallel-frames auto: 2 on oneDNN
}
GST_END_TEST;

static std::string model_cases_missing() {
  const std::string data = pose_test_shared_data_dir();
  if (data.empty()) return "shared data (../shared/data/images) not found";
  GstElement *e = gst_element_factory_make("posepaf", nullptr);
  gchar *m = nullptr;
  g_object_get(e, "model-file", &m, nullptr);
  const bool have = m && g_file_test(m, G_FILE_TEST_EXISTS);
  g_free(m);
  gst_object_unref(e);
  if (!have) return "default model not found; run scripts/fetch-model.sh";
  g_p3 = cv::imread(data + "/images/tfpose-p3.jpg", cv::IMREAD_COLOR);
  if (g_p3.empty()) return "cannot read tfpose-p3.jpg";
  return {};
}

int main(int argc, char **argv) {
  gst_check_init(&argc, &argv);
  const std::string missing = model_cases_missing();
  char templ[] = "/tmp/gst-pose-test-instance-XXXXXX";
  const char *d = mkdtemp(templ);
  g_tmp = d ? d : "/tmp";
  Suite *s = suite_create("posepaf-instance");
  TCase *tiny = tcase_create("tiny");
  tcase_set_timeout(tiny, 300);
  tcase_add_test(tiny, test_steady_run_posts_few_latency_messages);
  tcase_add_test(tiny, test_refused_frame_size_error_posted_once_and_the_pipeline_stops);
  suite_add_tcase(s, tiny);
  if (missing.empty()) {
    TCase *model = tcase_create("model");
    tcase_set_timeout(model, 300);
    tcase_add_test(model, test_shared_instance_matches_an_unshared_element);
    tcase_add_test(model, test_conflicting_settings_are_an_error_naming_both);
    tcase_add_test(model, test_leaving_the_instance_and_the_last_one_out);
    tcase_add_test(model, test_live_stream_drops_frames_instead_of_queueing);
    tcase_add_test(model, test_refused_frame_size_default_model);
    suite_add_tcase(s, model);
  }
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  const int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  std::error_code ec;
  if (d) std::filesystem::remove_all(g_tmp, ec);
  if (failed != 0) return 1;
  if (!missing.empty()) {
    g_print("SKIP: the model cases (%s); the tiny cases passed\n", missing.c_str());
    return 77;
  }
  return 0;
}
