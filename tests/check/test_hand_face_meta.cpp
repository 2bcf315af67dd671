// Hands and faces in GstPoseMeta (GstPoseKeypointSet): the C API, copies,
// the scale transform through a real videoscale, gst-pose/1 JSON and the
// OpenPose export and import.
#include <gst/app/gstappsink.h>
#include <gst/app/gstappsrc.h>
#include <gst/check/gstcheck.h>
#include <gst/pose/pose_json.h>
#include <gst/pose/pose_meta.h>
#include <json-glib/json-glib.h>

#include <string>
#include <vector>

namespace {

// Hand point k at (10 + k, 20 + k); face point k at (50 + k, 60 - k / 2).
std::vector<GstPoseKeypoint> sample_set(GstPoseKeypointSet set) {
  std::vector<GstPoseKeypoint> kps(gst_pose_keypoint_set_get_n_keypoints(set));
  for (size_t k = 0; k < kps.size(); ++k) {
    if (set == GST_POSE_KEYPOINT_SET_FACE)
      kps[k] = {50.f + k, 60.f - k / 2.f, 0.75f, TRUE};
    else
      kps[k] = {10.f + k, 20.f + k, 0.5f, TRUE};
  }
  if (set == GST_POSE_KEYPOINT_SET_HAND_RIGHT) kps[3] = {0.f, 0.f, 0.f, FALSE};
  return kps;
}

// A 100x100 COCO frame: person 0 with a right hand and a face, person 1 with
// a left hand only.
GstPoseMeta *add_sample(GstBuffer *buf) {
  GstPoseMeta *meta = gst_buffer_add_pose_meta_from_name(buf, "coco-18", 100, 100);
  fail_unless(meta != nullptr);
  gst_pose_meta_add_person(meta, 3, 1.f);
  gst_pose_meta_add_person(meta, 4, 1.f);
  GstPoseKeypoint nose{40.f, 30.f, 0.9f, TRUE};
  gst_pose_meta_set_keypoint(meta, 0, 0, &nose);
  gst_pose_meta_set_keypoint(meta, 1, 0, &nose);
  auto right = sample_set(GST_POSE_KEYPOINT_SET_HAND_RIGHT);
  auto face = sample_set(GST_POSE_KEYPOINT_SET_FACE);
  auto left = sample_set(GST_POSE_KEYPOINT_SET_HAND_LEFT);
  fail_unless(gst_pose_meta_set_person_keypoint_set(meta, 0, GST_POSE_KEYPOINT_SET_HAND_RIGHT,
                                                    right.data(), 21));
  fail_unless(
      gst_pose_meta_set_person_keypoint_set(meta, 0, GST_POSE_KEYPOINT_SET_FACE, face.data(), 70));
  fail_unless(gst_pose_meta_set_person_keypoint_set(meta, 1, GST_POSE_KEYPOINT_SET_HAND_LEFT,
                                                    left.data(), 21));
  return meta;
}

void check_sample(const GstPoseMeta *meta, float sx, float sy) {
  guint n = 0;
  const GstPoseKeypoint *r =
      gst_pose_meta_get_person_keypoint_set(meta, 0, GST_POSE_KEYPOINT_SET_HAND_RIGHT, &n);
  fail_unless(r != nullptr);
  fail_unless_equals_int(n, 21);
  fail_unless_equals_float(r[20].x, 30.f * sx);
  fail_unless_equals_float(r[20].y, 40.f * sy);
  fail_unless_equals_float(r[20].confidence, 0.5f);
  fail_if(r[3].visible);
  const GstPoseKeypoint *f =
      gst_pose_meta_get_person_keypoint_set(meta, 0, GST_POSE_KEYPOINT_SET_FACE, &n);
  fail_unless(f != nullptr);
  fail_unless_equals_int(n, 70);
  fail_unless_equals_float(f[69].x, 119.f * sx);
  fail_unless_equals_float(f[69].y, 25.5f * sy);
  fail_unless(gst_pose_meta_get_person_keypoint_set(meta, 0, GST_POSE_KEYPOINT_SET_HAND_LEFT, &n) ==
              nullptr);
  fail_unless_equals_int(n, 0);
  const GstPoseKeypoint *l =
      gst_pose_meta_get_person_keypoint_set(meta, 1, GST_POSE_KEYPOINT_SET_HAND_LEFT, &n);
  fail_unless(l != nullptr);
  fail_unless_equals_float(l[0].x, 10.f * sx);
}

GST_START_TEST(test_api_and_copy) {
  fail_unless_equals_int(gst_pose_keypoint_set_get_n_keypoints(GST_POSE_KEYPOINT_SET_HAND_LEFT),
                         21);
  fail_unless_equals_int(gst_pose_keypoint_set_get_n_keypoints(GST_POSE_KEYPOINT_SET_FACE), 70);
  fail_unless_equals_int(gst_pose_keypoint_set_get_n_keypoints(static_cast<GstPoseKeypointSet>(9)),
                         0);
  GEnumClass *klass = G_ENUM_CLASS(g_type_class_ref(GST_POSE_TYPE_KEYPOINT_SET));
  fail_unless_equals_string(g_enum_get_value(klass, GST_POSE_KEYPOINT_SET_HAND_RIGHT)->value_nick,
                            "hand-right");
  g_type_class_unref(klass);

  GstBuffer *buf = gst_buffer_new();
  GstPoseMeta *meta = add_sample(buf);
  check_sample(meta, 1.f, 1.f);
  // Wrong counts and persons are refused and change nothing.
  auto hand = sample_set(GST_POSE_KEYPOINT_SET_HAND_LEFT);
  fail_if(
      gst_pose_meta_set_person_keypoint_set(meta, 0, GST_POSE_KEYPOINT_SET_FACE, hand.data(), 21));
  fail_if(gst_pose_meta_set_person_keypoint_set(meta, 5, GST_POSE_KEYPOINT_SET_HAND_LEFT,
                                                hand.data(), 21));
  fail_if(gst_pose_meta_set_person_keypoint_set(meta, 0, static_cast<GstPoseKeypointSet>(3),
                                                hand.data(), 21));
  check_sample(meta, 1.f, 1.f);

  GstBuffer *copy = gst_buffer_copy(buf);
  check_sample(gst_buffer_get_pose_meta(copy), 1.f, 1.f);
  // Removing a set on the original leaves the copy alone.
  fail_unless(
      gst_pose_meta_set_person_keypoint_set(meta, 0, GST_POSE_KEYPOINT_SET_FACE, nullptr, 0));
  fail_unless(gst_pose_meta_get_person_keypoint_set(meta, 0, GST_POSE_KEYPOINT_SET_FACE, nullptr) ==
              nullptr);
  check_sample(gst_buffer_get_pose_meta(copy), 1.f, 1.f);
  // gst_pose_meta_scale() moves the sets with the body.
  gst_pose_meta_scale(gst_buffer_get_pose_meta(copy), 200, 50);
  check_sample(gst_buffer_get_pose_meta(copy), 2.f, 0.5f);
  gst_buffer_unref(copy);
  gst_buffer_unref(buf);
}
GST_END_TEST;

GST_START_TEST(test_videoscale_moves_hands_and_faces) {
  GError *err = nullptr;
  GstElement *pipe = gst_parse_launch(
      "appsrc name=src format=time caps=video/x-raw,format=RGBA,width=100,height=100,"
      "framerate=30/1 ! videoconvert ! videoscale ! video/x-raw,width=300,height=200 ! "
      "appsink name=sink sync=false",
      &err);
  fail_unless(pipe && !err);
  GstElement *src = gst_bin_get_by_name(GST_BIN(pipe), "src");
  GstElement *sink = gst_bin_get_by_name(GST_BIN(pipe), "sink");
  fail_unless(gst_element_set_state(pipe, GST_STATE_PLAYING) != GST_STATE_CHANGE_FAILURE);
  GstBuffer *in = gst_buffer_new_allocate(nullptr, 100 * 100 * 4, nullptr);
  gst_buffer_memset(in, 0, 0, 100 * 100 * 4);
  GST_BUFFER_PTS(in) = 0;
  add_sample(in);
  fail_unless(gst_app_src_push_buffer(GST_APP_SRC(src), in) == GST_FLOW_OK);
  gst_app_src_end_of_stream(GST_APP_SRC(src));
  GstSample *sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 10 * GST_SECOND);
  fail_unless(sample != nullptr);
  GstPoseMeta *meta = gst_buffer_get_pose_meta(gst_sample_get_buffer(sample));
  fail_unless(meta != nullptr, "videoscale dropped the pose meta");
  check_sample(meta, 3.f, 2.f);
  gst_sample_unref(sample);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(src);
  gst_object_unref(sink);
  gst_object_unref(pipe);
}
GST_END_TEST;

