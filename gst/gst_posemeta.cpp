/* gst-pose: posemeta, writes each frame's GstPoseMeta somewhere.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
/**
 * SECTION:element-posemeta
 * @title: posemeta
 *
 * Writes the #GstPoseMeta of each frame as JSON (a file, OpenPose files, an
 * MQTT broker) and posts it on the bus. Video passes through untouched. Reading
 * saved keypoints back onto frames is the poseimport element's job.
 *
 * It writes one JSON object per frame to #GstPosemeta:location: with
 * format=json one line per frame into a file (`-` is stdout), the gst-pose
 * schema of docs/METADATA.md; with
 * format=openpose one OpenPose `--write_json` file per frame into the
 * directory `location` (created if missing), named as OpenPose names them:
 * `<image>_keypoints.json` for a still image, `<video>_<12-digit
 * frame>_keypoints.json` for a video file, `<12-digit frame>_keypoints.json`
 * for a stream (#GstPosemeta:keypoint-scale and
 * #GstPosemeta:part-candidates are OpenPose's --keypoint_scale and
 * --part_candidates). A frame without a #GstPoseMeta is written with an empty people
 * list. Without a location nothing is written (useful with post-messages).
 * The file is opened in start() (an unwritable location fails the state
 * change with an error) and flushed after every frame and at EOS.
 *
 * With a location `mqtt://[user[:password]@]host[:port]/topic` (`mqtts://` for
 * TLS) each frame's message is published to an MQTT broker instead (the topic's
 * `{source}` is #GstPosemeta:source), from a network thread that never
 * holds up the stream: a bounded queue (#GstPosemeta:max-queued,
 * #GstPosemeta:queue-full), reconnection with backoff, QoS 1 messages
 * resent until acknowledged, EOS held until the queue is delivered (at most
 * #GstPosemeta:flush-timeout). docs/METADATA.md, section MQTT.
 *
 * Every message (file line, MQTT payload, bus `json`) is the same gst-pose/1
 * object: `schema`, `source`, wall-clock `timestamp`, then the frame.
 *
 * #GstPosemeta:mode=import is deprecated and goes in the next release: it
 * still reads keypoints back as poseimport does (with a warning naming
 * poseimport), for launch lines written before poseimport existed.
 *
 * Frames are counted from 0 at the first buffer after start(); seeks and
 * flushes do not reset the count.
 *
 * ## Bus messages
 * With #GstPosemeta:post-messages=true, an element message named
 * `pose` per frame (put after poseimport, it describes what was attached)
 * with the fields:
 *
 * - `frame` (guint64): the frame index
 * - `pts` (guint64): the buffer's PTS, GST_CLOCK_TIME_NONE if none
 * - `running-time` (guint64): the PTS as running time, GST_CLOCK_TIME_NONE if none
 * - `layout` (string): the skeleton layout, e.g. "coco-18"
 * - `width`, `height` (guint): frame size the coordinates refer to
 * - `n-people` (guint): number of people
 * - `json` (string): the frame in the gst-pose JSON schema (one line)
 * - `people` (GstValueList of GstStructure `person`): per person `id` (gint,
 *   -1 unless posetrack ran), `score` (gfloat), `bbox-x`, `bbox-y`,
 *   `bbox-width`, `bbox-height` (gfloat), `predicted` (gboolean, %TRUE for a
 *   pose posetrack predicted on a frame the network skipped) and `keypoints` (GstValueArray of gfloat: x, y, confidence per layout
 *   keypoint, 0, 0, 0 for a missing one)
 *
 * Metadata read: #GstPoseMeta.
 *
 * ## Example launch lines
 * |[
 * gst-launch-1.0 videotestsrc num-buffers=5 ! posemeta location=- ! fakesink
 * ]|
 * |[
 * gst-launch-1.0 filesrc location=tfpose-p3.jpg ! jpegdec ! videoconvert ! posepaf ! poseparse ! posemeta location=p3.jsonl post-messages=true ! fakesink
 * ]|
 * |[
 * gst-launch-1.0 videotestsrc num-buffers=5 ! posemeta format=openpose location=openpose-json ! fakesink
 * ]|
 */
#include <gst/base/gstbasetransform.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include <glib/gstdio.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>

#include "gst/pose/pose_json.h"
#include "gst/pose/pose_meta.h"
#include "pose_import_frames.h"
#include "posemeta_mqtt.h"
#include "posemeta_openpose.h"

