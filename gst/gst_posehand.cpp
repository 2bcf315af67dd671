/* gst-pose: posehand, 21 keypoints per hand from crops the body gives.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
/**
 * SECTION:element-posehand
 * @title: posehand
 *
 * Finds the hands of the people in the #GstPoseMeta that `poseparse` (or
 * `posetrack`) attached, the way OpenPose does: each person's wrist, elbow
 * and shoulder place a square crop around the hand (centre a third of the
 * forearm past the wrist, side 1.5 times the longer of the forearm and 0.9
 * upper arm), and a second network gives the hand's 21 keypoints in it.
 *
 * The network is MediaPipe's hand landmark model (TensorFlow.js form,
 * `models/mediapipe-tfjs/handlandmark-{full,lite}.json`, Apache-2.0), which
 * wants the hand upright: each crop is turned so that the forearm points up
 * in it. A hand is kept when the network's presence is at least
 * #GstPoseHand:min-presence; it is the person's left or right hand by the
 * body wrist its crop came from (not by the network's own guess). Its
 * keypoints go into the meta as the person's #GstPoseKeypointSet
 * (gst_pose_meta_get_person_keypoint_set(); "hand_left" and "hand_right" in
 * gst-pose/1 JSON, OpenPose's hand arrays in `posemeta format=openpose`),
 * each with the presence as its confidence.
 *
 * The element does nothing unless placed in a pipeline; people without a
 * confident wrist, elbow and shoulder cost nothing. At most
 * #GstPoseHand:max-people people (the highest scores) are looked at per
 * frame.
 *
 * The models are optional in set-up: scripts/fetch-model.sh links them. A
 * missing model is an error at start that names the file.
 *
 * Metadata read: #GstPoseMeta. Written: its hand keypoint sets. A buffer
 * without a #GstPoseMeta passes through unchanged.
 *
 * ## Example launch lines
 * |[
 * gst-launch-1.0 filesrc location=../shared/data/images/tfpose-handsup1.jpg ! jpegdec ! videoconvert ! posepaf ! poseparse ! posehand ! poseface ! posemeta location=- ! fakesink
 * ]| Body, hands and face of each person, as one JSON line.
 */
#include <gst/base/gstbasetransform.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "gst/pose/pose_meta.h"
#include "pose_landmark_glue.h"
#include "pose_enum_types.h"

GST_DEBUG_CATEGORY_STATIC(gst_pose_hand_debug);
#define GST_CAT_DEFAULT gst_pose_hand_debug

// GstPoseHandModel and GstPoseLandmarkEngine: pose_enums.h.
// After the properties both landmark elements have (pose_landmark_glue.h).
enum { PROP_MODEL = pose_landmark_glue::kLandmarkPropEnd };

#define DEFAULT_MODEL GST_POSE_HAND_MODEL_LITE

namespace {

struct Settings : pose_landmark_glue::LandmarkSettings {
  GstPoseHandModel model = DEFAULT_MODEL;
};

}  // namespace

struct GstPoseHandPrivate {
  std::mutex lock;  // guards settings
  Settings settings;
  std::unique_ptr<pose::landmarks::LandmarkNet> net;
  GstVideoInfo info;
  bool have_info = false;
  bool warned_format = false;
  cv::Mat converted;
};

G_DECLARE_FINAL_TYPE(GstPoseHand, gst_pose_hand, GST, POSE_HAND, GstBaseTransform)

struct _GstPoseHand {
  GstBaseTransform parent;
  GstPoseHandPrivate *priv;
};

G_DEFINE_TYPE(GstPoseHand, gst_pose_hand, GST_TYPE_BASE_TRANSFORM)
GST_ELEMENT_REGISTER_DEFINE(posehand, "posehand", GST_RANK_NONE, gst_pose_hand_get_type());

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE(
    "sink", GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS(POSE_LANDMARK_CAPS));
static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE(
    "src", GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS(POSE_LANDMARK_CAPS));

static gboolean gst_pose_hand_start(GstBaseTransform *trans) {
  GstPoseHandPrivate *priv = GST_POSE_HAND(trans)->priv;
  Settings s;
  {
    std::lock_guard<std::mutex> guard(priv->lock);
    s = priv->settings;
  }
  const char *relative = s.model == GST_POSE_HAND_MODEL_FULL
                             ? "mediapipe-tfjs/handlandmark-full.json"
                             : "mediapipe-tfjs/handlandmark-lite.json";
  std::string path;
  priv->net =
      pose_landmark_glue::load_net(GST_ELEMENT(trans), s, relative,
                                   pose::landmarks::LandmarkKind::kHand, "hand landmark", &path);
  if (!priv->net) return FALSE;
  GST_INFO_OBJECT(trans, "hand landmarks from %s on %s", path.c_str(),
                  priv->net->describe().c_str());
  priv->warned_format = false;
  return TRUE;
}

