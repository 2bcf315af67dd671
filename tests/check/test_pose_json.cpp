// JSON forms of GstPoseMeta: round trips of the gst-pose form and OpenPose's
// --write_json form, the exact schema, and errors with line numbers.
#include "pose_test_paths.h"

#include <gst/check/gstcheck.h>
#include <gst/pose/pose_json.h>
#include <json-glib/json-glib.h>

#include <cstring>
#include <string>
#include <vector>

namespace {

// Two people on a 640x480 COCO frame: person 0 with keypoints 0..4 visible at
// awkward float values, person 1 with only keypoint 17.
GstPoseMeta *add_people(GstBuffer *buf) {
  GstPoseMeta *meta = gst_buffer_add_pose_meta_from_name(buf, "coco-18", 640, 480);
  guint p = gst_pose_meta_add_person(meta, 0, 12.345f);
  for (guint k = 0; k < 5; ++k) {
    GstPoseKeypoint kp{100.1f + k / 3.f, 200.7f - k * 1.1f, 0.1f * (k + 1), TRUE};
    gst_pose_meta_set_keypoint(meta, p, k, &kp);
  }
  gst_pose_meta_update_person_bbox(meta, p);
  p = gst_pose_meta_add_person(meta, 5, 0.75f);
  GstPoseKeypoint ear{639.5f, 0.25f, 0.875f, TRUE};
  gst_pose_meta_set_keypoint(meta, p, 17, &ear);
  gst_pose_meta_set_person_bbox(meta, p, 630.f, 0.f, 9.5f, 3.25f);
  return meta;
}

// Same layout, size and people, every float bit-exact.
void assert_same_people(const GstPoseMeta *a, const GstPoseMeta *b, bool compare_scores_boxes) {
  fail_unless_equals_string(gst_pose_meta_get_layout_name(a), gst_pose_meta_get_layout_name(b));
  fail_unless_equals_int(gst_pose_meta_get_n_people(a), gst_pose_meta_get_n_people(b));
  for (guint p = 0; p < gst_pose_meta_get_n_people(a); ++p) {
    fail_unless_equals_int(gst_pose_meta_get_person_id(a, p), gst_pose_meta_get_person_id(b, p));
    if (compare_scores_boxes) {
      fail_unless(gst_pose_meta_get_person_score(a, p) == gst_pose_meta_get_person_score(b, p),
                  "score of person %u", p);
      gfloat ba[4], bb[4];
      gst_pose_meta_get_person_bbox(a, p, &ba[0], &ba[1], &ba[2], &ba[3]);
      gst_pose_meta_get_person_bbox(b, p, &bb[0], &bb[1], &bb[2], &bb[3]);
      for (int i = 0; i < 4; ++i) fail_unless(ba[i] == bb[i], "bbox[%d] of person %u", i, p);
    }
    guint na = 0, nb = 0;
    const GstPoseKeypoint *ka = gst_pose_meta_get_keypoints(a, p, &na);
    const GstPoseKeypoint *kb = gst_pose_meta_get_keypoints(b, p, &nb);
    fail_unless_equals_int(na, nb);
    for (guint k = 0; k < na; ++k) {
      fail_unless_equals_int(ka[k].visible, kb[k].visible);
      fail_unless(ka[k].x == kb[k].x && ka[k].y == kb[k].y && ka[k].confidence == kb[k].confidence,
                  "keypoint %u of person %u: (%.9g, %.9g, %.9g) vs (%.9g, %.9g, %.9g)", k, p,
                  ka[k].x, ka[k].y, ka[k].confidence, kb[k].x, kb[k].y, kb[k].confidence);
    }
  }
}

JsonObject *parse_object(JsonParser *parser, const gchar *text) {
  fail_unless(json_parser_load_from_data(parser, text, -1, nullptr), "not JSON: %s", text);
  JsonNode *root = json_parser_get_root(parser);
  fail_unless(JSON_NODE_HOLDS_OBJECT(root));
  return json_node_get_object(root);
}

// Parses `text` expecting an error; returns its message (caller frees).
gchar *expect_error(const gchar *text, guint line, GstPoseJsonError code) {
  GstBuffer *buf = gst_buffer_new();
  GError *err = nullptr;
  GstPoseMeta *meta = gst_buffer_add_pose_meta_from_json(buf, text, line, nullptr, nullptr, &err);
  fail_unless(meta == nullptr, "accepted: %s", text);
  fail_unless(err != nullptr);
  fail_unless(err->domain == GST_POSE_JSON_ERROR);
  fail_unless_equals_int(err->code, code);
  // A rejected line never leaves half a meta behind.
  fail_unless(gst_buffer_get_pose_meta(buf) == nullptr);
  gchar *msg = g_strdup(err->message);
  g_error_free(err);
  gst_buffer_unref(buf);
  return msg;
}

}  // namespace

