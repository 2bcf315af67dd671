// Hostile input (issue 17, issue 15 item 6): one test per cause that a probe
// found crashing, hanging or giving a silent wrong result, so each stays
// fixed. JSON readers (deep nesting, trailing content, numbers out of range),
// poseimport of files that are not JSON lines, posepaf's derived network
// size, flushing seeks with inference-interval and READY-only properties in
// PLAYING, and poseparse's property ranges.
// C++ and OpenCV headers first: gstcheck.h defines fail(), which std::ios has.
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "pose/io/json_scan.h"
#include "pose/net/model_presets.h"
#include "pose/net/multiscale.h"
#include "pose/net/graph.h"
#include "pose/net/openvino_ir.h"
#include "pose/parse/parse.h"
#include "pose/io/regular_file.h"
#include "pose/net/preprocess.h"
#include "pose_test_paths.h"
#include "pose_test_tempdir.h"

#include <sys/stat.h>
#include <sys/wait.h>

#include <glib/gstdio.h>
#include <gst/app/gstappsink.h>
#include <gst/check/gstcheck.h>
#include <gst/check/gstharness.h>
#include <gst/pose/pose_json.h>
#include <gst/pose/pose_meta.h>
#include <gst/pose/pose_tensor_meta.h>
#include <gst/video/video.h>
#include "pose_test_buffers.h"  // after gstcheck.h, whose macros other headers must not see

namespace {

std::string g_data_dir;
std::string g_model;  // empty: the element tests that need it are skipped

std::string nested(int levels) {
  return "{\"frame\":0,\"x\":" + std::string(levels, '[') + std::string(levels, ']') + "}";
}

// A valid one-person frame whose keypoint 0 x is `x` (text, so any number).
std::string frame_with_x(const std::string &x, const std::string &extra = "") {
  std::string kps = "[" + x + ",10,0.9]";
  for (int k = 1; k < 18; ++k) kps += ",[0,0,0]";
  return "{\"frame\":0,\"pts\":null,\"width\":64,\"height\":48,\"layout\":\"coco-18\"" + extra +
         ",\"people\":[{\"id\":0,\"score\":1,\"keypoints\":[" + kps + "]}]}";
}

// The error message of reading `json` as a gst-pose frame (line 7); "" if it
// was accepted.
std::string json_error(const std::string &json) {
  GstBuffer *b = gst_buffer_new();
  GError *err = nullptr;
  GstPoseMeta *m = gst_buffer_add_pose_meta_from_json(b, json.c_str(), 7, nullptr, nullptr, &err);
  std::string msg = m ? "" : (err ? err->message : "(no message)");
  fail_unless(m != nullptr || gst_buffer_get_pose_meta(b) == nullptr, "a failed read left a meta");
  g_clear_error(&err);
  gst_buffer_unref(b);
  return msg;
}

std::string openpose_error(const std::string &json) {
  GstBuffer *b = gst_buffer_new();
  GError *err = nullptr;
  GstPoseMeta *m =
      gst_buffer_add_pose_meta_from_openpose_json(b, json.c_str(), nullptr, 64, 48, &err);
  std::string msg = m ? "" : (err ? err->message : "(no message)");
  g_clear_error(&err);
  gst_buffer_unref(b);
  return msg;
}

void expect_contains(const std::string &text, const std::string &needle) {
  fail_unless(text.find(needle) != std::string::npos, "\"%s\" not in \"%s\"", needle.c_str(),
              text.c_str());
}

std::string openpose_person(const std::string &id) {
  std::string kps;
  for (int k = 0; k < 18; ++k) kps += std::string(k ? "," : "") + "10,20,0.5";
  return "{\"version\":1.3,\"people\":[{\"person_id\":[" + id + "],\"pose_keypoints_2d\":[" + kps +
         "]}]}";
}

}  // namespace

// ---- JSON readers ----------------------------------------------------------

GST_START_TEST(test_scan_structure) {
  fail_unless(pose::scan_json_structure("{\"a\":[1,2,{\"b\":\"]]}\\\"\"}]}").ok);
  fail_unless(pose::scan_json_structure(" [1] \n").ok);
  fail_unless(pose::scan_json_structure(std::string(64, '[') + std::string(64, ']')).ok);
  auto deep = pose::scan_json_structure(std::string(65, '[') + std::string(65, ']'));
  fail_if(deep.ok);
  expect_contains(deep.error, "line 1, column 65: nesting deeper than 64 levels");
  auto two = pose::scan_json_structure("{}\n {}");
  fail_if(two.ok);
  expect_contains(two.error, "line 2, column 2: unexpected content after the JSON value");
  fail_if(pose::scan_json_structure("1 2").ok);
  fail_if(pose::scan_json_structure("[}").ok);
  fail_if(pose::scan_json_structure("]").ok);
  fail_if(pose::scan_json_structure(std::string("[1,\0]", 5)).ok);
  auto empty = pose::scan_json_structure(" \n ");
  fail_if(empty.ok);
  expect_contains(empty.error, "the text is empty");
}
GST_END_TEST;

GST_START_TEST(test_deep_nesting_is_an_error) {
  // 80,000 levels crashed json-glib (stack overflow) before the pre-scan.
  const std::string deep = nested(80000);
  std::string msg = json_error(deep);
  expect_contains(msg, "line 7: invalid JSON: column 79: nesting deeper than 64 levels");
  msg = openpose_error("{\"people\":" + std::string(80000, '[') + std::string(80000, ']') + "}");
  expect_contains(msg, "nesting deeper than 64 levels");
}
GST_END_TEST;

