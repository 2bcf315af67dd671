/* gst-pose: posetrack, ids that follow people, smoothing, and poses on the
 * frames the network skipped.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
/**
 * SECTION:element-posetrack
 * @title: posetrack
 *
 * Follows the people of the #GstPoseMeta that `poseparse` attaches from frame
 * to frame (as gvatrack follows gvadetect): each person gets an id that stays
 * with them, new people get new ids, and an id is never given twice while
 * the element runs (between READY and NULL). The algorithm is the core's
 * `pose::track::Tracker` (docs/TRACKING.md): poses are paired by OKS with
 * each track's pose predicted to the frame's time by a constant-velocity
 * model (the boxes' overlap when they share fewer than two keypoints); a
 * track unseen for #GstPoseTrack:max-lost-frames frames is dropped, so a
 * person hidden for a moment gets their id back.
 *
 * With #GstPoseTrack:smooth, keypoints are filtered by a One Euro filter
 * (Casiez et al. 2012) tuned by #GstPoseTrack:smooth-min-cutoff and
 * #GstPoseTrack:smooth-beta; #GstPoseTrack:keep-raw keeps the detected
 * keypoints in the meta as well (gst_pose_meta_get_raw_keypoints(), and
 * "raw_keypoints" in JSON).
 *
 * On frames where posepaf did not run the network (inference-interval=N; the
 * #GstPoseTensorMeta says so with `stale`), the people are predicted from
 * their tracks and marked predicted: by default their last detected keypoints
 * are followed through the pixels by Lucas-Kanade optical flow (grey or
 * luma of GRAY8, I420, YV12, NV12, NV21, Y41B, Y42B, Y444 and packed 8-bit
 * RGB), the keypoints the flow loses by the constant-velocity model
 * (#GstPoseTrack:predict-with) (gst_pose_meta_get_person_predicted(),
 * "predicted": true in JSON). This needs the tensor meta, so keep
 * poseparse's drop-tensor=false (the default); without a tensor meta every
 * frame counts as inferred.
 *
 * Time comes from the buffers' PTS (the caps' frame rate, else 30 fps, when
 * there is none). A flush, a caps change and a PTS that goes backwards
 * forget the tracks (ids keep counting).
 *
 * Metadata read: #GstPoseMeta, #GstPoseTensorMeta (its `stale` flag).
 * Written: #GstPoseMeta (ids, keypoints, predicted flags, raw keypoints).
 * A buffer without a #GstPoseMeta passes through unchanged.
 *
 * ## Example launch lines
 * |[
 * gst-launch-1.0 filesrc location=../shared/data/video/video.avi ! decodebin ! videoconvert ! posepaf inference-interval=2 ! poseparse ! posetrack smooth=true ! posemeta location=- ! fakesink
 * ]| Ids, smoothed keypoints and a pose on every frame, one JSON line per frame.
 * |[
 * gst-launch-1.0 filesrc location=../shared/data/video/video.avi ! decodebin ! videoconvert ! posepaf ! poseparse ! posetrack ! poseoverlay color-by=id draw-ids=true ! videoconvert ! autovideosink
 * ]| Each person drawn in a colour of their own.
 */
#include <gst/base/gstbasetransform.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "gst/pose/pose_meta.h"
#include "gst/pose/pose_tensor_meta.h"
#include "pose/models.h"
#include "pose_enum_types.h"
#include "pose_property_glue.h"
#include "pose/track/appearance.h"
#include "pose/track/optical_flow.h"
#include "pose/track/tracker.h"

GST_DEBUG_CATEGORY_STATIC(gst_pose_track_debug);
#define GST_CAT_DEFAULT gst_pose_track_debug

enum {
  PROP_0,
  PROP_MAX_LOST_FRAMES,
  PROP_MIN_SIMILARITY,
  PROP_MIN_HITS,
  PROP_SMOOTH,
  PROP_SMOOTH_MIN_CUTOFF,
  PROP_SMOOTH_BETA,
  PROP_KEEP_RAW,
  PROP_PREDICT,
  PROP_PREDICT_WITH,
  PROP_APPEARANCE,
};

// The tracker's own defaults (pose::track::TrackerParams, measured:
// docs/TRACKING.md), so the properties cannot drift from the core.
#define DEFAULT_MAX_LOST_FRAMES (pose::track::TrackerParams().max_lost_frames)
#define DEFAULT_MIN_SIMILARITY (pose::track::TrackerParams().min_similarity)
#define DEFAULT_MIN_HITS (pose::track::TrackerParams().min_hits)
#define DEFAULT_SMOOTH (pose::track::TrackerParams().smooth)
#define DEFAULT_SMOOTH_MIN_CUTOFF (pose::track::TrackerParams().smoothing.min_cutoff)
#define DEFAULT_SMOOTH_BETA (pose::track::TrackerParams().smoothing.beta)
#define DEFAULT_KEEP_RAW FALSE
#define DEFAULT_PREDICT TRUE
#define DEFAULT_PREDICT_WITH GST_POSE_TRACK_PREDICT_WITH_OPTICAL_FLOW
#define DEFAULT_APPEARANCE TRUE

