/* gst-pose: poseoverlay
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
/**
 * SECTION:element-poseoverlay
 * @title: poseoverlay
 *
 * Draws the skeletons of the #GstPoseMeta on each frame, in place, with
 * OpenPose's colours (a limb takes the colour of its second keypoint). Line
 * width and joint size scale with each person as in OpenPose's CPU renderer
 * unless #GstPoseOverlay:line-thickness / #GstPoseOverlay:point-radius are set.
 * Keypoints below #GstPoseOverlay:render-threshold are not drawn, nor limbs
 * that touch them.
 *
 * With #GstPoseOverlay:show-channel set and a #GstPoseTensorMeta on the
 * buffer (posepaf attaches it), one heatmap or PAF channel of the network
 * output is resized to the frame with the tensor meta's cell-to-frame
 * transform, colour-mapped (JET; PAF channels show |value|) and blended over
 * the frame before the skeletons (OpenPose's `--part_to_show`).
 *
 * Packed RGB formats are drawn directly in their channel order; on I420 and
 * NV12 a colour's Y goes to the luma plane and its U, V (BT.601 or BT.709 from
 * the caps' colorimetry) to the half-size chroma planes.
 *
 * With #GstPoseOverlay:color-by=id every tracked person (an id from
 * `posetrack`) is drawn in one colour of their own, the same on every frame
 * while the element runs: a new id takes the golden-angle hue of its number
 * (ids n and n+1 137.5 degrees apart), or, when that hue is within 60 degrees
 * of someone in view, the next golden-angle step that is not (in a crowd, the
 * one farthest from everyone in view: about 180 / n degrees or more with n
 * people), so people seen together stay apart in hue.
 *
 * With #GstPoseOverlay:draw-ids each person's id (its index if untracked) is
 * written in black or white, whichever contrasts more (WCAG contrast ratio 4.5
 * or more), on a box of the person's colour above their keypoints; the text
 * is 12 % of the person's height, at least 14 pixels and at most a sixth of
 * the frame.
 *
 * Reads: #GstPoseMeta, #GstPoseTensorMeta (only with show-channel). Writes:
 * nothing but pixels. Posts no messages. An out-of-range show-channel is an
 * error (GST_STREAM_ERROR_FAILED) naming the tensor's channel count.
 *
 * ## Example launch lines
 * |[
 * gst-launch-1.0 filesrc location=../shared/data/images/tfpose-p3.jpg ! jpegdec ! videoconvert ! posepaf ! poseparse ! poseoverlay ! videoconvert ! jpegenc ! filesink location=out/p3-pose.jpg
 * ]| Annotates one image into out/p3-pose.jpg.
 * |[
 * gst-launch-1.0 filesrc location=../shared/data/video/video.avi ! qtdemux ! h264parse ! avdec_h264 ! videoconvert ! posepaf ! poseparse ! poseoverlay draw-ids=true draw-boxes=true ! videoconvert ! autovideosink
 * ]| Shows the annotated video with person ids and boxes.
 * |[
 * gst-launch-1.0 filesrc location=../shared/data/images/tfpose-p3.jpg ! jpegdec ! videoconvert ! posepaf ! poseoverlay show-channel=1 ! videoconvert ! pngenc ! filesink location=out/p3-neck-heatmap.png
 * ]| Writes the Neck heatmap (channel 1 of a COCO model) blended over the image.
 */
#include <gst/gst.h>
#include <gst/video/gstvideofilter.h>
#include <gst/video/video.h>

#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "gst/pose/pose_meta.h"
#include "gst/pose/pose_tensor_meta.h"
#include "pose/models.h"
#include "pose/render/render.h"
#include "pose_enum_types.h"
#include "pose_property_glue.h"
#include "pose_tensor_glue.h"

GST_DEBUG_CATEGORY_STATIC(gst_pose_overlay_debug);
#define GST_CAT_DEFAULT gst_pose_overlay_debug

