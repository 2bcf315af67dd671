/* gst-pose: poseparse, turns PAF network output into people.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
/**
 * SECTION:element-poseparse
 * @title: poseparse
 *
 * Reads the #GstPoseTensorMeta that `posepaf` attaches (part heatmaps and Part
 * Affinity Fields), runs the paper's association (peak finding, PAF line
 * integrals, greedy assembly; the core's `pose::parse()`) and attaches one
 * #GstPoseMeta with the people, in frame pixels of the buffer's video frame.
 * The video passes through untouched (in place).
 *
 * Thresholds mean what they mean in the paper and in OpenPose, and every one
 * defaults to -1, "the model's default" for the model of the tensor
 * (`pose::ParseParams::defaults_for()`, the core's table that the property
 * descriptions quote); they can change while PLAYING. For COCO-18 the
 * defaults were chosen by measured COCO AP on the shipped models
 * (docs/ACCURACY.md); BODY_25 and MPI-15 use OpenPose's. The values, and
 * OpenPose's own for COCO, are in docs/ALGORITHM.md, section 2. Each person's `score` is
 * OpenPose's summed person score divided by its number of parts (the value
 * #GstPoseParse:min-score is compared with); the sum itself and OpenPose's
 * normalised score are in the meta too (gst_pose_meta_get_person_score_sum(),
 * gst_pose_meta_get_person_openpose_score(), docs/METADATA.md "Scores"). Ids
 * are -1 ("not tracked"): put `posetrack` after it for ids that follow each
 * person.
 *
 * A buffer without a tensor meta passes through unchanged and the element
 * warns once (a WARNING message on the bus). A tensor that cannot be parsed
 * (wrong channel count for its model, NaN or infinity, empty) posts an ERROR
 * with the reason. A #GstPoseMeta already on the buffer is replaced.
 *
 * Metadata read: #GstPoseTensorMeta (removed after use with drop-tensor=true).
 * Written: #GstPoseMeta. Bus messages: the warning and errors above.
 *
 * ## Example launch lines
 * |[
 * gst-launch-1.0 filesrc location=tfpose-p3.jpg ! jpegdec ! videoconvert ! posepaf ! poseparse ! posemeta location=- ! fakesink
 * ]|
 * |[
 * gst-launch-1.0 videotestsrc num-buffers=5 ! video/x-raw,width=320,height=240 ! posepaf ! poseparse peak-threshold=0.1 max-people=2 drop-tensor=true ! fakesink
 * ]|
 * |[
 * gst-launch-1.0 filesrc location=tfpose-p3.jpg ! jpegdec ! videoconvert ! posepaf ! poseparse device=opencl ! posemeta location=- ! fakesink
 * ]|
 * The `device` property picks the CPU path or the OpenCL kernels (same people,
 * keypoints within 1e-3 px; docs/OPENCL.md). `auto` uses OpenCL only on a GPU.
 * The default is `cpu`: it was faster at every crowd size measured, and even
 * `auto`'s look for a GPU loads the OpenCL drivers (about 58 MB more resident
 * memory with PoCL) before it settles on the CPU (docs/PERFORMANCE.md).
 */
#include <gst/base/gstbasetransform.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "gst/pose/pose_meta.h"
#include "gst/pose/pose_tensor_meta.h"
#include "pose/models.h"
#include "pose/parse/opencl_postprocess.h"
#include "pose/parse/parse.h"
#include "pose_enum_types.h"
#include "pose_parse_defaults.h"
#include "pose_property_glue.h"
#include "pose_tensor_glue.h"

GST_DEBUG_CATEGORY_STATIC(gst_pose_parse_debug);
#define GST_CAT_DEFAULT gst_pose_parse_debug

enum {
  PROP_0,
  PROP_PEAK_THRESHOLD,
  PROP_PAF_THRESHOLD,
  PROP_MIN_ABOVE_FRACTION,
  PROP_MIN_PARTS,
  PROP_MIN_SCORE,
  PROP_MAX_PEOPLE,
  PROP_MAX_PEAKS,
  PROP_REFINE_RADIUS,
  PROP_DISTANCE_PRIOR,
  PROP_DROP_TENSOR,
  PROP_DEVICE,
};