namespace {

constexpr double kFallbackFps = 30.0;

struct Settings {
  int max_lost_frames = DEFAULT_MAX_LOST_FRAMES;
  float min_similarity = DEFAULT_MIN_SIMILARITY;
  int min_hits = DEFAULT_MIN_HITS;
  bool smooth = DEFAULT_SMOOTH;
  float smooth_min_cutoff = DEFAULT_SMOOTH_MIN_CUTOFF;
  float smooth_beta = DEFAULT_SMOOTH_BETA;
  bool keep_raw = DEFAULT_KEEP_RAW;
  bool predict = DEFAULT_PREDICT;
  GstPoseTrackPredictWith predict_with = DEFAULT_PREDICT_WITH;
  bool appearance = DEFAULT_APPEARANCE;

  pose::track::TrackerParams tracker_params() const {
    pose::track::TrackerParams p;
    p.max_lost_frames = max_lost_frames;
    p.min_similarity = min_similarity;
    p.min_hits = min_hits;
    p.smooth = smooth;
    p.smoothing.min_cutoff = smooth_min_cutoff;
    p.smoothing.beta = smooth_beta;
    return p;
  }
};

}  // namespace

struct GstPoseTrackPrivate {
  std::mutex lock;  // guards settings
  Settings settings;

  // Streaming state.
  std::unique_ptr<pose::track::Tracker> tracker;
  std::string layout_name;  // the layout the tracker was made for
  int next_id = 0;          // carried over when the tracker is replaced
  double fps = kFallbackFps;
  guint64 frames = 0;          // buffers seen since the last reset
  double last_time = -1;       // seconds, of the last buffer
  std::vector<gint> last_ids;  // ids of the last inferred frame (predict=false)
  bool have_size = false;
  gint width = 0, height = 0;
  GstVideoInfo info;
  bool have_info = false;
  cv::Mat last_grey;  // the last inferred frame, for optical flow
  bool warned_no_grey = false;
  bool warned_no_colour = false;
  // Grey images are kept only once a skipped frame was seen, so a stream
  // with the network on every frame pays nothing for the flow.
  bool seen_skipped = false;

  GstPoseTrackPrivate() { gst_video_info_init(&info); }

  void reset_tracks() {
    if (tracker) tracker->reset();
    frames = 0;
    last_time = -1;
    last_ids.clear();
    last_grey.release();
  }
};

G_DECLARE_FINAL_TYPE(GstPoseTrack, gst_pose_track, GST, POSE_TRACK, GstBaseTransform)

struct _GstPoseTrack {
  GstBaseTransform parent;
  GstPoseTrackPrivate *priv;
};

G_DEFINE_TYPE(GstPoseTrack, gst_pose_track, GST_TYPE_BASE_TRANSFORM)
GST_ELEMENT_REGISTER_DEFINE(posetrack, "posetrack", GST_RANK_NONE, gst_pose_track_get_type());

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE(
    "sink", GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS("video/x-raw(ANY)"));
static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE(
    "src", GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS("video/x-raw(ANY)"));

/* --- Helpers ------------------------------------------------------------------- */

// The OKS constants of the meta's layout: COCO's by part name for the built-in
// ones, one value for all keypoints of a custom layout.
static std::vector<float> sigmas_for(const GstPoseMeta *meta) {
  GstPoseModelType type;
  if (gst_pose_layout_get_model_type(gst_pose_meta_get_layout(meta), &type))
    return pose::track::oks_sigmas(pose::model_def(static_cast<pose::ModelType>(type)));
  return std::vector<float>(gst_pose_meta_get_n_keypoints(meta), 0.07f);
}

static std::vector<pose::Person> people_of(const GstPoseMeta *meta) {
  std::vector<pose::Person> people(gst_pose_meta_get_n_people(meta));
  for (guint p = 0; p < people.size(); ++p) {
    pose::Person &person = people[p];
    guint n = 0;
    const GstPoseKeypoint *kps = gst_pose_meta_get_keypoints(meta, p, &n);
    person.keypoints.resize(n);
    for (guint k = 0; k < n; ++k) {
      person.keypoints[k] = {kps[k].x, kps[k].y, kps[k].confidence, kps[k].visible != FALSE};
      if (kps[k].visible) ++person.num_parts;
    }
    // The meta holds the mean score; Person keeps the sum.
    person.score = gst_pose_meta_get_person_score(meta, p) * static_cast<float>(person.num_parts);
    gst_pose_meta_get_person_bbox(meta, p, &person.bbox_x, &person.bbox_y, &person.bbox_w,
                                  &person.bbox_h);
  }
  return people;
}