#define GST_TYPE_POSE_OVERLAY (gst_pose_overlay_get_type())
G_DECLARE_FINAL_TYPE(GstPoseOverlay, gst_pose_overlay, GST, POSE_OVERLAY, GstVideoFilter)

enum {
  PROP_0,
  PROP_RENDER_THRESHOLD,
  PROP_LINE_THICKNESS,
  PROP_POINT_RADIUS,
  PROP_ALPHA,
  PROP_DRAW_IDS,
  PROP_DRAW_BOXES,
  PROP_SHOW_CHANNEL,
  PROP_CHANNEL_ALPHA,
  PROP_COLOR_BY,
};

// The renderer's own defaults (pose::RenderParams), so the properties cannot
// drift from the core.
#define DEFAULT_RENDER_THRESHOLD (pose::RenderParams().render_threshold)
#define DEFAULT_LINE_THICKNESS (pose::RenderParams().line_thickness)
#define DEFAULT_POINT_RADIUS (pose::RenderParams().point_radius)
#define DEFAULT_ALPHA (pose::RenderParams().alpha)
#define DEFAULT_DRAW_IDS (pose::RenderParams().draw_ids)
#define DEFAULT_DRAW_BOXES (pose::RenderParams().draw_boxes)
#define DEFAULT_SHOW_CHANNEL -1
#define DEFAULT_CHANNEL_ALPHA 0.7  // OpenPose's --alpha_heatmap
#define DEFAULT_COLOR_BY GST_POSE_OVERLAY_COLOR_BY_PART
#define MAX_SIZE 1000
#define MAX_CHANNEL 4095

#define OVERLAY_FORMATS "{ BGRx, BGRA, RGBx, RGBA, xRGB, ARGB, xBGR, ABGR, BGR, RGB, I420, NV12 }"

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE(
    "sink", GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS(GST_VIDEO_CAPS_MAKE(OVERLAY_FORMATS)));
static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE(
    "src", GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS(GST_VIDEO_CAPS_MAKE(OVERLAY_FORMATS)));

namespace {

struct Settings {
  pose::RenderParams render;
  int show_channel = DEFAULT_SHOW_CHANNEL;
  double channel_alpha = DEFAULT_CHANNEL_ALPHA;
};

}  // namespace

struct GstPoseOverlayPrivate {
  std::mutex lock;  // guards settings
  Settings settings;
  // Model tables for layouts that are not built in (custom GstPoseLayouts),
  // built once per layout name; streaming thread only.
  std::map<std::string, std::unique_ptr<pose::ModelDef>> custom_models;
  // color-by=id: the colour each id was given (streaming thread; cleared on stop).
  pose::IdColours id_colours;
};

struct _GstPoseOverlay {
  GstVideoFilter parent;
  GstPoseOverlayPrivate *priv;
};

G_DEFINE_TYPE(GstPoseOverlay, gst_pose_overlay, GST_TYPE_VIDEO_FILTER);
GST_ELEMENT_REGISTER_DEFINE(poseoverlay, "poseoverlay", GST_RANK_NONE, GST_TYPE_POSE_OVERLAY);

// A custom layout has no colour table: its pairs and parts cycle through the
// COCO colours so neighbouring limbs still differ.
static const pose::ModelDef &model_for_layout(GstPoseOverlayPrivate *priv,
                                              const GstPoseLayout *layout) {
  GstPoseModelType type;
  if (gst_pose_layout_get_model_type(layout, &type))
    return pose::model_def(static_cast<pose::ModelType>(type));
  const std::string name = gst_pose_layout_get_name(layout);
  auto &slot = priv->custom_models[name];
  if (slot) return *slot;
  const pose::ModelDef &coco = pose::model_def(pose::ModelType::kCoco18);
  auto m = std::make_unique<pose::ModelDef>();
  m->type = pose::ModelType::kCoco18;
  m->name = "custom";
  const guint n = gst_pose_layout_get_n_keypoints(layout);
  for (guint i = 0; i < n; ++i)
    m->part_colours.push_back(coco.part_colours[i % coco.part_colours.size()]);
  const guint pairs = gst_pose_layout_get_n_pairs(layout);
  for (guint i = 0; i < pairs; ++i) {
    guint a = 0, b = 0;
    if (!gst_pose_layout_get_pair(layout, i, &a, &b)) continue;
    m->render_pairs.push_back({static_cast<int>(a), static_cast<int>(b)});
    m->render_pair_colours.push_back(m->part_colours[b % m->part_colours.size()]);
  }
  slot = std::move(m);
  return *slot;
}

