/* gst-pose: poseface, OpenPose's 70 face keypoints from crops the body gives.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
/**
 * SECTION:element-poseface
 * @title: poseface
 *
 * Finds the faces of the people in the #GstPoseMeta that `poseparse` (or
 * `posetrack`) attached, the way OpenPose does: each person's nose, neck,
 * eyes and ears place a square crop around the face (OpenPose's rule: the
 * mean of up to three estimates, from neck and nose, from the eyes and from
 * the ears), and a second network gives the face's keypoints in it.
 *
 * The network is MediaPipe's face mesh (TensorFlow.js form,
 * `models/mediapipe-tfjs/facemesh.json`, Apache-2.0), turned so that the
 * eyes are level in the crop. Its 468 points become OpenPose's 70 (the 68
 * iBUG 300-W points and the two pupils) by a fixed index table
 * (lib/pose/landmarks/face_layout.h, docs/METADATA.md). A face is kept when
 * the network's presence is at least #GstPoseFace:min-presence; its points
 * go into the meta as the person's %GST_POSE_KEYPOINT_SET_FACE ("face" in
 * gst-pose/1 JSON, "face_keypoints_2d" in `posemeta format=openpose`), each
 * with the presence as its confidence.
 *
 * The element does nothing unless placed in a pipeline; people without a
 * confident face part cost nothing. At most #GstPoseFace:max-people people
 * (the highest scores) are looked at per frame.
 *
 * The model is optional in set-up: scripts/fetch-model.sh links it. A
 * missing model is an error at start that names the file.
 *
 * Metadata read: #GstPoseMeta. Written: its face keypoint set. A buffer
 * without a #GstPoseMeta passes through unchanged.
 *
 * ## Example launch lines
 * |[
 * gst-launch-1.0 filesrc location=../shared/data/images/tfpose-apink2.jpg ! jpegdec ! videoconvert ! posepaf ! poseparse ! poseface ! poseoverlay ! videoconvert ! pngenc ! filesink location=out/faces.png
 * ]| Bodies and faces drawn on the picture.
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

GST_DEBUG_CATEGORY_STATIC(gst_pose_face_debug);
#define GST_CAT_DEFAULT gst_pose_face_debug

// Its properties are those both landmark elements have (pose_landmark_glue.h).

#define DEFAULT_MIN_SIZE 40

namespace {

struct Settings : pose_landmark_glue::LandmarkSettings {
  Settings() { min_size = DEFAULT_MIN_SIZE; }
};

}  // namespace

struct GstPoseFacePrivate {
  std::mutex lock;  // guards settings
  Settings settings;
  std::unique_ptr<pose::landmarks::LandmarkNet> net;
  GstVideoInfo info;
  bool have_info = false;
  bool warned_format = false;
  cv::Mat converted;
};

G_DECLARE_FINAL_TYPE(GstPoseFace, gst_pose_face, GST, POSE_FACE, GstBaseTransform)

struct _GstPoseFace {
  GstBaseTransform parent;
  GstPoseFacePrivate *priv;
};

G_DEFINE_TYPE(GstPoseFace, gst_pose_face, GST_TYPE_BASE_TRANSFORM)
GST_ELEMENT_REGISTER_DEFINE(poseface, "poseface", GST_RANK_NONE, gst_pose_face_get_type());

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE(
    "sink", GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS(POSE_LANDMARK_CAPS));
static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE(
    "src", GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS(POSE_LANDMARK_CAPS));

static gboolean gst_pose_face_start(GstBaseTransform *trans) {
  GstPoseFacePrivate *priv = GST_POSE_FACE(trans)->priv;
  Settings s;
  {
    std::lock_guard<std::mutex> guard(priv->lock);
    s = priv->settings;
  }
  std::string path;
  priv->net =
      pose_landmark_glue::load_net(GST_ELEMENT(trans), s, "mediapipe-tfjs/facemesh.json",
                                   pose::landmarks::LandmarkKind::kFace, "face mesh", &path);
  if (!priv->net) return FALSE;
  GST_INFO_OBJECT(trans, "face mesh from %s on %s", path.c_str(), priv->net->describe().c_str());
  priv->warned_format = false;
  return TRUE;
}

static gboolean gst_pose_face_stop(GstBaseTransform *trans) {
  GstPoseFacePrivate *priv = GST_POSE_FACE(trans)->priv;
  priv->net.reset();
  priv->converted.release();
  return TRUE;
}

static gboolean gst_pose_face_set_caps(GstBaseTransform *trans, GstCaps *incaps,
                                       GstCaps * /*outcaps*/) {
  GstPoseFacePrivate *priv = GST_POSE_FACE(trans)->priv;
  priv->have_info = gst_video_info_from_caps(&priv->info, incaps);
  return priv->have_info ? TRUE : FALSE;
}