// Shared with posemeta_mqtt.cpp.
GST_DEBUG_CATEGORY(gst_pose_meta_export_debug);
#define GST_CAT_DEFAULT gst_pose_meta_export_debug

/* The enums (mode, format, keypoint-scale, the MQTT ones) are in pose_enums.h. */
static_assert(int(GST_POSE_META_KEYPOINT_SCALE_PIXELS) == int(GST_POSE_KEYPOINT_SCALE_PIXELS) &&
                  int(GST_POSE_META_KEYPOINT_SCALE_ZERO_TO_ONE) ==
                      int(GST_POSE_KEYPOINT_SCALE_ZERO_TO_ONE) &&
                  int(GST_POSE_META_KEYPOINT_SCALE_PLUS_MINUS_ONE) ==
                      int(GST_POSE_KEYPOINT_SCALE_PLUS_MINUS_ONE),
              "keypoint-scale's values are the C API's GstPoseKeypointScale");

/* --- instance ------------------------------------------------------------- */

enum {
  PROP_0,
  PROP_MODE,
  PROP_FORMAT,
  PROP_LOCATION,
  PROP_POST_MESSAGES,
  PROP_LAYOUT,
  PROP_SOURCE,
  PROP_MQTT_FIRST,  // qos ... undelivered (posemeta_mqtt.h)
  PROP_KEYPOINT_SCALE = PROP_MQTT_FIRST + kPoseMetaMqttPropertyCount,
  PROP_PART_CANDIDATES,
  PROP_SOURCE_FRAMES,
  PROP_APPEND,
};

#define DEFAULT_MODE GST_POSE_META_MODE_EXPORT
#define DEFAULT_FORMAT GST_POSE_META_FORMAT_JSON
#define DEFAULT_LOCATION nullptr
#define DEFAULT_POST_MESSAGES FALSE
#define DEFAULT_LAYOUT "coco-18"
#define DEFAULT_SOURCE nullptr
#define DEFAULT_KEYPOINT_SCALE GST_POSE_KEYPOINT_SCALE_PIXELS
#define DEFAULT_PART_CANDIDATES FALSE
#define DEFAULT_SOURCE_FRAMES FALSE
#define DEFAULT_APPEND FALSE

namespace {

struct Settings {
  GstPoseMetaMode mode = DEFAULT_MODE;
  GstPoseMetaFormat format = DEFAULT_FORMAT;
  std::string location;  // empty: none
  bool post_messages = DEFAULT_POST_MESSAGES;
  std::string layout = DEFAULT_LAYOUT;
  std::string source;         // empty: "<pipeline>.<element>"
  PoseMetaMqttSettings mqtt;  // location mqtt://...
  // format=openpose export
  GstPoseKeypointScale keypoint_scale = DEFAULT_KEYPOINT_SCALE;
  bool part_candidates = DEFAULT_PART_CANDIDATES;
  // The buffer offset is the source's frame counter: write source_frame and dropped.
  bool source_frames = DEFAULT_SOURCE_FRAMES;
  bool append = DEFAULT_APPEND;  // format=json file: add to its end instead of replacing it
};

}  // namespace

struct GstPoseMetaExportPrivate {
  std::mutex lock;  // guards settings
  Settings settings;

  // Streaming state, touched only between start() and stop().
  Settings active;  // snapshot taken in start()
  FILE *file = nullptr;
  bool file_is_stdout = false;
  guint64 frame = 0;
  // source-frames: the previous message's source frame, for "dropped".
  bool have_source_frame = false;
  guint64 last_source_frame = 0;
  GstVideoInfo info;
  bool have_info = false;
  // mode=import (deprecated, poseimport's job): the frames read in start().
  PoseImportFrames imported{gst_pose_meta_export_debug};
  std::string source;                  // resolved in start()
  PoseMetaOpenPose openpose;           // format=openpose
  std::unique_ptr<PoseMetaMqtt> mqtt;  // location mqtt://...

  explicit GstPoseMetaExportPrivate(GstElement *element)
      : openpose(element), mqtt(new PoseMetaMqtt(element)) {
    gst_video_info_init(&info);
  }
};

G_DECLARE_FINAL_TYPE(GstPoseMetaExport, gst_pose_meta_export, GST, POSE_META_EXPORT,
                     GstBaseTransform)