GST_START_TEST(test_schema_of_written_frame) {
  GstBuffer *buf = gst_buffer_new();
  GstPoseMeta *meta = gst_buffer_add_pose_meta_from_name(buf, "coco-18", 320, 240);
  guint p = gst_pose_meta_add_person(meta, 3, 1.5f);
  GstPoseKeypoint kp{10.5f, 20.25f, 0.75f, TRUE};
  gst_pose_meta_set_keypoint(meta, p, 1, &kp);
  gst_pose_meta_set_person_bbox(meta, p, 10.5f, 20.25f, 0.f, 0.f);
  gchar *text = gst_pose_meta_to_json(meta, 42, 1500000000, nullptr, 0, 0);
  fail_if(strchr(text, '\n') != nullptr, "one frame must be one line");
  // The exact text users and tools see.
  fail_unless(g_str_has_prefix(text,
                               "{\"frame\":42,\"pts\":1500000000,\"width\":320,\"height\":240,"
                               "\"layout\":\"coco-18\",\"people\":[{\"id\":3,\"score\":1.5,"
                               "\"bbox\":[10.5,20.25,0,0],\"keypoints\":[[0,0,0],"
                               "[10.5,20.25,0.75],[0,0,0],"),
              "unexpected text: %s", text);
  JsonParser *parser = json_parser_new();
  JsonObject *root = parse_object(parser, text);
  JsonArray *people = json_object_get_array_member(root, "people");
  fail_unless_equals_int(json_array_get_length(people), 1);
  JsonObject *p0 = json_array_get_object_element(people, 0);
  fail_unless_equals_int(json_array_get_length(json_object_get_array_member(p0, "keypoints")), 18);
  g_object_unref(parser);
  g_free(text);

  // No pts: null. No meta: an empty people list with the given layout and size.
  text = gst_pose_meta_to_json(nullptr, 7, GST_CLOCK_TIME_NONE, "body-25", 64, 48);
  fail_unless_equals_string(
      text,
      "{\"frame\":7,\"pts\":null,\"width\":64,\"height\":48,\"layout\":\"body-25\",\"people\":[]}");
  g_free(text);
  gst_buffer_unref(buf);
}
GST_END_TEST;

// The gst-pose/1 message: the envelope first, then the frame's members; it
// reads back, and a later schema name is refused.
GST_START_TEST(test_message_form) {
  // 2026-12-15T08:49:36.123Z = 1797324576.123456 s since the epoch.
  const gint64 t_us = G_GINT64_CONSTANT(1797324576123456);
  gchar *text = gst_pose_meta_to_json_message(nullptr, 7, 0, "body-25", 64, 48, "cam\"1", t_us);
  fail_unless_equals_string(text,
                            "{\"schema\":\"gst-pose/1\",\"source\":\"cam\\\"1\",\"timestamp\":"
                            "\"2026-12-15T08:49:36.123Z\",\"frame\":7,\"pts\":0,\"width\":64,"
                            "\"height\":48,\"layout\":\"body-25\",\"people\":[]}");
  GstBuffer *buf = gst_buffer_new();
  guint64 frame = 0;
  GError *err = nullptr;
  fail_unless(gst_buffer_add_pose_meta_from_json(buf, text, 1, &frame, nullptr, &err), "%s",
              err ? err->message : "");
  fail_unless_equals_int(frame, 7);
  gst_buffer_unref(buf);
  g_free(text);
  gchar *msg = expect_error(
      "{\"schema\":\"gst-pose/2\",\"frame\":0,\"width\":8,\"height\":8,"
      "\"layout\":\"coco-18\",\"people\":[]}",
      2, GST_POSE_JSON_ERROR_SCHEMA);
  fail_unless_equals_string(
      msg, "line 2: schema \"gst-pose/2\" is not gst-pose/1, the one this reader knows");
  g_free(msg);
}
GST_END_TEST;

