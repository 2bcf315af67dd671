/* gst-pose: poseimport, attaches saved keypoints to the frames.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
/**
 * SECTION:element-poseimport
 * @title: poseimport
 *
 * Reads keypoints saved earlier and attaches them to the frames as a
 * #GstPoseMeta, as if posepaf ! poseparse had run: a JSON-lines file that
 * `posemeta location=...` wrote (format=json, the default), or a folder of
 * OpenPose `--write_json` files (format=openpose) that OpenPose or
 * `posemeta format=openpose` wrote. Video passes through untouched; only the
 * meta changes. It is posemeta's old `mode=import`, on its own.
 *
 * The whole file is read in start(), so a malformed line fails at once, with
 * its line number; a binary or empty file is an error too, and a last line cut
 * off without a newline is a warning, the frames before it still attach. In a
 * folder, any `*_keypoints.json` whose name ends in a 12-digit frame number is
 * that frame; without any, the `<image>_keypoints.json` files are frames 0, 1,
 * ... in name order. A folder without keypoint files is an error. Only regular
 * files are read (a FIFO is an error naming it, never a wait).
 *
 * The meta is attached to the frame with the same index, counted from 0 at the
 * first buffer after start() (seeks and flushes do not reset the count); a
 * meta already on the buffer is replaced, and a frame the file does not have
 * keeps what it had. Coordinates are rescaled when the stored frame size
 * differs from the video's; OpenPose files carry no size, so theirs are taken
 * to be in the video's pixels.
 *
 * Metadata written: #GstPoseMeta. To post the imported poses on the bus or
 * write them again, put posemeta after it.
 *
 * ## Example launch lines
 * |[
 * gst-launch-1.0 filesrc location=tfpose-p3.jpg ! jpegdec ! videoconvert ! posepaf ! poseparse ! posemeta location=p3-saved.jsonl ! fakesink
 * ]|
 * |[
 * gst-launch-1.0 filesrc location=tfpose-p3.jpg ! jpegdec ! videoconvert ! poseimport location=p3-saved.jsonl ! poseoverlay ! videoconvert ! pngenc ! filesink location=p3-saved.png
 * ]|
 * |[
 * gst-launch-1.0 videotestsrc num-buffers=5 ! posemeta format=openpose location=openpose-saved ! fakesink
 * ]|
 * |[
 * gst-launch-1.0 videotestsrc num-buffers=5 ! poseimport format=openpose location=openpose-saved ! posemeta post-messages=true ! fakesink
 * ]|
 */
#include <gst/base/gstbasetransform.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include <memory>
#include <mutex>
#include <string>

#include "gst/pose/pose_meta.h"
#include "pose_import_frames.h"

GST_DEBUG_CATEGORY_STATIC(gst_pose_import_debug);
#define GST_CAT_DEFAULT gst_pose_import_debug

enum {
  PROP_0,
  PROP_LOCATION,
  PROP_FORMAT,
};

#define DEFAULT_LOCATION nullptr
#define DEFAULT_FORMAT GST_POSE_META_FORMAT_JSON

namespace {

struct Settings {
  std::string location;  // empty: none (an error at start)
  GstPoseMetaFormat format = DEFAULT_FORMAT;
};

}  // namespace

struct GstPoseImportPrivate {
  std::mutex lock;  // guards settings
  Settings settings;

  // Streaming state, touched only between start() and stop().
  PoseImportFrames frames{gst_pose_import_debug};
  guint64 frame = 0;
  guint width = 0, height = 0;  // from the caps; 0: unknown
};

G_DECLARE_FINAL_TYPE(GstPoseImport, gst_pose_import, GST, POSE_IMPORT, GstBaseTransform)

struct _GstPoseImport {
  GstBaseTransform parent;
  GstPoseImportPrivate *priv;
};

G_DEFINE_TYPE(GstPoseImport, gst_pose_import, GST_TYPE_BASE_TRANSFORM)
GST_ELEMENT_REGISTER_DEFINE(poseimport, "poseimport", GST_RANK_NONE, gst_pose_import_get_type());

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE(
    "sink", GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS("video/x-raw(ANY)"));
static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE(
    "src", GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS("video/x-raw(ANY)"));

/* --- GstBaseTransform vfuncs, in pipeline order ------------------------------ */

static gboolean gst_pose_import_start(GstBaseTransform *trans) {
  auto *self = GST_POSE_IMPORT(trans);
  GstPoseImportPrivate *priv = self->priv;
  Settings s;
  {
    std::lock_guard<std::mutex> guard(priv->lock);
    s = priv->settings;
  }
  priv->frame = 0;
  priv->width = priv->height = 0;
  return priv->frames.load(GST_ELEMENT(self), s.format, s.location);
}

