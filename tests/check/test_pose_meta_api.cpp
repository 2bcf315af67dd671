// GstPoseMeta C API: layouts of the three models, add/get/iterate, copies
// through gst_buffer_copy, and the scale transform through a real videoscale.
#include <gst/app/gstappsink.h>
#include <gst/app/gstappsrc.h>
#include <gst/check/gstcheck.h>
#include <gst/pose/pose_meta.h>
#include <gst/video/video.h>

#include <string>
#include <vector>

#include "pose/models.h"

namespace {

GstPoseKeypoint make_kp(float x, float y, float c) { return GstPoseKeypoint{x, y, c, TRUE}; }

// A buffer of a w x h RGBA frame (zeroed) for pipelines.
GstBuffer *new_frame(int w, int h) {
  GstBuffer *buf = gst_buffer_new_allocate(nullptr, static_cast<gsize>(w) * h * 4, nullptr);
  gst_buffer_memset(buf, 0, 0, static_cast<gsize>(w) * h * 4);
  GST_BUFFER_PTS(buf) = 0;
  GST_BUFFER_DURATION(buf) = GST_SECOND / 30;
  return buf;
}

// One person at index 0 with Nose (10,20) c=0.9 and Neck (30,40) c=0.5 on a
// 100x100 COCO frame.
GstPoseMeta *add_sample_meta(GstBuffer *buf) {
  GstPoseMeta *meta = gst_buffer_add_pose_meta_from_name(buf, "coco-18", 100, 100);
  fail_unless(meta != nullptr);
  const guint p = gst_pose_meta_add_person(meta, 7, 2.5f);
  GstPoseKeypoint nose = make_kp(10.f, 20.f, 0.9f);
  GstPoseKeypoint neck = make_kp(30.f, 40.f, 0.5f);
  fail_unless(gst_pose_meta_set_keypoint(meta, p, 0, &nose));
  fail_unless(gst_pose_meta_set_keypoint(meta, p, 1, &neck));
  fail_unless(gst_pose_meta_update_person_bbox(meta, p));
  return meta;
}

// Pushes one frame with the sample meta through `middle` (between an RGBA
// w_in x h_in appsrc and an appsink) and returns the output buffer (ref).
GstBuffer *run_through(const char *middle, int w_in, int h_in) {
  std::string desc =
      "appsrc name=src format=time caps=video/x-raw,format=RGBA,width=" + std::to_string(w_in) +
      ",height=" + std::to_string(h_in) + ",framerate=30/1 ! " + middle +
      " ! appsink name=sink sync=false";
  GError *err = nullptr;
  GstElement *pipe = gst_parse_launch(desc.c_str(), &err);
  fail_unless(pipe != nullptr && err == nullptr, "pipeline '%s': %s", desc.c_str(),
              err ? err->message : "");
  GstElement *src = gst_bin_get_by_name(GST_BIN(pipe), "src");
  GstElement *sink = gst_bin_get_by_name(GST_BIN(pipe), "sink");
  fail_unless(gst_element_set_state(pipe, GST_STATE_PLAYING) != GST_STATE_CHANGE_FAILURE);
  GstBuffer *in = new_frame(w_in, h_in);
  add_sample_meta(in);
  fail_unless(gst_app_src_push_buffer(GST_APP_SRC(src), in) == GST_FLOW_OK);
  gst_app_src_end_of_stream(GST_APP_SRC(src));
  GstSample *sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 10 * GST_SECOND);
  fail_unless(sample != nullptr, "no output from '%s'", middle);
  GstBuffer *out = gst_buffer_ref(gst_sample_get_buffer(sample));
  gst_sample_unref(sample);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(src);
  gst_object_unref(sink);
  gst_object_unref(pipe);
  return out;
}

}  // namespace