// docs/METADATA.md lists the built-in layouts' keypoint names as part of the
// gst-pose/1 schema ("| `coco-18` | 0 Nose, 1 Neck, ..."): they are the
// layouts' own.
GST_START_TEST(test_documented_layouts) {
  const std::string doc = pose_test_source_text("docs/METADATA.md");
  fail_unless(!doc.empty(), "cannot read docs/METADATA.md of the source tree");
  for (const char *name : {"coco-18", "body-25", "mpi-15"}) {
    GstPoseLayout *layout = gst_pose_layout_new_from_name(name);
    std::string row = std::string("| `") + name + "` | ";
    for (guint k = 0; k < gst_pose_layout_get_n_keypoints(layout); ++k)
      row +=
          (k ? ", " : "") + std::to_string(k) + " " + gst_pose_layout_get_keypoint_name(layout, k);
    row += " |\n";
    fail_unless(doc.find(row) != std::string::npos, "METADATA.md lacks the row\n%s", row.c_str());
    gst_pose_layout_unref(layout);
  }
}
GST_END_TEST;

// OpenPose's --keypoint_scale 3 and 4: pixel centres 0 and W - 1 are the ends
// of the range; missing keypoints stay 0, 0, 0; part candidates in the same scale.
GST_START_TEST(test_openpose_scale_and_candidates) {
  GstBuffer *buf = gst_buffer_new();
  GstPoseMeta *meta = gst_buffer_add_pose_meta_from_name(buf, "mpi-15", 101, 51);
  const guint p = gst_pose_meta_add_person(meta, -1, 1.f);
  GstPoseKeypoint a{0.f, 0.f, 0.5f, TRUE}, b{100.f, 50.f, 0.25f, TRUE}, c{25.f, 12.5f, 1.f, TRUE};
  gst_pose_meta_set_keypoint(meta, p, 0, &a);
  gst_pose_meta_set_keypoint(meta, p, 1, &b);
  gst_pose_meta_set_keypoint(meta, p, 3, &c);
  const std::string missing = ",0,0,0";
  auto keypoints = [](const gchar *text) {
    const std::string t(text);
    const size_t from = t.find("\"pose_keypoints_2d\":[") + 21;
    return t.substr(from, t.find(']', from) - from);
  };
  gchar *text = gst_pose_meta_to_openpose_json_full(meta, GST_POSE_KEYPOINT_SCALE_PIXELS, 0, 0,
                                                    nullptr, nullptr, 0);
  gchar *plain = gst_pose_meta_to_openpose_json(meta);
  fail_unless_equals_string(text, plain);
  fail_unless(
      g_str_has_prefix(keypoints(text).c_str(), "0,0,0.5,100,50,0.25,0,0,0,25,12.5,1,0,0,0"), "%s",
      text);
  g_free(plain);
  g_free(text);
  text = gst_pose_meta_to_openpose_json_full(meta, GST_POSE_KEYPOINT_SCALE_ZERO_TO_ONE, 0, 0,
                                             nullptr, nullptr, 0);
  fail_unless(g_str_has_prefix(keypoints(text).c_str(), "0,0,0.5,1,1,0.25,0,0,0,0.25,0.25,1,0,0,0"),
              "%s", text);
  g_free(text);
  text = gst_pose_meta_to_openpose_json_full(meta, GST_POSE_KEYPOINT_SCALE_PLUS_MINUS_ONE, 0, 0,
                                             nullptr, nullptr, 0);
  fail_unless(
      g_str_has_prefix(keypoints(text).c_str(), "-1,-1,0.5,1,1,0.25,0,0,0,-0.5,-0.5,1,0,0,0"), "%s",
      text);
  fail_unless(strstr(text, "part_candidates") == nullptr);
  g_free(text);
  // Two parts: part 0 with two candidates, part 1 with none; a frame without meta.
  const gfloat cand[] = {0.f, 0.f, 0.5f, 100.f, 50.f, 0.75f};
  const guint counts[] = {2, 0};
  text = gst_pose_meta_to_openpose_json_full(nullptr, GST_POSE_KEYPOINT_SCALE_ZERO_TO_ONE, 101, 51,
                                             cand, counts, 2);
  fail_unless_equals_string(
      text,
      "{\"version\":1.3,\"people\":[],\"part_candidates\":[{\"0\":[0,0,0.5,1,1,0.75],\"1\":[]}]}");
  g_free(text);
  gst_buffer_unref(buf);

  // OpenPose's file names.
  const struct {
    const gchar *input;
    gboolean image;
    guint64 frame;
    const gchar *name;
  } names[] = {
      {"/data/COCO_val2014_000000000192.jpg", TRUE, 0, "COCO_val2014_000000000192_keypoints.json"},
      {"clip.v2.mp4", FALSE, 42, "clip.v2_000000000042_keypoints.json"},
      {nullptr, FALSE, 7, "000000000007_keypoints.json"},
      {"", TRUE, 7, "000000000007_keypoints.json"}};
  for (const auto &n : names) {
    gchar *name = gst_pose_openpose_json_filename_for_input(n.input, n.image, n.frame);
    fail_unless_equals_string(name, n.name);
    g_free(name);
  }
}
GST_END_TEST;