GST_START_TEST(test_trailing_content_is_an_error) {
  const std::string one = frame_with_x("5");
  {
    // Held in a named string: the check macro keeps the pointer past the statement.
    const std::string e = json_error(one);
    fail_unless(e.empty(), "expected no error, got: %s", e.c_str());
  }
  // Two objects on one line: json-glib kept the first and dropped the second.
  expect_contains(json_error(one + one), "line 7: invalid JSON: column");
  expect_contains(json_error(one + one), "unexpected content after the JSON value");
  expect_contains(json_error(one + " x"), "unexpected content after the JSON value");
  expect_contains(openpose_error(openpose_person("1") + "{}"), "unexpected content");
}
GST_END_TEST;

GST_START_TEST(test_numbers_out_of_range_are_errors) {
  // 1e39 overflows a float (it became a visible keypoint at x=0).
  for (const char *x : {"1e39", "1e308", "-1e39", "16777217"}) {
    const std::string msg = json_error(frame_with_x(x));
    expect_contains(msg, "line 7: \"people[0].keypoints[0][0]\" is ");
    expect_contains(msg, "outside the range");
  }
  {
    // Held in a named string: the check macro keeps the pointer past the statement.
    const std::string e = json_error(frame_with_x("16777216"));
    fail_unless(e.empty(), "expected no error, got: %s", e.c_str());
  }
  {
    // Held in a named string: the check macro keeps the pointer past the statement.
    const std::string e = json_error(frame_with_x("-3.5"));
    fail_unless(e.empty(), "expected no error, got: %s", e.c_str());
  }
  // "width": 0 and negative or huge sizes.
  std::string zero = frame_with_x("5");
  zero.replace(zero.find("\"width\":64"), 10, "\"width\":0");
  expect_contains(json_error(zero), "line 7: \"width\" is 0, out of range [1, 16777216]");
  std::string neg_h = frame_with_x("5");
  neg_h.replace(neg_h.find("\"height\":48"), 11, "\"height\":-48");
  expect_contains(json_error(neg_h), "\"height\" is -48, out of range");
  // The score, the box and the id are numbers read too.
  std::string score = frame_with_x("5");
  score.replace(score.find("\"score\":1"), 9, "\"score\":1e300");
  expect_contains(json_error(score), "\"people[0].score\" is 1e+300");
  std::string box = frame_with_x("5");
  box.replace(box.find("\"score\":1"), 9, "\"score\":1,\"bbox\":[0,0,-5,3]");
  expect_contains(json_error(box), "\"people[0].bbox\" has a negative width or height");
  std::string id = frame_with_x("5");
  id.replace(id.find("\"id\":0"), 6, "\"id\":1099511627776");
  expect_contains(json_error(id), "\"id\" is 1099511627776, out of range");
}
GST_END_TEST;

GST_START_TEST(test_openpose_values_checked) {
  {
    // Held in a named string: the check macro keeps the pointer past the statement.
    const std::string e = openpose_error(openpose_person("3"));
    fail_unless(e.empty(), "expected no error, got: %s", e.c_str());
  }
  {
    // Held in a named string: the check macro keeps the pointer past the statement.
    const std::string e = openpose_error(openpose_person("-1"));
    fail_unless(e.empty(), "expected no error, got: %s", e.c_str());
  }
  // 2^40 became id 0.
  expect_contains(openpose_error(openpose_person("1099511627776")),
                  "\"people[0].person_id\" is 1099511627776, out of range [-1, 2147483647]");
  expect_contains(openpose_error(openpose_person("-2")), "out of range");
  std::string big = openpose_person("1");
  big.replace(big.find("10,20,0.5"), 9, "1e39,20,0.5");
  expect_contains(openpose_error(big), "\"people[0].pose_keypoints_2d[0]\" is ");
  expect_contains(openpose_error(""), "the text is empty");
}
GST_END_TEST;

// ---- poseimport -------------------------------------------------------------

namespace {

struct ImportRun {
  bool error = false;
  std::string error_text;
  std::vector<std::string> warnings;
  std::vector<guint> people;  // per output frame, -1u for no meta
};

// videotestsrc num-buffers=n ! poseimport <props> ! appsink
ImportRun run_import(const std::string &props, int n) {
  const std::string desc = "videotestsrc num-buffers=" + std::to_string(n) +
                           " ! video/x-raw,format=RGBA,width=64,height=48,framerate=10/1 ! "
                           "poseimport " +
                           props + " ! appsink name=sink sync=false";
  GError *err = nullptr;
  GstElement *pipe = gst_parse_launch(desc.c_str(), &err);
  fail_unless(pipe && !err, "%s", err ? err->message : "");
  GstElement *sink = gst_bin_get_by_name(GST_BIN(pipe), "sink");
  GstBus *bus = gst_element_get_bus(pipe);
  ImportRun r;
  gst_element_set_state(pipe, GST_STATE_PLAYING);
  for (;;) {
    GstSample *s = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 10 * GST_MSECOND);
    if (s) {
      GstPoseMeta *m = gst_buffer_get_pose_meta(gst_sample_get_buffer(s));
      r.people.push_back(m ? gst_pose_meta_get_n_people(m) : G_MAXUINT);
      gst_sample_unref(s);
      continue;
    }
    GstMessage *msg = gst_bus_pop_filtered(
        bus,
        static_cast<GstMessageType>(GST_MESSAGE_ERROR | GST_MESSAGE_WARNING | GST_MESSAGE_EOS));
    if (!msg) continue;
    const GstMessageType type = GST_MESSAGE_TYPE(msg);
    if (type != GST_MESSAGE_EOS) {
      GError *e = nullptr;
      gchar *dbg = nullptr;
      if (type == GST_MESSAGE_ERROR)
        gst_message_parse_error(msg, &e, &dbg);
      else
        gst_message_parse_warning(msg, &e, &dbg);
      const std::string text = std::string(e->message) + " | " + (dbg ? dbg : "");
      if (type == GST_MESSAGE_ERROR) {
        r.error = true;
        r.error_text = text;
      } else {
        r.warnings.push_back(text);
      }
      g_error_free(e);
      g_free(dbg);
    }
    gst_message_unref(msg);
    if (type != GST_MESSAGE_WARNING) break;
  }
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(bus);
  gst_object_unref(sink);
  gst_object_unref(pipe);
  return r;
}