GST_START_TEST(test_builtin_layouts) {
  struct Expect {
    const char *name;
    GstPoseModelType type;
    guint n;
  };
  const Expect expects[] = {
      {"coco-18", GST_POSE_MODEL_TYPE_COCO_18, 18},
      {"body-25", GST_POSE_MODEL_TYPE_BODY_25, 25},
      {"mpi-15", GST_POSE_MODEL_TYPE_MPI_15, 15},
  };
  for (const Expect &e : expects) {
    GstPoseLayout *layout = gst_pose_layout_new_from_name(e.name);
    fail_unless(layout != nullptr, "layout %s", e.name);
    const pose::ModelDef &def = pose::model_def(static_cast<pose::ModelType>(e.type));
    fail_unless_equals_string(gst_pose_layout_get_name(layout), e.name);
    fail_unless_equals_int(gst_pose_layout_get_n_keypoints(layout), e.n);
    // Named locals: the check macros keep the pointer past the statement.
    const std::string name0(def.part_names[0]), name_last(def.part_names[e.n - 1]);
    fail_unless_equals_string(gst_pose_layout_get_keypoint_name(layout, 0), name0.c_str());
    fail_unless_equals_string(gst_pose_layout_get_keypoint_name(layout, e.n - 1),
                              name_last.c_str());
    fail_unless(gst_pose_layout_get_keypoint_name(layout, e.n) == nullptr);
    // Pairs are the drawn (non-redundant) limbs of the core table.
    fail_unless_equals_int(gst_pose_layout_get_n_pairs(layout), def.render_pairs.size());
    for (guint i = 0; i < def.render_pairs.size(); ++i) {
      guint a = 99, b = 99;
      fail_unless(gst_pose_layout_get_pair(layout, i, &a, &b));
      fail_unless_equals_int(a, def.render_pairs[i][0]);
      fail_unless_equals_int(b, def.render_pairs[i][1]);
    }
    fail_if(gst_pose_layout_get_pair(layout, def.render_pairs.size(), nullptr, nullptr));
    GstPoseModelType t = GST_POSE_MODEL_TYPE_MPI_15;
    fail_unless(gst_pose_layout_get_model_type(layout, &t));
    fail_unless_equals_int(t, e.type);
    gst_pose_layout_unref(layout);

    GstPoseLayout *by_model = gst_pose_layout_new_from_model(e.type);
    fail_unless_equals_string(gst_pose_layout_get_name(by_model), e.name);
    gst_pose_layout_unref(by_model);
  }
  // COCO specifics users rely on.
  GstPoseLayout *coco = gst_pose_layout_new_from_name("coco");
  fail_unless_equals_string(gst_pose_layout_get_name(coco), "coco-18");
  fail_unless_equals_string(gst_pose_layout_get_keypoint_name(coco, 0), "Nose");
  fail_unless_equals_string(gst_pose_layout_get_keypoint_name(coco, 1), "Neck");
  fail_unless_equals_int(gst_pose_layout_find_keypoint(coco, "RWrist"), 4);
  fail_unless_equals_int(gst_pose_layout_find_keypoint(coco, "Tail"), -1);
  fail_unless_equals_int(gst_pose_layout_get_n_pairs(coco), 17);
  guint a = 0, b = 0;
  fail_unless(gst_pose_layout_get_pair(coco, 0, &a, &b));
  fail_unless(a == 1 && b == 2);  // Neck-RShoulder
  gst_pose_layout_unref(coco);

  fail_unless(gst_pose_layout_new_from_name("coco-19") == nullptr);
  fail_unless(gst_pose_layout_new_from_model(static_cast<GstPoseModelType>(7)) == nullptr);
}
GST_END_TEST;

GST_START_TEST(test_custom_layout) {
  const gchar *names[] = {"head", "tail", "paw"};
  const guint pairs[] = {0, 1, 1, 2};
  GstPoseLayout *layout = gst_pose_layout_new_custom("critter-3", names, 3, pairs, 4);
  fail_unless(layout != nullptr);
  fail_unless_equals_string(gst_pose_layout_get_name(layout), "critter-3");
  fail_unless_equals_int(gst_pose_layout_get_n_keypoints(layout), 3);
  fail_unless_equals_string(gst_pose_layout_get_keypoint_name(layout, 2), "paw");
  fail_unless_equals_int(gst_pose_layout_get_n_pairs(layout), 2);
  guint a = 0, b = 0;
  fail_unless(gst_pose_layout_get_pair(layout, 1, &a, &b));
  fail_unless(a == 1 && b == 2);
  fail_if(gst_pose_layout_get_model_type(layout, nullptr));

  GstBuffer *buf = gst_buffer_new();
  GstPoseMeta *meta = gst_buffer_add_pose_meta(buf, layout, 64, 48);
  gst_pose_layout_unref(layout);  // the meta holds its own reference
  fail_unless_equals_string(gst_pose_meta_get_layout_name(meta), "critter-3");
  fail_unless_equals_int(gst_pose_meta_get_n_keypoints(meta), 3);
  fail_unless_equals_string(gst_pose_meta_get_keypoint_name(meta, 1), "tail");
  fail_unless(gst_pose_meta_get_pair(meta, 0, &a, &b) && a == 0 && b == 1);
  gst_buffer_unref(buf);

  // Bad definitions are refused, not accepted half-way.
  const guint bad_pairs[] = {0, 3};
  fail_unless(gst_pose_layout_new_custom("x", names, 3, bad_pairs, 2) == nullptr);
  fail_unless(gst_pose_layout_new_custom("x", names, 3, pairs, 3) == nullptr);
  fail_unless(gst_pose_layout_new_custom("", names, 3, nullptr, 0) == nullptr);
  fail_unless(gst_pose_layout_new_custom("x", names, 0, nullptr, 0) == nullptr);
}
GST_END_TEST;