GST_START_TEST(test_round_trip) {
  GstBuffer *buf = gst_buffer_new();
  GstPoseMeta *meta = add_people(buf);
  gchar *text = gst_pose_meta_to_json(meta, 123, 40 * GST_MSECOND, nullptr, 0, 0);

  GstBuffer *back = gst_buffer_new();
  guint64 frame = 0;
  GstClockTime pts = 0;
  GError *err = nullptr;
  GstPoseMeta *read = gst_buffer_add_pose_meta_from_json(back, text, 1, &frame, &pts, &err);
  fail_unless(read != nullptr, "%s", err ? err->message : "");
  fail_unless_equals_uint64(frame, 123);
  fail_unless_equals_uint64(pts, 40 * GST_MSECOND);
  fail_unless_equals_int(gst_pose_meta_get_width(read), 640);
  fail_unless_equals_int(gst_pose_meta_get_height(read), 480);
  assert_same_people(meta, read, true);
  // Writing what was read gives the same text.
  gchar *again = gst_pose_meta_to_json(read, frame, pts, nullptr, 0, 0);
  fail_unless_equals_string(again, text);
  g_free(again);
  g_free(text);
  gst_buffer_unref(back);
  gst_buffer_unref(buf);

  // pts -1 and null both mean "none".
  for (const char *pts_text : {"null", "-1"}) {
    std::string line = std::string("{\"frame\":0,\"pts\":") + pts_text +
                       ",\"width\":8,\"height\":8,\"layout\":\"mpi-15\",\"people\":[]}";
    GstBuffer *b = gst_buffer_new();
    pts = 0;
    fail_unless(gst_buffer_add_pose_meta_from_json(b, line.c_str(), 0, nullptr, &pts, nullptr));
    fail_unless(pts == GST_CLOCK_TIME_NONE);
    gst_buffer_unref(b);
  }
}
GST_END_TEST;

GST_START_TEST(test_custom_layout_round_trip) {
  const gchar *names[] = {"a", "b"};
  const guint pairs[] = {0, 1};
  GstPoseLayout *layout = gst_pose_layout_new_custom("two", names, 2, pairs, 2);
  GstBuffer *buf = gst_buffer_new();
  GstPoseMeta *meta = gst_buffer_add_pose_meta(buf, layout, 10, 10);
  gst_pose_layout_unref(layout);
  guint p = gst_pose_meta_add_person(meta, -1, 0.5f);
  GstPoseKeypoint kp{1.f, 2.f, 0.5f, TRUE};
  gst_pose_meta_set_keypoint(meta, p, 1, &kp);
  gchar *text = gst_pose_meta_to_json(meta, 0, 0, nullptr, 0, 0);
  fail_unless(strstr(text, "\"keypoint_names\":[\"a\",\"b\"]") != nullptr, "%s", text);
  GstBuffer *back = gst_buffer_new();
  GstPoseMeta *read = gst_buffer_add_pose_meta_from_json(back, text, 0, nullptr, nullptr, nullptr);
  fail_unless(read != nullptr);
  fail_unless_equals_int(gst_pose_meta_get_n_pairs(read), 1);
  fail_unless_equals_string(gst_pose_meta_get_keypoint_name(read, 1), "b");
  assert_same_people(meta, read, true);
  g_free(text);
  gst_buffer_unref(back);
  gst_buffer_unref(buf);
}
GST_END_TEST;

