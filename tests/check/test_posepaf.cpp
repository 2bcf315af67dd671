// posepaf through GstHarness: every property, every input format, the tensor
// meta it writes (and how it survives queue/tee/videoconvert/videoscale), the
// latency it reports, and every failure the issue lists (a clear ERROR on the
// bus, never a crash).
// Two groups: "tiny" (generated Caffe/ONNX networks and the error paths) needs
// nothing and always runs; "model" needs the default model and ../shared/data.
// Without those the tiny cases still run, and the program then exits 77
// (skipped) if they passed, 1 if not.
// C++ and OpenCV headers first: gstcheck.h defines macros that clash with them.
// First: gstcheck.h defines fail(), which breaks standard headers after it.
#include "pose_test_paths.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/core/ocl.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "../net/tiny_models.h"
#include "gst_pose_config.h"

#include <gst/check/gstcheck.h>
#include <gst/check/gstharness.h>
#include <gst/video/video.h>

#include "gst/pose/pose_tensor_meta.h"

namespace {

std::string g_data_dir;
std::string g_model;
std::string g_tmp;
cv::Mat g_p3;  // BGR 600x471

// Positions checked by eye on an overlay of the peaks on tfpose-p3.jpg.
const double kNecks[3][2] = {{294, 179}, {127, 261}, {450, 271}};

std::string find_model() {
  // The element's own default; the tests check it is found without settings.
  GstElement *e = gst_element_factory_make("posepaf", nullptr);
  if (!e) return {};
  gchar *m = nullptr;
  g_object_get(e, "model-file", &m, nullptr);
  std::string s = m ? m : "";
  g_free(m);
  gst_object_unref(e);
  return g_file_test(s.c_str(), G_FILE_TEST_EXISTS) ? s : std::string();
}

// A buffer in `format` holding `bgr`, laid out as GstVideoInfo says.
GstBuffer *frame_buffer(const cv::Mat &bgr, GstVideoFormat format) {
  GstVideoInfo info;
  gst_video_info_set_format(&info, format, bgr.cols, bgr.rows);
  GstBuffer *buf = gst_buffer_new_allocate(nullptr, GST_VIDEO_INFO_SIZE(&info), nullptr);
  GstVideoFrame f;
  fail_unless(gst_video_frame_map(&f, &info, buf, GST_MAP_WRITE));
  const int w = bgr.cols, h = bgr.rows;
  auto plane = [&](int p, int rows, int cols, int type) {
    return cv::Mat(rows, cols, type, GST_VIDEO_FRAME_PLANE_DATA(&f, p),
                   GST_VIDEO_FRAME_PLANE_STRIDE(&f, p));
  };
  switch (format) {
    case GST_VIDEO_FORMAT_BGR:
      bgr.copyTo(plane(0, h, w, CV_8UC3));
      break;
    case GST_VIDEO_FORMAT_RGB: {
      cv::Mat p = plane(0, h, w, CV_8UC3);
      cv::cvtColor(bgr, p, cv::COLOR_BGR2RGB);
      break;
    }
    case GST_VIDEO_FORMAT_BGRx:
    case GST_VIDEO_FORMAT_BGRA: {
      cv::Mat p = plane(0, h, w, CV_8UC4);
      cv::cvtColor(bgr, p, cv::COLOR_BGR2BGRA);
      break;
    }
    case GST_VIDEO_FORMAT_RGBx:
    case GST_VIDEO_FORMAT_RGBA: {
      cv::Mat p = plane(0, h, w, CV_8UC4);
      cv::cvtColor(bgr, p, cv::COLOR_BGR2RGBA);
      break;
    }
    case GST_VIDEO_FORMAT_I420:
    case GST_VIDEO_FORMAT_NV12: {
      const int ew = (w + 1) & ~1, eh = (h + 1) & ~1;
      cv::Mat even;
      cv::copyMakeBorder(bgr, even, 0, eh - h, 0, ew - w, cv::BORDER_REPLICATE);
      cv::Mat yuv;
      cv::cvtColor(even, yuv, cv::COLOR_BGR2YUV_I420);
      cv::Mat(h, w, CV_8UC1, yuv.data, ew).copyTo(plane(0, h, w, CV_8UC1));
      cv::Mat u(eh / 2, ew / 2, CV_8UC1, yuv.data + ew * eh, ew / 2);
      cv::Mat v(eh / 2, ew / 2, CV_8UC1, yuv.data + ew * eh + (ew / 2) * (eh / 2), ew / 2);
      if (format == GST_VIDEO_FORMAT_I420) {
        u.copyTo(plane(1, eh / 2, ew / 2, CV_8UC1));
        v.copyTo(plane(2, eh / 2, ew / 2, CV_8UC1));
      } else {
        cv::Mat uv[] = {u, v};
        cv::Mat dst = plane(1, eh / 2, ew / 2, CV_8UC2);
        cv::merge(uv, 2, dst);
      }
      break;
    }
    default:
      fail("unexpected format");
  }
  gst_video_frame_unmap(&f);
  return buf;
}

gchar *caps_string(GstVideoFormat format, int w, int h) {
  return g_strdup_printf("video/x-raw,format=%s,width=%d,height=%d,framerate=25/1",
                         gst_video_format_to_string(format), w, h);
}

GstHarness *harness(const char *launch, GstVideoFormat format, int w, int h) {
  GstHarness *hr = gst_harness_new_parse(launch);
  gchar *caps = caps_string(format, w, h);
  gst_harness_set_src_caps_str(hr, caps);
  g_free(caps);
  return hr;
}

// Largest value of a channel and its frame position.
void channel_max(const GstPoseTensorMeta *m, int c, double *fx, double *fy, float *value) {
  float best = -1e9f;
  int bx = 0, by = 0;
  for (guint y = 0; y < m->height; ++y)
    for (guint x = 0; x < m->width; ++x) {
      const float v = m->data[c * m->channel_stride + y * m->row_stride + x * m->col_stride];
      if (v > best) best = v, bx = static_cast<int>(x), by = static_cast<int>(y);
    }
  *fx = m->scale_x * bx + m->offset_x;
  *fy = m->scale_y * by + m->offset_y;
  *value = best;
}

// Each of the three necks has a strong neck-heatmap value nearby.
void check_necks(const GstPoseTensorMeta *m, double tolerance) {
  for (const auto &n : kNecks) {
    float best = 0;
    for (guint y = 0; y < m->height; ++y)
      for (guint x = 0; x < m->width; ++x) {
        const double fx = m->scale_x * x + m->offset_x, fy = m->scale_y * y + m->offset_y;
        if (std::hypot(fx - n[0], fy - n[1]) > tolerance) continue;
        best = std::max(best, m->data[1 * m->channel_stride + y * m->row_stride + x]);
      }
    fail_unless(best > 0.3f, "neck near (%.0f, %.0f): best %.3f", n[0], n[1], best);
  }
}

// Sets the element to PAUSED expecting failure; returns the ERROR text (debug part included).
std::string expect_start_error(GstElement *paf) {
  GstElement *pipe = gst_pipeline_new(nullptr);
  GstElement *src = gst_element_factory_make("videotestsrc", nullptr);
  GstElement *sink = gst_element_factory_make("fakesink", nullptr);
  g_object_set(src, "num-buffers", 1, nullptr);
  gst_bin_add_many(GST_BIN(pipe), src, paf, sink, nullptr);
  fail_unless(gst_element_link_many(src, paf, sink, nullptr));
  GstStateChangeReturn r = gst_element_set_state(pipe, GST_STATE_PAUSED);
  if (r == GST_STATE_CHANGE_ASYNC)
    r = gst_element_get_state(pipe, nullptr, nullptr, 30 * GST_SECOND);
  fail_unless_equals_int(r, GST_STATE_CHANGE_FAILURE);
  GstBus *bus = gst_element_get_bus(pipe);
  GstMessage *msg = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR);
  fail_unless(msg != nullptr, "no ERROR message on the bus");
  GError *err = nullptr;
  gchar *dbg = nullptr;
  gst_message_parse_error(msg, &err, &dbg);
  std::string text = std::string(err->message) + " | " + (dbg ? dbg : "");
  g_error_free(err);
  g_free(dbg);
  gst_message_unref(msg);
  gst_object_unref(bus);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(pipe);
  return text;
}

