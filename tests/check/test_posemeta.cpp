// posemeta: export of N frames gives N JSON lines, poseimport -> posemeta
// round trip, OpenPose directory round trip, bus messages, clear errors for an
// unwritable location and malformed JSON (with the line number), and the
// deprecated mode=import (still attaching, with a warning naming poseimport).
// poseimport's own tests are in test_poseimport.cpp.
#include "pose/io/mqtt_publisher.h"
#include "pose_test_properties.h"
#include "pose_test_tempdir.h"
#include <gst/app/gstappsink.h>
#include <gst/app/gstappsrc.h>
#include <gst/check/gstcheck.h>
#include <gst/pose/pose_json.h>
#include <gst/pose/pose_meta.h>
#include <glib/gstdio.h>
#include <json-glib/json-glib.h>

#include <cstring>
#include <string>
#include <vector>

namespace {

constexpr int kWidth = 64, kHeight = 48;

std::vector<std::string> read_lines(const std::string &path) {
  gchar *contents = nullptr;
  fail_unless(g_file_get_contents(path.c_str(), &contents, nullptr, nullptr), "cannot read %s",
              path.c_str());
  std::vector<std::string> lines;
  gchar **parts = g_strsplit(contents, "\n", -1);
  for (guint i = 0; parts[i]; ++i)
    if (*parts[i]) lines.emplace_back(parts[i]);
  g_strfreev(parts);
  g_free(contents);
  return lines;
}

// Frame i has i % 3 people (so frame 0 has none, and is pushed without a
// meta), person j with keypoints 0..2 at (i + j + k/4, 10 + k).
GstBuffer *make_frame(int i) {
  GstBuffer *buf = gst_buffer_new_allocate(nullptr, kWidth * kHeight * 4, nullptr);
  gst_buffer_memset(buf, 0, 0, kWidth * kHeight * 4);
  GST_BUFFER_PTS(buf) = i * GST_SECOND / 10;
  GST_BUFFER_DURATION(buf) = GST_SECOND / 10;
  if (i % 3 == 0) return buf;
  GstPoseMeta *meta = gst_buffer_add_pose_meta_from_name(buf, "coco-18", kWidth, kHeight);
  for (int j = 0; j < i % 3; ++j) {
    guint p = gst_pose_meta_add_person(meta, j, 0.5f + j);
    for (guint k = 0; k < 3; ++k) {
      GstPoseKeypoint kp{i + j + k / 4.f, 10.f + k, 0.25f * (k + 1), TRUE};
      gst_pose_meta_set_keypoint(meta, p, k, &kp);
    }
    gst_pose_meta_update_person_bbox(meta, p);
  }
  return buf;
}

struct RunResult {
  bool error = false;
  std::string error_text;  // message and debug of the first ERROR
  std::vector<GstBuffer *> out;
  std::vector<GstStructure *> messages;  // copies of the "pose" messages
  std::vector<std::string> warnings;     // message | debug of each WARNING
  ~RunResult() {
    for (GstBuffer *b : out) gst_buffer_unref(b);
    for (GstStructure *s : messages) gst_structure_free(s);
  }
};

// appsrc (RGBA 64x48) ! <chain> ! appsink; pushes n frames from
// make_frame() (or bare frames if !with_meta), collects output and messages.
void run_chain(const std::string &chain, int n, bool with_meta, RunResult *r) {
  std::string desc =
      "appsrc name=src format=time caps=video/x-raw,format=RGBA,width=" + std::to_string(kWidth) +
      ",height=" + std::to_string(kHeight) + ",framerate=10/1 ! " + chain +
      " ! appsink name=sink sync=false";
  GError *err = nullptr;
  GstElement *pipe = gst_parse_launch(desc.c_str(), &err);
  fail_unless(pipe != nullptr && !err, "%s: %s", desc.c_str(), err ? err->message : "");
  GstElement *src = gst_bin_get_by_name(GST_BIN(pipe), "src");
  GstElement *sink = gst_bin_get_by_name(GST_BIN(pipe), "sink");
  GstBus *bus = gst_element_get_bus(pipe);
  if (gst_element_set_state(pipe, GST_STATE_PLAYING) != GST_STATE_CHANGE_FAILURE) {
    for (int i = 0; i < n; ++i) {
      GstBuffer *b = with_meta ? make_frame(i) : make_frame(0);
      if (!with_meta) GST_BUFFER_PTS(b) = i * GST_SECOND / 10;
      if (gst_app_src_push_buffer(GST_APP_SRC(src), b) != GST_FLOW_OK) break;
    }
    gst_app_src_end_of_stream(GST_APP_SRC(src));
  }
  // Drain the bus until EOS or ERROR; collect samples as they come.
  for (;;) {
    GstSample *sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 0);
    if (sample) {
      r->out.push_back(gst_buffer_ref(gst_sample_get_buffer(sample)));
      gst_sample_unref(sample);
      continue;
    }
    GstMessage *msg = gst_bus_timed_pop(bus, 100 * GST_MSECOND);
    if (!msg) {
      if (gst_app_sink_is_eos(GST_APP_SINK(sink))) break;
      continue;
    }
    const GstMessageType type = GST_MESSAGE_TYPE(msg);
    if (type == GST_MESSAGE_ELEMENT && gst_message_has_name(msg, "pose"))
      r->messages.push_back(gst_structure_copy(gst_message_get_structure(msg)));
    bool done = false;
    if (type == GST_MESSAGE_ERROR || type == GST_MESSAGE_WARNING) {
      GError *e = nullptr;
      gchar *dbg = nullptr;
      if (type == GST_MESSAGE_ERROR)
        gst_message_parse_error(msg, &e, &dbg);
      else
        gst_message_parse_warning(msg, &e, &dbg);
      const std::string text = std::string(e->message) + " | " + (dbg ? dbg : "");
      if (type == GST_MESSAGE_WARNING) {
        r->warnings.push_back(text);
      } else {
        r->error = true;
        r->error_text = text;
        done = true;
      }
      g_error_free(e);
      g_free(dbg);
    }
    if (type == GST_MESSAGE_EOS) done = true;
    gst_message_unref(msg);
    if (done) break;
  }
  while (GstSample *sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 0)) {
    r->out.push_back(gst_buffer_ref(gst_sample_get_buffer(sample)));
    gst_sample_unref(sample);
  }
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(bus);
  gst_object_unref(src);
  gst_object_unref(sink);
  gst_object_unref(pipe);
}