GST_START_TEST(test_openpose_round_trip) {
  GstBuffer *buf = gst_buffer_new();
  GstPoseMeta *meta = add_people(buf);
  gchar *text = gst_pose_meta_to_openpose_json(meta);

  JsonParser *parser = json_parser_new();
  JsonObject *root = parse_object(parser, text);
  fail_unless_equals_float(json_object_get_double_member(root, "version"), 1.3);
  JsonArray *people = json_object_get_array_member(root, "people");
  fail_unless_equals_int(json_array_get_length(people), 2);
  JsonObject *p0 = json_array_get_object_element(people, 0);
  JsonArray *id = json_object_get_array_member(p0, "person_id");
  fail_unless_equals_int(json_array_get_length(id), 1);
  fail_unless_equals_int(json_array_get_int_element(id, 0), 0);
  JsonArray *kp = json_object_get_array_member(p0, "pose_keypoints_2d");
  fail_unless_equals_int(json_array_get_length(kp), 18 * 3);
  // Written as the shortest decimal of the float ("100.1"), read back exactly.
  fail_unless(static_cast<float>(json_array_get_double_element(kp, 0)) == 100.1f);
  fail_unless_equals_float(json_array_get_double_element(kp, 5 * 3 + 2), 0.0);  // missing
  for (const char *member : {"face_keypoints_2d", "hand_left_keypoints_2d",
                             "hand_right_keypoints_2d", "pose_keypoints_3d", "face_keypoints_3d",
                             "hand_left_keypoints_3d", "hand_right_keypoints_3d"}) {
    fail_unless(json_object_has_member(p0, member), "missing %s", member);
    fail_unless_equals_int(json_array_get_length(json_object_get_array_member(p0, member)), 0);
  }
  g_object_unref(parser);

  // Read back: layout inferred from 18 keypoints, frame size from the caller.
  GstBuffer *back = gst_buffer_new();
  GError *err = nullptr;
  GstPoseMeta *read =
      gst_buffer_add_pose_meta_from_openpose_json(back, text, nullptr, 640, 480, &err);
  fail_unless(read != nullptr, "%s", err ? err->message : "");
  fail_unless_equals_int(gst_pose_meta_get_width(read), 640);
  // OpenPose stores no score or box: keypoints and ids must match exactly.
  assert_same_people(meta, read, false);
  // Its score is the mean visible confidence, its box the keypoints' box.
  fail_unless_equals_float(gst_pose_meta_get_person_score(read, 1), 0.875f);
  gfloat x, y, w, h;
  gst_pose_meta_get_person_bbox(read, 1, &x, &y, &w, &h);
  fail_unless(x == 639.5f && y == 0.25f && w == 0.f && h == 0.f);
  gchar *again = gst_pose_meta_to_openpose_json(read);
  fail_unless_equals_string(again, text);
  g_free(again);
  g_free(text);
  gst_buffer_unref(back);
  gst_buffer_unref(buf);

  // Empty frame, OpenPose's own text for it, and BODY_25 inferred by count.
  text = gst_pose_meta_to_openpose_json(nullptr);
  fail_unless_equals_string(text, "{\"version\":1.3,\"people\":[]}");
  g_free(text);
  std::string body25 = "{\"version\":1.3,\"people\":[{\"person_id\":[-1],\"pose_keypoints_2d\":[";
  for (int k = 0; k < 25; ++k) body25 += std::string(k ? "," : "") + "1.5,2.5,0.5";
  body25 += "],\"face_keypoints_2d\":[]}]}";
  back = gst_buffer_new();
  read =
      gst_buffer_add_pose_meta_from_openpose_json(back, body25.c_str(), nullptr, 10, 10, nullptr);
  fail_unless(read != nullptr);
  fail_unless_equals_string(gst_pose_meta_get_layout_name(read), "body-25");
  fail_unless_equals_int(gst_pose_meta_get_person_id(read, 0), -1);
  fail_unless_equals_int(gst_pose_meta_get_n_visible_keypoints(read, 0), 25);
  gst_buffer_unref(back);

  gchar *name = gst_pose_openpose_json_filename(42);
  fail_unless_equals_string(name, "000000000042_keypoints.json");
  g_free(name);
}
GST_END_TEST;