GST_START_TEST(test_gst_pose_json_members) {
  GstBuffer *buf = gst_buffer_new();
  GstPoseMeta *meta = add_sample(buf);
  gchar *json = gst_pose_meta_to_json(meta, 0, GST_CLOCK_TIME_NONE, nullptr, 0, 0);
  JsonParser *parser = json_parser_new();
  fail_unless(json_parser_load_from_data(parser, json, -1, nullptr));
  JsonArray *people =
      json_object_get_array_member(json_node_get_object(json_parser_get_root(parser)), "people");
  JsonObject *p0 = json_array_get_object_element(people, 0);
  JsonObject *p1 = json_array_get_object_element(people, 1);
  // Only where present.
  fail_unless(json_object_has_member(p0, "hand_right"));
  fail_unless(json_object_has_member(p0, "face"));
  fail_if(json_object_has_member(p0, "hand_left"));
  fail_unless(json_object_has_member(p1, "hand_left"));
  fail_if(json_object_has_member(p1, "face"));
  fail_unless_equals_int(json_array_get_length(json_object_get_array_member(p0, "face")), 70);
  JsonArray *r3 = json_array_get_array_element(json_object_get_array_member(p0, "hand_right"), 3);
  fail_unless_equals_int(json_array_get_int_element(r3, 2), 0);  // missing: [0, 0, 0]
  g_object_unref(parser);

  // Read back: the same sets.
  GstBuffer *back = gst_buffer_new();
  GError *err = nullptr;
  GstPoseMeta *read = gst_buffer_add_pose_meta_from_json(back, json, 0, nullptr, nullptr, &err);
  fail_unless(read != nullptr, "%s", err ? err->message : "");
  check_sample(read, 1.f, 1.f);
  gst_buffer_unref(back);
  g_free(json);

  // A face of the wrong length is refused, naming the member.
  const char *bad =
      "{\"frame\":0,\"width\":10,\"height\":10,\"layout\":\"mpi-15\",\"people\":[{\"keypoints\":"
      "[[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],[0,0,0],"
      "[0,0,0],[0,0,0],[0,0,0],[0,0,0]],\"face\":[[1,2,0.5]]}]}";
  back = gst_buffer_new();
  fail_unless(gst_buffer_add_pose_meta_from_json(back, bad, 0, nullptr, nullptr, &err) == nullptr);
  fail_unless(err && strstr(err->message, "people[0].face"), "%s", err ? err->message : "");
  g_clear_error(&err);
  fail_unless(gst_buffer_get_pose_meta(back) == nullptr);
  gst_buffer_unref(back);
  gst_buffer_unref(buf);
}
GST_END_TEST;