void write_file(const std::string &path, const std::string &bytes) {
  fail_unless(
      g_file_set_contents(path.c_str(), bytes.data(), static_cast<gssize>(bytes.size()), nullptr));
}

}  // namespace

GST_START_TEST(test_import_deep_nesting) {
  PoseTestTempDir dir;
  const std::string path = dir.file("deep.jsonl");
  write_file(path, frame_with_x("5") + "\n" + nested(80000) + "\n");
  ImportRun r = run_import("location=" + path, 2);
  fail_unless(r.error, "deep nesting was accepted");
  expect_contains(r.error_text, path);
  expect_contains(r.error_text, "line 2: invalid JSON: column 79: nesting deeper than 64 levels");

  // The same in an OpenPose directory.
  const std::string op = dir.file("op");
  fail_unless(g_mkdir(op.c_str(), 0755) == 0);
  write_file(op + "/000000000000_keypoints.json",
             "{\"people\":" + std::string(80000, '[') + std::string(80000, ']') + "}");
  r = run_import("format=openpose location=" + op, 1);
  fail_unless(r.error, "deep OpenPose file was accepted");
  expect_contains(r.error_text, "000000000000_keypoints.json");
  expect_contains(r.error_text, "nesting deeper than 64 levels");
}
GST_END_TEST;

GST_START_TEST(test_import_of_files_that_are_not_json) {
  PoseTestTempDir dir;
  // A binary file (an MP4 begins with a size word holding NUL bytes): it was
  // "read" as no frames, with no error.
  const std::string bin = dir.file("video.mp4");
  write_file(bin, std::string("\0\0\0\x20"
                              "ftypisom\0\0\x02\0",
                              16) +
                      "\n\x01\x02");
  ImportRun r = run_import("location=" + bin, 1);
  fail_unless(r.error, "a binary file was imported");
  expect_contains(r.error_text, "\"" + bin + "\" is not a JSON-lines file");
  expect_contains(r.error_text, "line 1 holds a NUL byte");
  // An empty file.
  const std::string empty = dir.file("empty.jsonl");
  write_file(empty, "");
  r = run_import("location=" + empty, 1);
  fail_unless(r.error, "an empty file was imported");
  expect_contains(r.error_text, "\"" + empty + "\" holds no pose frames");
  expect_contains(r.error_text, "the file is empty");
  // A text file that is not JSON: the first line is named.
  const std::string text = dir.file("notes.txt");
  write_file(text, "hello\nworld\n");
  r = run_import("location=" + text, 1);
  fail_unless(r.error);
  expect_contains(r.error_text, text);
  expect_contains(r.error_text, "line 1: invalid JSON");
}
GST_END_TEST;

GST_START_TEST(test_import_truncated_last_line) {
  PoseTestTempDir dir;
  // Two whole frames and a third cut mid-line (the writer was killed): the
  // cut is reported, frames 0 and 1 still attach.
  const std::string path = dir.file("cut.jsonl");
  std::string f0 = frame_with_x("5"), f1 = frame_with_x("6"), f2 = frame_with_x("7");
  f1.replace(f1.find("\"frame\":0"), 9, "\"frame\":1");
  f2.replace(f2.find("\"frame\":0"), 9, "\"frame\":2");
  write_file(path, f0 + "\n" + f1 + "\n" + f2.substr(0, f2.size() / 2));
  ImportRun r = run_import("location=" + path, 3);
  fail_if(r.error, "%s", r.error_text.c_str());
  fail_unless_equals_int(r.warnings.size(), 1);
  expect_contains(r.warnings[0], "The last line of \"" + path + "\" is cut off");
  expect_contains(r.warnings[0], "line 3: invalid JSON");
  expect_contains(r.warnings[0], "the 2 frames before it are attached");
  fail_unless_equals_int(r.people.size(), 3);
  fail_unless_equals_int(r.people[0], 1);
  fail_unless_equals_int(r.people[1], 1);
  fail_unless_equals_int(r.people[2], G_MAXUINT);  // nothing for the cut frame
  // A broken line that is not the last is still an error.
  write_file(path, f0 + "\n" + f2.substr(0, f2.size() / 2) + "\n" + f1 + "\n");
  r = run_import("location=" + path, 3);
  fail_unless(r.error);
  expect_contains(r.error_text, "line 2: invalid JSON");
}
GST_END_TEST;

// ---- posepaf -------------------------------------------------------------------