struct _GstPoseMetaExport {
  GstBaseTransform parent;
  GstPoseMetaExportPrivate *priv;
};
// The GType is named "GstPosemeta", after the factory, not after the C type:
// GstObject derives default instance names from the type name, so they stay
// posemeta0, posemeta1, ... and the default "source" stays
// "<pipeline>.posemeta0". ("GstPoseMeta" is the meta's, and G_DEFINE_TYPE
// would take the C name, hence the registration by hand.)
static gpointer gst_pose_meta_export_parent_class = nullptr;
static void gst_pose_meta_export_init(GstPoseMetaExport *self);
static void gst_pose_meta_export_class_init(GstPoseMetaExportClass *klass);

static void gst_pose_meta_export_class_intern_init(gpointer klass, gpointer /*data*/) {
  gst_pose_meta_export_parent_class = g_type_class_peek_parent(klass);
  gst_pose_meta_export_class_init(static_cast<GstPoseMetaExportClass *>(klass));
}

static void gst_pose_meta_export_instance_init(GTypeInstance *instance, gpointer /*klass*/) {
  gst_pose_meta_export_init(reinterpret_cast<GstPoseMetaExport *>(instance));
}

GType gst_pose_meta_export_get_type(void) {
  static gsize id = 0;
  if (g_once_init_enter(&id)) {
    const GType type = g_type_register_static_simple(
        GST_TYPE_BASE_TRANSFORM, g_intern_static_string("GstPosemeta"),
        sizeof(GstPoseMetaExportClass), gst_pose_meta_export_class_intern_init,
        sizeof(GstPoseMetaExport), gst_pose_meta_export_instance_init, static_cast<GTypeFlags>(0));
    g_once_init_leave(&id, type);
  }
  return static_cast<GType>(id);
}
GST_ELEMENT_REGISTER_DEFINE(posemeta, "posemeta", GST_RANK_NONE, gst_pose_meta_export_get_type());

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE(
    "sink", GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS("video/x-raw(ANY)"));
static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE(
    "src", GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS("video/x-raw(ANY)"));

/* --- export --------------------------------------------------------------- */

static bool open_export(GstPoseMetaExport *self, const Settings &s) {
  GstPoseMetaExportPrivate *priv = self->priv;
  if (s.location.empty()) return true;
  if (posemeta_is_mqtt_location(s.location)) {
    if (s.format != GST_POSE_META_FORMAT_JSON) {
      GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS,
                        ("An MQTT location takes format=json (gst-pose/1 messages)"), (nullptr));
      return false;
    }
    return priv->mqtt->open(s.location, priv->source, s.mqtt);
  }
  if (s.format == GST_POSE_META_FORMAT_OPENPOSE)
    return priv->openpose.open(s.location, s.keypoint_scale, s.part_candidates);
  if (s.location == "-") {
    priv->file = stdout;
    priv->file_is_stdout = true;
    return true;
  }
  priv->file = g_fopen(s.location.c_str(), s.append ? "ab" : "wb");
  if (!priv->file) {
    GST_ELEMENT_ERROR(
        self, RESOURCE, OPEN_WRITE,
        ("Could not open file \"%s\" for writing: %s", s.location.c_str(), g_strerror(errno)),
        (nullptr));
    return false;
  }
  return true;
}

static bool flush_export(GstPoseMetaExport *self) {
  GstPoseMetaExportPrivate *priv = self->priv;
  if (priv->file && fflush(priv->file) != 0) {
    GST_ELEMENT_ERROR(
        self, RESOURCE, WRITE,
        ("Could not write to \"%s\": %s", priv->active.location.c_str(), g_strerror(errno)),
        (nullptr));
    return false;
  }
  return true;
}

static bool write_frame(GstPoseMetaExport *self, GstBuffer *buf, const GstPoseMeta *meta,
                        const gchar *json_line) {
  GstPoseMetaExportPrivate *priv = self->priv;
  const Settings &s = priv->active;
  if (s.location.empty()) return true;
  if (priv->mqtt->is_open()) return priv->mqtt->publish(json_line);
  if (s.format == GST_POSE_META_FORMAT_OPENPOSE)
    return priv->openpose.write(GST_BASE_TRANSFORM_SINK_PAD(self), buf, meta, priv->frame,
                                priv->have_info ? &priv->info : nullptr);
  if (fputs(json_line, priv->file) < 0 || fputc('\n', priv->file) == EOF) {
    GST_ELEMENT_ERROR(self, RESOURCE, WRITE,
                      ("Could not write to \"%s\": %s", s.location.c_str(), g_strerror(errno)),
                      (nullptr));
    return false;
  }
  // Flushed per frame so a reader following the file sees whole lines.
  return flush_export(self);
}