// appsrc ! posemeta name=pm <props> ! appsink
void run(const std::string &props, int n, bool with_meta, RunResult *r) {
  run_chain("posemeta name=pm " + props, n, with_meta, r);
}

}  // namespace

GST_START_TEST(test_export_n_frames_n_lines) {
  PoseTestTempDir dir;
  const std::string path = dir.file("out.jsonl");
  RunResult r;
  run("location=" + path, 10, true, &r);
  fail_if(r.error, "%s", r.error_text.c_str());
  fail_unless_equals_int(r.out.size(), 10);
  // The file is complete as soon as EOS has arrived (flushed, then closed).
  std::vector<std::string> lines = read_lines(path);
  fail_unless_equals_int(lines.size(), 10);
  for (int i = 0; i < 10; ++i) {
    GstBuffer *b = gst_buffer_new();
    guint64 frame = 99;
    GstClockTime pts = 0;
    GError *err = nullptr;
    GstPoseMeta *m =
        gst_buffer_add_pose_meta_from_json(b, lines[i].c_str(), i + 1, &frame, &pts, &err);
    fail_unless(m != nullptr, "line %d: %s", i + 1, err ? err->message : "");
    fail_unless_equals_uint64(frame, i);
    fail_unless_equals_uint64(pts, i * GST_SECOND / 10);
    // Frames without meta are written with an empty people list.
    fail_unless_equals_int(gst_pose_meta_get_n_people(m), i % 3);
    fail_unless_equals_int(gst_pose_meta_get_width(m), kWidth);
    fail_unless_equals_string(gst_pose_meta_get_layout_name(m), "coco-18");
    gst_buffer_unref(b);
  }
}
GST_END_TEST;

