// posemeta format=openpose with the real model on tfpose-p3.jpg (600x471, 3
// people): the file is named as OpenPose names it ("tfpose-p3_keypoints.json"),
// part-candidates lists every keypoint of the people among its part's
// candidates, keypoint-scale gives pixel / (W - 1) and its -1..1 form, and the
// directory imports back as frame 0. Exits 77 without the model or the image.
// C++ headers first: gstcheck.h defines a fail() macro.
#include <cmath>
#include <string>
#include <vector>

#include "pose_test_paths.h"
#include "pose_test_tempdir.h"

#include <glib/gstdio.h>
#include <gst/check/gstcheck.h>
#include <json-glib/json-glib.h>

namespace {

constexpr double kW = 600, kH = 471;

std::string image() { return pose_test_shared_data_dir() + "/images/tfpose-p3.jpg"; }

void run(const std::string &launch) {
  GError *error = nullptr;
  GstElement *pipeline = gst_parse_launch(launch.c_str(), &error);
  fail_unless(pipeline && !error, "%s: %s", launch.c_str(), error ? error->message : "");
  gst_element_set_state(pipeline, GST_STATE_PLAYING);
  GstBus *bus = gst_element_get_bus(pipeline);
  GstMessage *m = gst_bus_timed_pop_filtered(
      bus, 120 * GST_SECOND, static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
  fail_unless(m != nullptr, "timeout: %s", launch.c_str());
  if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ERROR) {
    GError *e = nullptr;
    gst_message_parse_error(m, &e, nullptr);
    fail_unless(false, "%s: %s", launch.c_str(), e->message);
  }
  gst_message_unref(m);
  gst_element_set_state(pipeline, GST_STATE_NULL);
  gst_object_unref(bus);
  gst_object_unref(pipeline);
}

std::vector<std::string> names_in(const std::string &dir) {
  std::vector<std::string> names;
  if (GDir *d = g_dir_open(dir.c_str(), 0, nullptr)) {
    while (const gchar *n = g_dir_read_name(d)) names.emplace_back(n);
    g_dir_close(d);
  }
  return names;
}

// people[p] = flat pose_keypoints_2d; candidates[part] = flat x, y, score.
struct OpenPoseFile {
  std::vector<std::vector<double>> people, candidates;
};

std::vector<double> numbers(JsonArray *a) {
  std::vector<double> v;
  for (guint i = 0; i < json_array_get_length(a); ++i)
    v.push_back(json_array_get_double_element(a, i));
  return v;
}

OpenPoseFile read_openpose(const std::string &path) {
  JsonParser *parser = json_parser_new();
  GError *err = nullptr;
  fail_unless(json_parser_load_from_file(parser, path.c_str(), &err), "%s: %s", path.c_str(),
              err ? err->message : "");
  JsonObject *root = json_node_get_object(json_parser_get_root(parser));
  OpenPoseFile f;
  JsonArray *people = json_object_get_array_member(root, "people");
  for (guint i = 0; i < json_array_get_length(people); ++i)
    f.people.push_back(numbers(json_object_get_array_member(
        json_array_get_object_element(people, i), "pose_keypoints_2d")));
  if (json_object_has_member(root, "part_candidates")) {
    JsonObject *pc =
        json_array_get_object_element(json_object_get_array_member(root, "part_candidates"), 0);
    for (guint part = 0; json_object_has_member(pc, std::to_string(part).c_str()); ++part)
      f.candidates.push_back(
          numbers(json_object_get_array_member(pc, std::to_string(part).c_str())));
  }
  g_object_unref(parser);
  return f;
}

// One inference, three exports (a tee): pixels with part candidates, 0..1, -1..1.
void export_all(const PoseTestTempDir &tmp) {
  const std::string out = " ! queue ! posemeta format=openpose location=";
  run("filesrc location=" + image() +
      " ! jpegdec ! videoconvert ! posepaf ! poseparse ! tee name=t " + "t." + out +
      tmp.file("px") + " part-candidates=true ! fakesink " + "t." + out + tmp.file("unit") +
      " keypoint-scale=zero-to-one ! fakesink " + "t." + out + tmp.file("pm1") +
      " keypoint-scale=plus-minus-one ! fakesink");
}

}  // namespace