static GstStructure *person_structure(const GstPoseMeta *meta, guint person) {
  gfloat x, y, w, h;
  gst_pose_meta_get_person_bbox(meta, person, &x, &y, &w, &h);
  GstStructure *s = gst_structure_new(
      "person", "id", G_TYPE_INT, gst_pose_meta_get_person_id(meta, person), "score", G_TYPE_FLOAT,
      gst_pose_meta_get_person_score(meta, person), "bbox-x", G_TYPE_FLOAT, x, "bbox-y",
      G_TYPE_FLOAT, y, "bbox-width", G_TYPE_FLOAT, w, "bbox-height", G_TYPE_FLOAT, h, "predicted",
      G_TYPE_BOOLEAN, gst_pose_meta_get_person_predicted(meta, person), nullptr);
  GValue arr = G_VALUE_INIT;
  gst_value_array_init(&arr, 0);
  guint n = 0;
  const GstPoseKeypoint *kps = gst_pose_meta_get_keypoints(meta, person, &n);
  GValue v = G_VALUE_INIT;
  g_value_init(&v, G_TYPE_FLOAT);
  for (guint k = 0; k < n; ++k) {
    const gfloat vals[3] = {kps[k].visible ? kps[k].x : 0.f, kps[k].visible ? kps[k].y : 0.f,
                            kps[k].visible ? kps[k].confidence : 0.f};
    for (gfloat f : vals) {
      g_value_set_float(&v, f);
      gst_value_array_append_value(&arr, &v);
    }
  }
  g_value_unset(&v);
  gst_structure_take_value(s, "keypoints", &arr);
  return s;
}

static void post_pose_message(GstPoseMetaExport *self, GstBuffer *buf, const GstPoseMeta *meta,
                              const gchar *json_line, const gchar *layout, guint width,
                              guint height) {
  GstPoseMetaExportPrivate *priv = self->priv;
  GstBaseTransform *bt = GST_BASE_TRANSFORM(self);
  const GstClockTime pts = GST_BUFFER_PTS(buf);
  const GstClockTime rt = GST_CLOCK_TIME_IS_VALID(pts)
                              ? gst_segment_to_running_time(&bt->segment, GST_FORMAT_TIME, pts)
                              : GST_CLOCK_TIME_NONE;
  const guint n_people = meta ? gst_pose_meta_get_n_people(meta) : 0;
  GstStructure *s =
      gst_structure_new("pose", "frame", G_TYPE_UINT64, priv->frame, "pts", G_TYPE_UINT64, pts,
                        "running-time", G_TYPE_UINT64, rt, "layout", G_TYPE_STRING,
                        meta ? gst_pose_meta_get_layout_name(meta) : layout, "width", G_TYPE_UINT,
                        meta ? gst_pose_meta_get_width(meta) : width, "height", G_TYPE_UINT,
                        meta ? gst_pose_meta_get_height(meta) : height, "n-people", G_TYPE_UINT,
                        n_people, "json", G_TYPE_STRING, json_line, nullptr);
  GValue list = G_VALUE_INIT;
  gst_value_list_init(&list, n_people);
  for (guint i = 0; i < n_people; ++i) {
    GValue v = G_VALUE_INIT;
    g_value_init(&v, GST_TYPE_STRUCTURE);
    g_value_take_boxed(&v, person_structure(meta, i));
    gst_value_list_append_and_take_value(&list, &v);
  }
  gst_structure_take_value(s, "people", &list);
  gst_element_post_message(GST_ELEMENT(self), gst_message_new_element(GST_OBJECT(self), s));
}

// Stable across runs of the same launch line: "<pipeline>.<element>".
static std::string default_source(GstPoseMetaExport *self) {
  auto *top = static_cast<GstObject *>(gst_object_ref(self));
  while (GstObject *parent = gst_object_get_parent(top)) {
    gst_object_unref(top);
    top = parent;
  }
  gchar *top_name = gst_object_get_name(top);
  gchar *own = gst_object_get_name(GST_OBJECT(self));
  std::string source = top == GST_OBJECT(self) ? own : std::string(top_name) + "." + own;
  g_free(own);
  g_free(top_name);
  gst_object_unref(top);
  return source;
}

