// posetrack: ids that follow people whatever poseparse's order, predicted
// poses on frames posepaf skipped (and "predicted" in JSON), smoothing with
// raw keypoints kept, predict=false, resets on a caps change and a flush, id
// -1 for tentative tracks, bad property values, and the real video through
// posepaf inference-interval=2 ! poseparse ! posetrack (skipped without data).
// The C++ headers first: gstcheck.h defines a fail() macro that breaks them.
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <glib/gstdio.h>
#include <gst/check/gstcheck.h>
#include <gst/check/gstharness.h>
#include <gst/video/video.h>
#include <gst/pose/pose_json.h>
#include <gst/pose/pose_meta.h>
#include <gst/pose/pose_tensor_meta.h>

#include "pose_test_paths.h"
#include "pose_test_properties.h"
#include "pose/track/tracker.h"

namespace {

constexpr int kWidth = 640, kHeight = 480;
const char *kCaps = "video/x-raw,format=GRAY8,width=640,height=480,framerate=30/1";

struct Body {
  float x, y;  // top left of the 3 x 6 keypoint grid
};

// A buffer at frame f (PTS f / 30 s) whose pose meta holds the bodies in
// this order, ids -1 as poseparse writes them; with `stale` a tensor meta
// saying the network did not run on it.
GstBuffer *make_buffer(int f, const std::vector<Body> &bodies, bool with_tensor = false,
                       bool stale = false, float noise = 0.f) {
  GstBuffer *buf = gst_buffer_new_allocate(nullptr, kWidth * kHeight, nullptr);
  gst_buffer_memset(buf, 0, 0, kWidth * kHeight);
  GST_BUFFER_PTS(buf) = gst_util_uint64_scale(f, GST_SECOND, 30);
  GST_BUFFER_DURATION(buf) = GST_SECOND / 30;
  GstPoseMeta *meta = gst_buffer_add_pose_meta_from_name(buf, "coco-18", kWidth, kHeight);
  for (size_t b = 0; b < bodies.size(); ++b) {
    const guint idx = gst_pose_meta_add_person(meta, -1, 0.8f);
    for (guint k = 0; k < 18; ++k) {
      // Deterministic "noise": alternating sign per frame and keypoint.
      const float n = noise * (((f + k) % 2) ? 1.f : -1.f);
      const GstPoseKeypoint kp{bodies[b].x + 20.f * (k % 3) + n, bodies[b].y + 20.f * (k / 3), 0.9f,
                               TRUE};
      gst_pose_meta_set_keypoint(meta, idx, k, &kp);
    }
    gst_pose_meta_update_person_bbox(meta, idx);
  }
  if (with_tensor) {
    std::vector<float> zeros(57, 0.f);
    GBytes *bytes = g_bytes_new(zeros.data(), zeros.size() * sizeof(float));
    GstPoseTensorMeta *tm =
        gst_buffer_add_pose_tensor_meta(buf, bytes, GST_POSE_MODEL_TYPE_COCO_18, 57, 1, 1);
    g_bytes_unref(bytes);
    tm->stale = stale;
  }
  return buf;
}

GstHarness *new_harness(const char *props = "") {
  std::string desc = std::string("posetrack ") + props;
  GstHarness *h = gst_harness_new_parse(desc.c_str());
  gst_harness_set_src_caps_str(h, kCaps);
  return h;
}

std::vector<gint> ids_of(GstBuffer *buf) {
  std::vector<gint> ids;
  GstPoseMeta *meta = gst_buffer_get_pose_meta(buf);
  fail_unless(meta != nullptr);
  for (guint p = 0; p < gst_pose_meta_get_n_people(meta); ++p)
    ids.push_back(gst_pose_meta_get_person_id(meta, p));
  return ids;
}

GST_START_TEST(test_ids_follow_people) {
  GstHarness *h = new_harness();
  for (int f = 0; f < 20; ++f) {
    const Body a{100.f + 4 * f, 100}, b{400.f - 4 * f, 120};
    // poseparse's order changes from frame to frame; ids must not.
    GstBuffer *out = gst_harness_push_and_pull(
        h, make_buffer(f, f % 2 ? std::vector<Body>{b, a} : std::vector<Body>{a, b}));
    const std::vector<gint> ids = ids_of(out);
    fail_unless_equals_int(ids.size(), 2);
    fail_unless_equals_int(ids[f % 2 ? 1 : 0], 0);
    fail_unless_equals_int(ids[f % 2 ? 0 : 1], 1);
    GstPoseMeta *meta = gst_buffer_get_pose_meta(out);
    fail_if(gst_pose_meta_get_person_predicted(meta, 0));
    // Smoothing is off by default: keypoints as detected, no raw copy.
    GstPoseKeypoint kp;
    gst_pose_meta_get_keypoint(meta, f % 2 ? 1 : 0, 0, &kp);
    fail_unless_equals_float(kp.x, 100.f + 4 * f);
    guint n_raw = 7;
    fail_unless(gst_pose_meta_get_raw_keypoints(meta, 0, &n_raw) == nullptr);
    fail_unless_equals_int(n_raw, 0);
    gst_buffer_unref(out);
  }
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_new_people_new_ids_never_reused) {
  GstHarness *h = new_harness("max-lost-frames=5");
  int f = 0;
  for (; f < 5; ++f) gst_buffer_unref(gst_harness_push_and_pull(h, make_buffer(f, {{100, 100}})));
  // Gone for 3 frames: back with id 0.
  for (int i = 0; i < 3; ++i, ++f)
    gst_buffer_unref(gst_harness_push_and_pull(h, make_buffer(f, {})));
  GstBuffer *out = gst_harness_push_and_pull(h, make_buffer(f++, {{100, 100}, {400, 300}}));
  std::vector<gint> ids = ids_of(out);
  gst_buffer_unref(out);
  fail_unless(ids == (std::vector<gint>{0, 1}), "ids %d %d", ids[0], ids[1]);
  // Gone for longer than max-lost-frames: a new id, 0 and 1 are not reused.
  for (int i = 0; i < 8; ++i, ++f)
    gst_buffer_unref(gst_harness_push_and_pull(h, make_buffer(f, {})));
  out = gst_harness_push_and_pull(h, make_buffer(f++, {{100, 100}}));
  ids = ids_of(out);
  gst_buffer_unref(out);
  fail_unless_equals_int(ids[0], 2);
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_predicted_frames) {
  GstHarness *h = new_harness();
  // Inferred on even frames (fresh tensor), skipped on odd ones: the stale
  // meta repeats the last inferred people, as poseparse does.
  for (int f = 0; f < 10; ++f) {
    const int source = f - f % 2;
    GstBuffer *out =
        gst_harness_push_and_pull(h, make_buffer(f, {{100.f + 6 * source, 100}}, true, f % 2 == 1));
    GstPoseMeta *meta = gst_buffer_get_pose_meta(out);
    fail_unless_equals_int(gst_pose_meta_get_n_people(meta), 1);
    fail_unless_equals_int(gst_pose_meta_get_person_id(meta, 0), 0);
    fail_unless_equals_int(gst_pose_meta_get_person_predicted(meta, 0), f % 2 == 1);
    GstPoseKeypoint kp;
    gst_pose_meta_get_keypoint(meta, 0, 0, &kp);
    fail_unless(kp.visible);
    // 6 px a frame: the prediction is where the person is, not where they were.
    // (The velocity is learnt over the first inferred frames.)
    if (f >= 5) fail_unless(std::fabs(kp.x - (100.f + 6 * f)) < 1.5f, "frame %d: x %f", f, kp.x);
    gchar *json = gst_pose_meta_to_json(meta, f, GST_BUFFER_PTS(out), nullptr, 0, 0);
    fail_unless_equals_int(strstr(json, "\"predicted\":true") != nullptr, f % 2 == 1);
    fail_unless(strstr(json, "\"id\":0") != nullptr, "%s", json);
    g_free(json);
    gst_buffer_unref(out);
  }
  gst_harness_teardown(h);
}
GST_END_TEST;

// Smoothed noise, 64 px wider than the frame (texture_width() columns).
int texture_width() { return kWidth + 64; }
std::vector<guint8> smoothed_texture() {
  const int kTexW = texture_width();
  std::vector<guint8> texture(static_cast<size_t>(kTexW) * kHeight);
  guint32 state = 12345;
  for (guint8 &v : texture) v = static_cast<guint8>((state = state * 1664525u + 1013904223u) >> 24);
  // A 5x5 box blur twice: smooth enough for the flow's gradients.
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<guint8> out(texture.size());
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kTexW; ++x) {
        int sum = 0, n = 0;
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) {
            const int yy = y + dy, xx = x + dx;
            if (yy < 0 || yy >= kHeight || xx < 0 || xx >= kTexW) continue;
            sum += texture[static_cast<size_t>(yy) * kTexW + xx];
            ++n;
          }
        out[static_cast<size_t>(y) * kTexW + x] = static_cast<guint8>(sum / n);
      }
    texture.swap(out);
  }
  return texture;
}

