// posehand and poseface: errors a user can act on when a model is missing,
// and on the real models and the shared images: hands found where the body
// has confident arms, each hand's wrist point near the body's wrist, face
// points inside the head box, the face table's order on real faces, and the
// OpenPose export's face and hand arrays at their lengths.
//
// Needs models/mediapipe-tfjs (scripts/fetch-model.sh), the default body
// model and ../shared/data; those cases exit 77 (skipped) without them.
// C++ and OpenCV headers before gstcheck.h, whose check macros clash with
// the standard library's.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pose/landmarks/crops.h"
#include "pose_test_paths.h"
// clang-format off
#include <gst/check/gstcheck.h>
// clang-format on
#include <gst/pose/pose_json.h>
#include <gst/pose/pose_meta.h>
#include <json-glib/json-glib.h>

#include "pose_test_pipeline.h"
#include "pose_test_tempdir.h"

namespace {

// Bounds these tests hold the elements to (measured values in
// docs/HANDS_FACES.md): a hand's point 0 lies within this fraction of the
// forearm (body wrist - elbow) from the body's wrist; this share of a face's
// points lies inside OpenPose's head box (the face crop before rotation).
constexpr double kMaxWristDistanceForearms = 0.5;
constexpr double kMinFaceInsideHeadBox = 0.9;
// An arm counts as confident above this (wrist, elbow and shoulder).
constexpr float kConfidentArm = 0.3f;

const char *missing_landmark_models() {
  if (const char *why = pose_test_missing_data_or_model()) return why;
  for (const char *f : {"mediapipe-tfjs/handlandmark-lite.json",
                        "mediapipe-tfjs/handlandmark-full.json", "mediapipe-tfjs/facemesh.json"})
    if (pose::find_model_file(f).empty())
      return "MediaPipe models not found (models/mediapipe-tfjs); run scripts/fetch-model.sh";
  return nullptr;
}

// Runs `launch` to its first error or EOS; the error (or nullptr).
GError *run_to_error(const std::string &launch, gchar **debug) {
  GError *err = nullptr;
  GstElement *pipe = gst_parse_launch(launch.c_str(), &err);
  fail_unless(pipe && !err, "%s: %s", launch.c_str(), err ? err->message : "");
  gst_element_set_state(pipe, GST_STATE_PLAYING);
  GstBus *bus = gst_element_get_bus(pipe);
  GstMessage *msg = gst_bus_timed_pop_filtered(
      bus, 60 * GST_SECOND, static_cast<GstMessageType>(GST_MESSAGE_ERROR | GST_MESSAGE_EOS));
  fail_unless(msg != nullptr, "%s: neither error nor EOS", launch.c_str());
  GError *error = nullptr;
  if (GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR) gst_message_parse_error(msg, &error, debug);
  gst_message_unref(msg);
  gst_object_unref(bus);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(pipe);
  return error;
}

GST_START_TEST(test_missing_model_is_a_clear_error) {
  for (const char *element : {"posehand", "poseface"}) {
    const std::string launch =
        std::string("videotestsrc num-buffers=1 ! video/x-raw,format=RGB ! ") + element +
        " model-file=/no/such/dir/model.json ! fakesink";
    gchar *debug = nullptr;
    GError *err = run_to_error(launch, &debug);
    fail_unless(err != nullptr, "%s started without its model", element);
    fail_unless(err->domain == GST_RESOURCE_ERROR && err->code == GST_RESOURCE_ERROR_NOT_FOUND,
                "%s: %s", element, err->message);
    fail_unless(debug && strstr(debug, "/no/such/dir/model.json"), "%s: %s", element,
                debug ? debug : "(no details)");
    g_error_free(err);
    g_free(debug);
  }
}
GST_END_TEST;

// A meta's body keypoints as the crop code reads them.
std::vector<pose::landmarks::BodyPoint> body_of(const GstPoseMeta *meta, guint p) {
  guint n = 0;
  const GstPoseKeypoint *kps = gst_pose_meta_get_keypoints(meta, p, &n);
  std::vector<pose::landmarks::BodyPoint> body(n);
  for (guint k = 0; k < n; ++k)
    body[k] = {kps[k].x, kps[k].y, kps[k].confidence, kps[k].visible != FALSE};
  return body;
}

struct ImageFigures {
  int confident_arms = 0, hands_on_confident_arms = 0, hands = 0, faces = 0;
  double worst_wrist_forearms = 0;  // max over hands of |hand[0] - wrist| / forearm
  double worst_face_inside = 1;     // min over faces of the share inside the head box
  int faces_in_order = 0, upright_faces = 0;
};

ImageFigures run_image(const std::string &image, const std::string &hand_props) {
  const std::string launch = "filesrc location=\"" + image +
                             "\" ! jpegdec ! videoconvert ! posepaf ! poseparse ! posehand " +
                             hand_props +
                             " max-people=0 ! poseface max-people=0 ! appsink name=sink";
  std::string error;
  GstSample *sample = pose_test_first_sample(launch, 120 * GST_SECOND, &error);
  fail_unless(sample != nullptr, "%s", error.c_str());
  GstPoseMeta *meta = gst_buffer_get_pose_meta(gst_sample_get_buffer(sample));
  fail_unless(meta != nullptr);
  std::vector<std::string_view> names;
  for (guint k = 0; k < gst_pose_meta_get_n_keypoints(meta); ++k)
    names.emplace_back(gst_pose_meta_get_keypoint_name(meta, k));
  const pose::landmarks::BodyPartIndices parts = pose::landmarks::body_part_indices(names);
  ImageFigures f;
  for (guint p = 0; p < gst_pose_meta_get_n_people(meta); ++p) {
    const auto body = body_of(meta, p);
    for (int side = 0; side < 2; ++side) {
      const bool left = side == 0;
      const int w = left ? parts.l_wrist : parts.r_wrist;
      const int e = left ? parts.l_elbow : parts.r_elbow;
      const int s = left ? parts.l_shoulder : parts.r_shoulder;
      const bool confident = body[w].visible && body[e].visible && body[s].visible &&
                             body[w].confidence > kConfidentArm &&
                             body[e].confidence > kConfidentArm &&
                             body[s].confidence > kConfidentArm;
      guint n = 0;
      const GstPoseKeypoint *hand = gst_pose_meta_get_person_keypoint_set(
          meta, p, left ? GST_POSE_KEYPOINT_SET_HAND_LEFT : GST_POSE_KEYPOINT_SET_HAND_RIGHT, &n);
      f.confident_arms += confident;
      if (!hand) continue;
      fail_unless_equals_int(n, 21);
      ++f.hands;
      f.hands_on_confident_arms += confident;
      const double forearm = std::hypot(body[w].x - body[e].x, body[w].y - body[e].y);
      const double d = std::hypot(hand[0].x - body[w].x, hand[0].y - body[w].y);
      f.worst_wrist_forearms = std::max(f.worst_wrist_forearms, d / forearm);
    }
    guint n = 0;
    const GstPoseKeypoint *face =
        gst_pose_meta_get_person_keypoint_set(meta, p, GST_POSE_KEYPOINT_SET_FACE, &n);
    if (!face) continue;
    fail_unless_equals_int(n, 70);
    ++f.faces;
    const auto box = pose::landmarks::face_crop(body, parts, 0.1f);
    fail_unless(box.has_value(), "a face without a head box");
    int inside = 0;
    for (guint k = 0; k < n; ++k)
      inside += std::fabs(face[k].x - box->cx) <= box->side / 2 &&
                std::fabs(face[k].y - box->cy) <= box->side / 2;
    f.worst_face_inside = std::min(f.worst_face_inside, double(inside) / n);
    // The table's order on an upright face: jaw from image left to right,
    // the chin its lowest point, the eyes above the mouth, the right pupil
    // (the person's) on the image's left.
    if (std::fabs(box->angle) < 0.3) {
      ++f.upright_faces;
      bool chin_lowest = true;
      for (int k = 0; k <= 16; ++k) chin_lowest &= face[k].y <= face[8].y + 1;
      f.faces_in_order += face[0].x < face[16].x && chin_lowest && face[36].y < face[48].y &&
                          face[45].y < face[54].y && face[68].x < face[69].x;
    }
  }
  gst_sample_unref(sample);
  return f;
}

GST_START_TEST(test_real_images) {
  const std::string images = pose_test_shared_data_dir() + "/images/";
  // The fewest hands and faces each photo must give: what the lite model
  // finds on them (docs/HANDS_FACES.md), hands raised or on the knees that a
  // reader sees, not hands hidden in laps or behind others.
  struct Expect {
    const char *name;
    int min_hands, min_faces;
  };
  int hands = 0, on_confident = 0;
  for (const Expect &e : {Expect{"tfpose-handsup1.jpg", 2, 3}, Expect{"tfpose-apink1.jpg", 0, 1},
                          Expect{"tfpose-apink2.jpg", 2, 3}, Expect{"tfpose-apink3.jpg", 2, 5}}) {
    const ImageFigures f = run_image(images + e.name, "");
    g_print(
        "%s: %d hands (%d of %d confident arms), %d faces; worst wrist %.2f forearms, "
        "worst face %.0f%% inside; %d/%d upright faces in order\n",
        e.name, f.hands, f.hands_on_confident_arms, f.confident_arms, f.faces,
        f.worst_wrist_forearms, 100 * f.worst_face_inside, f.faces_in_order, f.upright_faces);
    fail_unless(f.hands >= e.min_hands, "%s: %d hands, expected at least %d", e.name, f.hands,
                e.min_hands);
    fail_unless(f.faces >= e.min_faces, "%s: %d faces, expected at least %d", e.name, f.faces,
                e.min_faces);
    fail_unless(f.worst_wrist_forearms <= kMaxWristDistanceForearms,
                "%s: a hand's wrist lies %.2f forearms from the body's", e.name,
                f.worst_wrist_forearms);
    fail_unless(f.worst_face_inside >= kMinFaceInsideHeadBox,
                "%s: only %.0f%% of a face's points inside its head box", e.name,
                100 * f.worst_face_inside);
    fail_unless_equals_int(f.faces_in_order, f.upright_faces);
    hands += f.hands;
    on_confident += f.hands_on_confident_arms;
  }
  // Hands where the body has confident arms: some of the hands found are on
  // arms whose wrist, elbow and shoulder are all confident.
  fail_unless(on_confident >= 2, "only %d hands on confident arms", on_confident);
}
GST_END_TEST;

// The full model on the oneDNN engine (the other cases run lite on OpenCV
// DNN): the same bounds on the photo with raised hands.
GST_START_TEST(test_full_model) {
  const ImageFigures f = run_image(pose_test_shared_data_dir() + "/images/tfpose-handsup1.jpg",
                                   "model=full engine=onednn");
  fail_unless(f.hands >= 1);
  fail_unless(f.hands_on_confident_arms * 4 >= f.confident_arms * 3);
  fail_unless(f.worst_wrist_forearms <= kMaxWristDistanceForearms, "%.2f", f.worst_wrist_forearms);
}
GST_END_TEST;

guint array_length(JsonObject *person, const char *member) {
  return json_array_get_length(json_object_get_array_member(person, member));
}

// The OpenPose export of tfpose-handsup1.jpg through posehand and poseface,
// each with `props`, parsed; the caller unrefs it.
JsonParser *export_handsup1(const std::string &props) {
  PoseTestTempDir dir;
  const std::string launch = "filesrc location=\"" + pose_test_shared_data_dir() +
                             "/images/tfpose-handsup1.jpg\" ! jpegdec ! videoconvert ! posepaf ! "
                             "poseparse ! posehand " +
                             props + " ! poseface " + props +
                             " ! posemeta format=openpose location=" + std::string(dir.path) +
                             " ! fakesink";
  gchar *debug = nullptr;
  GError *err = run_to_error(launch, &debug);
  fail_unless(err == nullptr, "%s: %s", err ? err->message : "", debug ? debug : "");
  g_free(debug);
  gchar *text = nullptr;
  fail_unless(g_file_get_contents(dir.file("tfpose-handsup1_keypoints.json").c_str(), &text,
                                  nullptr, nullptr));
  JsonParser *parser = json_parser_new();
  fail_unless(json_parser_load_from_data(parser, text, -1, nullptr));
  g_free(text);
  return parser;
}

JsonArray *people_of(JsonParser *parser) {
  return json_object_get_array_member(json_node_get_object(json_parser_get_root(parser)), "people");
}

GST_START_TEST(test_openpose_export_lengths) {
  JsonParser *parser = export_handsup1("");
  JsonArray *people = people_of(parser);
  fail_unless(json_array_get_length(people) >= 1);
  int with_hand = 0;
  for (guint p = 0; p < json_array_get_length(people); ++p) {
    JsonObject *person = json_array_get_object_element(people, p);
    fail_unless_equals_int(array_length(person, "pose_keypoints_2d"), 18 * 3);
    fail_unless_equals_int(array_length(person, "face_keypoints_2d"), 70 * 3);
    fail_unless_equals_int(array_length(person, "hand_left_keypoints_2d"), 21 * 3);
    fail_unless_equals_int(array_length(person, "hand_right_keypoints_2d"), 21 * 3);
    JsonArray *right = json_object_get_array_member(person, "hand_right_keypoints_2d");
    JsonArray *left = json_object_get_array_member(person, "hand_left_keypoints_2d");
    with_hand +=
        json_array_get_double_element(right, 2) > 0 || json_array_get_double_element(left, 2) > 0;
  }
  fail_unless(with_hand >= 1, "no hand in the OpenPose export");
  g_object_unref(parser);
}
GST_END_TEST;

// Every hand and face value of the OpenPose export of tfpose-handsup1.jpg with
// `props` on both posehand and poseface.
std::vector<double> landmark_values(const std::string &props) {
  JsonParser *parser = export_handsup1(props);
  JsonArray *people = people_of(parser);
  std::vector<double> values;
  for (guint p = 0; p < json_array_get_length(people); ++p)
    for (const char *member :
         {"hand_left_keypoints_2d", "hand_right_keypoints_2d", "face_keypoints_2d"}) {
      JsonArray *a = json_object_get_array_member(json_array_get_object_element(people, p), member);
      for (guint i = 0; i < json_array_get_length(a); ++i)
        values.push_back(json_array_get_double_element(a, i));
    }
  g_object_unref(parser);
  return values;
}

// `engine` reaches the network: OpenCV DNN and oneDNN find the same hands and
// faces to well under a pixel, and not to the bit (two engines sum in other
// orders), so an element that ran one engine whatever `engine` said fails here.
GST_START_TEST(test_engine_property_is_honoured) {
  const std::vector<double> cv = landmark_values("engine=opencv");
  const std::vector<double> dnnl = landmark_values("engine=onednn");
  fail_unless_equals_int(static_cast<int>(cv.size()), static_cast<int>(dnnl.size()));
  fail_unless(cv.size() >= 21 * 3, "no hand or face values");
  double worst = 0.0;
  size_t differing = 0;
  for (size_t i = 0; i < cv.size(); ++i) {
    worst = std::max(worst, std::fabs(cv[i] - dnnl[i]));
    differing += cv[i] != dnnl[i];
  }
  fail_unless(worst < 0.5, "engines disagree by %.3f", worst);
  fail_unless(differing > 0,
              "engine=opencv and engine=onednn gave identical values: one engine ran");
}
GST_END_TEST;

}  // namespace

static Suite *posehand_poseface_suite(bool with_models) {
  Suite *s = suite_create("posehand_poseface");
  TCase *tc = tcase_create("general");
  tcase_set_timeout(tc, 300);
  suite_add_tcase(s, tc);
  tcase_add_test(tc, test_missing_model_is_a_clear_error);
  if (with_models) {
    tcase_add_test(tc, test_real_images);
    tcase_add_test(tc, test_full_model);
    tcase_add_test(tc, test_openpose_export_lengths);
    tcase_add_test(tc, test_engine_property_is_honoured);
  }
  return s;
}

// The error case always runs; the model cases need the models and the data,
// and without them the program exits 77 (skipped) once the error case passed.
int main(int argc, char **argv) {
  gst_check_init(&argc, &argv);
  const char *missing = missing_landmark_models();
  SRunner *sr = srunner_create(posehand_poseface_suite(missing == nullptr));
  srunner_run_all(sr, CK_NORMAL);
  const int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  if (failed) return 1;
  if (missing) {
    g_print("skipping the real-image cases: %s\n", missing);
    return 77;
  }
  return 0;
}