static gboolean gst_pose_hand_stop(GstBaseTransform *trans) {
  GstPoseHandPrivate *priv = GST_POSE_HAND(trans)->priv;
  priv->net.reset();
  priv->converted.release();
  return TRUE;
}

static gboolean gst_pose_hand_set_caps(GstBaseTransform *trans, GstCaps *incaps,
                                       GstCaps * /*outcaps*/) {
  GstPoseHandPrivate *priv = GST_POSE_HAND(trans)->priv;
  priv->have_info = gst_video_info_from_caps(&priv->info, incaps);
  return priv->have_info ? TRUE : FALSE;
}

static GstFlowReturn gst_pose_hand_transform_ip(GstBaseTransform *trans, GstBuffer *buf) {
  auto *self = GST_POSE_HAND(trans);
  GstPoseHandPrivate *priv = self->priv;
  GstPoseMeta *meta = gst_buffer_get_pose_meta(buf);
  if (!meta || gst_pose_meta_get_n_people(meta) == 0 || !priv->have_info || !priv->net)
    return GST_FLOW_OK;
  Settings s;
  {
    std::lock_guard<std::mutex> guard(priv->lock);
    s = priv->settings;
  }
  const double sx = gst_pose_meta_get_width(meta) > 0
                        ? double(GST_VIDEO_INFO_WIDTH(&priv->info)) / gst_pose_meta_get_width(meta)
                        : 1.0;
  const double sy =
      gst_pose_meta_get_height(meta) > 0
          ? double(GST_VIDEO_INFO_HEIGHT(&priv->info)) / gst_pose_meta_get_height(meta)
          : 1.0;
  const pose::landmarks::BodyPartIndices parts = pose_landmark_glue::parts_of(meta);

  // The crops first: a frame without a confident arm is not mapped at all.
  struct Job {
    guint person;
    pose::landmarks::HandSide side;
  };
  std::vector<Job> jobs;
  std::vector<pose::landmarks::CropBox> crops;
  for (guint p : pose_landmark_glue::people_to_process(meta, s.max_people)) {
    const auto body = pose_landmark_glue::body_of(meta, p, sx, sy);
    for (auto side : {pose::landmarks::HandSide::kLeft, pose::landmarks::HandSide::kRight}) {
      // A hand from an earlier frame or element is replaced or removed.
      gst_pose_meta_set_person_keypoint_set(meta, p,
                                            side == pose::landmarks::HandSide::kLeft
                                                ? GST_POSE_KEYPOINT_SET_HAND_LEFT
                                                : GST_POSE_KEYPOINT_SET_HAND_RIGHT,
                                            nullptr, 0);
      auto box = pose::landmarks::hand_crop(body, parts, side, s.min_body_confidence);
      if (box && box->side >= s.min_size) {
        jobs.push_back({p, side});
        crops.push_back(*box);
      }
    }
  }
  if (crops.empty()) return GST_FLOW_OK;

  GstVideoFrame frame;
  if (!gst_video_frame_map(&frame, &priv->info, buf, GST_MAP_READ)) {
    GST_ELEMENT_ERROR(self, STREAM, FAILED, ("Could not map the video frame"), (nullptr));
    return GST_FLOW_ERROR;
  }
  cv::Mat pixels;
  int to_rgb = -1;
  std::vector<pose::landmarks::LandmarkResult> results;
  std::string error;
  bool ok = true;
  if (!pose_landmark_glue::frame_pixels(&frame, &priv->converted, &pixels, &to_rgb)) {
    if (!priv->warned_format) {
      priv->warned_format = true;
      GST_WARNING_OBJECT(self, "cannot read %dx%d %s frames: hands not looked for",
                         GST_VIDEO_FRAME_WIDTH(&frame), GST_VIDEO_FRAME_HEIGHT(&frame),
                         gst_video_format_to_string(GST_VIDEO_FRAME_FORMAT(&frame)));
    }
  } else {
    ok = priv->net->run(pixels, to_rgb, crops, &results, &error);
  }
  gst_video_frame_unmap(&frame);
  if (!ok) {
    GST_ELEMENT_ERROR(self, STREAM, FAILED, ("The hand landmark network failed"),
                      ("%s", error.c_str()));
    return GST_FLOW_ERROR;
  }
  for (size_t i = 0; i < results.size(); ++i) {
    const pose::landmarks::LandmarkResult &r = results[i];
    GST_LOG_OBJECT(self, "person %u %s hand: presence %.3f, handedness %.3f", jobs[i].person,
                   jobs[i].side == pose::landmarks::HandSide::kLeft ? "left" : "right", r.presence,
                   r.handedness);
    if (!(r.presence >= s.min_presence) || r.points.size() != 21) continue;
    const std::vector<GstPoseKeypoint> kps =
        pose_landmark_glue::to_meta(r.points, r.presence, sx, sy);
    gst_pose_meta_set_person_keypoint_set(meta, jobs[i].person,
                                          jobs[i].side == pose::landmarks::HandSide::kLeft
                                              ? GST_POSE_KEYPOINT_SET_HAND_LEFT
                                              : GST_POSE_KEYPOINT_SET_HAND_RIGHT,
                                          kps.data(), static_cast<guint>(kps.size()));
  }
  return GST_FLOW_OK;
}