// The hands and faces of the meta's people (posehand, poseface) in this
// frame's pixels, as people_from_meta() scales the bodies.
static std::vector<pose::RenderLandmarks> landmarks_from_meta(const GstPoseMeta *meta, int width,
                                                              int height) {
  const guint mw = gst_pose_meta_get_width(meta), mh = gst_pose_meta_get_height(meta);
  const double sx = mw > 0 ? double(width) / mw : 1.0;
  const double sy = mh > 0 ? double(height) / mh : 1.0;
  std::vector<pose::RenderLandmarks> out;
  for (guint p = 0; p < gst_pose_meta_get_n_people(meta); ++p) {
    pose::RenderLandmarks person;
    bool any = false;
    const std::pair<GstPoseKeypointSet, std::vector<pose::Keypoint> *> sets[] = {
        {GST_POSE_KEYPOINT_SET_HAND_LEFT, &person.hand_left},
        {GST_POSE_KEYPOINT_SET_HAND_RIGHT, &person.hand_right},
        {GST_POSE_KEYPOINT_SET_FACE, &person.face}};
    for (const auto &set : sets) {
      guint n = 0;
      const GstPoseKeypoint *kps = gst_pose_meta_get_person_keypoint_set(meta, p, set.first, &n);
      if (!kps) continue;
      any = true;
      set.second->resize(n);
      for (guint k = 0; k < n; ++k) {
        pose::Keypoint &d = (*set.second)[k];
        d.x = static_cast<float>(kps[k].x * sx);
        d.y = static_cast<float>(kps[k].y * sy);
        d.confidence = kps[k].confidence;
        d.valid = kps[k].visible && std::isfinite(d.x) && std::isfinite(d.y);
      }
    }
    if (any) out.push_back(std::move(person));
  }
  return out;
}

// The people of the meta in this frame's pixels (the meta may refer to a
// frame of another size if an element scaled the video without transforming
// the meta).
static std::vector<pose::RenderPerson> people_from_meta(const GstPoseMeta *meta, int width,
                                                        int height) {
  std::vector<pose::RenderPerson> people;
  const guint mw = gst_pose_meta_get_width(meta), mh = gst_pose_meta_get_height(meta);
  const double sx = mw > 0 ? double(width) / mw : 1.0;
  const double sy = mh > 0 ? double(height) / mh : 1.0;
  const guint n = gst_pose_meta_get_n_people(meta);
  people.reserve(n);
  for (guint p = 0; p < n; ++p) {
    guint nk = 0;
    const GstPoseKeypoint *kps = gst_pose_meta_get_keypoints(meta, p, &nk);
    if (!kps) continue;
    pose::RenderPerson person;
    person.id = gst_pose_meta_get_person_id(meta, p);
    person.keypoints.resize(nk);
    for (guint k = 0; k < nk; ++k) {
      pose::Keypoint &d = person.keypoints[k];
      d.x = static_cast<float>(kps[k].x * sx);
      d.y = static_cast<float>(kps[k].y * sy);
      d.confidence = kps[k].confidence;
      d.valid = kps[k].visible && std::isfinite(d.x) && std::isfinite(d.y);
    }
    people.push_back(std::move(person));
  }
  return people;
}