/* --- GstBaseTransform vfuncs, in pipeline order ------------------------------ */

static gboolean gst_pose_meta_export_start(GstBaseTransform *trans) {
  auto *self = GST_POSE_META_EXPORT(trans);
  GstPoseMetaExportPrivate *priv = self->priv;
  {
    std::lock_guard<std::mutex> guard(priv->lock);
    priv->active = priv->settings;
  }
  priv->frame = 0;
  priv->have_source_frame = false;
  priv->have_info = false;
  priv->imported.clear();
  const Settings &s = priv->active;
  priv->source = s.source.empty() ? default_source(self) : s.source;
  if (s.mode == GST_POSE_META_MODE_IMPORT) {
    // Deprecated: poseimport does this now. It still works for one release,
    // with a warning that says what to write instead.
    GST_ELEMENT_WARNING(
        self, LIBRARY, SETTINGS, ("posemeta mode=import is deprecated: use the poseimport element"),
        ("write \"poseimport location=%s%s\" (and posemeta after it for bus "
         "messages or export); mode goes away in the next release",
         s.location.c_str(), s.format == GST_POSE_META_FORMAT_OPENPOSE ? " format=openpose" : ""));
    // Import writes metas, so buffers must be writable: no passthrough.
    gst_base_transform_set_passthrough(trans, FALSE);
    return priv->imported.load(GST_ELEMENT(self), s.format, s.location);
  }
  gst_base_transform_set_passthrough(trans, TRUE);
  return open_export(self, s);
}

static gboolean gst_pose_meta_export_set_caps(GstBaseTransform *trans, GstCaps *incaps,
                                              GstCaps * /*outcaps*/) {
  auto *self = GST_POSE_META_EXPORT(trans);
  GstPoseMetaExportPrivate *priv = self->priv;
  priv->have_info = gst_video_info_from_caps(&priv->info, incaps);
  if (!priv->have_info)
    GST_WARNING_OBJECT(self, "caps without a frame size: %" GST_PTR_FORMAT, incaps);
  return TRUE;
}

static gboolean gst_pose_meta_export_sink_event(GstBaseTransform *trans, GstEvent *event) {
  auto *self = GST_POSE_META_EXPORT(trans);
  GstPoseMetaExportPrivate *priv = self->priv;
  // Everything written is on disk (or at the broker) before EOS travels on
  // (and reaches the application).
  if (GST_EVENT_TYPE(event) == GST_EVENT_EOS) {
    flush_export(self);
    priv->mqtt->flush();
  }
  // A publish() waiting for room (queue-full=block) lets go on a flushing seek.
  if (GST_EVENT_TYPE(event) == GST_EVENT_FLUSH_START) priv->mqtt->set_cancelled(true);
  if (GST_EVENT_TYPE(event) == GST_EVENT_FLUSH_STOP) priv->mqtt->set_cancelled(false);
  return GST_BASE_TRANSFORM_CLASS(gst_pose_meta_export_parent_class)->sink_event(trans, event);
}