// The texture moving right 4 px a frame on frames 0..4, then back 8 px on
// frame 5, with one person detected on the even frames (odd ones stale), in
// `format`: GRAY8, or a packed 8-bit RGB order of `bpp` bytes whose colour
// bytes all hold the texture value (its grey under any luma weights summing
// to 1) and whose padding is 0. Returns keypoint 0's x on frame 5 as
// posetrack predict-with=`with` places it.
float frame5_x(const char *format, int bpp, const char *with) {
  const std::vector<guint8> texture = smoothed_texture();
  const int kTexW = texture_width();
  auto shift = [](int f) { return f <= 4 ? 4 * f : 16 - 8 * (f - 4); };
  GstVideoInfo info;
  gst_video_info_set_format(&info, gst_video_format_from_string(format), kWidth, kHeight);
  auto frame = [&](int f, bool stale) {
    const int detected_at = f - f % 2;
    GstBuffer *buf = make_buffer(f, {{100.f + shift(detected_at), 100}}, true, stale);
    gst_buffer_replace_all_memory(buf, gst_allocator_alloc(nullptr, info.size, nullptr));
    GstVideoFrame vf;
    fail_unless(gst_video_frame_map(&vf, &info, buf, GST_MAP_WRITE));
    auto *data = static_cast<guint8 *>(GST_VIDEO_FRAME_PLANE_DATA(&vf, 0));
    const int stride = GST_VIDEO_FRAME_PLANE_STRIDE(&vf, 0);
    const bool grey = GST_VIDEO_FRAME_N_COMPONENTS(&vf) == 1;
    const int offsets[] = {GST_VIDEO_FRAME_COMP_OFFSET(&vf, GST_VIDEO_COMP_R),
                           GST_VIDEO_FRAME_COMP_OFFSET(&vf, GST_VIDEO_COMP_G),
                           GST_VIDEO_FRAME_COMP_OFFSET(&vf, GST_VIDEO_COMP_B)};
    // Pixel x of the frame shows texture column x - shift + 32.
    for (int y = 0; y < kHeight; ++y) {
      guint8 *row = data + static_cast<ptrdiff_t>(y) * stride;
      memset(row, 0, static_cast<size_t>(kWidth) * bpp);
      for (int x = 0; x < kWidth; ++x) {
        const guint8 v = texture[static_cast<size_t>(y) * kTexW + (x - shift(f) + 32)];
        if (grey)
          row[x] = v;
        else
          for (int c : offsets) row[x * bpp + c] = v;
      }
    }
    gst_video_frame_unmap(&vf);
    return buf;
  };
  GstHarness *h = gst_harness_new_parse((std::string("posetrack predict-with=") + with).c_str());
  const std::string caps = std::string("video/x-raw,format=") + format +
                           ",width=" + std::to_string(kWidth) +
                           ",height=" + std::to_string(kHeight) + ",framerate=30/1";
  gst_harness_set_src_caps_str(h, caps.c_str());
  float x5 = 0;
  for (int f = 0; f <= 5; ++f) {
    GstBuffer *out = gst_harness_push_and_pull(h, frame(f, f % 2 == 1));
    GstPoseMeta *meta = gst_buffer_get_pose_meta(out);
    fail_unless_equals_int(gst_pose_meta_get_n_people(meta), 1);
    GstPoseKeypoint kp;
    gst_pose_meta_get_keypoint(meta, 0, 0, &kp);
    if (f == 5) x5 = kp.x;
    gst_buffer_unref(out);
  }
  gst_harness_teardown(h);
  return x5;
}