// -1 everywhere: "the model's default", resolved per buffer because the model
// comes with the tensor. max-people's 0 (no limit) is the core's default.
#define DEFAULT_PEAK_THRESHOLD -1.0f
#define DEFAULT_PAF_THRESHOLD -1.0f
#define DEFAULT_MIN_ABOVE_FRACTION -1.0f
#define DEFAULT_MIN_PARTS -1
#define DEFAULT_MIN_SCORE -1.0f
#define DEFAULT_MAX_PEOPLE (pose::ParseParams().max_people)
#define DEFAULT_MAX_PEAKS -1
#define DEFAULT_REFINE_RADIUS -1
#define DEFAULT_DISTANCE_PRIOR (pose::ParseParams().distance_prior)
#define DEFAULT_DROP_TENSOR FALSE
#define DEFAULT_DEVICE GST_POSE_PARSE_DEVICE_CPU

namespace {

constexpr float kDefaultStride = 8.f;  // all supported models

struct Settings {
  float peak_threshold = DEFAULT_PEAK_THRESHOLD;
  float paf_threshold = DEFAULT_PAF_THRESHOLD;
  float min_above_fraction = DEFAULT_MIN_ABOVE_FRACTION;
  int min_parts = DEFAULT_MIN_PARTS;
  float min_score = DEFAULT_MIN_SCORE;
  int max_people = DEFAULT_MAX_PEOPLE;
  int max_peaks = DEFAULT_MAX_PEAKS;
  int refine_radius = DEFAULT_REFINE_RADIUS;
  float distance_prior = DEFAULT_DISTANCE_PRIOR;
  bool drop_tensor = DEFAULT_DROP_TENSOR;
  GstPoseParseDevice device = DEFAULT_DEVICE;

  // The network's thresholds (from posepaf's GstPoseParseDefaults event) for
  // this skeleton; -1 where it has none.
  pose::PresetParseThresholds network;
  int network_model = -1;

  // The model's defaults, then the network's, with every property that is not
  // -1 overriding them.
  pose::ParseParams resolve(pose::ModelType model) const {
    pose::ParseParams p = pose::ParseParams::defaults_for(model);
    if (network_model == static_cast<int>(model)) pose::apply_preset_parse(network, &p);
    if (peak_threshold >= 0) p.peak_threshold = peak_threshold;
    if (paf_threshold >= 0) p.paf_threshold = paf_threshold;
    if (min_above_fraction >= 0) p.min_above_fraction = min_above_fraction;
    if (min_parts >= 0) p.min_parts = min_parts;
    if (min_score >= 0) p.min_score = min_score;
    p.max_people = max_people;
    // 0 = no limit: every peak above peak-threshold is kept.
    if (max_peaks == 0)
      p.max_peaks_per_part = G_MAXINT;
    else if (max_peaks > 0)
      p.max_peaks_per_part = max_peaks;
    if (refine_radius >= 0) p.refine_radius = refine_radius;
    p.distance_prior = distance_prior;
    return p;
  }
};

}  // namespace

struct GstPoseParsePrivate {
  std::mutex lock;  // guards settings
  Settings settings;

  // Streaming state.
  GstVideoInfo info;
  bool have_info = false;
  bool warned_no_tensor = false;
  bool warned_device_error = false;
  guint64 frames = 0;
  // Created in start() when the OpenCL path is chosen; null = CPU path.
  std::unique_ptr<pose::OpenClPostprocessor> opencl;

  GstPoseParsePrivate() { gst_video_info_init(&info); }
};

G_DECLARE_FINAL_TYPE(GstPoseParse, gst_pose_parse, GST, POSE_PARSE, GstBaseTransform)

struct _GstPoseParse {
  GstBaseTransform parent;
  GstPoseParsePrivate *priv;
};

G_DEFINE_TYPE(GstPoseParse, gst_pose_parse, GST_TYPE_BASE_TRANSFORM)
GST_ELEMENT_REGISTER_DEFINE(poseparse, "poseparse", GST_RANK_NONE, gst_pose_parse_get_type());

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE(
    "sink", GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS("video/x-raw(ANY)"));