static bool canvas_from_frame(GstVideoFrame *frame, pose::Canvas &canvas) {
  const GstVideoInfo *info = &frame->info;
  const int w = GST_VIDEO_FRAME_WIDTH(frame), h = GST_VIDEO_FRAME_HEIGHT(frame);
  const auto plane = [&](int i, int rows, int cols, int type) {
    return cv::Mat(rows, cols, type, GST_VIDEO_FRAME_PLANE_DATA(frame, i),
                   static_cast<size_t>(GST_VIDEO_FRAME_PLANE_STRIDE(frame, i)));
  };
  const pose::YuvMatrix matrix = info->colorimetry.matrix == GST_VIDEO_COLOR_MATRIX_BT709
                                     ? pose::YuvMatrix::kBt709
                                     : pose::YuvMatrix::kBt601;
  const bool full = info->colorimetry.range == GST_VIDEO_COLOR_RANGE_0_255;
  const int cw = (w + 1) / 2, ch = (h + 1) / 2;
  switch (GST_VIDEO_FRAME_FORMAT(frame)) {
    case GST_VIDEO_FORMAT_I420:
      canvas = pose::Canvas::i420(plane(0, h, w, CV_8UC1), plane(1, ch, cw, CV_8UC1),
                                  plane(2, ch, cw, CV_8UC1), matrix, full);
      return true;
    case GST_VIDEO_FORMAT_NV12:
      canvas = pose::Canvas::nv12(plane(0, h, w, CV_8UC1), plane(1, ch, cw, CV_8UC2), matrix, full);
      return true;
    default:
      break;
  }
  if (!GST_VIDEO_INFO_IS_RGB(info) || GST_VIDEO_INFO_N_PLANES(info) != 1) return false;
  const int pstride = GST_VIDEO_FRAME_COMP_PSTRIDE(frame, 0);
  if (pstride != 3 && pstride != 4) return false;
  // For packed 8-bit RGB the component offset is the byte index in the pixel.
  const int r = GST_VIDEO_FRAME_COMP_OFFSET(frame, 0);
  const int g = GST_VIDEO_FRAME_COMP_OFFSET(frame, 1);
  const int b = GST_VIDEO_FRAME_COMP_OFFSET(frame, 2);
  int a = -1;
  if (pstride == 4)
    a = GST_VIDEO_INFO_HAS_ALPHA(info) ? GST_VIDEO_FRAME_COMP_OFFSET(frame, 3)
                                       : 6 - r - g - b;  // the padding byte
  canvas = pose::Canvas::packed(plane(0, h, w, pstride == 4 ? CV_8UC4 : CV_8UC3), r, g, b, a);
  return true;
}

static GstFlowReturn show_tensor_channel(GstPoseOverlay *self, GstBuffer *buffer,
                                         pose::Canvas &canvas, const Settings &s) {
  GstPoseTensorMeta *tm = gst_buffer_get_pose_tensor_meta(buffer);
  if (!tm) {
    GST_LOG_OBJECT(self, "show-channel set but the buffer has no tensor meta");
    return GST_FLOW_OK;
  }
  if (s.show_channel >= static_cast<int>(tm->channels)) {
    GST_ELEMENT_ERROR(self, STREAM, FAILED, ("show-channel is out of range"),
                      ("show-channel=%d but the network output has %u channels (0..%u)",
                       s.show_channel, tm->channels, tm->channels - 1));
    return GST_FLOW_ERROR;
  }
  const pose::TensorView view = gst_pose_tensor_view(tm);
  pose::CellTransform t = gst_pose_tensor_cell_transform(tm);
  // The transform maps to a frame of frame_width x frame_height; rescale if
  // this frame differs (the same size-ratio convention as the pose meta).
  if (tm->frame_width > 0 && tm->frame_height > 0) {
    const double rx = double(canvas.width()) / tm->frame_width;
    const double ry = double(canvas.height()) / tm->frame_height;
    t.scale_x *= rx;
    t.offset_x *= rx;
    t.scale_y *= ry;
    t.offset_y *= ry;
  }
  const pose::OutputLayout &layout =
      pose::model_def(static_cast<pose::ModelType>(tm->model_type)).layout;
  const bool is_paf =
      s.show_channel >= layout.paf_offset && s.show_channel < layout.paf_offset + layout.num_pafs;
  cv::Mat colour;
  pose::RenderResult r = pose::channel_to_colour(view, s.show_channel, is_paf, t, canvas.width(),
                                                 canvas.height(), colour);
  if (r.ok()) r = pose::blend_image(canvas, colour, s.channel_alpha);
  if (!r.ok()) {
    GST_ELEMENT_ERROR(self, STREAM, FAILED, ("Could not draw the network output channel"),
                      ("show-channel=%d: %s", s.show_channel, r.error.c_str()));
    return GST_FLOW_ERROR;
  }
  return GST_FLOW_OK;
}