static GstFlowReturn gst_pose_meta_export_transform_ip(GstBaseTransform *trans, GstBuffer *buf) {
  auto *self = GST_POSE_META_EXPORT(trans);
  GstPoseMetaExportPrivate *priv = self->priv;
  bool post;
  {
    std::lock_guard<std::mutex> guard(priv->lock);
    post = priv->settings.post_messages;
  }
  const guint width = priv->have_info ? GST_VIDEO_INFO_WIDTH(&priv->info) : 0;
  const guint height = priv->have_info ? GST_VIDEO_INFO_HEIGHT(&priv->info) : 0;
  GstPoseMeta *meta = nullptr;

  if (priv->active.mode == GST_POSE_META_MODE_IMPORT)
    meta = priv->imported.attach(buf, priv->frame, width, height);
  else
    meta = gst_buffer_get_pose_meta(buf);

  const bool need_json =
      post || (priv->active.mode == GST_POSE_META_MODE_EXPORT && !priv->active.location.empty() &&
               priv->active.format == GST_POSE_META_FORMAT_JSON);
  // The same gst-pose/1 message for files, MQTT and the bus.
  gchar *json_line = need_json
                         ? gst_pose_meta_to_json_message(meta, priv->frame, GST_BUFFER_PTS(buf),
                                                         priv->active.layout.c_str(), width, height,
                                                         priv->source.c_str(), g_get_real_time())
                         : nullptr;
  if (json_line && priv->active.source_frames && GST_BUFFER_OFFSET_IS_VALID(buf)) {
    // Members added at the end of the object (gst-pose/1 only gains members):
    // the source's own counter, and how many of its frames never reached this
    // element since the previous message (0 for the first message).
    const guint64 source_frame = GST_BUFFER_OFFSET(buf);
    const guint64 dropped = priv->have_source_frame && source_frame > priv->last_source_frame
                                ? source_frame - priv->last_source_frame - 1
                                : 0;
    priv->have_source_frame = true;
    priv->last_source_frame = source_frame;
    const size_t n = strlen(json_line);
    if (n > 0 && json_line[n - 1] == '}') {
      json_line[n - 1] = '\0';
      gchar *longer = g_strdup_printf("%s,\"source_frame\":%" G_GUINT64_FORMAT
                                      ",\"dropped\":%" G_GUINT64_FORMAT "}",
                                      json_line, source_frame, dropped);
      g_free(json_line);
      json_line = longer;
    }
  }
  GstFlowReturn ret = GST_FLOW_OK;
  if (priv->active.mode == GST_POSE_META_MODE_EXPORT && !write_frame(self, buf, meta, json_line))
    ret = GST_FLOW_ERROR;
  if (ret == GST_FLOW_OK && post)
    post_pose_message(self, buf, meta, json_line, priv->active.layout.c_str(), width, height);
  g_free(json_line);
  ++priv->frame;
  return ret;
}

static gboolean gst_pose_meta_export_stop(GstBaseTransform *trans) {
  auto *self = GST_POSE_META_EXPORT(trans);
  GstPoseMetaExportPrivate *priv = self->priv;
  bool ok = flush_export(self);
  if (priv->file && !priv->file_is_stdout && fclose(priv->file) != 0 && ok) {
    GST_ELEMENT_ERROR(
        self, RESOURCE, CLOSE,
        ("Could not close \"%s\": %s", priv->active.location.c_str(), g_strerror(errno)),
        (nullptr));
    ok = false;
  }
  priv->file = nullptr;
  priv->file_is_stdout = false;
  priv->imported.clear();
  priv->mqtt->stop();
  return ok;
}

static GstStateChangeReturn gst_pose_meta_export_change_state(GstElement *element,
                                                              GstStateChange transition) {
  GstPoseMetaExportPrivate *priv = GST_POSE_META_EXPORT(element)->priv;
  // Going down: release a streaming thread waiting for queue room, or the
  // pads could not be deactivated.
  if (transition == GST_STATE_CHANGE_PAUSED_TO_READY) priv->mqtt->set_cancelled(true);
  return GST_ELEMENT_CLASS(gst_pose_meta_export_parent_class)->change_state(element, transition);
}

/* --- GObject --------------------------------------------------------------- */

static void gst_pose_meta_export_set_property(GObject *object, guint prop_id, const GValue *value,
                                              GParamSpec *pspec) {
  GstPoseMetaExportPrivate *priv = GST_POSE_META_EXPORT(object)->priv;
  std::lock_guard<std::mutex> guard(priv->lock);
  Settings &s = priv->settings;
  switch (prop_id) {
    case PROP_MODE:
      s.mode = static_cast<GstPoseMetaMode>(g_value_get_enum(value));
      break;
    case PROP_FORMAT:
      s.format = static_cast<GstPoseMetaFormat>(g_value_get_enum(value));
      break;
    case PROP_LOCATION: {
      const gchar *loc = g_value_get_string(value);
      s.location = loc ? loc : "";
      break;
    }
    case PROP_POST_MESSAGES:
      s.post_messages = g_value_get_boolean(value);
      break;
    case PROP_LAYOUT: {
      const gchar *l = g_value_get_string(value);
      s.layout = l && *l ? l : DEFAULT_LAYOUT;
      break;
    }
    case PROP_SOURCE:
      s.source = g_value_get_string(value) ? g_value_get_string(value) : "";
      break;
    case PROP_KEYPOINT_SCALE:
      s.keypoint_scale = static_cast<GstPoseKeypointScale>(g_value_get_enum(value));
      break;
    case PROP_PART_CANDIDATES:
      s.part_candidates = g_value_get_boolean(value);
      break;
    case PROP_SOURCE_FRAMES:
      s.source_frames = g_value_get_boolean(value);
      break;
    case PROP_APPEND:
      s.append = g_value_get_boolean(value);
      break;
    default:
      if (prop_id < PROP_MQTT_FIRST ||
          !posemeta_mqtt_set_property(&s.mqtt, prop_id - PROP_MQTT_FIRST, value))
        G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
  }
}