static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE(
    "src", GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS("video/x-raw(ANY)"));

/* --- GstBaseTransform vfuncs, in pipeline order ---------------------------------- */

static gboolean gst_pose_parse_start(GstBaseTransform *trans) {
  GstPoseParsePrivate *priv = GST_POSE_PARSE(trans)->priv;
  priv->have_info = false;
  priv->warned_no_tensor = false;
  priv->warned_device_error = false;
  priv->frames = 0;
  GstPoseParseDevice device;
  {
    std::lock_guard<std::mutex> guard(priv->lock);
    device = priv->settings.device;
  }
  priv->opencl.reset();
  const bool want_opencl = device == GST_POSE_PARSE_DEVICE_OPENCL ||
                           (device == GST_POSE_PARSE_DEVICE_AUTO && pose::opencl_device_is_gpu());
  if (want_opencl) {
    std::string error;
    priv->opencl = pose::OpenClPostprocessor::create(&error);
    if (!priv->opencl) {
      if (device == GST_POSE_PARSE_DEVICE_OPENCL) {
        GST_ELEMENT_ERROR(
            trans, RESOURCE, SETTINGS,
            ("OpenCL post-processing is not available; use device=cpu or device=auto"),
            ("device=opencl: %s", error.c_str()));
        return FALSE;
      }
      GST_INFO_OBJECT(trans, "OpenCL unusable (%s), using the CPU path", error.c_str());
    } else {
      GST_INFO_OBJECT(trans, "OpenCL post-processing on %s (kernels built in %.1f ms)",
                      priv->opencl->device_name().c_str(), priv->opencl->build_ms());
    }
  }
  return TRUE;
}

static gboolean gst_pose_parse_stop(GstBaseTransform *trans) {
  GstPoseParsePrivate *priv = GST_POSE_PARSE(trans)->priv;
  priv->opencl.reset();
  return TRUE;
}

static gboolean gst_pose_parse_set_caps(GstBaseTransform *trans, GstCaps *incaps,
                                        GstCaps * /*outcaps*/) {
  auto *self = GST_POSE_PARSE(trans);
  GstPoseParsePrivate *priv = self->priv;
  priv->have_info = gst_video_info_from_caps(&priv->info, incaps);
  if (!priv->have_info)
    GST_WARNING_OBJECT(self, "caps without a frame size, using the tensor's: %" GST_PTR_FORMAT,
                       incaps);
  return TRUE;
}

static gboolean gst_pose_parse_sink_event(GstBaseTransform *trans, GstEvent *event) {
  GstPoseParsePrivate *priv = GST_POSE_PARSE(trans)->priv;
  pose::PresetParseThresholds t;
  int model_type = -1;
  if (gst_pose_parse_defaults_event_parse(event, &t, &model_type)) {
    std::lock_guard<std::mutex> guard(priv->lock);
    priv->settings.network = t;
    priv->settings.network_model = model_type;
  }
  return GST_BASE_TRANSFORM_CLASS(gst_pose_parse_parent_class)->sink_event(trans, event);
}