static GstFlowReturn gst_pose_overlay_transform_frame_ip(GstVideoFilter *filter,
                                                         GstVideoFrame *frame) {
  GstPoseOverlay *self = GST_POSE_OVERLAY(filter);
  GstPoseOverlayPrivate *priv = self->priv;
  Settings s;
  {
    std::lock_guard<std::mutex> lk(priv->lock);
    s = priv->settings;
  }
  const GstPoseMeta *meta = gst_buffer_get_pose_meta(frame->buffer);
  if (!meta && s.show_channel < 0) return GST_FLOW_OK;

  pose::Canvas canvas;
  if (!canvas_from_frame(frame, canvas)) {
    GST_ELEMENT_ERROR(self, STREAM, FORMAT, ("Unsupported video format"),
                      ("format %s", gst_video_format_to_string(GST_VIDEO_FRAME_FORMAT(frame))));
    return GST_FLOW_ERROR;
  }
  try {
    if (s.show_channel >= 0) {
      const GstFlowReturn ret = show_tensor_channel(self, frame->buffer, canvas, s);
      if (ret != GST_FLOW_OK) return ret;
    }
    if (!meta) return GST_FLOW_OK;
    const pose::ModelDef &model = model_for_layout(priv, gst_pose_meta_get_layout(meta));
    auto people = people_from_meta(meta, canvas.width(), canvas.height());
    if (s.render.colour_by == pose::ColourBy::kId) priv->id_colours.assign(people);
    auto prims = pose::build_primitives(model, people, canvas.width(), canvas.height(), s.render);
    // Hands and faces (posehand, poseface) on top of the bodies.
    const auto landmark_prims =
        pose::build_landmark_primitives(landmarks_from_meta(meta, canvas.width(), canvas.height()),
                                        canvas.width(), canvas.height(), s.render);
    prims.insert(prims.end(), landmark_prims.begin(), landmark_prims.end());
    const pose::RenderResult r = pose::draw_primitives(canvas, prims, s.render.alpha);
    if (!r.ok()) {
      GST_ELEMENT_ERROR(self, STREAM, FAILED, ("Could not draw the skeletons"),
                        ("%s", r.error.c_str()));
      return GST_FLOW_ERROR;
    }
    GST_LOG_OBJECT(self, "drew %zu people (%zu primitives)", people.size(), prims.size());
  } catch (const std::exception &e) {
    GST_ELEMENT_ERROR(self, STREAM, FAILED, ("Could not draw the skeletons"), ("%s", e.what()));
    return GST_FLOW_ERROR;
  }
  return GST_FLOW_OK;
}