static void gst_pose_meta_export_get_property(GObject *object, guint prop_id, GValue *value,
                                              GParamSpec *pspec) {
  GstPoseMetaExportPrivate *priv = GST_POSE_META_EXPORT(object)->priv;
  std::lock_guard<std::mutex> guard(priv->lock);
  const Settings &s = priv->settings;
  switch (prop_id) {
    case PROP_MODE:
      g_value_set_enum(value, s.mode);
      break;
    case PROP_FORMAT:
      g_value_set_enum(value, s.format);
      break;
    case PROP_LOCATION:
      g_value_set_string(value, s.location.empty() ? nullptr : s.location.c_str());
      break;
    case PROP_POST_MESSAGES:
      g_value_set_boolean(value, s.post_messages);
      break;
    case PROP_LAYOUT:
      g_value_set_string(value, s.layout.c_str());
      break;
    case PROP_SOURCE:
      g_value_set_string(value, s.source.empty() ? nullptr : s.source.c_str());
      break;
    case PROP_KEYPOINT_SCALE:
      g_value_set_enum(value, s.keypoint_scale);
      break;
    case PROP_PART_CANDIDATES:
      g_value_set_boolean(value, s.part_candidates);
      break;
    case PROP_SOURCE_FRAMES:
      g_value_set_boolean(value, s.source_frames);
      break;
    case PROP_APPEND:
      g_value_set_boolean(value, s.append);
      break;
    default:
      if (prop_id < PROP_MQTT_FIRST ||
          !posemeta_mqtt_get_property(s.mqtt, prop_id - PROP_MQTT_FIRST, value))
        G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
  }
}

static void gst_pose_meta_export_init(GstPoseMetaExport *self) {
  self->priv = new GstPoseMetaExportPrivate(GST_ELEMENT(self));
  gst_base_transform_set_in_place(GST_BASE_TRANSFORM(self), TRUE);
  gst_base_transform_set_passthrough(GST_BASE_TRANSFORM(self), TRUE);
}

static void gst_pose_meta_export_finalize(GObject *object) {
  auto *self = GST_POSE_META_EXPORT(object);
  delete self->priv;
  self->priv = nullptr;
  G_OBJECT_CLASS(gst_pose_meta_export_parent_class)->finalize(object);
}