GST_START_TEST(test_import_export_round_trip) {
  PoseTestTempDir dir;
  const std::string first = dir.file("first.jsonl"), second = dir.file("second.jsonl");
  {
    RunResult r;
    run("location=" + first, 8, true, &r);
    fail_if(r.error, "%s", r.error_text.c_str());
  }
  // Import onto bare frames, check the attached metas, and export again.
  RunResult r;
  run_chain("poseimport location=" + first, 8, false, &r);
  fail_if(r.error, "%s", r.error_text.c_str());
  fail_unless_equals_int(r.out.size(), 8);
  for (int i = 0; i < 8; ++i) {
    GstPoseMeta *m = gst_buffer_get_pose_meta(r.out[i]);
    fail_unless(m != nullptr, "frame %d has no imported meta", i);
    fail_unless_equals_int(gst_pose_meta_get_n_people(m), i % 3);
    if (i % 3 == 0) continue;
    GstPoseKeypoint kp;
    fail_unless(gst_pose_meta_get_keypoint(m, 0, 1, &kp));
    fail_unless(kp.visible && kp.x == i + 0.25f && kp.y == 11.f && kp.confidence == 0.5f);
  }
  // Chain import ! export in one pipeline: the same text comes out.
  RunResult r2;
  run_chain("poseimport location=" + first + " ! posemeta location=" + second, 8, false, &r2);
  fail_if(r2.error, "%s", r2.error_text.c_str());
  std::vector<std::string> a = read_lines(first), b = read_lines(second);
  fail_unless_equals_int(a.size(), b.size());
  // The frames are the same text; the envelope (source, wall-clock timestamp)
  // belongs to each run.
  for (size_t i = 0; i < a.size(); ++i) {
    fail_unless(g_str_has_prefix(a[i].c_str(), "{\"schema\":\"gst-pose/1\",\"source\":"), "%s",
                a[i].c_str());
    const std::string frame_a = a[i].substr(a[i].find("\"frame\"")),
                      frame_b = b[i].substr(b[i].find("\"frame\""));
    fail_unless_equals_string(frame_a.c_str(), frame_b.c_str());
  }
}
GST_END_TEST;

GST_START_TEST(test_openpose_directory_round_trip) {
  PoseTestTempDir dir;
  const std::string out = dir.file("openpose");  // created by posemeta
  {
    RunResult r;
    run("format=openpose location=" + out, 4, true, &r);
    fail_if(r.error, "%s", r.error_text.c_str());
  }
  for (int i = 0; i < 4; ++i) {
    gchar *name = gst_pose_openpose_json_filename(i);
    gchar *path = g_build_filename(out.c_str(), name, nullptr);
    fail_unless(g_file_test(path, G_FILE_TEST_IS_REGULAR), "missing %s", path);
    gchar *text = nullptr;
    g_file_get_contents(path, &text, nullptr, nullptr);
    fail_unless(g_str_has_prefix(text, "{\"version\":1.3,\"people\":["), "%s", text);
    g_free(text);
    g_free(path);
    g_free(name);
  }
  RunResult r;
  run_chain("poseimport format=openpose location=" + out, 4, false, &r);
  fail_if(r.error, "%s", r.error_text.c_str());
  fail_unless_equals_int(r.out.size(), 4);
  GstPoseMeta *m = gst_buffer_get_pose_meta(r.out[2]);
  fail_unless(m != nullptr);
  fail_unless_equals_int(gst_pose_meta_get_n_people(m), 2);
  fail_unless_equals_int(gst_pose_meta_get_width(m), kWidth);  // from the video
  GstPoseKeypoint kp;
  gst_pose_meta_get_keypoint(m, 1, 2, &kp);
  fail_unless(kp.visible && kp.x == 3.5f && kp.y == 12.f && kp.confidence == 0.75f);
}
GST_END_TEST;