static GstFlowReturn gst_pose_parse_transform_ip(GstBaseTransform *trans, GstBuffer *buf) {
  auto *self = GST_POSE_PARSE(trans);
  GstPoseParsePrivate *priv = self->priv;
  ++priv->frames;
  GstPoseTensorMeta *tm = gst_buffer_get_pose_tensor_meta(buf);
  if (!tm) {
    if (!priv->warned_no_tensor) {
      priv->warned_no_tensor = true;
      GST_ELEMENT_WARNING(
          self, STREAM, FORMAT,
          ("poseparse got a buffer without pose tensor metadata; put posepaf "
           "before it (buffers without it pass through unchanged)"),
          ("frame %" G_GUINT64_FORMAT " has no GstPoseTensorMeta", priv->frames - 1));
    }
    return GST_FLOW_OK;
  }
  const int model_index = static_cast<int>(tm->model_type);
  if (model_index < 0 || model_index >= static_cast<int>(pose::all_models().size())) {
    GST_ELEMENT_ERROR(self, STREAM, FORMAT,
                      ("Pose tensor of an unknown model type %d", model_index), (nullptr));
    return GST_FLOW_ERROR;
  }
  const auto model = static_cast<pose::ModelType>(model_index);
  const pose::ModelDef &def = pose::model_def(model);

  Settings s;
  {
    std::lock_guard<std::mutex> guard(priv->lock);
    s = priv->settings;
  }
  const pose::ParseParams params = s.resolve(model);

  const pose::TensorView view = gst_pose_tensor_view(tm);
  const pose::CellTransform transform = gst_pose_tensor_cell_transform(tm);
  const float stride = tm->stride > 0 ? tm->stride : kDefaultStride;

  pose::ParseResult result;
  try {
    if (priv->opencl) {
      result = priv->opencl->parse(def, view, transform, params, stride);
      const std::string device_error = priv->opencl->device_error();
      if (!device_error.empty() && !priv->warned_device_error) {
        // The frame was computed on the CPU instead: nothing is lost.
        priv->warned_device_error = true;
        GST_ELEMENT_WARNING(self, RESOURCE, FAILED,
                            ("OpenCL post-processing failed; this frame used the CPU path"),
                            ("%s", device_error.c_str()));
      }
    } else {
      result = pose::parse(def, view, transform, params, stride);
    }
  } catch (const std::exception &e) {
    // No exception may cross into GStreamer.
    result.status = pose::ParseStatus::kEmptyTensor;
    result.error = std::string("internal error: ") + e.what();
  }
  if (!result.ok()) {
    GST_ELEMENT_ERROR(self, STREAM, DECODE,
                      ("Could not parse the pose tensor: %s", result.error.c_str()),
                      ("pose::parse status %s, model %s, tensor %u x %u x %u",
                       pose::parse_status_name(result.status), std::string(def.name).c_str(),
                       tm->channels, tm->height, tm->width));
    return GST_FLOW_ERROR;
  }

  // The tensor's transform maps to its frame size; the video's size is what
  // the meta should refer to (they agree unless something resized in between
  // without transforming the tensor meta).
  guint width = tm->frame_width, height = tm->frame_height;
  if (priv->have_info && (width == 0 || height == 0)) {
    width = GST_VIDEO_INFO_WIDTH(&priv->info);
    height = GST_VIDEO_INFO_HEIGHT(&priv->info);
  }
  while (GstPoseMeta *old = gst_buffer_get_pose_meta(buf))
    gst_buffer_remove_meta(buf, reinterpret_cast<GstMeta *>(old));
  GstPoseLayout *layout =
      gst_pose_layout_new_from_model(static_cast<GstPoseModelType>(model_index));
  GstPoseMeta *meta = gst_buffer_add_pose_meta(buf, layout, width, height);
  gst_pose_layout_unref(layout);
  if (!meta) {
    GST_ELEMENT_ERROR(self, CORE, FAILED, ("Could not attach pose metadata"), (nullptr));
    return GST_FLOW_ERROR;
  }
  const guint n_kp = gst_pose_meta_get_n_keypoints(meta);
  for (size_t i = 0; i < result.people.size(); ++i) {
    const pose::Person &person = result.people[i];
    // -1: not tracked; posetrack gives ids that last.
    const guint idx = gst_pose_meta_add_person(meta, -1, person.mean_score());
    gst_pose_meta_set_person_score_sum(meta, idx, person.score);
    for (guint k = 0; k < n_kp && k < person.keypoints.size(); ++k) {
      const pose::Keypoint &kp = person.keypoints[k];
      if (!kp.valid) continue;
      const GstPoseKeypoint out{kp.x, kp.y, kp.confidence, TRUE};
      gst_pose_meta_set_keypoint(meta, idx, k, &out);
    }
    gst_pose_meta_set_person_bbox(meta, idx, person.bbox_x, person.bbox_y, person.bbox_w,
                                  person.bbox_h);
  }
  if (priv->have_info && (GST_VIDEO_INFO_WIDTH(&priv->info) != static_cast<gint>(width) ||
                          GST_VIDEO_INFO_HEIGHT(&priv->info) != static_cast<gint>(height)))
    gst_pose_meta_scale(meta, GST_VIDEO_INFO_WIDTH(&priv->info),
                        GST_VIDEO_INFO_HEIGHT(&priv->info));
  GST_LOG_OBJECT(self, "frame %" G_GUINT64_FORMAT ": %zu people", priv->frames - 1,
                 result.people.size());

  if (s.drop_tensor) gst_buffer_remove_meta(buf, reinterpret_cast<GstMeta *>(tm));
  return GST_FLOW_OK;
}