// The frame as a grey image (a copy): the luma plane of planar and
// semi-planar YUV, a weighted sum of R, G, B for packed RGB. False for other
// formats (or memory that cannot be mapped).
static bool grey_of_buffer(const GstVideoInfo *info, GstBuffer *buf, cv::Mat *grey) {
  GstVideoFrame frame;
  if (!gst_video_frame_map(
          &frame, info, buf,
          static_cast<GstMapFlags>(GST_MAP_READ | GST_VIDEO_FRAME_MAP_FLAG_NO_REF)))
    return false;
  const int w = GST_VIDEO_FRAME_WIDTH(&frame), h = GST_VIDEO_FRAME_HEIGHT(&frame);
  bool ok = true;
  switch (GST_VIDEO_FRAME_FORMAT(&frame)) {
    case GST_VIDEO_FORMAT_GRAY8:
    case GST_VIDEO_FORMAT_I420:
    case GST_VIDEO_FORMAT_YV12:
    case GST_VIDEO_FORMAT_NV12:
    case GST_VIDEO_FORMAT_NV21:
    case GST_VIDEO_FORMAT_Y41B:
    case GST_VIDEO_FORMAT_Y42B:
    case GST_VIDEO_FORMAT_Y444:
      cv::Mat(h, w, CV_8UC1, GST_VIDEO_FRAME_PLANE_DATA(&frame, 0),
              static_cast<size_t>(GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0)))
          .copyTo(*grey);
      break;
    default: {
      const GstVideoInfo *fi = &frame.info;
      const int pstride = GST_VIDEO_FRAME_COMP_PSTRIDE(&frame, 0);
      if (!GST_VIDEO_INFO_IS_RGB(fi) || GST_VIDEO_INFO_N_PLANES(fi) != 1 ||
          (pstride != 3 && pstride != 4) || GST_VIDEO_FRAME_COMP_DEPTH(&frame, 0) != 8) {
        ok = false;
        break;
      }
      const int r = GST_VIDEO_FRAME_COMP_OFFSET(&frame, GST_VIDEO_COMP_R);
      const int g = GST_VIDEO_FRAME_COMP_OFFSET(&frame, GST_VIDEO_COMP_G);
      const int b = GST_VIDEO_FRAME_COMP_OFFSET(&frame, GST_VIDEO_COMP_B);
      const cv::Mat packed(h, w, CV_8UC(pstride), GST_VIDEO_FRAME_PLANE_DATA(&frame, 0),
                           static_cast<size_t>(GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0)));
      // BT.601 luma in 1/256 (77 R + 150 G + 29 B) >> 8, by cv::transform: the
      // weight of each colour at its byte (0 for padding, so every packed
      // order converts in one call) and an offset that turns transform's
      // rounding into that truncation, so the grey image (and the flow on it)
      // is the same, bit for bit, as this element's own loop gave.
      // cv::cvtColor rounds (its weights differ in the last bit): on BGRx
      // video that moved predicted keypoints on about half the skipped frames.
      cv::Mat weights = cv::Mat::zeros(1, pstride + 1, CV_32F);
      weights.at<float>(0, r) = 77.f / 256.f;
      weights.at<float>(0, g) = 150.f / 256.f;
      weights.at<float>(0, b) = 29.f / 256.f;
      weights.at<float>(0, pstride) = -0.5f + 1.f / 512.f;
      cv::transform(packed, *grey, weights);
    }
  }
  gst_video_frame_unmap(&frame);
  return ok;
}