// Optical flow on skipped frames: a textured frame whose texture moves right
// for the inferred frames and then back on the skipped one. The motion model
// carries the person on (wrong here), the flow follows the pixels.
GST_START_TEST(test_optical_flow_follows_pixels) {
  // Frame 5: detected at 116 on frame 4, the content is at 108 now.
  const float flow = frame5_x("GRAY8", 1, "optical-flow");
  fail_unless(std::fabs(flow - 108.f) < 1.f, "optical flow: x %f", flow);
  const float motion = frame5_x("GRAY8", 1, "motion");
  fail_unless(motion > 116.f, "motion model: x %f", motion);
}
GST_END_TEST;

// The flow on packed RGB frames (posetrack's grey image by cv::cvtColor, or
// reordered first for xRGB) gives what it gives on the same grey frame.
GST_START_TEST(test_optical_flow_on_packed_rgb) {
  const float on_grey = frame5_x("GRAY8", 1, "optical-flow");
  for (const auto &f :
       {std::make_pair("RGB", 3), std::make_pair("BGRx", 4), std::make_pair("xRGB", 4)}) {
    const float x = frame5_x(f.first, f.second, "optical-flow");
    fail_unless(std::fabs(x - 108.f) < 1.f, "%s: optical flow x %f", f.first, x);
    fail_unless(std::fabs(x - on_grey) < 1e-3f, "%s: x %f, on GRAY8 %f", f.first, x, on_grey);
  }
}
GST_END_TEST;