namespace {

// The first ERROR of a pipeline (within 60 s), or "".
std::string pipeline_error(const std::string &desc, GstClockTime wait = 60 * GST_SECOND) {
  GError *err = nullptr;
  GstElement *pipe = gst_parse_launch(desc.c_str(), &err);
  fail_unless(pipe && !err, "%s", err ? err->message : "");
  gst_element_set_state(pipe, GST_STATE_PLAYING);
  GstBus *bus = gst_element_get_bus(pipe);
  GstMessage *msg = gst_bus_timed_pop_filtered(
      bus, wait, static_cast<GstMessageType>(GST_MESSAGE_ERROR | GST_MESSAGE_EOS));
  std::string text;
  if (msg && GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR) {
    GError *e = nullptr;
    gchar *dbg = nullptr;
    gst_message_parse_error(msg, &e, &dbg);
    text = std::string(e->message) + " | " + (dbg ? dbg : "");
    g_error_free(e);
    g_free(dbg);
  }
  fail_unless(msg != nullptr, "neither ERROR nor EOS within the wait: %s", desc.c_str());
  gst_message_unref(msg);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(bus);
  gst_object_unref(pipe);
  return text;
}

cv::Mat g_p3;  // three people (tfpose-p3.jpg)

// A harness around `launch` (one element: that element itself) fed BGR
// frames of tfpose-p3.jpg's size.
GstHarness *p3_harness(const char *launch) {
  GstHarness *h =
      std::strchr(launch, '!') ? gst_harness_new_parse(launch) : gst_harness_new(launch);
  gchar *caps = g_strdup_printf("video/x-raw,format=BGR,width=%d,height=%d,framerate=25/1",
                                g_p3.cols, g_p3.rows);
  gst_harness_set_src_caps_str(h, caps);
  g_free(caps);
  return h;
}

}  // namespace

GST_START_TEST(test_derived_net_size_is_bounded) {
  fail_unless(!g_model.empty());
  // net-width=-1 on a 1280x1 frame asked for a 471,040-wide network (RSS
  // past 12 GB); now negotiation fails with the reason.
  const std::string msg = pipeline_error(
      "videotestsrc num-buffers=1 ! video/x-raw,format=BGR,width=1280,height=1 ! posepaf "
      "net-width=-1 ! fakesink");
  expect_contains(msg, "The frame size does not fit the network settings");
  expect_contains(msg, "net-width -1 on a 1280x1 frame gives a network width of 471040");
  expect_contains(msg, "over the limit of 4096");
  // A 1x1280 frame at two scales: the base is 16 wide and its second scale
  // empty. It failed only at the first frame, blaming scale-number and
  // scale-gap; now negotiation fails naming the frame's shape (issue 26).
  const std::string narrow = pipeline_error(
      "videotestsrc num-buffers=1 ! video/x-raw,format=BGR,width=1,height=1280 ! posepaf "
      "net-width=-1 scale-number=2 scale-gap=0.25 ! fakesink");
  expect_contains(narrow, "The frame size does not fit the network settings");
  expect_contains(narrow, "because of the frame's aspect ratio");
  // The core's rule, at its edges.
  int w = 0, h = 0;
  std::string e;
  fail_unless(pose::resolve_net_size(-1, 368, 4096 * 100, 368 * 100, &w, &h, &e));
  fail_unless_equals_int(w, 4096);
  fail_if(pose::resolve_net_size(-1, 368, 4120, 368, &w, &h, &e));
  fail_if(pose::resolve_net_size(4112, 368, 640, 480, &w, &h, &e));
  fail_if(pose::resolve_net_size(432, 4112, 640, 480, &w, &h, &e));
}
GST_END_TEST;