GST_START_TEST(test_tracking_fields) {
  GstBuffer *buf = gst_buffer_new();
  GstPoseMeta *meta = add_people(buf);
  // Untracked, detected: no "predicted", no "raw_keypoints" (the old form).
  gchar *plain = gst_pose_meta_to_json(meta, 0, 0, nullptr, 0, 0);
  fail_unless(strstr(plain, "predicted") == nullptr && strstr(plain, "raw_keypoints") == nullptr,
              "%s", plain);
  g_free(plain);
  gst_pose_meta_set_person_predicted(meta, 1, TRUE);
  std::vector<GstPoseKeypoint> raw(18, GstPoseKeypoint{0, 0, 0, FALSE});
  raw[2] = GstPoseKeypoint{1.5f, 2.25f, 0.5f, TRUE};
  gst_pose_meta_set_raw_keypoints(meta, 0, raw.data(), 18);
  gchar *json = gst_pose_meta_to_json(meta, 3, 0, nullptr, 0, 0);
  fail_unless(strstr(json, "\"predicted\":true") != nullptr, "%s", json);
  fail_unless(strstr(json, "\"raw_keypoints\":[[0,0,0],[0,0,0],[1.5,2.25,0.5],") != nullptr, "%s",
              json);
  GstBuffer *back = gst_buffer_new();
  GError *err = nullptr;
  GstPoseMeta *read = gst_buffer_add_pose_meta_from_json(back, json, 0, nullptr, nullptr, &err);
  fail_unless(read != nullptr, "%s", err ? err->message : "");
  assert_same_people(meta, read, true);
  fail_if(gst_pose_meta_get_person_predicted(read, 0));
  fail_unless(gst_pose_meta_get_person_predicted(read, 1));
  guint n = 0;
  const GstPoseKeypoint *rk = gst_pose_meta_get_raw_keypoints(read, 0, &n);
  fail_unless(rk != nullptr && n == 18 && rk[2].visible && rk[2].x == 1.5f);
  fail_unless(gst_pose_meta_get_raw_keypoints(read, 1, &n) == nullptr);
  // The OpenPose form carries the tracked id.
  gst_pose_meta_set_person_id(meta, 0, 42);
  gchar *op = gst_pose_meta_to_openpose_json(meta);
  fail_unless(strstr(op, "\"person_id\":[42]") != nullptr, "%s", op);
  g_free(op);
  g_free(json);
  gst_buffer_unref(back);
  gst_buffer_unref(buf);
  // A "predicted" that is not a boolean is named.
  std::string bad =
      "{\"frame\":0,\"pts\":null,\"width\":4,\"height\":4,\"layout\":\"mpi-15\",\"people\":[{"
      "\"keypoints\":[";
  for (int k = 0; k < 15; ++k) bad += k ? ",[0,0,0]" : "[0,0,0]";
  gchar *msg = expect_error((bad + "],\"predicted\":1}]}").c_str(), 2, GST_POSE_JSON_ERROR_SCHEMA);
  fail_unless(strstr(msg, "line 2: \"people[0].predicted\" must be true or false") != nullptr, "%s",
              msg);
  g_free(msg);
  msg = expect_error((bad + "],\"raw_keypoints\":[[0,0,0]]}]}").c_str(), 0,
                     GST_POSE_JSON_ERROR_SCHEMA);
  fail_unless(strstr(msg, "people[0].raw_keypoints") != nullptr, "%s", msg);
  g_free(msg);
}
GST_END_TEST;