GstElement *paf_with(const char *prop, const char *value) {
  GstElement *paf = gst_element_factory_make("posepaf", nullptr);
  if (prop) gst_util_set_object_arg(G_OBJECT(paf), prop, value);
  return paf;
}

void expect_contains(const std::string &text, const char *needle) {
  fail_unless(text.find(needle) != std::string::npos, "'%s' not in '%s'", needle, text.c_str());
}

// The generated BODY_25 Caffe network (78 channels), written once.
std::string tiny_caffe() {
  const std::string dir = g_tmp + "/caffe";
  const std::string file = dir + "/pose_iter.caffemodel";
  if (!g_file_test(file.c_str(), G_FILE_TEST_EXISTS)) {
    mkdir(dir.c_str(), 0700);
    fail_unless(tiny::write_caffe(dir, "pose_iter", 78));
  }
  return file;
}

// posepaf on the tiny Caffe network, with one more property set.
GstElement *tiny_paf_with(const char *prop, const char *value) {
  GstElement *paf = paf_with("model-file", tiny_caffe().c_str());
  if (prop) gst_util_set_object_arg(G_OBJECT(paf), prop, value);
  return paf;
}

struct Latency {
  gboolean live = FALSE;
  GstClockTime min = 0, max = 0;
};

// A LATENCY query from the harness's sink, through the element(s), to the
// harness's source (which answers live, with its upstream latency).
Latency query_latency(GstHarness *h) {
  Latency l;
  GstQuery *q = gst_query_new_latency();
  fail_unless(gst_pad_peer_query(h->sinkpad, q), "LATENCY query failed");
  gst_query_parse_latency(q, &l.live, &l.min, &l.max);
  gst_query_unref(q);
  return l;
}

}  // namespace