static GstFlowReturn gst_pose_face_transform_ip(GstBaseTransform *trans, GstBuffer *buf) {
  auto *self = GST_POSE_FACE(trans);
  GstPoseFacePrivate *priv = self->priv;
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

  // The crops first: a frame without a confident face is not mapped at all.
  std::vector<guint> jobs;
  std::vector<pose::landmarks::CropBox> crops;
  for (guint p : pose_landmark_glue::people_to_process(meta, s.max_people)) {
    const auto body = pose_landmark_glue::body_of(meta, p, sx, sy);
    // A face from an earlier frame or element is replaced or removed.
    gst_pose_meta_set_person_keypoint_set(meta, p, GST_POSE_KEYPOINT_SET_FACE, nullptr, 0);
    auto box = pose::landmarks::face_crop(body, parts, s.min_body_confidence);
    if (box && box->side >= s.min_size) {
      jobs.push_back(p);
      crops.push_back(*box);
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
      GST_WARNING_OBJECT(self, "cannot read %dx%d %s frames: faces not looked for",
                         GST_VIDEO_FRAME_WIDTH(&frame), GST_VIDEO_FRAME_HEIGHT(&frame),
                         gst_video_format_to_string(GST_VIDEO_FRAME_FORMAT(&frame)));
    }
  } else {
    ok = priv->net->run(pixels, to_rgb, crops, &results, &error);
  }
  gst_video_frame_unmap(&frame);
  if (!ok) {
    GST_ELEMENT_ERROR(self, STREAM, FAILED, ("The face mesh network failed"),
                      ("%s", error.c_str()));
    return GST_FLOW_ERROR;
  }
  for (size_t i = 0; i < results.size(); ++i) {
    const pose::landmarks::LandmarkResult &r = results[i];
    GST_LOG_OBJECT(self, "person %u face: presence %.3f", jobs[i], r.presence);
    if (!(r.presence >= s.min_presence) || r.points.size() != 70) continue;
    const std::vector<GstPoseKeypoint> kps =
        pose_landmark_glue::to_meta(r.points, r.presence, sx, sy);
    gst_pose_meta_set_person_keypoint_set(meta, jobs[i], GST_POSE_KEYPOINT_SET_FACE, kps.data(),
                                          static_cast<guint>(kps.size()));
  }
  return GST_FLOW_OK;
}

static void gst_pose_face_set_property(GObject *object, guint prop_id, const GValue *value,
                                       GParamSpec *pspec) {
  GstPoseFacePrivate *priv = GST_POSE_FACE(object)->priv;
  std::lock_guard<std::mutex> guard(priv->lock);
  if (!pose_landmark_glue::set_shared_property(&priv->settings, prop_id, value))
    G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
}

static void gst_pose_face_get_property(GObject *object, guint prop_id, GValue *value,
                                       GParamSpec *pspec) {
  GstPoseFacePrivate *priv = GST_POSE_FACE(object)->priv;
  std::lock_guard<std::mutex> guard(priv->lock);
  if (!pose_landmark_glue::get_shared_property(priv->settings, prop_id, value))
    G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
}

static void gst_pose_face_finalize(GObject *object) {
  delete GST_POSE_FACE(object)->priv;
  G_OBJECT_CLASS(gst_pose_face_parent_class)->finalize(object);
}

static void gst_pose_face_class_init(GstPoseFaceClass *klass) {
  GObjectClass *gobject_class = G_OBJECT_CLASS(klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS(klass);
  gobject_class->set_property = gst_pose_face_set_property;
  gobject_class->get_property = gst_pose_face_get_property;
  gobject_class->finalize = gst_pose_face_finalize;
  pose_landmark_glue::LandmarkBlurbs blurbs;
  blurbs.model_file =
      "A face mesh model.json (TensorFlow.js graph model, its .bin next to "
      "it) instead of models/mediapipe-tfjs/facemesh.json";
  blurbs.min_body_confidence =
      "A body part counts for the face crop (nose, neck, eyes, ears) only "
      "above this confidence";
  blurbs.min_presence =
      "Faces whose presence (the network's probability that the crop holds "
      "a face) is below this are dropped";
  blurbs.max_people =
      "Faces are looked for on at most this many people per frame, those "
      "with the highest scores (0: all)";
  blurbs.min_size =
      "Face crops smaller than this many pixels a side are not looked at (too "
      "few pixels for the network; saves its cost on distant people)";
  pose_landmark_glue::install_shared_properties(gobject_class, blurbs, Settings());
  gst_element_class_set_static_metadata(
      element_class, "Pose face keypoints", "Filter/Analyzer/Video",
      "OpenPose's 70 face keypoints from crops placed by the body keypoints (MediaPipe face "
      "mesh), into the GstPoseMeta",
      "gst-pose");
  gst_element_class_add_static_pad_template(element_class, &sink_template);
  gst_element_class_add_static_pad_template(element_class, &src_template);
  trans_class->start = GST_DEBUG_FUNCPTR(gst_pose_face_start);
  trans_class->stop = GST_DEBUG_FUNCPTR(gst_pose_face_stop);
  trans_class->set_caps = GST_DEBUG_FUNCPTR(gst_pose_face_set_caps);
  trans_class->transform_ip = GST_DEBUG_FUNCPTR(gst_pose_face_transform_ip);
  trans_class->passthrough_on_same_caps = FALSE;
  GST_DEBUG_CATEGORY_INIT(gst_pose_face_debug, "poseface", 0, "gst-pose face keypoints");
}

static void gst_pose_face_init(GstPoseFace *self) {
  self->priv = new GstPoseFacePrivate;
  gst_video_info_init(&self->priv->info);
  // Writes only metadata: the pixels pass untouched, in place.
  gst_base_transform_set_in_place(GST_BASE_TRANSFORM(self), TRUE);
}
