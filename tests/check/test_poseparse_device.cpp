// poseparse device=cpu|opencl|auto: the OpenCL path (PoCL here) gives the same
// people as the CPU path on the real model's output, auto picks the CPU on a
// CPU-only OpenCL device, and device=opencl without a usable device fails at
// start-up with a message. Exits 77 without an OpenCL device, the model or
// ../shared/data.
// First: gstcheck.h defines fail(), which breaks standard headers after it.
#include "pose_test_paths.h"
#include "pose_test_pipeline.h"

#include <gst/app/gstappsink.h>
#include <gst/check/gstcheck.h>
#include <gst/gst.h>

#include <cmath>
#include <string>
#include <vector>

#include "gst/pose/pose_meta.h"
#include "gst_pose_config.h"
#include "pose/parse/opencl_postprocess.h"

static std::string g_image;

static std::string find_image(const char *name) {
  const std::string dir = pose_test_shared_data_dir();
  const std::string p = dir + "/images/" + name;
  return !dir.empty() && g_file_test(p.c_str(), G_FILE_TEST_IS_REGULAR) ? p : "";
}

struct Frame {
  std::vector<std::vector<GstPoseKeypoint>> people;
  std::vector<float> scores;
};

// Runs the image through posepaf ! poseparse device=<device> and returns the
// people of its one frame.
static Frame run(const char *device) {
  std::string error;
  GstSample *sample = pose_test_first_sample(
      pose_test_image_launch(g_image, std::string("name=parse device=") + device), 300 * GST_SECOND,
      &error);
  fail_unless(sample != nullptr, "%s", error.c_str());
  GstPoseMeta *meta = gst_buffer_get_pose_meta(gst_sample_get_buffer(sample));
  fail_unless(meta != nullptr);
  Frame f;
  const guint n = gst_pose_meta_get_n_people(meta);
  const guint k = gst_pose_meta_get_n_keypoints(meta);
  for (guint i = 0; i < n; ++i) {
    std::vector<GstPoseKeypoint> kps(k);
    for (guint j = 0; j < k; ++j) gst_pose_meta_get_keypoint(meta, i, j, &kps[j]);
    f.people.push_back(kps);
    f.scores.push_back(gst_pose_meta_get_person_score(meta, i));
  }
  gst_sample_unref(sample);
  return f;
}

GST_START_TEST(test_opencl_equals_cpu) {
  const Frame cpu = run("cpu");
  const Frame cl = run("opencl");
  fail_unless_equals_int(cpu.people.size(), 3);
  fail_unless_equals_int(cl.people.size(), cpu.people.size());
  for (size_t i = 0; i < cpu.people.size(); ++i) {
    fail_unless(std::fabs(cpu.scores[i] - cl.scores[i]) <= 1e-5f, "person %zu score %f vs %f", i,
                cpu.scores[i], cl.scores[i]);
    for (size_t j = 0; j < cpu.people[i].size(); ++j) {
      const GstPoseKeypoint &a = cpu.people[i][j], &b = cl.people[i][j];
      fail_unless_equals_int(a.visible, b.visible);
      fail_unless(std::fabs(a.x - b.x) <= 1e-3f && std::fabs(a.y - b.y) <= 1e-3f,
                  "person %zu keypoint %zu: (%f,%f) vs (%f,%f)", i, j, a.x, a.y, b.x, b.y);
    }
  }
  // auto: PoCL is a CPU device, so the CPU path (same result by construction).
  if (!pose::opencl_device_is_gpu()) fail_unless_equals_int(run("auto").people.size(), 3);
}
GST_END_TEST;

GST_START_TEST(test_opencl_without_device_errors) {
  // A device filter that matches nothing: create() fails, and device=opencl
  // must refuse to start with a message (auto falls back to the CPU).
  g_setenv("GST_POSE_OPENCL_DEVICE", "no-such-device-xyz", TRUE);
  GstElement *pipe = gst_parse_launch(
      "videotestsrc num-buffers=1 ! posepaf ! poseparse device=opencl ! fakesink", nullptr);
  fail_unless(pipe != nullptr);
  GstBus *bus = gst_element_get_bus(pipe);
  fail_unless_equals_int(gst_element_set_state(pipe, GST_STATE_PLAYING), GST_STATE_CHANGE_FAILURE);
  GstMessage *msg = gst_bus_timed_pop_filtered(bus, 10 * GST_SECOND, GST_MESSAGE_ERROR);
  fail_unless(msg != nullptr, "no error message");
  GError *err = nullptr;
  gst_message_parse_error(msg, &err, nullptr);
  fail_unless(strstr(err->message, "OpenCL") != nullptr, "message: %s", err->message);
  g_error_free(err);
  gst_message_unref(msg);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(bus);
  gst_object_unref(pipe);
  g_unsetenv("GST_POSE_OPENCL_DEVICE");
}
GST_END_TEST;

int main(int argc, char **argv) {
  // PoCL's threads do not survive check's fork per test.
  g_setenv("CK_FORK", "no", FALSE);
  gst_check_init(&argc, &argv);
  std::string why;
  g_image = find_image("tfpose-p3.jpg");
  if (!pose::opencl_available(&why)) {
    g_print("poseparse device: no OpenCL device (%s); skipped\n", why.c_str());
    return 77;
  }
  if (g_image.empty() || pose_test_default_model().empty()) {
    g_print("poseparse device: the default model or ../shared/data is absent; skipped\n");
    return 77;
  }
  Suite *s = suite_create("poseparse-device");
  TCase *tc = tcase_create("device");
  tcase_set_timeout(tc, 600);
  suite_add_tcase(s, tc);
  tcase_add_test(tc, test_opencl_equals_cpu);
  tcase_add_test(tc, test_opencl_without_device_errors);
  return gst_check_run_suite(s, "poseparse-device", __FILE__) ? 1 : 0;
}