GST_START_TEST(test_flush_resets_inference_interval) {
  fail_unless(!g_model.empty());
  // Frames skipped by inference-interval carried the people of the frame
  // before a flushing seek; after FLUSH_STOP the next frame is inferred.
  GstHarness *h = p3_harness("posepaf inference-interval=100 ! poseparse");
  const cv::Mat empty_scene(g_p3.rows, g_p3.cols, CV_8UC3, cv::Scalar(40, 40, 40));
  for (int i = 0; i < 2; ++i) {
    GstBuffer *out = gst_harness_push_and_pull(h, pose_test_bgr_buffer(g_p3));
    GstPoseMeta *m = gst_buffer_get_pose_meta(out);
    fail_unless(m != nullptr);
    fail_unless_equals_int(gst_pose_meta_get_n_people(m), 3);
    gst_buffer_unref(out);
  }
  // A flushing seek, as the harness sees it: FLUSH_START, FLUSH_STOP, SEGMENT.
  fail_unless(gst_harness_push_event(h, gst_event_new_flush_start()));
  fail_unless(gst_harness_push_event(h, gst_event_new_flush_stop(TRUE)));
  GstSegment seg;
  gst_segment_init(&seg, GST_FORMAT_TIME);
  fail_unless(gst_harness_push_event(h, gst_event_new_segment(&seg)));
  GstBuffer *out = gst_harness_push_and_pull(h, pose_test_bgr_buffer(empty_scene));
  GstPoseTensorMeta *t = gst_buffer_get_pose_tensor_meta(out);
  GstPoseMeta *m = gst_buffer_get_pose_meta(out);
  fail_unless(m != nullptr);
  if (t) fail_if(t->stale, "the first frame after the seek reused the pre-seek tensor");
  fail_unless_equals_int(gst_pose_meta_get_n_people(m), 0);
  gst_buffer_unref(out);
  // Within the new segment the interval applies again: stale, same people.
  out = gst_harness_push_and_pull(h, pose_test_bgr_buffer(g_p3));
  fail_unless_equals_int(gst_pose_meta_get_n_people(gst_buffer_get_pose_meta(out)), 0);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_ready_only_property_in_playing) {
  fail_unless(!g_model.empty());
  GstHarness *h = p3_harness("posepaf");
  GstBuffer *out = gst_harness_push_and_pull(h, pose_test_bgr_buffer(g_p3));
  const guint net_h = gst_buffer_get_pose_tensor_meta(out)->net_height;
  gst_buffer_unref(out);
  // net-height read back the new value while the network kept the old one.
  GstBus *bus = gst_bus_new();
  gst_element_set_bus(h->element, bus);
  g_object_set(h->element, "net-height", 512, nullptr);
  gint readback = 0;
  g_object_get(h->element, "net-height", &readback, nullptr);
  fail_unless_equals_int(readback, static_cast<gint>(net_h));
  GstMessage *msg = gst_bus_pop_filtered(bus, GST_MESSAGE_WARNING);
  fail_unless(msg != nullptr, "no warning for a READY-only property set in PLAYING");
  GError *e = nullptr;
  gst_message_parse_warning(msg, &e, nullptr);
  expect_contains(e->message, "\"net-height\" cannot change while the element is running");
  g_error_free(e);
  gst_message_unref(msg);
  out = gst_harness_push_and_pull(h, pose_test_bgr_buffer(g_p3));
  fail_unless_equals_int(gst_buffer_get_pose_tensor_meta(out)->net_height, net_h);
  gst_buffer_unref(out);
  // The flag says so, and a mutable-in-PLAYING property still changes.
  GParamSpec *ps = g_object_class_find_property(G_OBJECT_GET_CLASS(h->element), "net-height");
  fail_unless(ps->flags & GST_PARAM_MUTABLE_READY);
  g_object_set(h->element, "inference-interval", 2u, nullptr);
  guint interval = 0;
  g_object_get(h->element, "inference-interval", &interval, nullptr);
  fail_unless_equals_int(interval, 2);
  gst_element_set_bus(h->element, nullptr);
  gst_object_unref(bus);
  gst_harness_teardown(h);
  // Stopped, the new value is accepted and used.
  GstElement *paf = gst_element_factory_make("posepaf", nullptr);
  g_object_set(paf, "net-height", 512, nullptr);
  g_object_get(paf, "net-height", &readback, nullptr);
  fail_unless_equals_int(readback, 512);
  gst_object_unref(paf);
}
GST_END_TEST;

// ---- poseparse -------------------------------------------------------------------