static void gst_pose_hand_set_property(GObject *object, guint prop_id, const GValue *value,
                                       GParamSpec *pspec) {
  GstPoseHandPrivate *priv = GST_POSE_HAND(object)->priv;
  std::lock_guard<std::mutex> guard(priv->lock);
  Settings &s = priv->settings;
  if (pose_landmark_glue::set_shared_property(&s, prop_id, value)) return;
  if (prop_id == PROP_MODEL)
    s.model = static_cast<GstPoseHandModel>(g_value_get_enum(value));
  else
    G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
}

static void gst_pose_hand_get_property(GObject *object, guint prop_id, GValue *value,
                                       GParamSpec *pspec) {
  GstPoseHandPrivate *priv = GST_POSE_HAND(object)->priv;
  std::lock_guard<std::mutex> guard(priv->lock);
  const Settings &s = priv->settings;
  if (pose_landmark_glue::get_shared_property(s, prop_id, value)) return;
  if (prop_id == PROP_MODEL)
    g_value_set_enum(value, s.model);
  else
    G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
}

static void gst_pose_hand_finalize(GObject *object) {
  delete GST_POSE_HAND(object)->priv;
  G_OBJECT_CLASS(gst_pose_hand_parent_class)->finalize(object);
}

static void gst_pose_hand_class_init(GstPoseHandClass *klass) {
  GObjectClass *gobject_class = G_OBJECT_CLASS(klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS(klass);
  gobject_class->set_property = gst_pose_hand_set_property;
  gobject_class->get_property = gst_pose_hand_get_property;
  gobject_class->finalize = gst_pose_hand_finalize;
  g_object_class_install_property(
      gobject_class, PROP_MODEL,
      g_param_spec_enum("model", "Model",
                        "Which hand landmark network: full or lite (MediaPipe's; "
                        "models/mediapipe-tfjs/handlandmark-*.json)",
                        gst_pose_hand_model_get_type(), DEFAULT_MODEL, pose_property_glue::kReady));
  pose_landmark_glue::LandmarkBlurbs blurbs;
  blurbs.model_file =
      "A hand landmark model.json (TensorFlow.js graph model, its .bin next "
      "to it) instead of the model property's";
  blurbs.min_body_confidence =
      "A hand is looked for only where wrist, elbow and shoulder all have "
      "more than this confidence";
  blurbs.min_presence =
      "Hands whose presence (the network's probability that the crop holds "
      "a hand) is below this are dropped";
  blurbs.max_people =
      "Hands are looked for on at most this many people per frame, those "
      "with the highest scores (0: all)";
  blurbs.min_size =
      "Hand crops smaller than this many pixels a side are not looked at (too "
      "few pixels for the network; saves its cost on distant people)";
  pose_landmark_glue::install_shared_properties(gobject_class, blurbs, Settings());
  gst_element_class_set_static_metadata(
      element_class, "Pose hand keypoints", "Filter/Analyzer/Video",
      "21 keypoints per hand from crops placed by the body keypoints (MediaPipe hand landmark "
      "network), into the GstPoseMeta",
      "gst-pose");
  gst_element_class_add_static_pad_template(element_class, &sink_template);
  gst_element_class_add_static_pad_template(element_class, &src_template);
  trans_class->start = GST_DEBUG_FUNCPTR(gst_pose_hand_start);
  trans_class->stop = GST_DEBUG_FUNCPTR(gst_pose_hand_stop);
  trans_class->set_caps = GST_DEBUG_FUNCPTR(gst_pose_hand_set_caps);
  trans_class->transform_ip = GST_DEBUG_FUNCPTR(gst_pose_hand_transform_ip);
  trans_class->passthrough_on_same_caps = FALSE;
  pose_property_glue::mark_plugin_api({gst_pose_hand_model_get_type()});
  GST_DEBUG_CATEGORY_INIT(gst_pose_hand_debug, "posehand", 0, "gst-pose hand keypoints");
}

static void gst_pose_hand_init(GstPoseHand *self) {
  self->priv = new GstPoseHandPrivate;
  gst_video_info_init(&self->priv->info);
  // Writes only metadata: the pixels pass untouched, in place.
  gst_base_transform_set_in_place(GST_BASE_TRANSFORM(self), TRUE);
}