/* --- GObject ----------------------------------------------------------------- */

// A property description that ends with the model defaults of `field`, read
// from the core's table so that it cannot drift from it: "<text>; -1 = the
// model's default: 0.02 for coco-18, 0.05 for body-25, 0.6 for mpi-15)"
// (models with the same value share it; one value for all: "..., 3)").
// Interned: property strings live as long as the class.
template <typename T>
static const gchar *blurb_with_model_defaults(const char *text, T pose::ParseDefaults::*field) {
  std::vector<std::pair<std::string, std::string>> groups;  // value, "coco-18 and mpi-15"
  for (const pose::ModelDef *m : pose::all_models()) {
    gchar *value = g_strdup_printf("%g", static_cast<double>(m->defaults.*field));
    auto it =
        std::find_if(groups.begin(), groups.end(), [&](const auto &g) { return g.first == value; });
    if (it == groups.end())
      groups.emplace_back(value, std::string(m->name));
    else
      it->second += " and " + std::string(m->name);
    g_free(value);
  }
  std::string blurb = std::string(text) + "; -1 = the model's default";
  if (groups.size() == 1) {
    blurb += ", " + groups[0].first;
  } else {
    for (size_t i = 0; i < groups.size(); ++i)
      blurb += (i == 0 ? ": " : ", ") + groups[i].first + " for " + groups[i].second;
  }
  return g_intern_string((blurb + ")").c_str());
}

static void gst_pose_parse_set_property(GObject *object, guint prop_id, const GValue *value,
                                        GParamSpec *pspec) {
  GstPoseParsePrivate *priv = GST_POSE_PARSE(object)->priv;
  std::lock_guard<std::mutex> guard(priv->lock);
  Settings &s = priv->settings;
  switch (prop_id) {
    case PROP_PEAK_THRESHOLD:
      s.peak_threshold = g_value_get_float(value);
      break;
    case PROP_PAF_THRESHOLD:
      s.paf_threshold = g_value_get_float(value);
      break;
    case PROP_MIN_ABOVE_FRACTION:
      s.min_above_fraction = g_value_get_float(value);
      break;
    case PROP_MIN_PARTS:
      s.min_parts = g_value_get_int(value);
      break;
    case PROP_MIN_SCORE:
      s.min_score = g_value_get_float(value);
      break;
    case PROP_MAX_PEOPLE:
      s.max_people = g_value_get_int(value);
      break;
    case PROP_MAX_PEAKS:
      s.max_peaks = g_value_get_int(value);
      break;
    case PROP_REFINE_RADIUS:
      s.refine_radius = g_value_get_int(value);
      break;
    case PROP_DISTANCE_PRIOR:
      s.distance_prior = g_value_get_float(value);
      break;
    case PROP_DROP_TENSOR:
      s.drop_tensor = g_value_get_boolean(value);
      break;
    case PROP_DEVICE:
      s.device = static_cast<GstPoseParseDevice>(g_value_get_enum(value));
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
  }
}