GST_START_TEST(test_default_model_tensor_meta) {
  GstHarness *h = harness("posepaf", GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  GstBuffer *out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  fail_unless(out != nullptr);
  GstPoseTensorMeta *m = gst_buffer_get_pose_tensor_meta(out);
  fail_unless(m != nullptr);
  fail_unless_equals_int(m->channels, 57);
  // The default size is -1x368 (measured more accurate than 432x368,
  // docs/ACCURACY.md). The default model (Lightweight OpenPose) takes any
  // multiple of 8: 8 * round(368 * 600 / 471 / 8) = 472 wide.
  fail_unless_equals_int(m->height, 46);
  fail_unless_equals_int(m->width, 59);
  fail_unless_equals_int(m->model_type, GST_POSE_MODEL_TYPE_COCO_18);
  fail_unless_equals_int(m->frame_width, 600);
  fail_unless_equals_int(m->frame_height, 471);
  fail_unless_equals_int(m->net_width, 472);
  fail_unless_equals_int(m->net_height, 368);
  fail_unless_equals_float(m->stride, 8.0f);
  fail_unless(!m->stale);
  fail_unless_equals_int(m->channel_stride, 46 * 59);
  fail_unless(g_bytes_get_size(m->bytes) == 57u * 46 * 59 * sizeof(float));
  // Stretch (to the nearest multiple of 8): cell 0 -> net 3.5 -> frame
  // 4 * 600 / 472 - 0.5.
  fail_unless(std::fabs(m->scale_x * 0 + m->offset_x - (4.0 * 600 / 472 - 0.5)) < 1e-9);
  check_necks(m, 16.0);
  // The frame is untouched.
  GstMapInfo map;
  fail_unless(gst_buffer_map(out, &map, GST_MAP_READ));
  fail_unless(std::memcmp(map.data, g_p3.data, 3 * 600) == 0);
  gst_buffer_unmap(out, &map);
  GstElement *paf = gst_harness_find_element(h, "posepaf");
  guint channels = 0;
  gint type = -1;
  gdouble ms = 0;
  g_object_get(paf, "output-channels", &channels, "active-model-type", &type, "inference-time", &ms,
               nullptr);
  fail_unless_equals_int(channels, 57);
  fail_unless_equals_int(type, GST_POSE_MODEL_TYPE_COCO_18);
  fail_unless(ms > 0.0);
  gst_object_unref(paf);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_all_formats) {
  const GstVideoFormat formats[] = {
      GST_VIDEO_FORMAT_BGR,  GST_VIDEO_FORMAT_BGRx, GST_VIDEO_FORMAT_RGB,  GST_VIDEO_FORMAT_RGBx,
      GST_VIDEO_FORMAT_RGBA, GST_VIDEO_FORMAT_BGRA, GST_VIDEO_FORMAT_I420, GST_VIDEO_FORMAT_NV12};
  for (GstVideoFormat f : formats) {
    GstHarness *h = harness("posepaf", f, g_p3.cols, g_p3.rows);
    GstBuffer *out = gst_harness_push_and_pull(h, frame_buffer(g_p3, f));
    GstPoseTensorMeta *m = gst_buffer_get_pose_tensor_meta(out);
    fail_unless(m != nullptr, "%s", gst_video_format_to_string(f));
    fail_unless_equals_int(m->channels, 57);
    check_necks(m, 16.0);
    gst_buffer_unref(out);
    gst_harness_teardown(h);
  }
}
GST_END_TEST;

GST_START_TEST(test_net_width_fixed_and_sizes) {
  // The model's training size, stretched (the default is -1, above).
  GstHarness *h =
      harness("posepaf net-width=432 net-height=368", GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  GstBuffer *out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  GstPoseTensorMeta *m = gst_buffer_get_pose_tensor_meta(out);
  fail_unless(m != nullptr);
  fail_unless_equals_int(m->net_width, 432);
  fail_unless_equals_int(m->width, 54);
  fail_unless(std::fabs(m->scale_x - 8.0 * 600 / 432) < 1e-9);
  check_necks(m, 16.0);
  gst_buffer_unref(out);
  gst_harness_teardown(h);

  h = harness("posepaf net-width=224 net-height=192", GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  m = gst_buffer_get_pose_tensor_meta(out);
  fail_unless_equals_int(m->width, 28);
  fail_unless_equals_int(m->height, 24);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_letterbox_and_scaling_properties) {
  GstHarness *h = harness("posepaf net-width=432 resize-mode=letterbox", GST_VIDEO_FORMAT_BGR,
                          g_p3.cols, g_p3.rows);
  GstBuffer *out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  GstPoseTensorMeta *m = gst_buffer_get_pose_tensor_meta(out);
  // 600x471 into 432x368: content 432x339 (whole pixels), so nearly the same
  // scale on both axes.
  fail_unless(std::fabs(m->scale_y - 8.0 * 471 / 339) < 1e-9);
  fail_unless(std::fabs(m->scale_x - 8.0 * 600 / 432) < 1e-9);
  check_necks(m, 20.0);
  gst_buffer_unref(out);
  gst_harness_teardown(h);

  // pixel-scaling changes the input values: x/256 - 0.5 instead of 0..255.
  h = harness("posepaf pixel-scaling=openpose", GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  GstHarness *raw =
      harness("posepaf pixel-scaling=raw", GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  GstBuffer *rout = gst_harness_push_and_pull(raw, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  m = gst_buffer_get_pose_tensor_meta(out);
  GstPoseTensorMeta *r = gst_buffer_get_pose_tensor_meta(rout);
  check_necks(r, 16.0);  // raw is this model's auto choice
  float diff = 0;
  for (gsize i = 0; i < gsize(m->channels) * m->height * m->width; ++i)
    diff = std::max(diff, std::fabs(m->data[i] - r->data[i]));
  fail_unless(diff > 0.1f, "pixel-scaling had no effect (%.4f)", diff);
  gst_buffer_unref(out);
  gst_buffer_unref(rout);
  gst_harness_teardown(h);
  gst_harness_teardown(raw);
}
GST_END_TEST;

GST_START_TEST(test_scale_number) {
  GstHarness *h1 = harness("posepaf", GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  GstHarness *h2 =
      harness("posepaf scale-number=2 scale-gap=0.25", GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  GstBuffer *o1 = gst_harness_push_and_pull(h1, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  GstBuffer *o2 = gst_harness_push_and_pull(h2, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  GstPoseTensorMeta *m1 = gst_buffer_get_pose_tensor_meta(o1),
                    *m2 = gst_buffer_get_pose_tensor_meta(o2);
  fail_unless_equals_int(m2->width, m1->width);
  fail_unless_equals_int(m2->height, m1->height);
  float diff = 0;
  for (gsize i = 0; i < gsize(m1->channels) * m1->height * m1->width; ++i)
    diff = std::max(diff, std::fabs(m1->data[i] - m2->data[i]));
  fail_unless(diff > 0.05f, "two scales identical to one (%.4f)", diff);
  check_necks(m2, 16.0);
  gst_buffer_unref(o1);
  gst_buffer_unref(o2);
  gst_harness_teardown(h1);
  gst_harness_teardown(h2);
}
GST_END_TEST;

GST_START_TEST(test_inference_interval_stale) {
  GstHarness *h =
      harness("posepaf inference-interval=3", GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  const gboolean stale[] = {FALSE, TRUE, TRUE, FALSE, TRUE, TRUE, FALSE};
  const guint64 source[] = {0, 0, 0, 3, 3, 3, 6};
  GBytes *prev = nullptr;
  for (int i = 0; i < 7; ++i) {
    GstBuffer *out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
    GstPoseTensorMeta *m = gst_buffer_get_pose_tensor_meta(out);
    fail_unless(m != nullptr);
    fail_unless_equals_int(m->stale, stale[i]);
    fail_unless_equals_uint64(m->source_frame, source[i]);
    if (stale[i]) fail_unless(m->bytes == prev, "a stale meta shares the last tensor");
    if (prev) g_bytes_unref(prev);
    prev = g_bytes_ref(m->bytes);
    gst_buffer_unref(out);
  }
  g_bytes_unref(prev);
  // Mutable in PLAYING.
  GstElement *paf = gst_harness_find_element(h, "posepaf");
  g_object_set(paf, "inference-interval", 1u, nullptr);
  gst_object_unref(paf);
  GstBuffer *out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  fail_unless(!gst_buffer_get_pose_tensor_meta(out)->stale);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

// parallel-frames=2 (the default on 2 cores): every frame comes out once,
// in order, with the tensor one-at-a-time gives it (each worker runs one
// thread, as threads=1 does), and EOS leaves only after every frame.
GST_START_TEST(test_parallel_frames_in_order_and_drained) {
  cv::Mat mirrored;
  cv::flip(g_p3, mirrored, 1);
  const int n = 6;
  std::vector<std::vector<float>> want;
  for (const char *launch : {"posepaf parallel-frames=1 threads=1", "posepaf parallel-frames=2"}) {
    GstHarness *h = harness(launch, GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
    for (int i = 0; i < n; ++i) {
      GstBuffer *b = frame_buffer(i % 2 ? mirrored : g_p3, GST_VIDEO_FORMAT_BGR);
      GST_BUFFER_PTS(b) = i * 40 * GST_MSECOND;
      fail_unless_equals_int(gst_harness_push(h, b), GST_FLOW_OK);
    }
    fail_unless(gst_harness_push_event(h, gst_event_new_eos()));
    // The EOS waited for the frames before it.
    fail_unless_equals_int(gst_harness_buffers_in_queue(h), n);
    for (int i = 0; i < n; ++i) {
      GstBuffer *out = gst_harness_pull(h);
      fail_unless_equals_uint64(GST_BUFFER_PTS(out), i * 40 * GST_MSECOND);
      const GstPoseTensorMeta *m = gst_buffer_get_pose_tensor_meta(out);
      fail_unless(m != nullptr && !m->stale);
      fail_unless_equals_uint64(m->source_frame, static_cast<guint64>(i));
      const size_t values = g_bytes_get_size(m->bytes) / sizeof(float);
      if (want.size() < static_cast<size_t>(n)) {
        want.emplace_back(m->data, m->data + values);
      } else {
        fail_unless_equals_int(values, want[i].size());
        fail_unless(std::memcmp(m->data, want[i].data(), values * sizeof(float)) == 0,
                    "%s: frame %d's tensor differs from one at a time", launch, i);
      }
      gst_buffer_unref(out);
    }
    // The mirrored frames really differ (a tensor given to the wrong frame shows).
    fail_unless(std::memcmp(want[0].data(), want[1].data(), want[0].size() * sizeof(float)) != 0);
    gst_harness_teardown(h);
  }
}
GST_END_TEST;

// inference-interval with frames in parallel: the frames in between carry the
// tensor of the frame that ran before them, as one at a time.
GST_START_TEST(test_parallel_frames_inference_interval) {
  GstHarness *h = harness("posepaf parallel-frames=2 inference-interval=3", GST_VIDEO_FORMAT_BGR,
                          g_p3.cols, g_p3.rows);
  const gboolean stale[] = {FALSE, TRUE, TRUE, FALSE, TRUE, TRUE, FALSE};
  const guint64 source[] = {0, 0, 0, 3, 3, 3, 6};
  for (int i = 0; i < 7; ++i)
    fail_unless_equals_int(gst_harness_push(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR)),
                           GST_FLOW_OK);
  GBytes *prev = nullptr;
  for (int i = 0; i < 7; ++i) {
    GstBuffer *out = gst_harness_pull(h);
    fail_unless(out != nullptr);
    GstPoseTensorMeta *m = gst_buffer_get_pose_tensor_meta(out);
    fail_unless(m != nullptr);
    fail_unless_equals_int(m->stale, stale[i]);
    fail_unless_equals_uint64(m->source_frame, source[i]);
    if (stale[i]) fail_unless(m->bytes == prev, "a stale meta shares the last tensor");
    if (i == 0) check_necks(m, 16.0);
    if (prev) g_bytes_unref(prev);
    prev = g_bytes_ref(m->bytes);
    gst_buffer_unref(out);
  }
  g_bytes_unref(prev);
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_threads_property) {
  GstHarness *h = harness("posepaf threads=1", GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  GstBuffer *out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  check_necks(gst_buffer_get_pose_tensor_meta(out), 16.0);
  fail_unless_equals_int(cv::getNumThreads(), 1);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
  cv::setNumThreads(-1);
}
GST_END_TEST;

GST_START_TEST(test_caps_change_midstream) {
  GstHarness *h = harness("posepaf net-width=432", GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  GstBuffer *out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  fail_unless_equals_int(gst_buffer_get_pose_tensor_meta(out)->frame_width, 600);
  gst_buffer_unref(out);
  cv::Mat small;
  cv::resize(g_p3, small, cv::Size(301, 237));  // odd sizes too
  gchar *caps = caps_string(GST_VIDEO_FORMAT_I420, small.cols, small.rows);
  gst_harness_set_src_caps_str(h, caps);
  g_free(caps);
  out = gst_harness_push_and_pull(h, frame_buffer(small, GST_VIDEO_FORMAT_I420));
  GstPoseTensorMeta *m = gst_buffer_get_pose_tensor_meta(out);
  fail_unless(m != nullptr);
  fail_unless_equals_int(m->frame_width, 301);
  fail_unless_equals_int(m->frame_height, 237);
  fail_unless(std::fabs(m->scale_x - 8.0 * 301 / 432) < 1e-9);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_meta_survives_queue_tee_videoconvert_and_scales) {
  GstHarness *h =
      harness("posepaf ! queue ! tee ! videoconvert ! capsfilter caps=video/x-raw,format=RGBA",
              GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  GstBuffer *out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  GstPoseTensorMeta *m = gst_buffer_get_pose_tensor_meta(out);
  fail_unless(m != nullptr, "meta lost through queue/tee/videoconvert");
  fail_unless_equals_int(m->frame_width, 600);
  check_necks(m, 16.0);
  gst_buffer_unref(out);
  gst_harness_teardown(h);

  h = harness(
      "posepaf net-width=432 ! videoscale ! capsfilter caps=video/x-raw,width=300,height=157",
      GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  m = gst_buffer_get_pose_tensor_meta(out);
  fail_unless(m != nullptr, "meta lost through videoscale");
  fail_unless_equals_int(m->frame_width, 300);
  fail_unless_equals_int(m->frame_height, 157);
  // Pixel-centre mapping: x' = (x + 0.5) * 300 / 600 - 0.5.
  const double sx = 300.0 / 600, sy = 157.0 / 471;
  fail_unless(std::fabs(m->scale_x - 8.0 * 600 / 432 * sx) < 1e-9);
  fail_unless(std::fabs(m->offset_x - ((4.0 * 600 / 432 - 0.5 + 0.5) * sx - 0.5)) < 1e-9);
  fail_unless(std::fabs(m->scale_y - 8.0 * 471 / 368 * sy) < 1e-9);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_tiny_caffe_body25_and_onnx_mpi) {
  const std::string caffe_dir = g_tmp + "/caffe";
  tiny_caffe();
  const std::string onnx = g_tmp + "/mpi.onnx";
  fail_unless(tiny::write_onnx(onnx, 44));
  struct Case {
    std::string launch;
    guint channels;
    GstPoseModelType type;
  } cases[] = {{"posepaf net-width=432 model-file=" + caffe_dir + "/pose_iter.caffemodel", 78,
                GST_POSE_MODEL_TYPE_BODY_25},
               {"posepaf net-width=432 model-file=" + caffe_dir +
                    "/pose_iter.caffemodel model-config=" + caffe_dir +
                    "/pose_iter.prototxt model-type=body-25",
                78, GST_POSE_MODEL_TYPE_BODY_25},
               {"posepaf net-width=432 model-file=" + onnx, 44, GST_POSE_MODEL_TYPE_MPI_15}};
  cv::Mat grey(240, 320, CV_8UC3, cv::Scalar(200, 100, 50));
  for (const Case &c : cases) {
    GstHarness *h = harness(c.launch.c_str(), GST_VIDEO_FORMAT_BGR, grey.cols, grey.rows);
    GstBuffer *out = gst_harness_push_and_pull(h, frame_buffer(grey, GST_VIDEO_FORMAT_BGR));
    GstPoseTensorMeta *m = gst_buffer_get_pose_tensor_meta(out);
    fail_unless(m != nullptr);
    fail_unless_equals_int(m->channels, c.channels);
    fail_unless_equals_int(m->model_type, c.type);
    // OpenPose input: x/256 - 0.5, letterbox top-left (320x240 -> 432x324 in
    // 432x368: the same scale on both axes).
    const float x[3] = {200 / 256.f - .5f, 100 / 256.f - .5f, 50 / 256.f - .5f};
    fail_unless(std::fabs(m->data[5 * m->channel_stride + 10 * m->row_stride + 10] -
                          tiny::tiny_expected(5, x)) < 1e-5);
    fail_unless(std::fabs(m->scale_x - m->scale_y) < 1e-9);
    gst_buffer_unref(out);
    gst_harness_teardown(h);
  }
}
GST_END_TEST;

GST_START_TEST(test_errors_fail_the_state_change) {
  expect_contains(expect_start_error(paf_with("model-file", "/nonexistent/graph.pb")),
                  "does not exist");

  const std::string garbage = g_tmp + "/corrupt.pb";
  fail_unless(tiny::write_file(garbage, std::string(4096, '\x13')));
  expect_contains(expect_start_error(paf_with("model-file", garbage.c_str())), "corrupt.pb");

  const std::string unreadable = g_tmp + "/unreadable.onnx";
  fail_unless(tiny::write_file(unreadable, "x"));
  chmod(unreadable.c_str(), 0);
  if (access(unreadable.c_str(), R_OK) != 0)  // root can read anything
    expect_contains(expect_start_error(paf_with("model-file", unreadable.c_str())),
                    "cannot be read");

  expect_contains(expect_start_error(tiny_paf_with("net-width", "100")), "multiple of 16");
  expect_contains(expect_start_error(tiny_paf_with("net-height", "360")), "multiple of 16");
  expect_contains(expect_start_error(tiny_paf_with("scale-number", "5")), "scale");
  expect_contains(expect_start_error(tiny_paf_with("model-type", "mpi-15")), "78 channels");
  // The engine and precision rules (NetRunner::create's failure kinds), with
  // the user sentence each kind gets.
  std::string text = expect_start_error(tiny_paf_with("engine", "onednn"));
  expect_contains(text, "The oneDNN engine cannot run this model");
  expect_contains(text, "Caffe and ONNX models run on OpenCV DNN only");
  text = expect_start_error(tiny_paf_with("precision", "int8"));
  expect_contains(text, "INT8 is not available for this model");
  GstElement *opencv_int8 = tiny_paf_with("engine", "opencv");
  gst_util_set_object_arg(G_OBJECT(opencv_int8), "precision", "int8");
  text = expect_start_error(opencv_int8);
  expect_contains(text, "Precision not available on OpenCV DNN");
  expect_contains(text, "needs engine=onednn");
  // A custom model-file that is empty is the user's setting, said as such.
  expect_contains(expect_start_error(paf_with("model-file", "")), "model-file is empty");

  // An output no skeleton fits (12 channels), and a config that does not fit the weights.
  const std::string dir = g_tmp + "/odd";
  mkdir(dir.c_str(), 0700);
  fail_unless(tiny::write_caffe(dir, "twelve", 12));
  expect_contains(expect_start_error(paf_with("model-file", (dir + "/twelve.caffemodel").c_str())),
                  "12 channels");
  fail_unless(tiny::write_caffe(dir, "mismatch", 78, 44));
  GstElement *paf = paf_with("model-file", (dir + "/mismatch.caffemodel").c_str());
  g_object_set(paf, "model-config", (dir + "/mismatch.prototxt").c_str(), nullptr);
  expect_contains(expect_start_error(paf), "mismatch");
  paf = paf_with("model-file", (dir + "/mismatch.caffemodel").c_str());
  g_object_set(paf, "model-config", (dir + "/none.prototxt").c_str(), nullptr);
  expect_contains(expect_start_error(paf), "does not exist");
}
GST_END_TEST;

// The model property: names resolve to the files set-up installs, model-file
// makes it custom, and the 1.4 uint8 file needs its input quantisation ignored
// (docs/TFLITE.md), which its preset does by itself.
GST_START_TEST(test_model_presets) {
  GstElement *paf = gst_element_factory_make("posepaf", nullptr);
  auto model_nick = [&](GstElement *e) {
    GValue v = G_VALUE_INIT;
    g_value_init(&v, g_type_from_name("GstPosePafModel"));
    g_object_get_property(G_OBJECT(e), "model", &v);
    GEnumValue *ev =
        g_enum_get_value(G_ENUM_CLASS(g_type_class_peek(G_VALUE_TYPE(&v))), g_value_get_enum(&v));
    g_value_unset(&v);
    return std::string(ev ? ev->value_nick : "?");
  };
  // (The nick is held in a named string: the check macro keeps the pointer.)
  const std::string nick_default = model_nick(paf);
  fail_unless_equals_string(nick_default.c_str(), "default");
  gchar *file = nullptr;
  g_object_get(paf, "model-file", &file, nullptr);
  fail_unless_equals_string(file, g_model.c_str());
  g_free(file);
  gst_util_set_object_arg(G_OBJECT(paf), "model", "mobilenet-v2-1.4");
  g_object_get(paf, "model-file", &file, nullptr);
  fail_unless(
      g_str_has_suffix(
          file, "/pinto-mobilenetv2-pose/mobilenet_v2_pose_dm14_368_432_weight_quant.tflite"),
      "%s", file);
  const bool have_pinto = g_file_test(file, G_FILE_TEST_EXISTS);
  g_free(file);
  g_object_set(paf, "model-file", g_model.c_str(), nullptr);
  const std::string nick_custom = model_nick(paf);
  fail_unless_equals_string(nick_custom.c_str(), "custom");
  gst_object_unref(paf);

  if (!have_pinto) {
    g_print("test_model_presets: models/pinto-mobilenetv2-pose not installed; skipping the runs\n");
    return;
  }
  // Read faithfully, the 1.4 uint8 file finds nobody (its input claims -1..1);
  // its preset ignores the input quantisation and finds the three necks.
  GstHarness *h =
      harness("posepaf model=mobilenet-v2-1.4-uint8", GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  GstBuffer *out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  check_necks(gst_buffer_get_pose_tensor_meta(out), 16.0);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
  h = harness("posepaf model=mobilenet-v2-1.4-uint8 input-quantization=apply", GST_VIDEO_FORMAT_BGR,
              g_p3.cols, g_p3.rows);
  out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  double fx, fy;
  float neck_max;
  channel_max(gst_buffer_get_pose_tensor_meta(out), 1, &fx, &fy, &neck_max);
  fail_unless(neck_max < 0.1f, "input-quantization=apply: neck max %.3f", neck_max);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
  // The accurate alias (Lightweight OpenPose, OpenVINO IR) on the same frame:
  // at its preset's own 544 high (8 * round(544 * 600 / 471 / 8) = 696 wide)
  // and two scales, unless net-height / scale-number are set.
  if (pose_test_model_file("accurate").empty()) {
    g_print("test_model_presets: the accurate model is not installed; skipping its run\n");
    return;
  }
  h = harness("posepaf model=accurate", GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  GstPoseTensorMeta *m = gst_buffer_get_pose_tensor_meta(out);
  fail_unless_equals_int(m->net_height, 544);
  fail_unless_equals_int(m->net_width, 696);
  check_necks(m, 16.0);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
  // The user's size wins, in either order of the properties.
  for (const char *line :
       {"posepaf model=accurate net-height=368", "posepaf net-height=368 model=accurate"}) {
    h = harness(line, GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
    out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
    m = gst_buffer_get_pose_tensor_meta(out);
    fail_unless_equals_int(m->net_height, 368);
    fail_unless_equals_int(m->net_width, 472);
    gst_buffer_unref(out);
    gst_harness_teardown(h);
  }
}
GST_END_TEST;

GST_START_TEST(test_opencl_device) {
  // PoCL's CPU device is expected here; without any OpenCL device the element
  // must refuse to start with a clear error instead.
  setenv("OPENCV_OPENCL_DEVICE", ":CPU:0", 0);
  if (!cv::ocl::haveOpenCL()) {
    expect_contains(expect_start_error(paf_with("dnn-target", "opencl")), "OpenCL");
    return;
  }
  // On the mobilenet (float on both): the default model runs INT8 on the CPU
  // (oneDNN) but its FakeQuantize emulated in float on OpenCL, which differ by
  // design, and the emulation is slow on a CPU OpenCL device.
  GstHarness *h = harness("posepaf model=mobilenet-v2-small dnn-target=opencl",
                          GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  GstHarness *ref =
      harness("posepaf model=mobilenet-v2-small", GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  GstBuffer *out = gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  GstBuffer *rout = gst_harness_push_and_pull(ref, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR));
  if (out) {
    GstPoseTensorMeta *m = gst_buffer_get_pose_tensor_meta(out),
                      *r = gst_buffer_get_pose_tensor_meta(rout);
    fail_unless(m && r);
    float diff = 0;
    for (gsize i = 0; i < gsize(m->channels) * m->height * m->width; ++i)
      diff = std::max(diff, std::fabs(m->data[i] - r->data[i]));
    fail_unless(diff < 1e-3f, "OpenCL differs from CPU by %g", diff);
    gst_buffer_unref(out);
  }
  gst_buffer_unref(rout);
  gst_harness_teardown(h);
  gst_harness_teardown(ref);
}
GST_END_TEST;

// LATENCY: posepaf adds its per-frame inference time to upstream's latency,
// measured on the frames it ran after the first (one such frame: exactly its
// inference-time), and posts a LATENCY message when that changes, so the
// pipeline asks again.
// A buffer smaller than its caps say: a clear STREAM error and GST_FLOW_ERROR
// from the push, one frame at a time and in parallel (where the frame is
// mapped before it reaches a worker), after a good frame went through.
GST_START_TEST(test_short_buffer_is_an_error) {
  for (const char *frames : {"1", "2"}) {
    const std::string launch = std::string("posepaf net-width=432 parallel-frames=") + frames +
                               " model-file=" + tiny_caffe();
    GstHarness *h = harness(launch.c_str(), GST_VIDEO_FORMAT_BGR, 320, 240);
    GstElement *paf = gst_harness_find_element(h, "posepaf");
    GstBus *bus = gst_bus_new();
    gst_element_set_bus(paf, bus);
    cv::Mat frame(240, 320, CV_8UC3, cv::Scalar(200, 100, 50));
    GstBuffer *out = gst_harness_push_and_pull(h, frame_buffer(frame, GST_VIDEO_FORMAT_BGR));
    fail_unless(gst_buffer_get_pose_tensor_meta(out) != nullptr, "parallel-frames=%s", frames);
    gst_buffer_unref(out);
    fail_unless_equals_int(gst_harness_push(h, gst_buffer_new_allocate(nullptr, 100, nullptr)),
                           GST_FLOW_ERROR);
    GstMessage *msg = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR);
    fail_unless(msg != nullptr, "parallel-frames=%s: no ERROR message", frames);
    GError *err = nullptr;
    gst_message_parse_error(msg, &err, nullptr);
    expect_contains(err->message, "Could not map video frame");
    g_error_free(err);
    gst_message_unref(msg);
    gst_element_set_bus(paf, nullptr);
    gst_object_unref(bus);
    gst_object_unref(paf);
    gst_harness_teardown(h);
  }
}
GST_END_TEST;

GST_START_TEST(test_latency_query_adds_inference_time) {
  const std::string launch = "posepaf net-width=432 model-file=" + tiny_caffe();
  GstHarness *h = harness(launch.c_str(), GST_VIDEO_FORMAT_BGR, 320, 240);
  GstElement *paf = gst_harness_find_element(h, "posepaf");
  GstBus *bus = gst_bus_new();
  gst_element_set_bus(paf, bus);
  const GstClockTime upstream = 20 * GST_MSECOND;
  gst_harness_set_upstream_latency(h, upstream);
  // Loaded, no frame yet: nothing measured, nothing added.
  Latency l = query_latency(h);
  fail_unless(l.live, "the live flag of upstream is kept");
  fail_unless_equals_uint64(l.min, upstream);
  cv::Mat frame(240, 320, CV_8UC3, cv::Scalar(200, 100, 50));
  // The first frame may build the network instance for its size: left out.
  GstBuffer *out = gst_harness_push_and_pull(h, frame_buffer(frame, GST_VIDEO_FORMAT_BGR));
  gst_buffer_unref(out);
  fail_unless_equals_uint64(query_latency(h).min, upstream);
  fail_unless(gst_bus_pop_filtered(bus, GST_MESSAGE_LATENCY) == nullptr);
  out = gst_harness_push_and_pull(h, frame_buffer(frame, GST_VIDEO_FORMAT_BGR));
  fail_unless(gst_buffer_get_pose_tensor_meta(out) != nullptr);
  gst_buffer_unref(out);
  GstMessage *msg = gst_bus_pop_filtered(bus, GST_MESSAGE_LATENCY);
  fail_unless(msg != nullptr, "no LATENCY message after the first measured frame");
  gst_message_unref(msg);
  gdouble ms = 0;
  g_object_get(paf, "inference-time", &ms, nullptr);
  l = query_latency(h);
  fail_unless(l.live);
  fail_unless(l.min > upstream, "min latency %" GST_TIME_FORMAT " has no inference time",
              GST_TIME_ARGS(l.min));
  const double own_ms = static_cast<double>(l.min - upstream) / GST_MSECOND;
  fail_unless(ms > 0.0);
  fail_unless(std::fabs(own_ms - ms) < 1e-3, "latency %.6f ms, inference-time %.6f ms", own_ms, ms);
  gst_element_set_bus(paf, nullptr);
  gst_object_unref(bus);
  gst_object_unref(paf);
  gst_harness_teardown(h);
}
GST_END_TEST;

// The same with the real model: milliseconds once it has run on frames.
GST_START_TEST(test_latency_query_default_model) {
  GstHarness *h = harness("posepaf", GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
  gst_harness_set_upstream_latency(h, 0);
  for (int i = 0; i < 2; ++i)
    gst_buffer_unref(gst_harness_push_and_pull(h, frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR)));
  const Latency l = query_latency(h);
  fail_unless(l.min > GST_MSECOND, "min latency %" GST_TIME_FORMAT, GST_TIME_ARGS(l.min));
  gst_harness_teardown(h);
}
GST_END_TEST;

// Live sources (QoS): once a sink reports the stream late, frames whose
// running time is before the reported earliest time are dropped before the
// network runs; with qos=false they are processed; later frames always are.
GST_START_TEST(test_qos_drops_late_frames) {
  // One frame at a time and frames in parallel (where frames leave from
  // posepaf's own thread: what comes out is checked by order, not by timing).
  for (const char *launch : {"posepaf parallel-frames=1", "posepaf parallel-frames=1 qos=false",
                             "posepaf parallel-frames=2", "posepaf parallel-frames=2 qos=false"}) {
    const bool qos = std::strstr(launch, "qos=false") == nullptr;
    GstHarness *h = harness(launch, GST_VIDEO_FORMAT_BGR, g_p3.cols, g_p3.rows);
    auto frame_at = [](GstClockTime pts) {
      GstBuffer *b = frame_buffer(g_p3, GST_VIDEO_FORMAT_BGR);
      GST_BUFFER_PTS(b) = pts;
      GST_BUFFER_DURATION(b) = 40 * GST_MSECOND;
      return b;
    };
    GstBuffer *out = gst_harness_push_and_pull(h, frame_at(0));
    fail_unless(gst_buffer_get_pose_tensor_meta(out) != nullptr, "%s", launch);
    gst_buffer_unref(out);
    // A sink rendered the frame at 40 ms one second late: earliest is 1.04 s.
    fail_unless(gst_harness_push_upstream_event(
        h, gst_event_new_qos(GST_QOS_TYPE_UNDERFLOW, 0.5, GST_SECOND, 40 * GST_MSECOND)));
    fail_unless_equals_int(gst_harness_push(h, frame_at(80 * GST_MSECOND)), GST_FLOW_OK);
    // A frame after the earliest time is processed.
    fail_unless_equals_int(gst_harness_push(h, frame_at(2 * GST_SECOND)), GST_FLOW_OK);
    if (!qos) {
      out = gst_harness_pull(h);
      fail_unless(out != nullptr, "%s", launch);
      fail_unless_equals_uint64(GST_BUFFER_PTS(out), 80 * GST_MSECOND);
      fail_unless(gst_buffer_get_pose_tensor_meta(out) != nullptr, "%s", launch);
      gst_buffer_unref(out);
    }
    // With qos the late frame was dropped: the next one out is the 2 s frame.
    out = gst_harness_pull(h);
    fail_unless(out != nullptr, "%s", launch);
    fail_unless_equals_uint64(GST_BUFFER_PTS(out), 2 * GST_SECOND);
    fail_unless(gst_buffer_get_pose_tensor_meta(out) != nullptr, "%s", launch);
    gst_buffer_unref(out);
    fail_unless_equals_int(gst_harness_buffers_in_queue(h), 0);
    gst_harness_teardown(h);
  }
}
GST_END_TEST;

// dnn-target is the OpenCV DNN target; device, its old name, is a deprecated
// alias for one release: both names read and write the same value, the old
// one is flagged deprecated, and a launch line that uses it still runs.
GST_START_TEST(test_dnn_target_and_deprecated_device_alias) {
  GstElement *paf = gst_element_factory_make("posepaf", nullptr);
  GParamSpec *target = g_object_class_find_property(G_OBJECT_GET_CLASS(paf), "dnn-target");
  GParamSpec *device = g_object_class_find_property(G_OBJECT_GET_CLASS(paf), "device");
  fail_unless(target && device);
  fail_unless(!(target->flags & G_PARAM_DEPRECATED));
  fail_unless(device->flags & G_PARAM_DEPRECATED);
  fail_unless_equals_int(device->value_type, target->value_type);
  auto nick_of = [paf](const char *prop) {
    gint v = -1;
    g_object_get(paf, prop, &v, nullptr);
    GEnumClass *k = G_ENUM_CLASS(
        g_type_class_peek(g_object_class_find_property(G_OBJECT_GET_CLASS(paf), prop)->value_type));
    GEnumValue *e = g_enum_get_value(k, v);
    return std::string(e ? e->value_nick : "?");
  };
  fail_unless(nick_of("dnn-target") == "cpu", "dnn-target is %s", nick_of("dnn-target").c_str());
  gst_util_set_object_arg(G_OBJECT(paf), "dnn-target", "opencl");
  fail_unless(nick_of("device") == "opencl", "device is %s", nick_of("device").c_str());
  gst_util_set_object_arg(G_OBJECT(paf), "device", "cpu");
  fail_unless(nick_of("dnn-target") == "cpu", "dnn-target is %s", nick_of("dnn-target").c_str());
  gst_util_set_object_arg(G_OBJECT(paf), "device", "opencl");
  fail_unless(nick_of("dnn-target") == "opencl", "dnn-target is %s", nick_of("dnn-target").c_str());
  gst_object_unref(paf);

  // The old name in a launch line: parsed onto dnn-target, and the pipeline
  // runs (cpu, so that no OpenCL device is needed) with a tensor on each frame.
  const std::string line =
      "videotestsrc num-buffers=2 ! video/x-raw,width=64,height=48 ! "
      "posepaf name=p model-file=" +
      tiny_caffe() + " device=cpu ! fakesink name=s signal-handoffs=true";
  GError *err = nullptr;
  GstElement *pipe = gst_parse_launch(line.c_str(), &err);
  fail_unless(pipe && !err, "%s", err ? err->message : line.c_str());
  GstElement *p = gst_bin_get_by_name(GST_BIN(pipe), "p");
  GstElement *sink = gst_bin_get_by_name(GST_BIN(pipe), "s");
  guint with_tensor = 0;
  g_signal_connect(sink, "handoff",
                   G_CALLBACK(+[](GstElement *, GstBuffer *b, GstPad *, gpointer n) {
                     if (gst_buffer_get_pose_tensor_meta(b)) ++*static_cast<guint *>(n);
                   }),
                   &with_tensor);
  gint target_value = -1;
  g_object_get(p, "dnn-target", &target_value, nullptr);
  fail_unless_equals_int(target_value, 0);  // cpu
  fail_unless_equals_int(gst_element_set_state(pipe, GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE,
                         FALSE);
  GstBus *bus = gst_element_get_bus(pipe);
  GstMessage *msg = gst_bus_timed_pop_filtered(
      bus, 60 * GST_SECOND, static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
  fail_unless(msg && GST_MESSAGE_TYPE(msg) == GST_MESSAGE_EOS, "no EOS for '%s'", line.c_str());
  fail_unless_equals_int(with_tensor, 2);
  gst_message_unref(msg);
  gst_object_unref(bus);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(p);
  gst_object_unref(sink);
  gst_object_unref(pipe);

  // A launch line with the old name and opencl reads back opencl on the new one.
  GstElement *parsed = gst_parse_launch("posepaf device=opencl", &err);
  fail_unless(parsed && !err);
  gint v = -1;
  g_object_get(parsed, "dnn-target", &v, nullptr);
  fail_unless_equals_int(v, 1);  // opencl
  gst_object_unref(parsed);
}
GST_END_TEST;

// The cases that need neither the model nor ../shared/data.
static void add_tiny_cases(Suite *s) {
  TCase *tc = tcase_create("tiny");
  tcase_set_timeout(tc, 1200);  // sanitizer builds on a shared 2-core machine
  suite_add_tcase(s, tc);
  tcase_add_test(tc, test_tiny_caffe_body25_and_onnx_mpi);
  tcase_add_test(tc, test_errors_fail_the_state_change);
  tcase_add_test(tc, test_latency_query_adds_inference_time);
  tcase_add_test(tc, test_short_buffer_is_an_error);
  tcase_add_test(tc, test_dnn_target_and_deprecated_device_alias);
}

// The cases on the default model and the shared images.
static void add_model_cases(Suite *s) {
  TCase *tc = tcase_create("model");
  tcase_set_timeout(tc, 1200);
  suite_add_tcase(s, tc);
  tcase_add_test(tc, test_default_model_tensor_meta);
  tcase_add_test(tc, test_all_formats);
  tcase_add_test(tc, test_net_width_fixed_and_sizes);
  tcase_add_test(tc, test_letterbox_and_scaling_properties);
  tcase_add_test(tc, test_scale_number);
  tcase_add_test(tc, test_inference_interval_stale);
  tcase_add_test(tc, test_qos_drops_late_frames);
  tcase_add_test(tc, test_parallel_frames_in_order_and_drained);
  tcase_add_test(tc, test_parallel_frames_inference_interval);
  tcase_add_test(tc, test_threads_property);
  tcase_add_test(tc, test_caps_change_midstream);
  tcase_add_test(tc, test_meta_survives_queue_tee_videoconvert_and_scales);
  tcase_add_test(tc, test_model_presets);
  tcase_add_test(tc, test_opencl_device);
  tcase_add_test(tc, test_latency_query_default_model);
}

// Why the model cases cannot run, or empty when they can (loads g_p3).
static std::string model_cases_missing() {
  g_data_dir = pose_test_shared_data_dir();
  g_model = find_model();
  if (g_data_dir.empty()) return "shared data (../shared/data/images) not found";
  if (g_model.empty()) return "default model not found; run scripts/fetch-model.sh";
  g_p3 = cv::imread(g_data_dir + "/images/tfpose-p3.jpg", cv::IMREAD_COLOR);
  if (g_p3.empty()) return "cannot read tfpose-p3.jpg";
  return {};
}

int main(int argc, char **argv) {
  gst_check_init(&argc, &argv);
  const std::string missing = model_cases_missing();
  char templ[] = "/tmp/gst-pose-test-posepaf-XXXXXX";
  const char *d = mkdtemp(templ);
  g_tmp = d ? d : "/tmp";
  Suite *s = suite_create("posepaf");
  add_tiny_cases(s);
  if (missing.empty()) add_model_cases(s);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  const int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  std::error_code ec;
  if (d) std::filesystem::remove_all(g_tmp, ec);
  if (failed != 0) return 1;
  if (!missing.empty()) {
    g_print("SKIP: the model cases (%s); the tiny cases passed\n", missing.c_str());
    return 77;
  }
  return 0;
}