// The frame as a BGR image (a copy) for the appearance histograms: packed
// 8-bit RGB orders with cv::cvtColor, I420, YV12, NV12 and NV21 through a
// contiguous copy of their planes. False for other formats (grey has no
// colour) or memory that cannot be mapped.
static bool bgr_of_buffer(const GstVideoInfo *info, GstBuffer *buf, cv::Mat *bgr) {
  GstVideoFrame frame;
  if (!gst_video_frame_map(
          &frame, info, buf,
          static_cast<GstMapFlags>(GST_MAP_READ | GST_VIDEO_FRAME_MAP_FLAG_NO_REF)))
    return false;
  const int w = GST_VIDEO_FRAME_WIDTH(&frame), h = GST_VIDEO_FRAME_HEIGHT(&frame);
  auto plane = [&](int p, int rows, int cols, int type) {
    return cv::Mat(rows, cols, type, GST_VIDEO_FRAME_PLANE_DATA(&frame, p),
                   static_cast<size_t>(GST_VIDEO_FRAME_PLANE_STRIDE(&frame, p)));
  };
  bool ok = true;
  const GstVideoFormat format = GST_VIDEO_FRAME_FORMAT(&frame);
  switch (format) {
    case GST_VIDEO_FORMAT_RGB:
      cv::cvtColor(plane(0, h, w, CV_8UC3), *bgr, cv::COLOR_RGB2BGR);
      break;
    case GST_VIDEO_FORMAT_BGR:
      plane(0, h, w, CV_8UC3).copyTo(*bgr);
      break;
    case GST_VIDEO_FORMAT_RGBx:
    case GST_VIDEO_FORMAT_RGBA:
      cv::cvtColor(plane(0, h, w, CV_8UC4), *bgr, cv::COLOR_RGBA2BGR);
      break;
    case GST_VIDEO_FORMAT_BGRx:
    case GST_VIDEO_FORMAT_BGRA:
      cv::cvtColor(plane(0, h, w, CV_8UC4), *bgr, cv::COLOR_BGRA2BGR);
      break;
    case GST_VIDEO_FORMAT_I420:
    case GST_VIDEO_FORMAT_YV12:
    case GST_VIDEO_FORMAT_NV12:
    case GST_VIDEO_FORMAT_NV21: {
      if (w % 2 || h % 2) {
        ok = false;
        break;
      }
      // OpenCV reads these as one (h * 3/2) x w image: the planes, packed.
      cv::Mat packed(h * 3 / 2, w, CV_8UC1);
      plane(0, h, w, CV_8UC1).copyTo(packed.rowRange(0, h));
      const bool semi = format == GST_VIDEO_FORMAT_NV12 || format == GST_VIDEO_FORMAT_NV21;
      if (semi) {
        plane(1, h / 2, w, CV_8UC1).copyTo(packed.rowRange(h, h * 3 / 2));
      } else {
        // Each chroma plane is (h/2) x (w/2), i.e. h/4 rows of w in the packing.
        for (int p = 1; p <= 2; ++p)
          plane(p, h / 2, w / 2, CV_8UC1)
              .copyTo(cv::Mat(h / 2, w / 2, CV_8UC1, packed.ptr(h + (p - 1) * h / 4)));
      }
      const int code = format == GST_VIDEO_FORMAT_I420   ? cv::COLOR_YUV2BGR_I420
                       : format == GST_VIDEO_FORMAT_YV12 ? cv::COLOR_YUV2BGR_YV12
                       : format == GST_VIDEO_FORMAT_NV12 ? cv::COLOR_YUV2BGR_NV12
                                                         : cv::COLOR_YUV2BGR_NV21;
      cv::cvtColor(packed, *bgr, code);
      break;
    }
    default:
      ok = false;
  }
  gst_video_frame_unmap(&frame);
  return ok;
}

static std::vector<GstPoseKeypoint> to_meta_keypoints(const std::vector<pose::Keypoint> &kps) {
  std::vector<GstPoseKeypoint> out(kps.size(), GstPoseKeypoint{0.f, 0.f, 0.f, FALSE});
  for (size_t k = 0; k < kps.size(); ++k)
    if (kps[k].valid) out[k] = {kps[k].x, kps[k].y, kps[k].confidence, TRUE};
  return out;
}

/* --- GstBaseTransform vfuncs, in pipeline order ---------------------------------- */

static gboolean gst_pose_track_start(GstBaseTransform *trans) {
  GstPoseTrackPrivate *priv = GST_POSE_TRACK(trans)->priv;
  // A new session: ids start again at 0.
  priv->tracker.reset();
  priv->layout_name.clear();
  priv->next_id = 0;
  priv->have_size = false;
  priv->seen_skipped = false;
  priv->warned_no_grey = false;
  priv->fps = kFallbackFps;
  priv->reset_tracks();
  std::string error;
  {
    std::lock_guard<std::mutex> guard(priv->lock);
    error = priv->settings.tracker_params().validate();
  }
  if (!error.empty()) {
    GST_ELEMENT_ERROR(trans, LIBRARY, SETTINGS, ("Invalid posetrack settings: %s", error.c_str()),
                      (nullptr));
    return FALSE;
  }
  return TRUE;
}

static gboolean gst_pose_track_stop(GstBaseTransform *trans) {
  GstPoseTrackPrivate *priv = GST_POSE_TRACK(trans)->priv;
  priv->tracker.reset();
  return TRUE;
}