static void gst_pose_parse_get_property(GObject *object, guint prop_id, GValue *value,
                                        GParamSpec *pspec) {
  GstPoseParsePrivate *priv = GST_POSE_PARSE(object)->priv;
  std::lock_guard<std::mutex> guard(priv->lock);
  const Settings &s = priv->settings;
  switch (prop_id) {
    case PROP_PEAK_THRESHOLD:
      g_value_set_float(value, s.peak_threshold);
      break;
    case PROP_PAF_THRESHOLD:
      g_value_set_float(value, s.paf_threshold);
      break;
    case PROP_MIN_ABOVE_FRACTION:
      g_value_set_float(value, s.min_above_fraction);
      break;
    case PROP_MIN_PARTS:
      g_value_set_int(value, s.min_parts);
      break;
    case PROP_MIN_SCORE:
      g_value_set_float(value, s.min_score);
      break;
    case PROP_MAX_PEOPLE:
      g_value_set_int(value, s.max_people);
      break;
    case PROP_MAX_PEAKS:
      g_value_set_int(value, s.max_peaks);
      break;
    case PROP_REFINE_RADIUS:
      g_value_set_int(value, s.refine_radius);
      break;
    case PROP_DISTANCE_PRIOR:
      g_value_set_float(value, s.distance_prior);
      break;
    case PROP_DROP_TENSOR:
      g_value_set_boolean(value, s.drop_tensor);
      break;
    case PROP_DEVICE:
      g_value_set_enum(value, s.device);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
  }
}

static void gst_pose_parse_init(GstPoseParse *self) {
  self->priv = new GstPoseParsePrivate();
  // In place, never passthrough: the meta is added to the buffer, so the base
  // class must hand us a writable one.
  gst_base_transform_set_in_place(GST_BASE_TRANSFORM(self), TRUE);
  gst_base_transform_set_passthrough(GST_BASE_TRANSFORM(self), FALSE);
}

static void gst_pose_parse_finalize(GObject *object) {
  auto *self = GST_POSE_PARSE(object);
  delete self->priv;
  self->priv = nullptr;
  G_OBJECT_CLASS(gst_pose_parse_parent_class)->finalize(object);
}