// Every line is a gst-pose/1 message: "source" is the property, or by default
// "<pipeline name>.<element name>"; "timestamp" is the wall clock, ISO 8601 UTC.
GST_START_TEST(test_message_envelope) {
  PoseTestTempDir dir;
  const std::string path = dir.file("out.jsonl");
  GRegex *stamp = g_regex_new("^\\d{4}-\\d\\d-\\d\\dT\\d\\d:\\d\\d:\\d\\d\\.\\d{3}Z$",
                              G_REGEX_DEFAULT, G_REGEX_MATCH_DEFAULT, nullptr);
  for (const std::string &props : {std::string(), std::string("source=cam7 ")}) {
    RunResult r;
    const gint64 before = g_get_real_time();
    run(props + "location=" + path, 3, true, &r);
    const gint64 after = g_get_real_time();
    fail_if(r.error, "%s", r.error_text.c_str());
    const std::vector<std::string> lines = read_lines(path);
    fail_unless_equals_int(lines.size(), 3);
    for (const std::string &line : lines) {
      JsonParser *parser = json_parser_new();
      fail_unless(json_parser_load_from_data(parser, line.c_str(), -1, nullptr), "%s",
                  line.c_str());
      JsonObject *o = json_node_get_object(json_parser_get_root(parser));
      fail_unless_equals_string(json_object_get_string_member(o, "schema"), "gst-pose/1");
      const gchar *source = json_object_get_string_member(o, "source");
      if (props.empty())
        fail_unless(g_str_has_prefix(source, "pipeline") && g_str_has_suffix(source, ".pm"),
                    "default source \"%s\"", source);
      else
        fail_unless_equals_string(source, "cam7");
      const gchar *ts = json_object_get_string_member(o, "timestamp");
      fail_unless(g_regex_match(stamp, ts, G_REGEX_MATCH_DEFAULT, nullptr), "timestamp %s", ts);
      GDateTime *t = g_date_time_new_from_iso8601(ts, nullptr);
      fail_unless(t != nullptr, "%s", ts);
      const gint64 us = g_date_time_to_unix(t) * G_USEC_PER_SEC + g_date_time_get_microsecond(t);
      fail_unless(us >= before - 1000 && us <= after, "timestamp %s outside the run", ts);
      g_date_time_unref(t);
      g_object_unref(parser);
    }
  }
  g_regex_unref(stamp);
}
GST_END_TEST;

GST_START_TEST(test_messages) {
  RunResult r;
  run("post-messages=true", 3, true, &r);
  fail_if(r.error, "%s", r.error_text.c_str());
  fail_unless_equals_int(r.messages.size(), 3);
  const GstStructure *s = r.messages[2];
  guint64 frame = 0, pts = 0;
  guint n = 0, w = 0;
  fail_unless(gst_structure_get_uint64(s, "frame", &frame) && frame == 2);
  fail_unless(gst_structure_get_uint64(s, "pts", &pts) && pts == 2 * GST_SECOND / 10);
  fail_unless(gst_structure_get_uint(s, "n-people", &n) && n == 2);
  fail_unless(gst_structure_get_uint(s, "width", &w) && w == kWidth);
  fail_unless_equals_string(gst_structure_get_string(s, "layout"), "coco-18");
  const gchar *json = gst_structure_get_string(s, "json");
  fail_unless(json && g_str_has_prefix(json, "{\"schema\":\"gst-pose/1\",\"source\":\"") &&
                  strstr(json, ",\"frame\":2,\"pts\":200000000,"),
              "json: %s", json);
  const GValue *people = gst_structure_get_value(s, "people");
  fail_unless(people && GST_VALUE_HOLDS_LIST(people));
  fail_unless_equals_int(gst_value_list_get_size(people), 2);
  const GstStructure *p1 = gst_value_get_structure(gst_value_list_get_value(people, 1));
  fail_unless(gst_structure_has_name(p1, "person"));
  gint id = -5;
  gfloat score = 0;
  fail_unless(gst_structure_get_int(p1, "id", &id) && id == 1);
  gboolean predicted = TRUE;
  fail_unless(gst_structure_get_boolean(p1, "predicted", &predicted) && !predicted);
  fail_unless(gst_structure_get(p1, "score", G_TYPE_FLOAT, &score, nullptr) && score == 1.5f);
  const GValue *kps = gst_structure_get_value(p1, "keypoints");
  fail_unless(kps && GST_VALUE_HOLDS_ARRAY(kps));
  fail_unless_equals_int(gst_value_array_get_size(kps), 18 * 3);
  // Keypoint 2 of person 1 on frame 2: (3.5, 12, 0.75); keypoint 3 missing.
  fail_unless_equals_float(g_value_get_float(gst_value_array_get_value(kps, 6)), 3.5f);
  fail_unless_equals_float(g_value_get_float(gst_value_array_get_value(kps, 8)), 0.75f);
  fail_unless_equals_float(g_value_get_float(gst_value_array_get_value(kps, 11)), 0.f);
  // Frame 0 had no meta: zero people, still a message.
  fail_unless(gst_structure_get_uint(r.messages[0], "n-people", &n) && n == 0);
}
GST_END_TEST;