GST_START_TEST(test_add_get_iterate) {
  GstBuffer *buf = gst_buffer_new();
  fail_unless(gst_buffer_get_pose_meta(buf) == nullptr);
  GstPoseMeta *meta = gst_buffer_add_pose_meta_from_name(buf, "body-25", 640, 480);
  fail_unless(meta != nullptr);
  fail_unless(gst_buffer_get_pose_meta(buf) == meta);
  fail_unless_equals_int(gst_pose_meta_get_width(meta), 640);
  fail_unless_equals_int(gst_pose_meta_get_height(meta), 480);
  fail_unless_equals_int(gst_pose_meta_get_n_keypoints(meta), 25);
  fail_unless_equals_int(gst_pose_meta_get_n_people(meta), 0);

  // Three people; person i has keypoint k at (10i + k, 100 + k) for even k.
  for (int i = 0; i < 3; ++i) {
    const guint p = gst_pose_meta_add_person(meta, 100 + i, 1.0f + i);
    fail_unless_equals_int(p, i);
    // A new person has all keypoints missing.
    fail_unless_equals_int(gst_pose_meta_get_n_visible_keypoints(meta, p), 0);
    for (guint k = 0; k < 25; k += 2) {
      GstPoseKeypoint kp = make_kp(10.f * i + k, 100.f + k, 0.5f);
      fail_unless(gst_pose_meta_set_keypoint(meta, p, k, &kp));
    }
    fail_unless(gst_pose_meta_update_person_bbox(meta, p));
  }
  fail_unless_equals_int(gst_pose_meta_get_n_people(meta), 3);
  for (guint p = 0; p < gst_pose_meta_get_n_people(meta); ++p) {
    fail_unless_equals_int(gst_pose_meta_get_person_id(meta, p), 100 + p);
    fail_unless_equals_float(gst_pose_meta_get_person_score(meta, p), 1.0f + p);
    fail_unless_equals_int(gst_pose_meta_get_n_visible_keypoints(meta, p), 13);
    guint n = 0;
    const GstPoseKeypoint *kps = gst_pose_meta_get_keypoints(meta, p, &n);
    fail_unless_equals_int(n, 25);
    for (guint k = 0; k < n; ++k) {
      GstPoseKeypoint kp;
      fail_unless(gst_pose_meta_get_keypoint(meta, p, k, &kp));
      fail_unless_equals_int(kp.visible, kps[k].visible);
      if (k % 2 == 0) {
        fail_unless(kp.visible);
        fail_unless_equals_float(kp.x, 10.f * p + k);
        fail_unless_equals_float(kp.y, 100.f + k);
        fail_unless_equals_float(kp.confidence, 0.5f);
      } else {
        fail_if(kp.visible);
        fail_unless_equals_float(kp.confidence, 0.f);
      }
    }
    gfloat x, y, w, h;
    fail_unless(gst_pose_meta_get_person_bbox(meta, p, &x, &y, &w, &h));
    fail_unless_equals_float(x, 10.f * p);
    fail_unless_equals_float(y, 100.f);
    fail_unless_equals_float(w, 24.f);
    fail_unless_equals_float(h, 24.f);
  }
  // Out of range: FALSE and zeroed outputs, never a crash.
  GstPoseKeypoint kp = make_kp(1, 2, 3);
  fail_if(gst_pose_meta_get_keypoint(meta, 3, 0, &kp));
  fail_if(kp.visible);
  fail_if(gst_pose_meta_get_keypoint(meta, 0, 25, &kp));
  fail_if(gst_pose_meta_set_keypoint(meta, 0, 25, &kp));
  fail_unless(gst_pose_meta_get_keypoints(meta, 5, nullptr) == nullptr);
  fail_unless_equals_int(gst_pose_meta_get_person_id(meta, 5), -1);
  GstPoseKeypoint few[2] = {};
  fail_if(gst_pose_meta_set_keypoints(meta, 0, few, 2));

  // Edits.
  fail_unless(gst_pose_meta_set_person_id(meta, 1, 42));
  fail_unless(gst_pose_meta_set_person_score(meta, 1, 9.f));
  fail_unless(gst_pose_meta_set_person_bbox(meta, 1, 1.f, 2.f, 3.f, 4.f));
  gfloat bx = 0;
  gst_pose_meta_get_person_bbox(meta, 1, &bx, nullptr, nullptr, nullptr);
  fail_unless_equals_float(bx, 1.f);
  fail_unless(gst_pose_meta_remove_person(meta, 0));
  fail_unless_equals_int(gst_pose_meta_get_n_people(meta), 2);
  fail_unless_equals_int(gst_pose_meta_get_person_id(meta, 0), 42);
  fail_if(gst_pose_meta_remove_person(meta, 2));
  gst_pose_meta_clear_people(meta);
  fail_unless_equals_int(gst_pose_meta_get_n_people(meta), 0);
  gst_buffer_unref(buf);
}
GST_END_TEST;