GST_START_TEST(test_poseparse_ranges_match_the_core) {
  GstElement *parse = gst_element_factory_make("poseparse", nullptr);
  fail_unless(parse != nullptr);
  GParamSpec *rr = g_object_class_find_property(G_OBJECT_GET_CLASS(parse), "refine-radius");
  fail_unless_equals_int(G_PARAM_SPEC_INT(rr)->maximum, pose::kMaxRefineRadius);
  gst_object_unref(parse);
  if (g_model.empty()) return;
  // max-peaks=0 (no limit) and refine-radius at the top of its range run on a
  // frame (9..16 passed the property system and failed the first frame).
  GstHarness *h = p3_harness("posepaf ! poseparse max-peaks=0 refine-radius=8");
  GstBuffer *out = gst_harness_push_and_pull(h, pose_test_bgr_buffer(g_p3));
  fail_unless(out != nullptr);
  GstPoseMeta *m = gst_buffer_get_pose_meta(out);
  fail_unless(m != nullptr);
  fail_unless_equals_int(gst_pose_meta_get_n_people(m), 3);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

// ---- issue 26: the number grammar, integer ranges, BOM, special files ------

// RFC 8259's number grammar, in every reader: json-glib read "0x10" as 16 and
// "00" as 0. Each class member is tried where a frame, an id and a keypoint
// are read, so a sibling of one case is found too.
GST_START_TEST(test_json_number_grammar) {
  const char *not_numbers[] = {"0x10", "00", "01",  "-01", "+1",  ".5",  "1.",   "1.e3", "1e",
                               "1e+",  "-",  "--1", "0x",  "1_0", "0b1", "1e3x", "1.5.2"};
  for (const char *n : not_numbers) {
    std::string frame = frame_with_x("5");
    frame.replace(frame.find("\"frame\":0"), 9, std::string("\"frame\":") + n);
    expect_contains(json_error(frame), std::string("\"") + n + "\" is not a JSON number");
    expect_contains(json_error(frame_with_x(n)), std::string("\"") + n + "\" is not a JSON number");
    expect_contains(openpose_error(openpose_person(n)), "is not a JSON number");
  }
  // Bare words, comments and single quotes are not JSON either.
  for (const char *v : {"Infinity", "NaN", "nul", "True", "'a'", "/*c*/1", "#1"})
    expect_contains(json_error(frame_with_x(v)), "is not a JSON value");
  // What RFC 8259 allows still reads, with its value.
  for (const char *x : {"0", "-0", "5", "-3.5", "1e2", "1E+2", "2.5e-1", "0.0"}) {
    const std::string e = json_error(frame_with_x(x));
    fail_unless(e.empty(), "%s: %s", x, e.c_str());
  }
  // Inside strings: raw control characters and escapes JSON does not have.
  expect_contains(json_error(frame_with_x("5", ",\"source\":\"a\tb\"")),
                  "control character 9 inside a string");
  expect_contains(json_error(frame_with_x("5", ",\"source\":\"a\\qb\"")),
                  "'\\q' is not a JSON escape");
  expect_contains(json_error(frame_with_x("5", ",\"source\":\"\\u12\"")),
                  "\\u must be followed by four hex digits");
}
GST_END_TEST;

// Integers beyond 64 bits: json-glib saturated them (an image id of 2^63 came
// out as -2^63, frame 2^64+5 as -1). The error names the literal, and each
// member's own range names the real value.
GST_START_TEST(test_json_integer_ranges) {
  const char *huge[] = {"9223372036854775808", "-9223372036854775809", "18446744073709551621",
                        "100000000000000000000000000000"};
  for (const char *n : huge) {
    for (const char *member : {"\"frame\":0", "\"pts\":null", "\"width\":64"}) {
      std::string frame = frame_with_x("5");
      const std::string key = std::string(member).substr(0, std::string(member).find(':') + 1);
      frame.replace(frame.find(member), std::strlen(member), key + n);
      const std::string e = json_error(frame);
      expect_contains(e, std::string("integer \"") + n + "\" is out of range");
    }
    std::string id = frame_with_x("5");
    id.replace(id.find("\"id\":0"), 6, std::string("\"id\":") + n);
    expect_contains(json_error(id), std::string("integer \"") + n + "\" is out of range");
    expect_contains(openpose_error(openpose_person(n)),
                    std::string("integer \"") + n + "\" is out of range");
  }
  // Within 64 bits, each member's range as what it becomes: the id is a gint.
  std::string id = frame_with_x("5");
  id.replace(id.find("\"id\":0"), 6, "\"id\":2147483648");
  expect_contains(json_error(id), "\"id\" is 2147483648, out of range [-2147483648, 2147483647]");
  std::string frame = frame_with_x("5");
  frame.replace(frame.find("\"frame\":0"), 9, "\"frame\":-1");
  expect_contains(json_error(frame), "\"frame\" is -1, out of range [0, 9223372036854775807]");
  frame = frame_with_x("5");
  frame.replace(frame.find("\"frame\":0"), 9, "\"frame\":9223372036854775807");
  {
    const std::string e = json_error(frame);
    fail_unless(e.empty(), "the largest frame was refused: %s", e.c_str());
  }
  // A custom layout's pair index names its value too.
  std::string custom =
      "{\"frame\":0,\"width\":8,\"height\":8,\"layout\":\"two\",\"keypoint_names\":"
      "[\"a\",\"b\"],\"pairs\":[[0,7]],\"people\":[]}";
  expect_contains(json_error(custom), "\"pairs\" index 7 is out of range [0, 1]");
}
GST_END_TEST;

GST_START_TEST(test_json_bom_is_named) {
  const std::string bom = "\xEF\xBB\xBF";
  expect_contains(json_error(bom + frame_with_x("5")), "UTF-8 byte order mark");
  expect_contains(openpose_error(bom + openpose_person("1")), "UTF-8 byte order mark");
  auto r = pose::scan_json_structure(bom + "{}");
  fail_if(r.ok);
  expect_contains(r.error, "line 1, column 1: the text starts with a UTF-8 byte order mark");
}
GST_END_TEST;

namespace {

// A file of each kind that is not a regular file, made in dir: what a user
// may name by mistake, and what reading must refuse by name at once.
struct SpecialFiles {
  std::string fifo, directory, device = "/dev/null";
  explicit SpecialFiles(PoseTestTempDir &dir) : fifo(dir.file("fifo")), directory(dir.file("d")) {
    fail_unless(mkfifo(fifo.c_str(), 0600) == 0);
    fail_unless(g_mkdir(directory.c_str(), 0755) == 0);
  }
};

}  // namespace

// Reading what a user names: never blocks, refuses what is not a regular file
// and says what it is. (A FIFO held posemeta's start() forever.)
GST_START_TEST(test_special_files_refused_by_name) {
  PoseTestTempDir dir;
  SpecialFiles special(dir);
  std::string text, error;
  fail_if(pose::read_regular_file(special.fifo, &text, &error));
  expect_contains(error, "\"" + special.fifo + "\" is a FIFO (named pipe), not a regular file");
  fail_if(pose::read_regular_file(special.directory, &text, &error));
  expect_contains(error, "is a directory, not a regular file");
  fail_if(pose::read_regular_file(special.device, &text, &error));
  expect_contains(error, "\"/dev/null\" is a character device, not a regular file");
  fail_if(pose::read_regular_file(dir.file("missing"), &text, &error));
  expect_contains(error, "No such file or directory");
  fail_if(pose::check_regular_file(special.fifo, &error));
  expect_contains(error, "FIFO");

  // poseimport, JSON lines: each kind is an error naming it.
  for (const std::string &path : {special.fifo, special.directory, special.device}) {
    ImportRun r = run_import("location=" + path, 1);
    fail_unless(r.error, "%s was imported", path.c_str());
    expect_contains(r.error_text, "\"" + path + "\" is ");
    expect_contains(r.error_text, "not a regular file");
  }
  // OpenPose import: a FIFO, or a folder, named like a keypoints file.
  const std::string op = dir.file("op");
  fail_unless(g_mkdir(op.c_str(), 0755) == 0);
  write_file(op + "/000000000000_keypoints.json", openpose_person("1"));
  const std::string fifo_entry = op + "/000000000001_keypoints.json";
  fail_unless(mkfifo(fifo_entry.c_str(), 0600) == 0);
  ImportRun r = run_import("format=openpose location=" + op, 2);
  fail_unless(r.error, "a FIFO in the OpenPose folder was read");
  expect_contains(r.error_text, "\"" + fifo_entry + "\" is a FIFO (named pipe)");
  g_unlink(fifo_entry.c_str());
  fail_unless(g_mkdir(fifo_entry.c_str(), 0755) == 0);
  r = run_import("format=openpose location=" + op, 2);
  fail_unless(r.error, "a folder named like a keypoints file was read");
  expect_contains(r.error_text, "\"" + fifo_entry + "\" is a directory");
}
GST_END_TEST;

// An OpenPose folder with nothing to import was a success with no people.
GST_START_TEST(test_openpose_folder_without_keypoint_files) {
  PoseTestTempDir dir;
  const std::string op = dir.file("op");
  fail_unless(g_mkdir(op.c_str(), 0755) == 0);
  ImportRun r = run_import("format=openpose location=" + op, 1);
  fail_unless(r.error, "an empty folder was imported");
  expect_contains(r.error_text, "No OpenPose keypoint files in \"" + op + "\"");
  expect_contains(r.error_text, "the folder is empty");
  write_file(op + "/notes.txt", "x");
  write_file(op + "/000000000000.json", openpose_person("1"));
  r = run_import("format=openpose location=" + op, 1);
  fail_unless(r.error, "a folder of other files was imported");
  expect_contains(r.error_text, "holds no file named *_keypoints.json");
  // One keypoints file: imported, its person attached.
  write_file(op + "/000000000000_keypoints.json", openpose_person("1"));
  r = run_import("format=openpose location=" + op, 1);
  fail_if(r.error, "%s", r.error_text.c_str());
  fail_unless(r.people.size() == 1 && r.people[0] == 1);
}
GST_END_TEST;

// A catalogued model file whose bytes differ from the catalogue's sha256 (2000
// bytes changed in the installed .bin gave rc 0 and no people) is refused,
// naming the file and what to run; the real files pass, and pass again from
// the cache.
GST_START_TEST(test_catalogued_model_checksum) {
  const std::string xml = pose::find_model_file(pose::default_model_preset().relative_path);
  if (xml.empty()) return;  // no models here: nothing to compare
  std::string error;
  fail_unless(pose::verify_catalogued_model(xml, "", &error), "%s", error.c_str());
  fail_unless(pose::verify_catalogued_model(xml, "", &error), "(cached) %s", error.c_str());
  PoseTestTempDir dir;
  const std::string rel = std::string(pose::default_model_preset().relative_path);
  const std::string copy_xml = dir.file(rel.c_str());
  const std::string copy_bin = copy_xml.substr(0, copy_xml.size() - 4) + ".bin";
  g_mkdir_with_parents(std::filesystem::path(copy_xml).parent_path().c_str(), 0755);
  std::string bytes;
  fail_unless(pose::read_regular_file(xml, &bytes, &error));
  write_file(copy_xml, bytes);
  fail_unless(pose::read_regular_file(xml.substr(0, xml.size() - 4) + ".bin", &bytes, &error));
  for (size_t i = 100000; i < 102000 && i < bytes.size(); ++i) bytes[i] = '\0';
  write_file(copy_bin, bytes);
  fail_if(pose::verify_catalogued_model(copy_xml, "", &error), "a damaged .bin passed");
  expect_contains(error, "model file \"" + copy_bin + "\" is damaged");
  expect_contains(error, "scripts/fetch-model.sh");
  expect_contains(error, "gst-pose-fetch-model");
  // A file the catalogue does not name is not checked.
  const std::string other = dir.file("mine.xml");
  write_file(other, "x");
  fail_unless(pose::verify_catalogued_model(other, "", &error));
  // The element: model=default from a models folder holding the damaged copy.
  const char *saved = g_getenv("GST_POSE_MODEL_DIR");
  const std::string saved_dir = saved ? saved : "";
  g_setenv("GST_POSE_MODEL_DIR", dir.path, TRUE);
  GstElement *pipe = gst_parse_launch("videotestsrc num-buffers=1 ! posepaf ! fakesink", nullptr);
  g_setenv("GST_POSE_MODEL_DIR", saved_dir.c_str(), TRUE);
  fail_unless(pipe != nullptr);
  fail_unless(gst_element_set_state(pipe, GST_STATE_PAUSED) == GST_STATE_CHANGE_FAILURE);
  GstBus *bus = gst_element_get_bus(pipe);
  GstMessage *msg = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR);
  fail_unless(msg != nullptr, "no error on the bus");
  GError *e = nullptr;
  gchar *dbg = nullptr;
  gst_message_parse_error(msg, &e, &dbg);
  expect_contains(dbg ? dbg : "", "is damaged or not the catalogued");
  expect_contains(dbg ? dbg : "", copy_bin);
  g_error_free(e);
  g_free(dbg);
  gst_message_unref(msg);
  gst_object_unref(bus);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(pipe);
}
GST_END_TEST;