GST_START_TEST(test_errors) {
  const char *good_head =
      "{\"frame\":0,\"pts\":null,\"width\":8,\"height\":8,\"layout\":\"coco-18\",";
  gchar *msg = expect_error("{\"frame\": 0, \"people\": [", 7, GST_POSE_JSON_ERROR_SYNTAX);
  fail_unless(g_str_has_prefix(msg, "line 7: invalid JSON"), "message: %s", msg);
  g_free(msg);

  msg = expect_error("[1, 2]", 3, GST_POSE_JSON_ERROR_SCHEMA);
  fail_unless(g_str_has_prefix(msg, "line 3: "), "message: %s", msg);
  g_free(msg);

  msg = expect_error("{\"pts\":null,\"width\":8,\"height\":8,\"layout\":\"coco-18\",\"people\":[]}",
                     2, GST_POSE_JSON_ERROR_SCHEMA);
  fail_unless(strstr(msg, "\"frame\"") != nullptr, "message: %s", msg);
  g_free(msg);

  msg = expect_error("{\"frame\":0,\"width\":8,\"height\":8,\"layout\":\"horse-9\",\"people\":[]}",
                     4, GST_POSE_JSON_ERROR_LAYOUT);
  fail_unless(strstr(msg, "horse-9") != nullptr, "message: %s", msg);
  g_free(msg);

  // 2 keypoints where the layout has 18.
  std::string few =
      std::string(good_head) + "\"people\":[{\"id\":0,\"keypoints\":[[1,2,3],[1,2,3]]}]}";
  msg = expect_error(few.c_str(), 5, GST_POSE_JSON_ERROR_SCHEMA);
  fail_unless(strstr(msg, "people[0].keypoints") != nullptr && strstr(msg, "18") != nullptr,
              "message: %s", msg);
  g_free(msg);

  std::string bad_kp = std::string(good_head) + "\"people\":[{\"keypoints\":[";
  for (int k = 0; k < 18; ++k)
    bad_kp += std::string(k ? "," : "") + (k == 3 ? "[1,\"x\",3]" : "[1,2,3]");
  bad_kp += "]}]}";
  msg = expect_error(bad_kp.c_str(), 0, GST_POSE_JSON_ERROR_SCHEMA);
  fail_unless(strstr(msg, "people[0].keypoints[3]") != nullptr, "message: %s", msg);
  fail_if(g_str_has_prefix(msg, "line"), "no line number when none was given: %s", msg);
  g_free(msg);

  // OpenPose form: a keypoint count that fits no layout, and a bad array.
  GstBuffer *buf = gst_buffer_new();
  GError *err = nullptr;
  fail_unless(gst_buffer_add_pose_meta_from_openpose_json(
                  buf, "{\"people\":[{\"pose_keypoints_2d\":[1,2,3,4,5,6]}]}", nullptr, 8, 8,
                  &err) == nullptr);
  fail_unless(g_error_matches(err, GST_POSE_JSON_ERROR, GST_POSE_JSON_ERROR_LAYOUT));
  g_clear_error(&err);
  fail_unless(gst_buffer_add_pose_meta_from_openpose_json(
                  buf, "{\"people\":[{\"pose_keypoints_2d\":[1,2]}]}", nullptr, 8, 8, &err) ==
              nullptr);
  fail_unless(g_error_matches(err, GST_POSE_JSON_ERROR, GST_POSE_JSON_ERROR_SCHEMA));
  g_clear_error(&err);
  fail_unless(gst_buffer_add_pose_meta_from_openpose_json(buf, "{\"people\":", nullptr, 8, 8,
                                                          &err) == nullptr);
  fail_unless(g_error_matches(err, GST_POSE_JSON_ERROR, GST_POSE_JSON_ERROR_SYNTAX));
  g_clear_error(&err);
  fail_unless(gst_buffer_get_pose_meta(buf) == nullptr);
  gst_buffer_unref(buf);
}
GST_END_TEST;

static Suite *pose_json_suite() {
  Suite *s = suite_create("pose_json");
  TCase *tc = tcase_create("general");
  suite_add_tcase(s, tc);
  tcase_add_test(tc, test_schema_of_written_frame);
  tcase_add_test(tc, test_message_form);
  tcase_add_test(tc, test_documented_layouts);
  tcase_add_test(tc, test_openpose_scale_and_candidates);
  tcase_add_test(tc, test_round_trip);
  tcase_add_test(tc, test_custom_layout_round_trip);
  tcase_add_test(tc, test_openpose_round_trip);
  tcase_add_test(tc, test_errors);
  tcase_add_test(tc, test_tracking_fields);
  return s;
}

GST_CHECK_MAIN(pose_json)