// (Each test runs the model once; under ASan that is the cost that counts.)
GST_START_TEST(test_image_name_and_candidates) {
  PoseTestTempDir tmp;
  export_all(tmp);
  const std::string dir = tmp.file("px");
  const std::vector<std::string> names = names_in(dir);
  fail_unless_equals_int(names.size(), 1);
  fail_unless_equals_string(names[0].c_str(), "tfpose-p3_keypoints.json");
  const OpenPoseFile f = read_openpose(dir + "/" + names[0]);
  fail_unless_equals_int(f.people.size(), 3);
  fail_unless_equals_int(f.candidates.size(), 18);
  // Every keypoint of a person is one of its part's candidates (the association
  // only picks among them).
  int matched = 0;
  for (const auto &person : f.people) {
    fail_unless_equals_int(person.size(), 18 * 3);
    for (size_t k = 0; k < 18; ++k) {
      if (person[3 * k + 2] <= 0) continue;
      bool found = false;
      const auto &c = f.candidates[k];
      for (size_t i = 0; i + 2 < c.size() && !found; i += 3)
        found = std::fabs(c[i] - person[3 * k]) < 1e-3 &&
                std::fabs(c[i + 1] - person[3 * k + 1]) < 1e-3 &&
                std::fabs(c[i + 2] - person[3 * k + 2]) < 1e-6;
      fail_unless(found, "keypoint %zu (%.2f, %.2f) is no candidate", k, person[3 * k],
                  person[3 * k + 1]);
      ++matched;
    }
  }
  fail_unless(matched >= 30, "only %d keypoints", matched);

  // Back in: the unnumbered image file is frame 0.
  const std::string jsonl = tmp.file("back.jsonl");
  run("filesrc location=" + image() +
      " ! jpegdec ! videoconvert ! poseimport format=openpose location=" + dir +
      " ! posemeta location=" + jsonl + " ! fakesink");
  gchar *text = nullptr;
  fail_unless(g_file_get_contents(jsonl.c_str(), &text, nullptr, nullptr));
  JsonParser *parser = json_parser_new();
  fail_unless(json_parser_load_from_data(parser, text, -1, nullptr));
  JsonObject *o = json_node_get_object(json_parser_get_root(parser));
  fail_unless_equals_int(json_array_get_length(json_object_get_array_member(o, "people")), 3);
  g_object_unref(parser);
  g_free(text);
}
GST_END_TEST;

GST_START_TEST(test_keypoint_scale) {
  PoseTestTempDir tmp;
  export_all(tmp);
  const std::string name = "/tfpose-p3_keypoints.json";
  const OpenPoseFile px = read_openpose(tmp.file("px") + name),
                     unit = read_openpose(tmp.file("unit") + name),
                     pm1 = read_openpose(tmp.file("pm1") + name);
  fail_unless_equals_int(px.people.size(), 3);
  fail_unless(unit.candidates.empty(), "part candidates without part-candidates=true");
  fail_unless_equals_int(unit.people.size(), 3);
  fail_unless_equals_int(pm1.people.size(), 3);
  for (size_t p = 0; p < 3; ++p) {
    for (size_t k = 0; k < 18; ++k) {
      const double x = px.people[p][3 * k], y = px.people[p][3 * k + 1],
                   c = px.people[p][3 * k + 2];
      fail_unless(unit.people[p][3 * k + 2] == c && pm1.people[p][3 * k + 2] == c);
      if (c <= 0) {
        fail_unless(unit.people[p][3 * k] == 0 && pm1.people[p][3 * k] == 0,
                    "missing keypoint moved");
        continue;
      }
      fail_unless(std::fabs(unit.people[p][3 * k] - x / (kW - 1)) < 1e-5);
      fail_unless(std::fabs(unit.people[p][3 * k + 1] - y / (kH - 1)) < 1e-5);
      fail_unless(std::fabs(pm1.people[p][3 * k] - (2 * x / (kW - 1) - 1)) < 1e-5);
      fail_unless(std::fabs(pm1.people[p][3 * k + 1] - (2 * y / (kH - 1) - 1)) < 1e-5);
      fail_unless(unit.people[p][3 * k] >= 0 && unit.people[p][3 * k] <= 1);
    }
  }
}
GST_END_TEST;

static Suite *openpose_suite(void) {
  Suite *s = suite_create("openpose-export");
  TCase *tc = tcase_create("model");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, test_image_name_and_candidates);
  tcase_add_test(tc, test_keypoint_scale);
  suite_add_tcase(s, tc);
  return s;
}

int main(int argc, char **argv) {
  if (const char *missing = pose_test_missing_data_or_model()) {
    g_print("skipping: %s\n", missing);
    return 77;
  }
  gst_check_init(&argc, &argv);
  Suite *s = openpose_suite();
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  const int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed == 0 ? 0 : 1;
}