// Weak messages: a scale under 16 pixels because the frame is 1 pixel wide
// named scale-number and scale-gap, which were not the cause.
GST_START_TEST(test_narrow_frame_scale_message) {
  std::string error;
  fail_unless(pose::scale_levels(16, 368, 2, 0.25, &error).empty());
  expect_contains(error, "because of the frame's aspect ratio");
  expect_contains(error, "set net-width");
  fail_unless(error.find("lower scale-number") == std::string::npos, "%s", error.c_str());
  fail_unless(pose::scale_levels(432, 368, 30, 0.1, &error).empty());
  expect_contains(error, "lower scale-number or scale-gap");
}
GST_END_TEST;

// An IR offset beyond 64 bits was reported as "not a list of integers".
GST_START_TEST(test_ir_offset_beyond_64_bits) {
  const std::string xml_path = pose::find_model_file(pose::default_model_preset().relative_path);
  if (xml_path.empty()) return;
  std::string xml, error;
  fail_unless(pose::read_regular_file(xml_path, &xml, &error));
  const size_t at = xml.find("offset=\"");
  fail_unless(at != std::string::npos);
  const size_t value = at + std::strlen("offset=\"");
  xml.replace(value, xml.find('"', value) - value, "18446744073709551615");
  pose::net::Graph graph;
  fail_if(pose::net::read_openvino_ir_from_memory(xml, std::vector<std::uint8_t>(16), "ir.xml",
                                                  "ir.bin", &graph, &error));
  expect_contains(error, "holds 18446744073709551615, beyond the 64-bit integer range");
}
GST_END_TEST;

