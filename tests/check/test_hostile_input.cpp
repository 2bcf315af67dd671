// Hostile input (issue 17, issue 15 item 6): one test per cause that a probe
// found crashing, hanging or giving a silent wrong result, so each stays
// fixed. JSON readers (deep nesting, trailing content, numbers out of range),
// posemeta import of files that are not JSON lines, posepaf's derived network
// size, flushing seeks with inference-interval and READY-only properties in
// PLAYING, and poseparse's property ranges.
// C++ and OpenCV headers first: gstcheck.h defines fail(), which std::ios has.
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "pose/json_scan.h"
#include "pose/parse.h"
#include "pose/preprocess.h"
#include "pose_test_paths.h"
#include "pose_test_tempdir.h"

#include <glib/gstdio.h>
#include <gst/app/gstappsink.h>
#include <gst/check/gstcheck.h>
#include <gst/check/gstharness.h>
#include <gst/pose/pose_json.h>
#include <gst/pose/pose_meta.h>
#include <gst/pose/pose_tensor_meta.h>
#include <gst/video/video.h>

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

// ---- posemeta mode=import ----------------------------------------------------

namespace {

struct ImportRun {
  bool error = false;
  std::string error_text;
  std::vector<std::string> warnings;
  std::vector<guint> people;  // per output frame, -1u for no meta
};

// videotestsrc num-buffers=n ! posemeta mode=import <props> ! appsink
ImportRun run_import(const std::string &props, int n) {
  const std::string desc = "videotestsrc num-buffers=" + std::to_string(n) +
                           " ! video/x-raw,format=RGBA,width=64,height=48,framerate=10/1 ! "
                           "posemeta mode=import " +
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

GstBuffer *bgr_buffer(const cv::Mat &bgr) {
  GstVideoInfo info;
  gst_video_info_set_format(&info, GST_VIDEO_FORMAT_BGR, bgr.cols, bgr.rows);
  GstBuffer *buf = gst_buffer_new_allocate(nullptr, GST_VIDEO_INFO_SIZE(&info), nullptr);
  GstVideoFrame f;
  fail_unless(gst_video_frame_map(&f, &info, buf, GST_MAP_WRITE));
  bgr.copyTo(cv::Mat(bgr.rows, bgr.cols, CV_8UC3, GST_VIDEO_FRAME_PLANE_DATA(&f, 0),
                     GST_VIDEO_FRAME_PLANE_STRIDE(&f, 0)));
  gst_video_frame_unmap(&f);
  return buf;
}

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
    GstBuffer *out = gst_harness_push_and_pull(h, bgr_buffer(g_p3));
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
  GstBuffer *out = gst_harness_push_and_pull(h, bgr_buffer(empty_scene));
  GstPoseTensorMeta *t = gst_buffer_get_pose_tensor_meta(out);
  GstPoseMeta *m = gst_buffer_get_pose_meta(out);
  fail_unless(m != nullptr);
  if (t) fail_if(t->stale, "the first frame after the seek reused the pre-seek tensor");
  fail_unless_equals_int(gst_pose_meta_get_n_people(m), 0);
  gst_buffer_unref(out);
  // Within the new segment the interval applies again: stale, same people.
  out = gst_harness_push_and_pull(h, bgr_buffer(g_p3));
  fail_unless_equals_int(gst_pose_meta_get_n_people(gst_buffer_get_pose_meta(out)), 0);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_ready_only_property_in_playing) {
  fail_unless(!g_model.empty());
  GstHarness *h = p3_harness("posepaf");
  GstBuffer *out = gst_harness_push_and_pull(h, bgr_buffer(g_p3));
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
  out = gst_harness_push_and_pull(h, bgr_buffer(g_p3));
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
  GstBuffer *out = gst_harness_push_and_pull(h, bgr_buffer(g_p3));
  fail_unless(out != nullptr);
  GstPoseMeta *m = gst_buffer_get_pose_meta(out);
  fail_unless(m != nullptr);
  fail_unless_equals_int(gst_pose_meta_get_n_people(m), 3);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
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