static gboolean gst_pose_track_set_caps(GstBaseTransform *trans, GstCaps *incaps,
                                        GstCaps * /*outcaps*/) {
  GstPoseTrackPrivate *priv = GST_POSE_TRACK(trans)->priv;
  GstVideoInfo info;
  const bool have_info = gst_video_info_from_caps(&info, incaps);
  const gint w = have_info ? GST_VIDEO_INFO_WIDTH(&info) : 0;
  const gint h = have_info ? GST_VIDEO_INFO_HEIGHT(&info) : 0;
  // Coordinates of another frame size are not comparable with the tracks'.
  if (priv->have_size && (w != priv->width || h != priv->height)) {
    GST_INFO_OBJECT(trans, "frame size changed to %dx%d: forgetting the tracks", w, h);
    priv->reset_tracks();
  }
  priv->have_size = have_info;
  priv->width = w;
  priv->height = h;
  priv->have_info = have_info;
  if (have_info) priv->info = info;
  priv->fps = have_info && GST_VIDEO_INFO_FPS_N(&info) > 0 && GST_VIDEO_INFO_FPS_D(&info) > 0
                  ? static_cast<double>(GST_VIDEO_INFO_FPS_N(&info)) / GST_VIDEO_INFO_FPS_D(&info)
                  : kFallbackFps;
  return TRUE;
}

static gboolean gst_pose_track_sink_event(GstBaseTransform *trans, GstEvent *event) {
  GstPoseTrackPrivate *priv = GST_POSE_TRACK(trans)->priv;
  if (GST_EVENT_TYPE(event) == GST_EVENT_FLUSH_STOP) {
    GST_DEBUG_OBJECT(trans, "flush: forgetting the tracks");
    priv->reset_tracks();
  }
  return GST_BASE_TRANSFORM_CLASS(gst_pose_track_parent_class)->sink_event(trans, event);
}