GST_START_TEST(test_buffer_copy_is_deep) {
  GstBuffer *buf = gst_buffer_new();
  add_sample_meta(buf);
  GstBuffer *copy = gst_buffer_copy(buf);
  GstPoseMeta *cm = gst_buffer_get_pose_meta(copy);
  fail_unless(cm != nullptr, "gst_buffer_copy lost the pose meta");
  fail_unless_equals_string(gst_pose_meta_get_layout_name(cm), "coco-18");
  fail_unless_equals_int(gst_pose_meta_get_width(cm), 100);
  fail_unless_equals_int(gst_pose_meta_get_n_people(cm), 1);
  fail_unless_equals_int(gst_pose_meta_get_person_id(cm, 0), 7);
  fail_unless_equals_float(gst_pose_meta_get_person_score(cm, 0), 2.5f);
  GstPoseKeypoint kp;
  fail_unless(gst_pose_meta_get_keypoint(cm, 0, 1, &kp));
  fail_unless(kp.visible && kp.x == 30.f && kp.y == 40.f && kp.confidence == 0.5f);
  // Changing the copy leaves the original alone.
  GstPoseKeypoint moved = make_kp(1.f, 1.f, 1.f);
  gst_pose_meta_set_keypoint(cm, 0, 1, &moved);
  gst_pose_meta_add_person(cm, 8, 1.f);
  GstPoseMeta *om = gst_buffer_get_pose_meta(buf);
  fail_unless_equals_int(gst_pose_meta_get_n_people(om), 1);
  gst_pose_meta_get_keypoint(om, 0, 1, &kp);
  fail_unless_equals_float(kp.x, 30.f);
  gst_buffer_unref(buf);
  gst_buffer_unref(copy);
}
GST_END_TEST;

GST_START_TEST(test_scale_method) {
  GstBuffer *buf = gst_buffer_new();
  GstPoseMeta *meta = add_sample_meta(buf);
  gst_pose_meta_scale(meta, 50, 200);
  GstPoseKeypoint kp;
  gst_pose_meta_get_keypoint(meta, 0, 0, &kp);
  fail_unless_equals_float(kp.x, 5.f);
  fail_unless_equals_float(kp.y, 40.f);
  fail_unless_equals_int(gst_pose_meta_get_width(meta), 50);
  fail_unless_equals_int(gst_pose_meta_get_height(meta), 200);
  // Missing keypoints stay (0, 0), missing.
  gst_pose_meta_get_keypoint(meta, 0, 5, &kp);
  fail_if(kp.visible);
  fail_unless(kp.x == 0.f && kp.y == 0.f);
  gst_buffer_unref(buf);
}
GST_END_TEST;