GST_START_TEST(test_unwritable_location) {
  RunResult r;
  run("location=/nonexistent-dir/sub/out.jsonl", 2, true, &r);
  fail_unless(r.error, "no error for an unwritable location");
  fail_unless(r.error_text.find("/nonexistent-dir/sub/out.jsonl") != std::string::npos,
              "error does not name the file: %s", r.error_text.c_str());
  fail_unless(r.error_text.find("writing") != std::string::npos, "%s", r.error_text.c_str());
}
GST_END_TEST;

GST_START_TEST(test_malformed_import) {
  PoseTestTempDir dir;
  const std::string path = dir.file("bad.jsonl");
  gchar *good0 = gst_pose_meta_to_json(nullptr, 0, 0, "coco-18", kWidth, kHeight);
  gchar *good1 = gst_pose_meta_to_json(nullptr, 1, 100, "coco-18", kWidth, kHeight);
  // Line 3 is blank (allowed), line 4 is broken.
  std::string text = std::string(good0) + "\n" + good1 + "\n\n{\"frame\": 2, \"people\": [}\n";
  g_free(good0);
  g_free(good1);
  fail_unless(g_file_set_contents(path.c_str(), text.c_str(), -1, nullptr));
  RunResult r;
  run_chain("poseimport location=" + path, 3, false, &r);
  fail_unless(r.error, "malformed JSON was accepted");
  fail_unless(r.error_text.find("line 4") != std::string::npos, "no line number: %s",
              r.error_text.c_str());
  fail_unless(r.error_text.find(path) != std::string::npos, "no file name: %s",
              r.error_text.c_str());

  RunResult missing;
  run_chain("poseimport location=" + dir.file("nothing.jsonl"), 1, false, &missing);
  fail_unless(missing.error);
  fail_unless(missing.error_text.find("nothing.jsonl") != std::string::npos);
}
GST_END_TEST;