guint array_length(JsonObject *person, const char *member) {
  return json_array_get_length(json_object_get_array_member(person, member));
}

GST_START_TEST(test_openpose_arrays) {
  GstBuffer *buf = gst_buffer_new();
  GstPoseMeta *meta = add_sample(buf);
  gchar *json = gst_pose_meta_to_openpose_json(meta);
  JsonParser *parser = json_parser_new();
  fail_unless(json_parser_load_from_data(parser, json, -1, nullptr));
  JsonArray *people =
      json_object_get_array_member(json_node_get_object(json_parser_get_root(parser)), "people");
  JsonObject *p0 = json_array_get_object_element(people, 0);
  JsonObject *p1 = json_array_get_object_element(people, 1);
  // As OpenPose with --face --hand: every person's arrays at full length.
  for (JsonObject *p : {p0, p1}) {
    fail_unless_equals_int(array_length(p, "face_keypoints_2d"), 70 * 3);
    fail_unless_equals_int(array_length(p, "hand_left_keypoints_2d"), 21 * 3);
    fail_unless_equals_int(array_length(p, "hand_right_keypoints_2d"), 21 * 3);
    fail_unless_equals_int(array_length(p, "face_keypoints_3d"), 0);
  }
  JsonArray *r = json_object_get_array_member(p0, "hand_right_keypoints_2d");
  fail_unless_equals_float(json_array_get_double_element(r, 60), 30.0);
  fail_unless_equals_float(json_array_get_double_element(r, 62), 0.5);
  // Person 1 has no face: zeros, as OpenPose writes a face it did not find.
  JsonArray *f1 = json_object_get_array_member(p1, "face_keypoints_2d");
  for (guint i = 0; i < json_array_get_length(f1); ++i)
    fail_unless(json_array_get_double_element(f1, i) == 0.0);
  g_object_unref(parser);

  // Import: the sets come back; the all-zero face stays absent.
  GstBuffer *back = gst_buffer_new();
  GError *err = nullptr;
  GstPoseMeta *read =
      gst_buffer_add_pose_meta_from_openpose_json(back, json, nullptr, 100, 100, &err);
  fail_unless(read != nullptr, "%s", err ? err->message : "");
  check_sample(read, 1.f, 1.f);
  fail_unless(gst_pose_meta_get_person_keypoint_set(read, 1, GST_POSE_KEYPOINT_SET_FACE, nullptr) ==
              nullptr);
  gst_buffer_unref(back);
  g_free(json);

  // Without any set, the arrays are empty (the modules off).
  GstBuffer *plain = gst_buffer_new();
  GstPoseMeta *pm = gst_buffer_add_pose_meta_from_name(plain, "coco-18", 10, 10);
  gst_pose_meta_add_person(pm, -1, 1.f);
  json = gst_pose_meta_to_openpose_json(pm);
  fail_unless(strstr(json,
                     "\"face_keypoints_2d\":[],\"hand_left_keypoints_2d\":[],"
                     "\"hand_right_keypoints_2d\":[]") != nullptr,
              "%s", json);
  g_free(json);
  gst_buffer_unref(plain);

  // A hand array of another length is an error naming it.
  const char *bad =
      "{\"version\":1.3,\"people\":[{\"pose_keypoints_2d\":[],"
      "\"hand_left_keypoints_2d\":[1,2,3]}]}";
  back = gst_buffer_new();
  fail_unless(gst_buffer_add_pose_meta_from_openpose_json(back, bad, "coco-18", 10, 10, &err) ==
              nullptr);
  fail_unless(err && strstr(err->message, "hand_left_keypoints_2d"), "%s", err ? err->message : "");
  g_clear_error(&err);
  gst_buffer_unref(back);
  gst_buffer_unref(buf);
}
GST_END_TEST;

}  // namespace

static Suite *hand_face_meta_suite() {
  Suite *s = suite_create("hand_face_meta");
  TCase *tc = tcase_create("general");
  tcase_set_timeout(tc, 60);
  suite_add_tcase(s, tc);
  tcase_add_test(tc, test_api_and_copy);
  tcase_add_test(tc, test_videoscale_moves_hands_and_faces);
  tcase_add_test(tc, test_gst_pose_json_members);
  tcase_add_test(tc, test_openpose_arrays);
  return s;
}

GST_CHECK_MAIN(hand_face_meta)