namespace {

struct ScriptRun {
  int status = -1;
  std::string out;  // stdout and stderr
};

ScriptRun run_fetch_model(const std::vector<std::string> &args) {
  std::vector<const char *> argv = {"bash", GST_POSE_SOURCE_ROOT "/scripts/fetch-model.sh"};
  for (const std::string &a : args) argv.push_back(a.c_str());
  argv.push_back(nullptr);
  ScriptRun r;
  gchar *out = nullptr, *err = nullptr;
  gint status = 0;
  fail_unless(g_spawn_sync(nullptr, const_cast<gchar **>(argv.data()), nullptr, G_SPAWN_SEARCH_PATH,
                           nullptr, nullptr, &out, &err, &status, nullptr));
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = std::string(out ? out : "") + (err ? err : "");
  g_free(out);
  g_free(err);
  return r;
}

}  // namespace

// fetch-model's messages: an option without its value gave bash's "unbound
// variable"; a file with the wrong sha256 was "not found; downloading".
GST_START_TEST(test_fetch_model_messages) {
  for (const char *opt : {"--from", "--models-dir", "--catalogue"}) {
    const ScriptRun r = run_fetch_model({opt});
    fail_unless_equals_int(r.status, 2);
    expect_contains(r.out, std::string(opt) + " needs a value");
    fail_unless(r.out.find("unbound variable") == std::string::npos, "%s", r.out.c_str());
  }
  PoseTestTempDir dir;
  const std::string from = dir.file("from"), models = dir.file("models");
  g_mkdir_with_parents((from + "/m").c_str(), 0755);
  g_mkdir_with_parents((models + "/m").c_str(), 0755);
  write_file(from + "/m/a.bin", "not the catalogued bytes");
  write_file(models + "/m/a.bin", "damaged");
  // An optional file whose upstream cannot be fetched (no network needed).
  write_file(dir.file("catalogue.txt"),
             "m/a.bin " + std::string(64, '0') + " file:///nonexistent/a.bin\n");
  const ScriptRun r = run_fetch_model(
      {"--catalogue", dir.file("catalogue.txt"), "--from", from, "--models-dir", models});
  fail_unless_equals_int(r.status, 0);
  expect_contains(r.out, models + "/m/a.bin has the wrong sha256");
  expect_contains(r.out, from + "/m/a.bin has the wrong sha256; downloading");
  fail_unless(r.out.find("not found") == std::string::npos, "%s", r.out.c_str());
}
GST_END_TEST;

static Suite *hostile_suite() {
  Suite *s = suite_create("hostile-input");
  TCase *json = tcase_create("json");
  tcase_set_timeout(json, 300);
  suite_add_tcase(s, json);
  tcase_add_test(json, test_scan_structure);
  tcase_add_test(json, test_deep_nesting_is_an_error);
  tcase_add_test(json, test_trailing_content_is_an_error);
  tcase_add_test(json, test_numbers_out_of_range_are_errors);
  tcase_add_test(json, test_openpose_values_checked);
  tcase_add_test(json, test_import_deep_nesting);
  tcase_add_test(json, test_import_of_files_that_are_not_json);
  tcase_add_test(json, test_import_truncated_last_line);
  tcase_add_test(json, test_poseparse_ranges_match_the_core);
  tcase_add_test(json, test_json_number_grammar);
  tcase_add_test(json, test_json_integer_ranges);
  tcase_add_test(json, test_json_bom_is_named);
  tcase_add_test(json, test_special_files_refused_by_name);
  tcase_add_test(json, test_openpose_folder_without_keypoint_files);
  tcase_add_test(json, test_catalogued_model_checksum);
  tcase_add_test(json, test_narrow_frame_scale_message);
  tcase_add_test(json, test_ir_offset_beyond_64_bits);
  tcase_add_test(json, test_fetch_model_messages);
  if (!g_model.empty()) {
    TCase *net = tcase_create("network");
    tcase_set_timeout(net, 1200);
    suite_add_tcase(s, net);
    tcase_add_test(net, test_derived_net_size_is_bounded);
    tcase_add_test(net, test_flush_resets_inference_interval);
    tcase_add_test(net, test_ready_only_property_in_playing);
  }
  return s;
}

int main(int argc, char **argv) {
  gst_check_init(&argc, &argv);
  // The JSON tests need nothing; the element tests with a network need the
  // default model and tfpose-p3.jpg (they are left out, with a note, without).
  g_data_dir = pose_test_shared_data_dir();
  if (const char *missing = pose_test_missing_data_or_model()) {
    g_print("NOTE: %s: the posepaf tests are left out\n", missing);
  } else {
    g_p3 = cv::imread(g_data_dir + "/images/tfpose-p3.jpg", cv::IMREAD_COLOR);
    if (!g_p3.empty()) g_model = pose_test_default_model();
  }
  Suite *s = hostile_suite();
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  const int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed == 0 ? 0 : 1;
}