static GstFlowReturn gst_pose_track_transform_ip(GstBaseTransform *trans, GstBuffer *buf) {
  auto *self = GST_POSE_TRACK(trans);
  GstPoseTrackPrivate *priv = self->priv;
  GstPoseMeta *meta = gst_buffer_get_pose_meta(buf);
  if (!meta) return GST_FLOW_OK;

  Settings s;
  {
    std::lock_guard<std::mutex> guard(priv->lock);
    s = priv->settings;
  }
  // A new layout needs new OKS constants; the ids go on counting.
  const std::string layout = gst_pose_meta_get_layout_name(meta);
  if (!priv->tracker || layout != priv->layout_name) {
    if (priv->tracker) priv->next_id = priv->tracker->next_id();
    priv->tracker =
        std::make_unique<pose::track::Tracker>(sigmas_for(meta), s.tracker_params(), priv->next_id);
    priv->layout_name = layout;
    priv->reset_tracks();
  } else {
    priv->tracker->set_params(s.tracker_params());
  }

  double t = GST_BUFFER_PTS_IS_VALID(buf) ? static_cast<double>(GST_BUFFER_PTS(buf)) / GST_SECOND
                                          : static_cast<double>(priv->frames) / priv->fps;
  // Backwards only: a repeated timestamp is a zero time step, which the
  // tracker takes.
  if (priv->last_time >= 0 && t < priv->last_time) {
    GST_INFO_OBJECT(self, "time went back from %.3f s to %.3f s: forgetting the tracks",
                    priv->last_time, t);
    priv->reset_tracks();
    if (!GST_BUFFER_PTS_IS_VALID(buf)) t = 0;
  }
  priv->last_time = t;
  ++priv->frames;

  const GstPoseTensorMeta *tm = gst_buffer_get_pose_tensor_meta(buf);
  const bool skipped = tm && tm->stale;
  const guint n_kp = gst_pose_meta_get_n_keypoints(meta);

  if (skipped && !s.predict) {
    // The stale poses stay; they are the last inferred frame's people again,
    // in the same order, so they get the same ids.
    const guint n = gst_pose_meta_get_n_people(meta);
    for (guint i = 0; i < n; ++i)
      gst_pose_meta_set_person_id(meta, i, n == priv->last_ids.size() ? priv->last_ids[i] : -1);
    priv->tracker->skip();  // counts the frame for max-lost-frames
    return GST_FLOW_OK;
  }
  // Optical flow needs the frame's pixels; the meta's coordinates are scaled
  // to them if the two sizes differ.
  const bool use_flow =
      s.predict && s.predict_with == GST_POSE_TRACK_PREDICT_WITH_OPTICAL_FLOW && priv->have_info;
  const double to_video_x =
      use_flow && gst_pose_meta_get_width(meta) > 0
          ? double(GST_VIDEO_INFO_WIDTH(&priv->info)) / gst_pose_meta_get_width(meta)
          : 1.0;
  const double to_video_y =
      use_flow && gst_pose_meta_get_height(meta) > 0
          ? double(GST_VIDEO_INFO_HEIGHT(&priv->info)) / gst_pose_meta_get_height(meta)
          : 1.0;
  if (skipped) priv->seen_skipped = true;
  cv::Mat grey;
  if (use_flow && priv->seen_skipped && !grey_of_buffer(&priv->info, buf, &grey)) {
    grey.release();
    if (!priv->warned_no_grey) {
      priv->warned_no_grey = true;
      GST_WARNING_OBJECT(self, "no grey image from %s frames: predicting with the motion model",
                         gst_video_format_to_string(GST_VIDEO_INFO_FORMAT(&priv->info)));
    }
  }

  if (skipped) {
    std::vector<std::vector<pose::Keypoint>> observed;
    if (!grey.empty() && !priv->last_grey.empty()) {
      std::vector<std::vector<pose::Keypoint>> from = priv->tracker->last_detected_poses();
      for (auto &pose_kps : from)
        for (pose::Keypoint &k : pose_kps) {
          k.x = static_cast<float>(k.x * to_video_x);
          k.y = static_cast<float>(k.y * to_video_y);
        }
      observed = pose::track::follow_keypoints(priv->last_grey, grey, from);
      for (auto &pose_kps : observed)
        for (pose::Keypoint &k : pose_kps) {
          k.x = static_cast<float>(k.x / to_video_x);
          k.y = static_cast<float>(k.y / to_video_y);
        }
    }
    const std::vector<pose::track::TrackedPerson> predicted = priv->tracker->predict(t, observed);
    gst_pose_meta_clear_people(meta);
    for (const pose::track::TrackedPerson &tp : predicted) {
      const guint idx = gst_pose_meta_add_person(meta, tp.id, tp.score);
      const std::vector<GstPoseKeypoint> kps = to_meta_keypoints(tp.keypoints);
      gst_pose_meta_set_keypoints(meta, idx, kps.data(), n_kp);
      gst_pose_meta_set_person_bbox(meta, idx, tp.bbox_x, tp.bbox_y, tp.bbox_w, tp.bbox_h);
      gst_pose_meta_set_person_predicted(meta, idx, TRUE);
    }
    GST_LOG_OBJECT(self, "t %.3f s: %zu people predicted", t, predicted.size());
    return GST_FLOW_OK;
  }

  const std::vector<pose::Person> people = people_of(meta);
  // Colour histograms for re-linking by appearance, in the meta's
  // coordinates (the frame resized to them if the two sizes differ).
  std::vector<pose::track::Appearance> appearances;
  if (s.appearance && priv->have_info && !people.empty()) {
    cv::Mat bgr;
    if (bgr_of_buffer(&priv->info, buf, &bgr)) {
      const int mw = static_cast<int>(gst_pose_meta_get_width(meta));
      const int mh = static_cast<int>(gst_pose_meta_get_height(meta));
      if (mw > 0 && mh > 0 && (mw != bgr.cols || mh != bgr.rows))
        cv::resize(bgr, bgr, cv::Size(mw, mh), 0, 0, cv::INTER_AREA);
      for (const pose::Person &p : people)
        appearances.push_back(pose::track::person_appearance(bgr, p));
    } else if (!priv->warned_no_colour) {
      priv->warned_no_colour = true;
      GST_INFO_OBJECT(self,
                      "no colour image from %s frames: tracks are not re-linked by "
                      "appearance",
                      gst_video_format_to_string(GST_VIDEO_INFO_FORMAT(&priv->info)));
    }
  }
  const std::vector<pose::track::TrackedPerson> tracked =
      priv->tracker->update(people, t, appearances.empty() ? nullptr : &appearances);
  // The grey image of an inferred frame is where the next skipped frames'
  // flow starts (only kept when posepaf marks frames, i.e. a tensor meta).
  priv->last_grey = grey;
  priv->last_ids.clear();
  for (guint i = 0; i < tracked.size(); ++i) {
    const pose::track::TrackedPerson &tp = tracked[i];
    gst_pose_meta_set_person_id(meta, i, tp.id);
    priv->last_ids.push_back(tp.id);
    if (s.keep_raw) {
      const std::vector<GstPoseKeypoint> raw = to_meta_keypoints(tp.raw);
      gst_pose_meta_set_raw_keypoints(meta, i, raw.data(), n_kp);
    }
    if (s.smooth) {
      const std::vector<GstPoseKeypoint> kps = to_meta_keypoints(tp.keypoints);
      gst_pose_meta_set_keypoints(meta, i, kps.data(), n_kp);
      gst_pose_meta_update_person_bbox(meta, i);
    }
  }
  GST_LOG_OBJECT(self, "t %.3f s: %zu people, %zu tracks", t, tracked.size(),
                 priv->tracker->n_tracks());
  return GST_FLOW_OK;
}