static void gst_pose_parse_class_init(GstPoseParseClass *klass) {
  GObjectClass *gobject_class = G_OBJECT_CLASS(klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS(klass);

  GST_DEBUG_CATEGORY_INIT(gst_pose_parse_debug, "poseparse", 0, "gst-pose PAF association");

  gobject_class->set_property = gst_pose_parse_set_property;
  gobject_class->get_property = gst_pose_parse_get_property;
  gobject_class->finalize = gst_pose_parse_finalize;

  const GParamFlags playing = pose_property_glue::kPlaying;
  g_object_class_install_property(
      gobject_class, PROP_PEAK_THRESHOLD,
      g_param_spec_float("peak-threshold", "Peak threshold",
                         blurb_with_model_defaults("Heatmap value a part peak must exceed "
                                                   "(OpenPose's NMS threshold",
                                                   &pose::ParseDefaults::peak_threshold),
                         -1.f, G_MAXFLOAT, DEFAULT_PEAK_THRESHOLD, playing));
  g_object_class_install_property(
      gobject_class, PROP_PAF_THRESHOLD,
      g_param_spec_float("paf-threshold", "PAF threshold",
                         blurb_with_model_defaults("Per-sample PAF . limb-direction value "
                                                   "counted as support (OpenPose's inter threshold",
                                                   &pose::ParseDefaults::paf_threshold),
                         -1.f, G_MAXFLOAT, DEFAULT_PAF_THRESHOLD, playing));
  g_object_class_install_property(
      gobject_class, PROP_MIN_ABOVE_FRACTION,
      g_param_spec_float("min-above-fraction", "Minimum above fraction",
                         blurb_with_model_defaults("Fraction of line-integral samples that must "
                                                   "exceed paf-threshold for a limb candidate "
                                                   "(OpenPose's inter min above threshold",
                                                   &pose::ParseDefaults::min_above_fraction),
                         -1.f, 1.f, DEFAULT_MIN_ABOVE_FRACTION, playing));
  g_object_class_install_property(
      gobject_class, PROP_MIN_PARTS,
      g_param_spec_int("min-parts", "Minimum parts",
                       blurb_with_model_defaults("People with fewer parts are dropped "
                                                 "(OpenPose's min subset count",
                                                 &pose::ParseDefaults::min_parts),
                       -1, G_MAXINT, DEFAULT_MIN_PARTS, playing));
  g_object_class_install_property(
      gobject_class, PROP_MIN_SCORE,
      g_param_spec_float("min-score", "Minimum score",
                         blurb_with_model_defaults("People whose score divided by their part "
                                                   "count is lower are dropped (OpenPose's min "
                                                   "subset score",
                                                   &pose::ParseDefaults::min_score),
                         -1.f, G_MAXFLOAT, DEFAULT_MIN_SCORE, playing));
  g_object_class_install_property(
      gobject_class, PROP_MAX_PEOPLE,
      g_param_spec_int("max-people", "Maximum people",
                       "Keep at most this many people, the best scored (0 = no limit; "
                       "OpenPose's number_people_max)",
                       0, G_MAXINT, DEFAULT_MAX_PEOPLE, playing));
  g_object_class_install_property(
      gobject_class, PROP_MAX_PEAKS,
      g_param_spec_int(
          "max-peaks", "Maximum peaks",
          g_intern_string(("Peaks kept per part heatmap, the strongest (-1 = the default, " +
                           std::to_string(pose::ParseParams().max_peaks_per_part) +
                           " as in OpenPose; 0 = no limit)")
                              .c_str()),
          -1, G_MAXINT, DEFAULT_MAX_PEAKS, playing));
  g_object_class_install_property(
      gobject_class, PROP_REFINE_RADIUS,
      g_param_spec_int("refine-radius", "Refine radius",
                       blurb_with_model_defaults("Half-size in cells of the window whose "
                                                 "weighted mean gives the sub-cell peak position "
                                                 "(0 = integer cells",
                                                 &pose::ParseDefaults::refine_radius),
                       -1, pose::kMaxRefineRadius, DEFAULT_REFINE_RADIUS, playing));
  g_object_class_install_property(
      gobject_class, PROP_DISTANCE_PRIOR,
      g_param_spec_float("distance-prior", "Distance prior",
                         "c of the limb distance prior of the paper's code and tf-pose: a limb "
                         "candidate's score becomes score + min(c * map height / length - 1, "
                         "0) and must stay above 0, so only limbs longer than c map heights "
                         "are penalised (0 = off, as OpenPose; they use 0.5; docs/ALGORITHM.md)",
                         0.f, G_MAXFLOAT, DEFAULT_DISTANCE_PRIOR, playing));
  g_object_class_install_property(
      gobject_class, PROP_DROP_TENSOR,
      g_param_spec_boolean("drop-tensor", "Drop tensor",
                           "Remove the pose tensor meta after parsing (saves memory downstream; "
                           "poseoverlay's channel view needs it)",
                           DEFAULT_DROP_TENSOR, playing));
  g_object_class_install_property(
      gobject_class, PROP_DEVICE,
      g_param_spec_enum("device", "Device",
                        "Where peaks and limb scores are computed: cpu, opencl (kernels on any "
                        "OpenCL device, PoCL included; error at start-up without one) or auto "
                        "(OpenCL only on a GPU: on CPU devices the CPU path is faster; "
                        "probing loads the OpenCL drivers)",
                        gst_pose_parse_device_get_type(), DEFAULT_DEVICE,
                        pose_property_glue::kReady));

  gst_element_class_set_static_metadata(
      element_class, "Pose PAF parser", "Filter/Analyzer/Video",
      "Finds people (keypoints) in the PAF network output of posepaf and attaches GstPoseMeta",
      "gst-pose developers");
  gst_element_class_add_static_pad_template(element_class, &sink_template);
  gst_element_class_add_static_pad_template(element_class, &src_template);

  trans_class->start = GST_DEBUG_FUNCPTR(gst_pose_parse_start);
  trans_class->stop = GST_DEBUG_FUNCPTR(gst_pose_parse_stop);
  trans_class->set_caps = GST_DEBUG_FUNCPTR(gst_pose_parse_set_caps);
  trans_class->transform_ip = GST_DEBUG_FUNCPTR(gst_pose_parse_transform_ip);
  trans_class->sink_event = GST_DEBUG_FUNCPTR(gst_pose_parse_sink_event);

  pose_property_glue::mark_plugin_api({gst_pose_parse_device_get_type()});
}