GST_START_TEST(test_predict_off_keeps_stale_poses) {
  GstHarness *h = new_harness("predict=false");
  for (int f = 0; f < 6; ++f) {
    const int source = f - f % 2;
    GstBuffer *out =
        gst_harness_push_and_pull(h, make_buffer(f, {{100.f + 6 * source, 100}}, true, f % 2 == 1));
    GstPoseMeta *meta = gst_buffer_get_pose_meta(out);
    fail_unless_equals_int(gst_pose_meta_get_person_id(meta, 0), 0);
    fail_if(gst_pose_meta_get_person_predicted(meta, 0));
    GstPoseKeypoint kp;
    gst_pose_meta_get_keypoint(meta, 0, 0, &kp);
    fail_unless_equals_float(kp.x, 100.f + 6 * source);
    gst_buffer_unref(out);
  }
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_smoothing_keeps_raw) {
  GstHarness *h = new_harness("smooth=true keep-raw=true");
  double raw_jitter = 0, out_jitter = 0;
  for (int f = 0; f < 60; ++f) {
    GstBuffer *out = gst_harness_push_and_pull(h, make_buffer(f, {{200, 100}}, false, false, 3.f));
    GstPoseMeta *meta = gst_buffer_get_pose_meta(out);
    guint n_raw = 0;
    const GstPoseKeypoint *raw = gst_pose_meta_get_raw_keypoints(meta, 0, &n_raw);
    fail_unless_equals_int(n_raw, 18);
    // The raw keypoint is the input's, exactly.
    fail_unless_equals_float(raw[0].x, 200.f + 3.f * ((f % 2) ? 1.f : -1.f));
    GstPoseKeypoint kp;
    gst_pose_meta_get_keypoint(meta, 0, 0, &kp);
    if (f >= 10) {
      raw_jitter += std::fabs(raw[0].x - 200.f);
      out_jitter += std::fabs(kp.x - 200.f);
    }
    if (f == 59) {
      gchar *json = gst_pose_meta_to_json(meta, f, GST_BUFFER_PTS(out), nullptr, 0, 0);
      fail_unless(strstr(json, "\"raw_keypoints\":[[") != nullptr, "%s", json);
      // ... and reads back.
      GstBuffer *back = gst_buffer_new();
      GError *error = nullptr;
      GstPoseMeta *read =
          gst_buffer_add_pose_meta_from_json(back, json, 0, nullptr, nullptr, &error);
      fail_unless(read != nullptr, "%s", error ? error->message : "");
      guint n = 0;
      const GstPoseKeypoint *rr = gst_pose_meta_get_raw_keypoints(read, 0, &n);
      fail_unless(n == 18 && rr[0].x == raw[0].x);
      gst_buffer_unref(back);
      g_free(json);
    }
    gst_buffer_unref(out);
  }
  fail_unless(out_jitter < 0.3 * raw_jitter, "smoothed %f vs raw %f", out_jitter, raw_jitter);
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_tentative_tracks_untracked) {
  GstHarness *h = new_harness("min-hits=3");
  std::vector<gint> seen;
  for (int f = 0; f < 4; ++f) {
    GstBuffer *out = gst_harness_push_and_pull(h, make_buffer(f, {{100, 100}}));
    seen.push_back(ids_of(out)[0]);
    gst_buffer_unref(out);
  }
  fail_unless(seen == (std::vector<gint>{-1, -1, 0, 0}));
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_caps_change_and_flush_reset) {
  GstHarness *h = new_harness();
  int f = 0;
  for (; f < 3; ++f) gst_buffer_unref(gst_harness_push_and_pull(h, make_buffer(f, {{100, 100}})));
  // Another frame size: the coordinates are another frame's, the track is
  // forgotten; the same place gives a new id.
  gst_harness_set_src_caps_str(h, "video/x-raw,format=GRAY8,width=320,height=240,framerate=30/1");
  GstBuffer *out = gst_harness_push_and_pull(h, make_buffer(f++, {{100, 100}}));
  fail_unless_equals_int(ids_of(out)[0], 1);
  gst_buffer_unref(out);
  out = gst_harness_push_and_pull(h, make_buffer(f++, {{100, 100}}));
  fail_unless_equals_int(ids_of(out)[0], 1);
  gst_buffer_unref(out);
  // A flush (a seek) forgets the tracks too.
  fail_unless(gst_harness_push_event(h, gst_event_new_flush_start()));
  fail_unless(gst_harness_push_event(h, gst_event_new_flush_stop(TRUE)));
  GstSegment segment;
  gst_segment_init(&segment, GST_FORMAT_TIME);
  fail_unless(gst_harness_push_event(h, gst_event_new_segment(&segment)));
  out = gst_harness_push_and_pull(h, make_buffer(f++, {{100, 100}}));
  fail_unless_equals_int(ids_of(out)[0], 2);
  gst_buffer_unref(out);
  // A PTS that goes back (a stream restarted without a flush) as well.
  out = gst_harness_push_and_pull(h, make_buffer(0, {{100, 100}}));
  fail_unless_equals_int(ids_of(out)[0], 3);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_buffer_without_meta_passes) {
  GstHarness *h = new_harness();
  GstBuffer *in = gst_buffer_new_allocate(nullptr, kWidth * kHeight, nullptr);
  GstBuffer *out = gst_harness_push_and_pull(h, in);
  fail_unless(gst_buffer_get_pose_meta(out) == nullptr);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_bad_properties) {
  GstElement *e = gst_element_factory_make("posetrack", nullptr);
  fail_unless(e != nullptr);
  // Out-of-range values are refused by the property specs (GObject keeps the
  // old value and warns), each bound being the one documented.
  struct Case {
    const char *name;
    double bad;
  } cases[] = {{"min-similarity", 1.5}, {"min-similarity", -0.1}, {"smooth-min-cutoff", 0.0},
               {"smooth-beta", -1.0},   {"max-lost-frames", -1},  {"min-hits", 0}};
  for (const Case &c : cases) {
    GParamSpec *spec = g_object_class_find_property(G_OBJECT_GET_CLASS(e), c.name);
    fail_unless(spec != nullptr, "%s", c.name);
    GValue v = G_VALUE_INIT;
    g_value_init(&v, spec->value_type);
    if (spec->value_type == G_TYPE_FLOAT)
      g_value_set_float(&v, static_cast<float>(c.bad));
    else
      g_value_set_int(&v, static_cast<int>(c.bad));
    fail_unless(g_param_value_validate(spec, &v), "%s=%f accepted", c.name, c.bad);
    g_value_unset(&v);
  }
  gst_object_unref(e);
  // A value that is not a number is an error of the launch line.
  GError *error = nullptr;
  GstElement *p = gst_parse_launch("fakesrc ! posetrack min-similarity=high ! fakesink", &error);
  fail_unless(error != nullptr);
  fail_unless(strstr(error->message, "min-similarity") != nullptr, "%s", error->message);
  g_clear_error(&error);
  if (p) gst_object_unref(p);
}
GST_END_TEST;