static void gst_pose_overlay_set_property(GObject *object, guint prop_id, const GValue *value,
                                          GParamSpec *pspec) {
  GstPoseOverlayPrivate *priv = GST_POSE_OVERLAY(object)->priv;
  std::lock_guard<std::mutex> lk(priv->lock);
  Settings &s = priv->settings;
  switch (prop_id) {
    case PROP_RENDER_THRESHOLD:
      s.render.render_threshold = g_value_get_float(value);
      break;
    case PROP_LINE_THICKNESS:
      s.render.line_thickness = g_value_get_int(value);
      break;
    case PROP_POINT_RADIUS:
      s.render.point_radius = g_value_get_int(value);
      break;
    case PROP_ALPHA:
      s.render.alpha = g_value_get_double(value);
      break;
    case PROP_DRAW_IDS:
      s.render.draw_ids = g_value_get_boolean(value);
      break;
    case PROP_DRAW_BOXES:
      s.render.draw_boxes = g_value_get_boolean(value);
      break;
    case PROP_SHOW_CHANNEL:
      s.show_channel = g_value_get_int(value);
      break;
    case PROP_CHANNEL_ALPHA:
      s.channel_alpha = g_value_get_double(value);
      break;
    case PROP_COLOR_BY:
      s.render.colour_by = g_value_get_enum(value) == GST_POSE_OVERLAY_COLOR_BY_ID
                               ? pose::ColourBy::kId
                               : pose::ColourBy::kPart;
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
      break;
  }
}

static void gst_pose_overlay_get_property(GObject *object, guint prop_id, GValue *value,
                                          GParamSpec *pspec) {
  GstPoseOverlayPrivate *priv = GST_POSE_OVERLAY(object)->priv;
  std::lock_guard<std::mutex> lk(priv->lock);
  const Settings &s = priv->settings;
  switch (prop_id) {
    case PROP_RENDER_THRESHOLD:
      g_value_set_float(value, s.render.render_threshold);
      break;
    case PROP_LINE_THICKNESS:
      g_value_set_int(value, s.render.line_thickness);
      break;
    case PROP_POINT_RADIUS:
      g_value_set_int(value, s.render.point_radius);
      break;
    case PROP_ALPHA:
      g_value_set_double(value, s.render.alpha);
      break;
    case PROP_DRAW_IDS:
      g_value_set_boolean(value, s.render.draw_ids);
      break;
    case PROP_DRAW_BOXES:
      g_value_set_boolean(value, s.render.draw_boxes);
      break;
    case PROP_SHOW_CHANNEL:
      g_value_set_int(value, s.show_channel);
      break;
    case PROP_CHANNEL_ALPHA:
      g_value_set_double(value, s.channel_alpha);
      break;
    case PROP_COLOR_BY:
      g_value_set_enum(value, s.render.colour_by == pose::ColourBy::kId
                                  ? GST_POSE_OVERLAY_COLOR_BY_ID
                                  : GST_POSE_OVERLAY_COLOR_BY_PART);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
      break;
  }
}

static gboolean gst_pose_overlay_stop(GstBaseTransform *trans) {
  GST_POSE_OVERLAY(trans)->priv->id_colours.clear();  // a new run: fresh colours
  const auto parent_stop = GST_BASE_TRANSFORM_CLASS(gst_pose_overlay_parent_class)->stop;
  return parent_stop ? parent_stop(trans) : TRUE;
}

static void gst_pose_overlay_init(GstPoseOverlay *self) {
  self->priv = new GstPoseOverlayPrivate();
}

static void gst_pose_overlay_finalize(GObject *object) {
  GstPoseOverlay *self = GST_POSE_OVERLAY(object);
  delete self->priv;
  self->priv = nullptr;
  G_OBJECT_CLASS(gst_pose_overlay_parent_class)->finalize(object);
}