/* --- GObject ----------------------------------------------------------------- */

static void gst_pose_track_set_property(GObject *object, guint prop_id, const GValue *value,
                                        GParamSpec *pspec) {
  GstPoseTrackPrivate *priv = GST_POSE_TRACK(object)->priv;
  std::lock_guard<std::mutex> guard(priv->lock);
  Settings &s = priv->settings;
  switch (prop_id) {
    case PROP_MAX_LOST_FRAMES:
      s.max_lost_frames = g_value_get_int(value);
      break;
    case PROP_MIN_SIMILARITY:
      s.min_similarity = g_value_get_float(value);
      break;
    case PROP_MIN_HITS:
      s.min_hits = g_value_get_int(value);
      break;
    case PROP_SMOOTH:
      s.smooth = g_value_get_boolean(value);
      break;
    case PROP_SMOOTH_MIN_CUTOFF:
      s.smooth_min_cutoff = g_value_get_float(value);
      break;
    case PROP_SMOOTH_BETA:
      s.smooth_beta = g_value_get_float(value);
      break;
    case PROP_KEEP_RAW:
      s.keep_raw = g_value_get_boolean(value);
      break;
    case PROP_PREDICT:
      s.predict = g_value_get_boolean(value);
      break;
    case PROP_PREDICT_WITH:
      s.predict_with = static_cast<GstPoseTrackPredictWith>(g_value_get_enum(value));
      break;
    case PROP_APPEARANCE:
      s.appearance = g_value_get_boolean(value);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
  }
}

static void gst_pose_track_get_property(GObject *object, guint prop_id, GValue *value,
                                        GParamSpec *pspec) {
  GstPoseTrackPrivate *priv = GST_POSE_TRACK(object)->priv;
  std::lock_guard<std::mutex> guard(priv->lock);
  const Settings &s = priv->settings;
  switch (prop_id) {
    case PROP_MAX_LOST_FRAMES:
      g_value_set_int(value, s.max_lost_frames);
      break;
    case PROP_MIN_SIMILARITY:
      g_value_set_float(value, s.min_similarity);
      break;
    case PROP_MIN_HITS:
      g_value_set_int(value, s.min_hits);
      break;
    case PROP_SMOOTH:
      g_value_set_boolean(value, s.smooth);
      break;
    case PROP_SMOOTH_MIN_CUTOFF:
      g_value_set_float(value, s.smooth_min_cutoff);
      break;
    case PROP_SMOOTH_BETA:
      g_value_set_float(value, s.smooth_beta);
      break;
    case PROP_KEEP_RAW:
      g_value_set_boolean(value, s.keep_raw);
      break;
    case PROP_PREDICT:
      g_value_set_boolean(value, s.predict);
      break;
    case PROP_PREDICT_WITH:
      g_value_set_enum(value, s.predict_with);
      break;
    case PROP_APPEARANCE:
      g_value_set_boolean(value, s.appearance);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
  }
}

static void gst_pose_track_init(GstPoseTrack *self) {
  self->priv = new GstPoseTrackPrivate();
  // In place, never passthrough: the meta is changed, so the base class must
  // hand us a writable buffer.
  gst_base_transform_set_in_place(GST_BASE_TRANSFORM(self), TRUE);
  gst_base_transform_set_passthrough(GST_BASE_TRANSFORM(self), FALSE);
}

static void gst_pose_track_finalize(GObject *object) {
  auto *self = GST_POSE_TRACK(object);
  delete self->priv;
  self->priv = nullptr;
  G_OBJECT_CLASS(gst_pose_track_parent_class)->finalize(object);
}