// The defaults are the tracker's (pose::track::TrackerParams), and with each
// numeric property at either end of its range the element starts (the core's
// TrackerParams::validate() accepts it) and tracks a person.
GST_START_TEST(test_property_defaults_and_ranges_are_the_trackers) {
  const pose::track::TrackerParams core;
  fail_unless_equals_float(pose_test_property_default("posetrack", "min-similarity"),
                           core.min_similarity);
  fail_unless_equals_int(pose_test_property_default("posetrack", "max-lost-frames"),
                         core.max_lost_frames);
  fail_unless_equals_int(pose_test_property_default("posetrack", "min-hits"), core.min_hits);
  fail_unless_equals_int(pose_test_property_default("posetrack", "smooth"), core.smooth);
  fail_unless_equals_float(pose_test_property_default("posetrack", "smooth-min-cutoff"),
                           core.smoothing.min_cutoff);
  fail_unless_equals_float(pose_test_property_default("posetrack", "smooth-beta"),
                           core.smoothing.beta);
  const bool ok = pose_test_each_range_end(
      "posetrack",
      {"max-lost-frames", "min-similarity", "min-hits", "smooth-min-cutoff", "smooth-beta"},
      [](const std::string &setting) {
        GstHarness *h = new_harness(("smooth=true " + setting).c_str());
        GstFlowReturn ret = GST_FLOW_OK;
        for (int f = 0; f < 2 && ret == GST_FLOW_OK; ++f) {
          ret = gst_harness_push(h, make_buffer(f, {{100, 100}}));
          if (ret == GST_FLOW_OK) gst_buffer_unref(gst_harness_pull(h));
        }
        gst_harness_teardown(h);
        if (ret != GST_FLOW_OK)
          g_printerr("posetrack %s: flow %s\n", setting.c_str(), gst_flow_get_name(ret));
        return ret == GST_FLOW_OK;
      });
  fail_unless(ok, "a property value in range is refused by the tracker (see above)");
}
GST_END_TEST;