// The contract: (10, 20) on 100x100 arrives at (20, 40) on 200x200
// through a real videoscale (coordinates multiplied by the size ratio).
GST_START_TEST(test_videoscale_scales_keypoints) {
  GstBuffer *out = run_through("videoscale ! video/x-raw,width=200,height=200", 100, 100);
  GstPoseMeta *meta = gst_buffer_get_pose_meta(out);
  fail_unless(meta != nullptr, "videoscale dropped the pose meta");
  fail_unless_equals_int(gst_pose_meta_get_width(meta), 200);
  fail_unless_equals_int(gst_pose_meta_get_height(meta), 200);
  fail_unless_equals_int(gst_pose_meta_get_n_people(meta), 1);
  GstPoseKeypoint kp;
  fail_unless(gst_pose_meta_get_keypoint(meta, 0, 0, &kp));
  fail_unless(kp.visible);
  fail_unless_equals_float(kp.x, 20.f);
  fail_unless_equals_float(kp.y, 40.f);
  fail_unless_equals_float(kp.confidence, 0.9f);
  fail_unless(gst_pose_meta_get_keypoint(meta, 0, 1, &kp));
  fail_unless_equals_float(kp.x, 60.f);
  fail_unless_equals_float(kp.y, 80.f);
  gfloat x, y, w, h;
  gst_pose_meta_get_person_bbox(meta, 0, &x, &y, &w, &h);
  fail_unless_equals_float(x, 20.f);
  fail_unless_equals_float(y, 40.f);
  fail_unless_equals_float(w, 40.f);
  fail_unless_equals_float(h, 40.f);
  gst_buffer_unref(out);
}
GST_END_TEST;

// Non-uniform down-scaling, with videoconvert, queue and tee on the way
// (colour conversion and plain forwarding keep the meta unchanged).
GST_START_TEST(test_convert_queue_tee_scale) {
  GstBuffer *out = run_through(
      "videoconvert ! video/x-raw,format=I420 ! queue ! tee ! queue ! videoscale ! "
      "video/x-raw,width=50,height=400 ! videoconvert ! video/x-raw,format=RGB",
      100, 100);
  GstPoseMeta *meta = gst_buffer_get_pose_meta(out);
  fail_unless(meta != nullptr, "the pose meta was dropped");
  fail_unless_equals_int(gst_pose_meta_get_width(meta), 50);
  fail_unless_equals_int(gst_pose_meta_get_height(meta), 400);
  GstPoseKeypoint kp;
  fail_unless(gst_pose_meta_get_keypoint(meta, 0, 0, &kp));
  fail_unless_equals_float(kp.x, 5.f);
  fail_unless_equals_float(kp.y, 80.f);
  gst_buffer_unref(out);
}
GST_END_TEST;

// The predicted flag and the raw keypoints: default off / none, set, copied
// with the buffer, scaled with the keypoints, removable, range-checked.
GST_START_TEST(test_predicted_and_raw_keypoints) {
  GstBuffer *buf = gst_buffer_new();
  GstPoseMeta *meta = add_sample_meta(buf);
  fail_if(gst_pose_meta_get_person_predicted(meta, 0));
  guint n = 9;
  fail_unless(gst_pose_meta_get_raw_keypoints(meta, 0, &n) == nullptr);
  fail_unless_equals_int(n, 0);
  fail_unless(gst_pose_meta_set_person_predicted(meta, 0, TRUE));
  fail_unless(gst_pose_meta_get_person_predicted(meta, 0));
  fail_if(gst_pose_meta_set_person_predicted(meta, 3, TRUE));
  fail_if(gst_pose_meta_get_person_predicted(meta, 3));

  std::vector<GstPoseKeypoint> raw(gst_pose_meta_get_n_keypoints(meta),
                                   GstPoseKeypoint{0, 0, 0, FALSE});
  raw[0] = make_kp(11.f, 21.f, 0.5f);
  fail_if(gst_pose_meta_set_raw_keypoints(meta, 0, raw.data(), 3), "wrong count accepted");
  fail_unless(gst_pose_meta_set_raw_keypoints(meta, 0, raw.data(), raw.size()));
  GstBuffer *copy = gst_buffer_copy(buf);
  GstPoseMeta *cm = gst_buffer_get_pose_meta(copy);
  fail_unless(gst_pose_meta_get_person_predicted(cm, 0));
  const GstPoseKeypoint *got = gst_pose_meta_get_raw_keypoints(cm, 0, &n);
  fail_unless(got != nullptr && n == raw.size());
  fail_unless_equals_float(got[0].x, 11.f);
  // Scaled like the keypoints (100x100 -> 200x50).
  gst_pose_meta_scale(cm, 200, 50);
  got = gst_pose_meta_get_raw_keypoints(cm, 0, &n);
  fail_unless_equals_float(got[0].x, 22.f);
  fail_unless_equals_float(got[0].y, 10.5f);
  // NULL, 0 removes them.
  fail_unless(gst_pose_meta_set_raw_keypoints(cm, 0, nullptr, 0));
  fail_unless(gst_pose_meta_get_raw_keypoints(cm, 0, &n) == nullptr);
  gst_buffer_unref(copy);
  gst_buffer_unref(buf);
}
GST_END_TEST;