static void gst_pose_track_class_init(GstPoseTrackClass *klass) {
  GObjectClass *gobject_class = G_OBJECT_CLASS(klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS(klass);

  GST_DEBUG_CATEGORY_INIT(gst_pose_track_debug, "posetrack", 0, "gst-pose tracking");

  gobject_class->set_property = gst_pose_track_set_property;
  gobject_class->get_property = gst_pose_track_get_property;
  gobject_class->finalize = gst_pose_track_finalize;

  const GParamFlags playing = pose_property_glue::kPlaying;
  g_object_class_install_property(
      gobject_class, PROP_MAX_LOST_FRAMES,
      g_param_spec_int("max-lost-frames", "Maximum lost frames",
                       "Frames a person may go unseen and still get their id back (0 = a "
                       "person missed on one inferred frame gets a new id)",
                       0, G_MAXINT, DEFAULT_MAX_LOST_FRAMES, playing));
  g_object_class_install_property(
      gobject_class, PROP_MIN_SIMILARITY,
      g_param_spec_float("min-similarity", "Minimum similarity",
                         "Least pose similarity (OKS against the predicted pose, box IoU when "
                         "fewer than two keypoints are shared) for a detection to continue a "
                         "track",
                         0.f, 1.f, DEFAULT_MIN_SIMILARITY, playing));
  g_object_class_install_property(
      gobject_class, PROP_MIN_HITS,
      g_param_spec_int("min-hits", "Minimum hits",
                       "Frames a new person must be seen before getting an id (until then the "
                       "id is -1; 1 = at once)",
                       1, G_MAXINT, DEFAULT_MIN_HITS, playing));
  g_object_class_install_property(
      gobject_class, PROP_SMOOTH,
      g_param_spec_boolean("smooth", "Smooth",
                           "Filter each keypoint with a One Euro filter (less jitter, a little "
                           "lag; docs/TRACKING.md)",
                           DEFAULT_SMOOTH, playing));
  g_object_class_install_property(
      gobject_class, PROP_SMOOTH_MIN_CUTOFF,
      g_param_spec_float("smooth-min-cutoff", "Smoothing minimum cutoff",
                         "One Euro filter cutoff frequency of a still keypoint, Hz (lower: "
                         "less jitter, more lag)",
                         0.001f, 1000.f, DEFAULT_SMOOTH_MIN_CUTOFF, playing));
  g_object_class_install_property(
      gobject_class, PROP_SMOOTH_BETA,
      g_param_spec_float("smooth-beta", "Smoothing beta",
                         "One Euro filter cutoff increase per unit of speed, the speed measured "
                         "in person sizes (square root of the box area) per second (higher: "
                         "less lag when moving)",
                         0.f, 1000.f, DEFAULT_SMOOTH_BETA, playing));
  g_object_class_install_property(
      gobject_class, PROP_KEEP_RAW,
      g_param_spec_boolean("keep-raw", "Keep raw",
                           "Also store the detected (unsmoothed) keypoints in the meta "
                           "(gst_pose_meta_get_raw_keypoints, \"raw_keypoints\" in JSON)",
                           DEFAULT_KEEP_RAW, playing));
  g_object_class_install_property(
      gobject_class, PROP_PREDICT,
      g_param_spec_boolean("predict", "Predict",
                           "On frames posepaf skipped (inference-interval), replace the stale "
                           "poses by poses predicted from the tracks, marked predicted",
                           DEFAULT_PREDICT, playing));
  g_object_class_install_property(
      gobject_class, PROP_PREDICT_WITH,
      g_param_spec_enum("predict-with", "Predict with",
                        "How skipped frames' poses are found: optical-flow (the last detections "
                        "followed through the pixels, Lucas-Kanade; measured closest to the "
                        "network's poses, docs/TRACKING.md) or motion (the tracks' "
                        "constant-velocity model, no pixels needed)",
                        gst_pose_track_predict_with_get_type(), DEFAULT_PREDICT_WITH, playing));
  g_object_class_install_property(
      gobject_class, PROP_APPEARANCE,
      g_param_spec_boolean("appearance", "Appearance",
                           "Re-link a person no track took by pose to a lost track whose colour "
                           "histogram matches, near where it was last seen, and refuse pose "
                           "pairs whose colours differ (needs RGB, BGR, RGBx, BGRx, RGBA, BGRA, "
                           "I420, YV12, NV12 or NV21 frames; docs/TRACKING.md)",
                           DEFAULT_APPEARANCE, playing));

  gst_element_class_set_static_metadata(
      element_class, "Pose tracker", "Filter/Analyzer/Video",
      "Gives the people of GstPoseMeta ids that follow them across frames, smooths keypoints "
      "and predicts poses on frames without inference",
      "gst-pose developers");
  gst_element_class_add_static_pad_template(element_class, &sink_template);
  gst_element_class_add_static_pad_template(element_class, &src_template);

  trans_class->start = GST_DEBUG_FUNCPTR(gst_pose_track_start);
  trans_class->stop = GST_DEBUG_FUNCPTR(gst_pose_track_stop);
  trans_class->set_caps = GST_DEBUG_FUNCPTR(gst_pose_track_set_caps);
  trans_class->sink_event = GST_DEBUG_FUNCPTR(gst_pose_track_sink_event);
  trans_class->transform_ip = GST_DEBUG_FUNCPTR(gst_pose_track_transform_ip);

  pose_property_glue::mark_plugin_api({gst_pose_track_predict_with_get_type()});
}