static void gst_pose_overlay_class_init(GstPoseOverlayClass *klass) {
  GObjectClass *gobject_class = G_OBJECT_CLASS(klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
  GstVideoFilterClass *filter_class = GST_VIDEO_FILTER_CLASS(klass);

  gobject_class->set_property = gst_pose_overlay_set_property;
  gobject_class->get_property = gst_pose_overlay_get_property;
  gobject_class->finalize = gst_pose_overlay_finalize;

  const GParamFlags flags = pose_property_glue::kPlaying;
  g_object_class_install_property(
      gobject_class, PROP_RENDER_THRESHOLD,
      g_param_spec_float("render-threshold", "Render threshold",
                         "Keypoints with a lower confidence are not drawn (OpenPose's "
                         "--render_threshold)",
                         0.0f, 1.0f, DEFAULT_RENDER_THRESHOLD, flags));
  g_object_class_install_property(
      gobject_class, PROP_LINE_THICKNESS,
      g_param_spec_int("line-thickness", "Line thickness",
                       "Limb width in pixels; 0 = scale with the person's size as OpenPose does", 0,
                       MAX_SIZE, DEFAULT_LINE_THICKNESS, flags));
  g_object_class_install_property(
      gobject_class, PROP_POINT_RADIUS,
      g_param_spec_int("point-radius", "Point radius",
                       "Joint disc radius in pixels; 0 = scale with the person's size as "
                       "OpenPose does",
                       0, MAX_SIZE, DEFAULT_POINT_RADIUS, flags));
  g_object_class_install_property(
      gobject_class, PROP_ALPHA,
      g_param_spec_double("alpha", "Alpha", "Opacity of the skeletons (1 = opaque, 0 = invisible)",
                          0.0, 1.0, DEFAULT_ALPHA, flags));
  g_object_class_install_property(
      gobject_class, PROP_DRAW_IDS,
      g_param_spec_boolean("draw-ids", "Draw ids",
                           "Label each person with its id (its index if untracked): black or white "
                           "text on a box of the person's colour, sized with the person",
                           DEFAULT_DRAW_IDS, flags));
  g_object_class_install_property(
      gobject_class, PROP_DRAW_BOXES,
      g_param_spec_boolean("draw-boxes", "Draw boxes",
                           "Draw each person's box around its drawn keypoints", DEFAULT_DRAW_BOXES,
                           flags));
  g_object_class_install_property(
      gobject_class, PROP_SHOW_CHANNEL,
      g_param_spec_int("show-channel", "Show channel",
                       "Network output channel (heatmap or PAF) to blend over the frame when "
                       "a tensor meta is present; -1 = none (OpenPose's --part_to_show)",
                       -1, MAX_CHANNEL, DEFAULT_SHOW_CHANNEL, flags));
  g_object_class_install_property(
      gobject_class, PROP_CHANNEL_ALPHA,
      g_param_spec_double("channel-alpha", "Channel alpha",
                          "Opacity of the show-channel view (OpenPose's --alpha_heatmap)", 0.0, 1.0,
                          DEFAULT_CHANNEL_ALPHA, flags));
  g_object_class_install_property(
      gobject_class, PROP_COLOR_BY,
      g_param_spec_enum("color-by", "Colour by",
                        "What the skeleton colours follow: part (OpenPose's colour per "
                        "keypoint and limb) or id (one stable colour per tracked person, "
                        "people in view together far apart in hue; put posetrack before)",
                        gst_pose_overlay_color_by_get_type(), DEFAULT_COLOR_BY, flags));

  gst_element_class_set_static_metadata(
      element_class, "Pose overlay", "Filter/Effect/Video",
      "Draws multi-person pose skeletons (GstPoseMeta) and network channels on video",
      "gst-pose developers");
  gst_element_class_add_static_pad_template(element_class, &sink_template);
  gst_element_class_add_static_pad_template(element_class, &src_template);

  filter_class->transform_frame_ip = GST_DEBUG_FUNCPTR(gst_pose_overlay_transform_frame_ip);
  GST_BASE_TRANSFORM_CLASS(klass)->stop = GST_DEBUG_FUNCPTR(gst_pose_overlay_stop);

  pose_property_glue::mark_plugin_api({gst_pose_overlay_color_by_get_type()});

  GST_DEBUG_CATEGORY_INIT(gst_pose_overlay_debug, "poseoverlay", 0, "pose skeleton overlay");
}