// The shared video, 60 frames, the network on every second frame: every
// frame has poses, the skipped ones predicted, with ids that stay few. On
// mobilenet-v2-small, the model the id bound was set with (docs/TRACKING.md);
// the default model (Lightweight OpenPose) finds more people here, small
// background figures it detects on some frames only, and gave 23 ids for at
// most 8 people a frame (docs/TRACKING.md, "on today's default model").
GST_START_TEST(test_real_video_interval_2) {
  const std::string data = pose_test_shared_data_dir();
  const std::string jsonl = std::string(g_get_tmp_dir()) + "/posetrack-video.jsonl";
  const std::string desc =
      "filesrc location=\"" + data +
      "/video/video.avi\" ! qtdemux ! "
      "h264parse ! avdec_h264 ! videoconvert ! videoscale ! "
      "video/x-raw,width=640,height=360 ! identity eos-after=60 ! "
      "posepaf model=mobilenet-v2-small inference-interval=2 ! poseparse ! posetrack ! "
      "posemeta location=\"" +
      jsonl + "\" ! fakesink";
  GError *error = nullptr;
  GstElement *pipeline = gst_parse_launch(desc.c_str(), &error);
  fail_unless(pipeline != nullptr, "%s", error ? error->message : "");
  fail_unless(gst_element_set_state(pipeline, GST_STATE_PLAYING) != GST_STATE_CHANGE_FAILURE);
  GstBus *bus = gst_element_get_bus(pipeline);
  GstMessage *msg = gst_bus_timed_pop_filtered(
      bus, 300 * GST_SECOND, static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
  fail_unless(msg != nullptr && GST_MESSAGE_TYPE(msg) == GST_MESSAGE_EOS, "no EOS");
  gst_message_unref(msg);
  gst_object_unref(bus);
  gst_element_set_state(pipeline, GST_STATE_NULL);
  gst_object_unref(pipeline);

  std::ifstream in(jsonl);
  std::string line;
  int frames = 0, predicted_frames = 0, people = 0, untracked = 0;
  std::set<int> ids;
  size_t max_people = 0;
  while (std::getline(in, line)) {
    GstBuffer *buf = gst_buffer_new();
    GstPoseMeta *meta =
        gst_buffer_add_pose_meta_from_json(buf, line.c_str(), 0, nullptr, nullptr, &error);
    fail_unless(meta != nullptr, "%s", error ? error->message : "");
    const guint n = gst_pose_meta_get_n_people(meta);
    max_people = std::max<size_t>(max_people, n);
    bool any_predicted = false;
    for (guint p = 0; p < n; ++p) {
      const gint id = gst_pose_meta_get_person_id(meta, p);
      if (id < 0)
        ++untracked;
      else
        ids.insert(id);
      any_predicted |= gst_pose_meta_get_person_predicted(meta, p) != FALSE;
      ++people;
    }
    if (frames % 2 == 1) {
      fail_unless(n == 0 || any_predicted, "frame %d: skipped but not predicted", frames);
    } else {
      fail_if(any_predicted, "frame %d: inferred but predicted", frames);
    }
    predicted_frames += any_predicted;
    ++frames;
    gst_buffer_unref(buf);
  }
  g_unlink(jsonl.c_str());
  // identity's eos-after lets the frames already in flight through.
  fail_unless(frames >= 60 && frames <= 64, "%d frames", frames);
  fail_unless(people > frames, "only %d people in %d frames", people, frames);
  // Only people inside someone else's box wait for an id (overlap_min_hits
  // frames: fragments and duplicates, docs/TRACKING.md); everyone else has
  // one at once.
  fail_unless(untracked * 10 <= people, "%d of %d people without an id", untracked, people);
  g_print(
      "posetrack on 60 frames at 640x360: %zu ids for at most %zu people, %d of %d people "
      "without an id\n",
      ids.size(), max_people, untracked, people);
  fail_unless(predicted_frames >= 25, "%d predicted frames", predicted_frames);
  // Ids per person: the video shows a handful of people; a tracker that
  // lost them often would need many more ids.
  // (The bound, docs/ACCURACY.md "Tracking": at most 2 ids per
  // person of the most crowded frame.)
  fail_unless(ids.size() <= 2 * max_people, "%zu ids for at most %zu people a frame", ids.size(),
              max_people);
}
GST_END_TEST;

}  // namespace