static gboolean gst_pose_import_set_caps(GstBaseTransform *trans, GstCaps *incaps,
                                         GstCaps * /*outcaps*/) {
  GstPoseImportPrivate *priv = GST_POSE_IMPORT(trans)->priv;
  GstVideoInfo info;
  if (gst_video_info_from_caps(&info, incaps)) {
    priv->width = GST_VIDEO_INFO_WIDTH(&info);
    priv->height = GST_VIDEO_INFO_HEIGHT(&info);
  } else {
    // Attached as stored (OpenPose files: no frame size at all).
    priv->width = priv->height = 0;
    GST_WARNING_OBJECT(trans, "caps without a frame size: %" GST_PTR_FORMAT, incaps);
  }
  return TRUE;
}

static GstFlowReturn gst_pose_import_transform_ip(GstBaseTransform *trans, GstBuffer *buf) {
  GstPoseImportPrivate *priv = GST_POSE_IMPORT(trans)->priv;
  priv->frames.attach(buf, priv->frame, priv->width, priv->height);
  ++priv->frame;
  return GST_FLOW_OK;
}

static gboolean gst_pose_import_stop(GstBaseTransform *trans) {
  GST_POSE_IMPORT(trans)->priv->frames.clear();
  return TRUE;
}

/* --- GObject --------------------------------------------------------------- */

static void gst_pose_import_set_property(GObject *object, guint prop_id, const GValue *value,
                                         GParamSpec *pspec) {
  GstPoseImportPrivate *priv = GST_POSE_IMPORT(object)->priv;
  std::lock_guard<std::mutex> guard(priv->lock);
  switch (prop_id) {
    case PROP_LOCATION: {
      const gchar *loc = g_value_get_string(value);
      priv->settings.location = loc ? loc : "";
      break;
    }
    case PROP_FORMAT:
      priv->settings.format = static_cast<GstPoseMetaFormat>(g_value_get_enum(value));
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
  }
}

static void gst_pose_import_get_property(GObject *object, guint prop_id, GValue *value,
                                         GParamSpec *pspec) {
  GstPoseImportPrivate *priv = GST_POSE_IMPORT(object)->priv;
  std::lock_guard<std::mutex> guard(priv->lock);
  switch (prop_id) {
    case PROP_LOCATION:
      g_value_set_string(
          value, priv->settings.location.empty() ? nullptr : priv->settings.location.c_str());
      break;
    case PROP_FORMAT:
      g_value_set_enum(value, priv->settings.format);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
  }
}

static void gst_pose_import_init(GstPoseImport *self) {
  self->priv = new GstPoseImportPrivate();
  // In place, never passthrough: attaching a meta needs a writable buffer.
  gst_base_transform_set_in_place(GST_BASE_TRANSFORM(self), TRUE);
  gst_base_transform_set_passthrough(GST_BASE_TRANSFORM(self), FALSE);
}

static void gst_pose_import_finalize(GObject *object) {
  auto *self = GST_POSE_IMPORT(object);
  delete self->priv;
  self->priv = nullptr;
  G_OBJECT_CLASS(gst_pose_import_parent_class)->finalize(object);
}

static void gst_pose_import_class_init(GstPoseImportClass *klass) {
  GObjectClass *gobject_class = G_OBJECT_CLASS(klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS(klass);

  GST_DEBUG_CATEGORY_INIT(gst_pose_import_debug, "poseimport", 0,
                          "gst-pose keypoints read back onto frames");

  gobject_class->set_property = gst_pose_import_set_property;
  gobject_class->get_property = gst_pose_import_get_property;
  gobject_class->finalize = gst_pose_import_finalize;

  const auto ready = static_cast<GParamFlags>(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
                                              GST_PARAM_MUTABLE_READY);
  g_object_class_install_property(
      gobject_class, PROP_LOCATION,
      g_param_spec_string("location", "Location",
                          "JSON-lines file that posemeta wrote (format=json), or folder of "
                          "OpenPose *_keypoints.json files (format=openpose)",
                          DEFAULT_LOCATION, ready));
  g_object_class_install_property(
      gobject_class, PROP_FORMAT,
      g_param_spec_enum("format", "Format",
                        "json: gst-pose JSON lines in a file; openpose: OpenPose --write_json "
                        "files in a directory",
                        gst_pose_meta_format_get_type(), DEFAULT_FORMAT, ready));

  gst_element_class_set_static_metadata(
      element_class, "Pose keypoints import", "Filter/Metadata/Video",
      "Attaches GstPoseMeta read from gst-pose JSON lines or OpenPose JSON files to the frames",
      "gst-pose developers");
  gst_element_class_add_static_pad_template(element_class, &sink_template);
  gst_element_class_add_static_pad_template(element_class, &src_template);

  trans_class->start = GST_DEBUG_FUNCPTR(gst_pose_import_start);
  trans_class->set_caps = GST_DEBUG_FUNCPTR(gst_pose_import_set_caps);
  trans_class->transform_ip = GST_DEBUG_FUNCPTR(gst_pose_import_transform_ip);
  trans_class->stop = GST_DEBUG_FUNCPTR(gst_pose_import_stop);

  gst_type_mark_as_plugin_api(gst_pose_meta_format_get_type(), static_cast<GstPluginAPIFlags>(0));
}