// posemeta mode=import, deprecated for poseimport, still attaches what was
// saved (the same people as poseimport attaches), posts a warning that says
// what to write instead, and its property is flagged deprecated.
GST_START_TEST(test_deprecated_mode_import) {
  PoseTestTempDir dir;
  const std::string saved = dir.file("saved.jsonl");
  {
    RunResult r;
    run("location=" + saved, 5, true, &r);
    fail_if(r.error, "%s", r.error_text.c_str());
  }
  RunResult old_way, new_way;
  run("mode=import post-messages=true location=" + saved, 5, false, &old_way);
  run_chain("poseimport location=" + saved, 5, false, &new_way);
  fail_if(old_way.error, "%s", old_way.error_text.c_str());
  fail_if(new_way.error, "%s", new_way.error_text.c_str());
  fail_unless_equals_int(old_way.warnings.size(), 1);
  const std::string &w = old_way.warnings[0];
  fail_unless(
      w.find("posemeta mode=import is deprecated: use the poseimport element") != std::string::npos,
      "%s", w.c_str());
  fail_unless(w.find("poseimport location=" + saved) != std::string::npos, "%s", w.c_str());
  fail_unless(new_way.warnings.empty(), "poseimport warned: %s", new_way.warnings[0].c_str());
  fail_unless_equals_int(old_way.out.size(), 5);
  fail_unless_equals_int(new_way.out.size(), 5);
  fail_unless_equals_int(old_way.messages.size(), 5);
  for (int i = 0; i < 5; ++i) {
    gchar *a = gst_pose_meta_to_json(gst_buffer_get_pose_meta(old_way.out[i]), i, 0, "coco-18",
                                     kWidth, kHeight);
    gchar *b = gst_pose_meta_to_json(gst_buffer_get_pose_meta(new_way.out[i]), i, 0, "coco-18",
                                     kWidth, kHeight);
    fail_unless_equals_string(a, b);
    guint n = 99;
    fail_unless(gst_structure_get_uint(old_way.messages[i], "n-people", &n) && n == guint(i % 3));
    g_free(a);
    g_free(b);
  }
  GstElement *e = gst_element_factory_make("posemeta", nullptr);
  GParamSpec *mode = pose_test_property_spec(e, "mode");
  fail_unless(mode->flags & G_PARAM_DEPRECATED, "mode is not flagged deprecated");
  gst_object_unref(e);
}
GST_END_TEST;

// The MQTT properties' defaults are the publisher core's (pose::mqtt::Config),
// and qos's range is the one Publisher::start() accepts.
GST_START_TEST(test_mqtt_defaults_are_the_publishers) {
  const pose::mqtt::Config core;
  fail_unless_equals_int(pose_test_property_default("posemeta", "qos"), core.qos);
  fail_unless_equals_int(pose_test_property_default("posemeta", "retain"), core.retain);
  fail_unless_equals_int(pose_test_property_default("posemeta", "keep-alive"), core.keep_alive_s);
  fail_unless_equals_int(pose_test_property_default("posemeta", "max-queued"), core.max_queued);
  GstElement *e = gst_element_factory_make("posemeta", nullptr);
  GParamSpec *qos = pose_test_property_spec(e, "qos");
  fail_unless_equals_int(G_PARAM_SPEC_INT(qos)->minimum, 0);
  fail_unless_equals_int(G_PARAM_SPEC_INT(qos)->maximum, 2);
  gst_object_unref(e);
}
GST_END_TEST;

// Default instance names follow the factory name (the GType is GstPosemeta),
// so gst_bin_get_by_name(bin, "posemeta0") finds the first one.
GST_START_TEST(test_default_instance_name) {
  GstElement *pipe =
      gst_parse_launch("videotestsrc num-buffers=1 ! posemeta location=- ! fakesink", nullptr);
  fail_unless(pipe != nullptr);
  GstElement *e = gst_bin_get_by_name(GST_BIN(pipe), "posemeta0");
  fail_unless(e != nullptr, "no element named posemeta0");
  fail_unless_equals_string(G_OBJECT_TYPE_NAME(e), "GstPosemeta");
  gst_object_unref(e);
  gst_object_unref(pipe);
}
GST_END_TEST;

static Suite *posemeta_suite() {
  Suite *s = suite_create("posemeta");
  TCase *tc = tcase_create("general");
  tcase_set_timeout(tc, 120);
  suite_add_tcase(s, tc);
  tcase_add_test(tc, test_default_instance_name);
  tcase_add_test(tc, test_mqtt_defaults_are_the_publishers);
  tcase_add_test(tc, test_export_n_frames_n_lines);
  tcase_add_test(tc, test_import_export_round_trip);
  tcase_add_test(tc, test_openpose_directory_round_trip);
  tcase_add_test(tc, test_messages);
  tcase_add_test(tc, test_message_envelope);
  tcase_add_test(tc, test_unwritable_location);
  tcase_add_test(tc, test_malformed_import);
  tcase_add_test(tc, test_deprecated_mode_import);
  return s;
}

GST_CHECK_MAIN(posemeta)