static Suite *posetrack_suite(bool real) {
  Suite *s = suite_create("posetrack");
  TCase *tc = tcase_create("general");
  suite_add_tcase(s, tc);
  tcase_add_test(tc, test_ids_follow_people);
  tcase_add_test(tc, test_new_people_new_ids_never_reused);
  tcase_add_test(tc, test_predicted_frames);
  tcase_add_test(tc, test_optical_flow_follows_pixels);
  tcase_add_test(tc, test_optical_flow_on_packed_rgb);
  tcase_add_test(tc, test_predict_off_keeps_stale_poses);
  tcase_add_test(tc, test_smoothing_keeps_raw);
  tcase_add_test(tc, test_tentative_tracks_untracked);
  tcase_add_test(tc, test_caps_change_and_flush_reset);
  tcase_add_test(tc, test_buffer_without_meta_passes);
  tcase_add_test(tc, test_bad_properties);
  tcase_add_test(tc, test_property_defaults_and_ranges_are_the_trackers);
  if (real) {
    TCase *r = tcase_create("real");
    tcase_set_timeout(r, 300);
    suite_add_tcase(s, r);
    tcase_add_test(r, test_real_video_interval_2);
  }
  return s;
}

int main(int argc, char **argv) {
  gst_check_init(&argc, &argv);
  const std::string data = pose_test_shared_data_dir();
  // The real case runs mobilenet-v2-small (see test_real_video_interval_2).
  const bool real = !data.empty() && !pose_test_model_file("mobilenet-v2-small").empty() &&
                    g_file_test((data + "/video/video.avi").c_str(), G_FILE_TEST_EXISTS);
  if (!real)
    g_print(
        "posetrack: the shared video or the default model is absent; the real-video test "
        "is skipped\n");
  const int failures = gst_check_run_suite(posetrack_suite(real), "posetrack", __FILE__);
  if (failures) return 1;
  return real ? 0 : 77;
}