// The three scores (docs/METADATA.md, "Scores"): the summed part and limb
// scores, the mean (score) and OpenPose's normalised score.
GST_START_TEST(test_person_scores) {
  GstBuffer *buf = gst_buffer_new();
  GstPoseMeta *meta = add_sample_meta(buf);  // score 2.5, 2 visible keypoints
  // Without a stored sum it is the score times the parts found.
  fail_unless_equals_float(gst_pose_meta_get_person_score_sum(meta, 0), 5.f);
  const pose::ModelDef &coco = pose::model_def(pose::ModelType::kCoco18);
  const double coco_denom = coco.num_parts() + static_cast<double>(coco.limbs.size());
  fail_unless_equals_int(static_cast<int>(coco_denom), 37);  // OpenPose's 18 parts + 19 limbs
  fail_unless_equals_float(gst_pose_meta_get_person_openpose_score(meta, 0),
                           static_cast<gfloat>(5.0 / 37));
  // A stored sum is returned as is and drives OpenPose's score; the score stays.
  fail_unless(gst_pose_meta_set_person_score_sum(meta, 0, 5.25f));
  fail_unless_equals_float(gst_pose_meta_get_person_score_sum(meta, 0), 5.25f);
  fail_unless_equals_float(gst_pose_meta_get_person_score(meta, 0), 2.5f);
  fail_unless_equals_float(gst_pose_meta_get_person_openpose_score(meta, 0),
                           static_cast<gfloat>(5.25 / 37));
  // Copies keep it; out of range is 0 / FALSE.
  GstBuffer *copy = gst_buffer_copy(buf);
  fail_unless_equals_float(gst_pose_meta_get_person_score_sum(gst_buffer_get_pose_meta(copy), 0),
                           5.25f);
  gst_buffer_unref(copy);
  fail_if(gst_pose_meta_set_person_score_sum(meta, 1, 1.f));
  fail_unless_equals_float(gst_pose_meta_get_person_score_sum(meta, 1), 0.f);
  fail_unless_equals_float(gst_pose_meta_get_person_openpose_score(meta, 1), 0.f);
  gst_buffer_unref(buf);

  // A custom layout divides by its keypoints plus pairs.
  const gchar *names[] = {"head", "tail", "paw"};
  const guint pairs[] = {0, 1, 1, 2};
  GstPoseLayout *layout = gst_pose_layout_new_custom("critter-3", names, 3, pairs, 4);
  buf = gst_buffer_new();
  meta = gst_buffer_add_pose_meta(buf, layout, 64, 48);
  gst_pose_layout_unref(layout);
  gst_pose_meta_add_person(meta, -1, 1.f);
  fail_unless(gst_pose_meta_set_person_score_sum(meta, 0, 2.5f));
  fail_unless_equals_float(gst_pose_meta_get_person_openpose_score(meta, 0), 0.5f);
  gst_buffer_unref(buf);
}
GST_END_TEST;

static Suite *pose_meta_api_suite() {
  Suite *s = suite_create("pose_meta_api");
  TCase *tc = tcase_create("general");
  tcase_set_timeout(tc, 60);
  suite_add_tcase(s, tc);
  tcase_add_test(tc, test_builtin_layouts);
  tcase_add_test(tc, test_custom_layout);
  tcase_add_test(tc, test_add_get_iterate);
  tcase_add_test(tc, test_buffer_copy_is_deep);
  tcase_add_test(tc, test_scale_method);
  tcase_add_test(tc, test_predicted_and_raw_keypoints);
  tcase_add_test(tc, test_person_scores);
  tcase_add_test(tc, test_videoscale_scales_keypoints);
  tcase_add_test(tc, test_convert_queue_tee_scale);
  return s;
}

GST_CHECK_MAIN(pose_meta_api)