static void gst_pose_meta_export_class_init(GstPoseMetaExportClass *klass) {
  GObjectClass *gobject_class = G_OBJECT_CLASS(klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS(klass);

  GST_DEBUG_CATEGORY_INIT(gst_pose_meta_export_debug, "posemeta", 0, "gst-pose metadata export");

  gobject_class->set_property = gst_pose_meta_export_set_property;
  gobject_class->get_property = gst_pose_meta_export_get_property;
  gobject_class->finalize = gst_pose_meta_export_finalize;

  g_object_class_install_property(
      gobject_class, PROP_MODE,
      g_param_spec_enum("mode", "Mode",
                        "Deprecated, goes in the next release: import is the poseimport element "
                        "now (mode=import still works, with a warning). Export the metadata of "
                        "each frame, or import it from location",
                        gst_pose_meta_mode_get_type(), DEFAULT_MODE,
                        static_cast<GParamFlags>(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
                                                 GST_PARAM_MUTABLE_READY | G_PARAM_DEPRECATED)));
  g_object_class_install_property(
      gobject_class, PROP_FORMAT,
      g_param_spec_enum(
          "format", "Format",
          "json: gst-pose JSON lines in a file; openpose: OpenPose --write_json files "
          "in a directory",
          gst_pose_meta_format_get_type(), DEFAULT_FORMAT,
          static_cast<GParamFlags>(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
                                   GST_PARAM_MUTABLE_READY)));
  g_object_class_install_property(
      gobject_class, PROP_LOCATION,
      g_param_spec_string("location", "Location",
                          "File (format=json; '-' is stdout), directory (format=openpose), or an "
                          "MQTT broker and topic mqtt://[user[:password]@]host[:port]/topic "
                          "({source} in the topic is the source property); none: nothing is "
                          "written. With the deprecated mode=import: the file or folder to read",
                          DEFAULT_LOCATION,
                          static_cast<GParamFlags>(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
                                                   GST_PARAM_MUTABLE_READY)));
  g_object_class_install_property(
      gobject_class, PROP_POST_MESSAGES,
      g_param_spec_boolean("post-messages", "Post messages",
                           "Post a 'pose' element message per frame", DEFAULT_POST_MESSAGES,
                           static_cast<GParamFlags>(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
                                                    GST_PARAM_MUTABLE_PLAYING)));
  g_object_class_install_property(
      gobject_class, PROP_LAYOUT,
      g_param_spec_string("layout", "Layout",
                          "Layout name written for frames without pose metadata", DEFAULT_LAYOUT,
                          static_cast<GParamFlags>(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
                                                   GST_PARAM_MUTABLE_READY)));

  const auto ready = static_cast<GParamFlags>(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
                                              GST_PARAM_MUTABLE_READY);
  g_object_class_install_property(
      gobject_class, PROP_SOURCE,
      g_param_spec_string("source", "Source",
                          "Stream name written as \"source\" in every message and put in the "
                          "topic's {source}; none: \"<pipeline name>.<element name>\"",
                          DEFAULT_SOURCE, ready));
  posemeta_mqtt_install_properties(gobject_class, PROP_MQTT_FIRST, ready);

  g_object_class_install_property(
      gobject_class, PROP_KEYPOINT_SCALE,
      g_param_spec_enum("keypoint-scale", "Keypoint scale",
                        "format=openpose: coordinates in frame pixels, 0..1 or -1..1 (OpenPose's "
                        "--keypoint_scale 0, 3, 4)",
                        gst_pose_meta_keypoint_scale_get_type(), DEFAULT_KEYPOINT_SCALE, ready));
  g_object_class_install_property(
      gobject_class, PROP_PART_CANDIDATES,
      g_param_spec_boolean("part-candidates", "Part candidates",
                           "format=openpose: also write every heatmap peak per part "
                           "(OpenPose's --part_candidates), from posepaf's tensor",
                           DEFAULT_PART_CANDIDATES, ready));
  g_object_class_install_property(
      gobject_class, PROP_SOURCE_FRAMES,
      g_param_spec_boolean("source-frames", "Source frames",
                           "The buffer offset is the source's own frame counter (v4l2src, "
                           "videotestsrc and gst-pose-run set one): each message also gets "
                           "source_frame and dropped, the source's frames that never reached "
                           "posemeta since the previous message",
                           DEFAULT_SOURCE_FRAMES, ready));
  g_object_class_install_property(
      gobject_class, PROP_APPEND,
      g_param_spec_boolean("append", "Append",
                           "format=json to a file: add the lines to the end of the file instead of "
                           "replacing it (a camera rebuilt after a drop keeps one file)",
                           DEFAULT_APPEND, ready));

  gst_element_class_set_static_metadata(
      element_class, "Pose metadata export", "Filter/Metadata/Video",
      "Writes GstPoseMeta as JSON lines, OpenPose JSON files, MQTT messages and bus messages "
      "(poseimport reads them back)",
      "gst-pose developers");
  gst_element_class_add_static_pad_template(element_class, &sink_template);
  gst_element_class_add_static_pad_template(element_class, &src_template);

  element_class->change_state = GST_DEBUG_FUNCPTR(gst_pose_meta_export_change_state);
  trans_class->start = GST_DEBUG_FUNCPTR(gst_pose_meta_export_start);
  trans_class->set_caps = GST_DEBUG_FUNCPTR(gst_pose_meta_export_set_caps);
  trans_class->sink_event = GST_DEBUG_FUNCPTR(gst_pose_meta_export_sink_event);
  trans_class->transform_ip = GST_DEBUG_FUNCPTR(gst_pose_meta_export_transform_ip);
  trans_class->stop = GST_DEBUG_FUNCPTR(gst_pose_meta_export_stop);
  trans_class->transform_ip_on_passthrough = TRUE;

  gst_type_mark_as_plugin_api(gst_pose_meta_mode_get_type(), static_cast<GstPluginAPIFlags>(0));
  gst_type_mark_as_plugin_api(gst_pose_meta_format_get_type(), static_cast<GstPluginAPIFlags>(0));
  gst_type_mark_as_plugin_api(gst_pose_meta_keypoint_scale_get_type(),
                              static_cast<GstPluginAPIFlags>(0));
}
