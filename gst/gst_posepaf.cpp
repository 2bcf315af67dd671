/* gst-pose: posepaf, runs an OpenPose-style Part Affinity Field network.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
/**
 * SECTION:element-posepaf
 * @title: posepaf
 *
 * Runs a PAF network (OpenPose / tf-pose-estimation family) on each video
 * frame, with oneDNN or OpenCV DNN (#GstPosePaf:engine, #GstPosePaf:precision),
 * and attaches its raw output (part heatmaps, background and PAFs) as
 * #GstPoseTensorMeta, with the transform from output cells to frame
 * pixels. The frame itself passes through untouched (in-place, mapped
 * read-only). `poseparse` turns the tensor into people.
 *
 * #GstPosePaf:model picks a model by name (`default`, `fast`, `accurate`, or
 * one of the MobileNetV2 PAF models set-up installs, listed by gst-inspect);
 * the file is found without configuration (the folders of `$GST_POSE_MODEL_DIR`,
 * then the installed `<prefix>/share/gst-pose/models`, which gst-pose-fetch-model
 * fills). #GstPosePaf:model-file loads any
 * other network: TensorFlow `.pb` (patched in memory when OpenCV cannot import
 * its run-time-sized resize), Caffe `.caffemodel` + `.prototxt`, ONNX,
 * TensorFlow Lite `.tflite` (float, 8-bit weights, or fully quantized) and
 * OpenVINO IR `.xml` (its `.bin` beside it or as model-config; net sizes
 * multiples of 8). A network that has a preset gets the preset's settings
 * (parser thresholds, sent to poseparse as a sticky event) also when loaded
 * by model-file.
 *
 * Live sources: with #GstBaseTransform:qos (default %TRUE) the frames that a
 * syncing sink reports late through QoS events are dropped before the network
 * runs (a QoS message is posted for each), so the pipeline keeps up with a
 * live camera however slow the network is; `qos=false` processes every frame.
 * LATENCY queries get upstream's latency plus the measured inference time
 * (the median of the last 15 frames that ran the network, nothing before the
 * first), and a LATENCY message is posted when it changes enough to matter,
 * with hysteresis (the first estimate; then up by 25 % and 2 ms, or down to
 * 60 %, for 5 frames in a row, at most once per 30 frames), so that the
 * application recalculates the pipeline latency without doing it all the time.
 * docs/USAGE.md has the RTSP recipe (leaky queue, rtspsrc latency).
 *
 * Frames in parallel: with #GstPosePaf:parallel-frames N > 1 (auto: 2 for
 * oneDNN on a CPU with 2 or more cores) N network instances run N frames at
 * once, one worker thread each, and an output task on the source pad pushes
 * the frames in order; downstream elements then run in that task, beside the
 * network. Serialized events wait for the frames before them; a flush drops
 * the frames in flight. More frames per second on few cores for about one
 * frame more of latency; parallel-frames=1 processes one frame at a time in
 * the upstream thread.
 *
 * One network for many streams: every posepaf of the process with the same
 * #GstPosePaf:instance shares one loaded network and inference pool; the first
 * element's settings define it, an element whose settings differ fails to
 * start naming both. Frames are taken round-robin among the elements; a live
 * stream keeps only its newest frame waiting (at most 1 s), older ones are
 * dropped, counted and posted as QoS messages. #GstPosePaf:stats counts frames
 * in, processed, inferred and dropped, and the inference time (docs/ELEMENTS.md).
 *
 * Metadata written: #GstPoseTensorMeta (one per buffer; `stale` is %TRUE on the
 * frames in between when #GstPosePaf:inference-interval > 1). Read: none.
 * Bus messages: errors (missing/corrupt model, bad net size, a model whose
 * output fits no known skeleton, a conflicting instance; a refused frame size
 * once per caps), LATENCY (see above), QOS for each frame dropped.
 *
 * ## Example launch lines
 * |[
 * gst-launch-1.0 filesrc location=tfpose-p3.jpg ! jpegdec ! videoconvert ! posepaf ! fakesink
 * ]|
 * |[
 * gst-launch-1.0 videotestsrc num-buffers=10 ! video/x-raw,width=640,height=360 ! posepaf net-width=-1 scale-number=2 inference-interval=2 ! fakesink
 * ]|
 */
#include <gst/base/gstbasetransform.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "gst/pose/pose_tensor_meta.h"
#include "gst/pose/pose_types.h"
#include "gst_pose_config.h"
#include "pose/net/inference_pool.h"
#include "pose/net/model_presets.h"
#include "pose/models.h"
#include "pose/net/net_runner.h"
#include "pose/net/run_stats.h"
#include "pose_parse_defaults.h"
#include "pose_property_glue.h"
#include "pose_enum_types.h"
#include "posepaf_frame_queue.h"

// Not static: posepaf_frame_queue.cpp logs in it too.
GST_DEBUG_CATEGORY(gst_pose_paf_debug);
#define GST_CAT_DEFAULT gst_pose_paf_debug

/* --- enums of this element ----------------------------------------------
 * The static ones are in pose_enums.h (registrations generated). */

/**
 * GstPosePafModel:
 *
 * The models posepaf knows by name (`pose::model_presets()`): `custom` is
 * whatever #GstPosePaf:model-file names; `default`, `fast` and `accurate` are
 * aliases chosen by measurement (docs/ACCURACY.md); the others name one model
 * each. The values: 0 custom, then the aliases (`pose::model_alias_names()`,
 * `default` first), then the preset table in its order.
 */
enum { GST_POSE_PAF_MODEL_CUSTOM = 0, GST_POSE_PAF_MODEL_DEFAULT = 1 };

// The enum value of the first preset of the table (after the aliases).
static int first_named_model_value() {
  return GST_POSE_PAF_MODEL_DEFAULT + static_cast<int>(pose::model_alias_names().size());
}

// Registered by hand, not from pose_enums.h: the values are the preset
// catalogue's (pose::model_presets(), pose::model_alias_names()), known at
// run time only.
static GType gst_pose_paf_model_get_type() {
  static gsize type = 0;
  if (g_once_init_enter(&type)) {
    // Built from the preset table once; the strings live as long as the type.
    const auto &presets = pose::model_presets();
    const auto &aliases = pose::model_alias_names();
    const int first = first_named_model_value();
    auto *values = g_new0(GEnumValue, first + presets.size() + 1);
    values[0] = {GST_POSE_PAF_MODEL_CUSTOM, "The file named by model-file", "custom"};
    for (size_t i = 0; i < aliases.size(); ++i) {
      const std::string alias(aliases[i]), target(pose::resolve_model_alias(aliases[i]));
      values[GST_POSE_PAF_MODEL_DEFAULT + i] = {
          static_cast<gint>(GST_POSE_PAF_MODEL_DEFAULT + i),
          g_strdup_printf("%s (%s)", alias.c_str(), target.c_str()), g_strdup(alias.c_str())};
    }
    for (size_t i = 0; i < presets.size(); ++i) {
      const auto &p = presets[i];
      values[first + i] = {static_cast<gint>(first + i),
                           g_strdup(std::string(p.description).c_str()),
                           g_strdup(std::string(p.name).c_str())};
    }
    GType t = g_enum_register_static("GstPosePafModel", values);
    g_once_init_leave(&type, t);
  }
  return type;
}

// The preset an enum value stands for (nullopt for custom).
static std::optional<pose::ModelPreset> preset_of_model_value(int value) {
  const int first = first_named_model_value();
  if (value >= GST_POSE_PAF_MODEL_DEFAULT && value < first)
    return pose::find_model_preset(pose::model_alias_names()[value - GST_POSE_PAF_MODEL_DEFAULT]);
  const size_t i = static_cast<size_t>(value - first);
  if (value >= first && i < pose::model_presets().size()) return pose::model_presets()[i];
  return std::nullopt;
}

/* --- instance ----------------------------------------------------------- */

#define GST_TYPE_POSE_PAF (gst_pose_paf_get_type())
G_DECLARE_FINAL_TYPE(GstPosePaf, gst_pose_paf, GST, POSE_PAF, GstBaseTransform)

enum {
  PROP_0,
  PROP_MODEL,
  PROP_MODEL_FILE,
  PROP_MODEL_CONFIG,
  PROP_INPUT_QUANTIZATION,
  PROP_MODEL_TYPE,
  PROP_NET_WIDTH,
  PROP_NET_HEIGHT,
  PROP_SCALE_NUMBER,
  PROP_SCALE_GAP,
  PROP_DNN_TARGET,
  PROP_DEVICE,  // the deprecated name of dnn-target
  PROP_THREADS,
  PROP_PARALLEL_FRAMES,
  PROP_ENGINE,
  PROP_PRECISION,
  PROP_INFERENCE_INTERVAL,
  PROP_RESIZE_MODE,
  PROP_PIXEL_SCALING,
  PROP_OUTPUT_CHANNELS,
  PROP_ACTIVE_MODEL_TYPE,
  PROP_INFERENCE_TIME,
  PROP_INSTANCE,
  PROP_STATS,
};

#define DEFAULT_MODEL GST_POSE_PAF_MODEL_DEFAULT
#define DEFAULT_MODEL_CONFIG ""
#define DEFAULT_INPUT_QUANTIZATION GST_POSE_PAF_INPUT_QUANTIZATION_AUTO
#define DEFAULT_MODEL_TYPE GST_POSE_PAF_MODEL_TYPE_AUTO
#define DEFAULT_NET_WIDTH -1
#define DEFAULT_NET_HEIGHT 368
#define DEFAULT_SCALE_NUMBER 1
#define DEFAULT_SCALE_GAP 0.25
#define DEFAULT_DEVICE GST_POSE_PAF_DEVICE_CPU
#define DEFAULT_THREADS 0
#define DEFAULT_PARALLEL_FRAMES 0
#define MAX_PARALLEL_FRAMES 16
#define DEFAULT_ENGINE GST_POSE_PAF_ENGINE_AUTO
#define DEFAULT_PRECISION GST_POSE_PAF_PRECISION_AUTO
#define DEFAULT_INFERENCE_INTERVAL 1
#define DEFAULT_RESIZE_MODE GST_POSE_PAF_RESIZE_AUTO
#define DEFAULT_PIXEL_SCALING GST_POSE_PAF_SCALING_AUTO

namespace {

// The properties, read by the streaming thread as one snapshot (see
// GstPosePafPrivate::lock).
struct Settings {
  int model = DEFAULT_MODEL;  // a GstPosePafModel value
  // What `model` stands for, resolved once when it is set (nullopt: custom).
  std::optional<pose::ModelPreset> preset = preset_of_model_value(DEFAULT_MODEL);
  std::string model_file;  // the preset's file when model is not custom
  std::string model_config = DEFAULT_MODEL_CONFIG;
  GstPosePafInputQuantization input_quantization = DEFAULT_INPUT_QUANTIZATION;
  GstPosePafModelType model_type = DEFAULT_MODEL_TYPE;
  int net_width = DEFAULT_NET_WIDTH;
  int net_height = DEFAULT_NET_HEIGHT;
  guint scale_number = DEFAULT_SCALE_NUMBER;
  // Set by the user: then a preset's own net size / scale count is not used.
  bool net_height_set = false, scale_number_set = false;
  double scale_gap = DEFAULT_SCALE_GAP;
  GstPosePafDevice device = DEFAULT_DEVICE;  // dnn-target (or its old name, device)
  int threads = DEFAULT_THREADS;
  guint parallel_frames = DEFAULT_PARALLEL_FRAMES;  // 0: auto (decided by the engine)
  GstPosePafEngine engine = DEFAULT_ENGINE;
  GstPosePafPrecision precision = DEFAULT_PRECISION;
  guint inference_interval = DEFAULT_INFERENCE_INTERVAL;
  GstPosePafResizeMode resize_mode = DEFAULT_RESIZE_MODE;
  GstPosePafPixelScaling pixel_scaling = DEFAULT_PIXEL_SCALING;
  std::string instance;  // empty: this element's own network
};

// A preset measured at its own size (model=accurate) runs at it unless the
// user set net-height / scale-number.
void apply_preset_size(Settings *s) {
  const std::optional<pose::ModelPreset> &preset = s->preset;
  if (!preset) return;
  if (preset->net_height > 0 && !s->net_height_set) s->net_height = preset->net_height;
  if (preset->scale_number > 0 && !s->scale_number_set)
    s->scale_number = static_cast<guint>(preset->scale_number);
}

// The per-frame inference time reported as latency: the median of the last
// kFrames inferred frames (robust to the odd slow frame), 0 before the first.
// The first frame after start() or a caps change is left out: it may build a
// network instance for its size, many times a frame's time. Not the start-up
// probe's time either: in start() on a machine whose cores are shared it runs
// far slower than on the streaming thread, and an overestimate is costly (a
// live pipeline with a leaky queue renders about one frame per reported
// latency). Both measured in docs/PERFORMANCE.md, "First frames and the
// start-up probe".
class LatencyEstimate {
 public:
  static constexpr size_t kFrames = 15;
  void reset() {
    recent_.clear();
    next_ = 0;
    skip_next();
  }
  void skip_next() { skip_ = true; }
  void add(GstClockTime t) {
    if (skip_) {
      skip_ = false;
      return;
    }
    if (recent_.size() < kFrames)
      recent_.push_back(t);
    else
      recent_[next_] = t;
    next_ = (next_ + 1) % kFrames;
  }
  GstClockTime value() const {
    if (recent_.empty()) return 0;
    std::vector<GstClockTime> sorted = recent_;
    const size_t mid = (sorted.size() - 1) / 2;  // the lower of two middles
    std::nth_element(sorted.begin(), sorted.begin() + mid, sorted.end());
    return sorted[mid];
  }

 private:
  std::vector<GstClockTime> recent_;
  size_t next_ = 0;
  bool skip_ = true;
};

GstClockTime elapsed_since(std::chrono::steady_clock::time_point t0) {
  return static_cast<GstClockTime>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
          .count());
}

}  // namespace

// The element's C++ state (docs/ARCHITECTURE.md, "Element private state"):
// created in _init, deleted in finalize, so constructors and destructors run.
struct GstPosePafPrivate {
  GstPosePafPrivate(GstPad *srcpad, PosePafFrameQueue::Finish finish)
      : frames(srcpad, std::move(finish)) {}
  ~GstPosePafPrivate() {
    clear_last();
    gst_caps_replace(&refused_caps, nullptr);
  }

  Settings snapshot() {
    std::lock_guard<std::mutex> g(lock);
    return settings;
  }
  void clear_last() {
    if (last_bytes) g_bytes_unref(last_bytes);
    last_bytes = nullptr;
  }
  // The next frame runs the network (after a seek, a new segment or caps):
  // no frame may carry a tensor from before. Streaming thread, with no frame
  // in flight.
  void forget_last() {
    clear_last();
    ran_any = false;
  }
  // Leaves the network: a shared instance's stream is closed (its waiting
  // frames cancelled) and the instance freed if this was its last element.
  void release_network() {
    if (pool && stream) pool->close_stream(stream);
    stream = 0;
    live = false;
    pool.reset();
    shared.reset();
    instance_creator.clear();
    runner.reset();
  }
  // Under `lock`.
  void count_processed() {
    std::lock_guard<std::mutex> g(lock);
    ++frames_processed;
  }
  void reset_counters() {
    frames_in = frames_processed = frames_inferred = dropped_qos = dropped_deadline = 0;
    networks_loaded = 0;
    forward_ms.clear();
  }
  // The network in use (the pool's first when frames run in parallel).
  const pose::NetRunner *active_runner() const { return pool ? &pool->runner() : runner.get(); }

  std::mutex lock;  // guards settings, the read-only info and the latency below
  Settings settings;
  guint output_channels = 0;
  GstPoseModelType active_model_type = GST_POSE_MODEL_TYPE_COCO_18;
  double inference_ms = 0.0;
  LatencyEstimate latency;
  GstClockTime reported_latency = 0;         // last answered to a LATENCY query, or announced
  pose::LatencyHysteresis latency_announce;  // when a LATENCY message is worth posting
  // Between a successful start() and stop(): READY-only settings are refused.
  bool running = false;
  // The counters of the `stats` property (docs/ELEMENTS.md), since start().
  guint64 frames_in = 0;         // buffers that reached posepaf
  guint64 frames_processed = 0;  // pushed on with a tensor (run or stale)
  guint64 frames_inferred = 0;   // ran the network
  guint64 dropped_qos = 0;       // late at a sink (QoS events)
  guint64 dropped_deadline = 0;  // shared instance, live: replaced or past the deadline
  guint networks_loaded = 0;     // 1 when this start() loaded a network
  std::shared_ptr<pose::InferencePool> stats_pool;  // the pool in use, for `stats`
  pose::RecentDurations forward_ms;                 // the forward alone, last 128 frames

  // Streaming-thread state (start/stop/set_caps/transform_ip only).
  std::unique_ptr<pose::NetRunner> runner;  // parallel-frames 1
  GstVideoInfo info;
  bool have_info = false;
  GstCaps *refused_caps = nullptr;  // the last caps set_caps refused (its error posted)
  guint64 frame_index = 0;
  // Which frames run the network (inference-interval), decided on arrival.
  bool ran_any = false;
  guint64 last_run_index = 0;
  // The last tensor, attached to the frames that do not run: written by the
  // thread that pushes (the upstream one, or the output task in parallel).
  GBytes *last_bytes = nullptr;  // tensor of the last inference (shared with metas)
  pose::RunResult last;
  guint64 last_source_frame = 0;

  // Frames in parallel (parallel-frames > 1): the upstream thread submits
  // frames to the pool, `frames` (posepaf_frame_queue.h) pushes them in order.
  // With `instance` the pool is the shared network's (kept alive by `shared`),
  // fed through this element's own stream.
  std::shared_ptr<pose::InferencePool> pool;
  std::shared_ptr<pose::SharedNetwork> shared;
  std::string instance_creator;              // who made the shared network
  pose::InferencePool::StreamId stream = 0;  // 0: the pool's own queue (parallel-frames)
  bool live = false;                         // upstream is live (asked at the first frame)
  // The frames between submit and push, and the output task that pushes them.
  PosePafFrameQueue frames;
  // The network's parser thresholds (its preset's), sent downstream once per start.
  pose::PresetParseThresholds parse_defaults;
  bool parse_defaults_sent = false;
  // The deprecated `device` was set (and said so in the log), under `lock`.
  bool warned_device_alias = false;
};

struct _GstPosePaf {
  GstBaseTransform parent;
  GstPosePafPrivate *priv;
};

G_DEFINE_TYPE(GstPosePaf, gst_pose_paf, GST_TYPE_BASE_TRANSFORM);
GST_ELEMENT_REGISTER_DEFINE(posepaf, "posepaf", GST_RANK_NONE, GST_TYPE_POSE_PAF);

#define POSE_PAF_CAPS GST_VIDEO_CAPS_MAKE("{ BGR, BGRx, RGB, RGBx, RGBA, BGRA, I420, NV12 }")

static GstStaticPadTemplate sink_template =
    GST_STATIC_PAD_TEMPLATE("sink", GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS(POSE_PAF_CAPS));
static GstStaticPadTemplate src_template =
    GST_STATIC_PAD_TEMPLATE("src", GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS(POSE_PAF_CAPS));

static bool pixel_format_of(GstVideoFormat f, pose::PixelFormat *out) {
  switch (f) {
    case GST_VIDEO_FORMAT_BGR:
      *out = pose::PixelFormat::kBgr;
      return true;
    case GST_VIDEO_FORMAT_RGB:
      *out = pose::PixelFormat::kRgb;
      return true;
    case GST_VIDEO_FORMAT_BGRx:
      *out = pose::PixelFormat::kBgrx;
      return true;
    case GST_VIDEO_FORMAT_RGBx:
      *out = pose::PixelFormat::kRgbx;
      return true;
    case GST_VIDEO_FORMAT_BGRA:
      *out = pose::PixelFormat::kBgra;
      return true;
    case GST_VIDEO_FORMAT_RGBA:
      *out = pose::PixelFormat::kRgba;
      return true;
    case GST_VIDEO_FORMAT_I420:
      *out = pose::PixelFormat::kI420;
      return true;
    case GST_VIDEO_FORMAT_NV12:
      *out = pose::PixelFormat::kNv12;
      return true;
    default:
      return false;
  }
}

/* --- start(): the steps ------------------------------------------------- */

// A model file is set, or the error says which preset file is missing.
static bool check_model_file_set(GstPosePaf *self, const Settings &s,
                                 const std::optional<pose::ModelPreset> &preset) {
  if (!s.model_file.empty()) return true;
  if (!preset) {
    GST_ELEMENT_ERROR(self, RESOURCE, NOT_FOUND, ("No pose model set"),
                      ("model-file is empty; set it to a network file or use the model "
                       "property (for example model=default)"));
    return false;
  }
  const std::string name(preset->name), rel(preset->relative_path);
  GEnumValue *v =
      g_enum_get_value(G_ENUM_CLASS(g_type_class_peek(gst_pose_paf_model_get_type())), s.model);
  std::string searched;
  for (const std::string &d : pose::model_search_dirs())
    searched += (searched.empty() ? "" : ", ") + d;
  GST_ELEMENT_ERROR(
      self, RESOURCE, NOT_FOUND, ("Pose model not installed"),
      ("model '%s' (%s) needs %s, which is not under %s (GST_POSE_MODEL_DIR "
       "adds folders); run gst-pose-fetch-model (installed) or "
       "scripts/fetch-model.sh (source tree), or set model-file",
       v ? v->value_nick : name.c_str(), name.c_str(), rel.c_str(), searched.c_str()));
  return false;
}

// The properties as the core's runner configuration: the model file (its
// format read once, by runner_config_for), how it is read (`network` is the
// preset of the model, or the one whose file model-file is), and the settings.
static pose::RunnerConfig runner_config_of(const Settings &s,
                                           const std::optional<pose::ModelPreset> &network) {
  pose::RunnerConfig cfg = pose::runner_config_for(s.model_file, s.model_config);
  cfg.load.tflite_real_input = s.input_quantization == GST_POSE_PAF_INPUT_QUANTIZATION_IGNORE ||
                               (s.input_quantization == GST_POSE_PAF_INPUT_QUANTIZATION_AUTO &&
                                s.preset && s.preset->tflite_real_input);
  cfg.load.emulate_quantization = network && network->emulate_quantization;
  cfg.net_width = s.net_width;
  cfg.net_height = s.net_height;
  cfg.scale_number = static_cast<int>(s.scale_number);
  cfg.scale_gap = s.scale_gap;
  cfg.device =
      s.device == GST_POSE_PAF_DEVICE_OPENCL ? pose::DnnDevice::kOpenCL : pose::DnnDevice::kCpu;
  if (s.pixel_scaling == GST_POSE_PAF_SCALING_RAW) {
    cfg.input.scale = 1.0;
    cfg.input.offset = 0.0;
  } else if (s.pixel_scaling == GST_POSE_PAF_SCALING_OPENPOSE) {
    cfg.input.scale = 1.0 / 256.0;
    cfg.input.offset = -0.5;
  }
  switch (s.resize_mode) {
    case GST_POSE_PAF_RESIZE_STRETCH:
      cfg.input.mode = pose::ResizeMode::kStretch;
      break;
    case GST_POSE_PAF_RESIZE_LETTERBOX:
      cfg.input.mode = pose::ResizeMode::kLetterboxTopLeft;
      break;
    case GST_POSE_PAF_RESIZE_LETTERBOX_CENTER:
      cfg.input.mode = pose::ResizeMode::kLetterboxCenter;
      break;
    default:
      break;
  }
  cfg.threads = s.threads;
  cfg.parallel_frames = static_cast<int>(s.parallel_frames);
  cfg.cores = static_cast<int>(g_get_num_processors());
  cfg.engine = s.engine == GST_POSE_PAF_ENGINE_OPENCV   ? pose::EngineChoice::kOpenCv
               : s.engine == GST_POSE_PAF_ENGINE_ONEDNN ? pose::EngineChoice::kOneDnn
                                                        : pose::EngineChoice::kAuto;
  switch (s.precision) {
    case GST_POSE_PAF_PRECISION_FP32:
      cfg.precision = pose::net::Precision::kFp32;
      break;
    case GST_POSE_PAF_PRECISION_BF16:
      cfg.precision = pose::net::Precision::kBf16;
      break;
    case GST_POSE_PAF_PRECISION_INT8:
      cfg.precision = pose::net::Precision::kInt8;
      break;
    default:
      cfg.precision = pose::net::Precision::kAuto;
      break;
  }
  return cfg;
}

// What OpenCV reads from the process rather than from the runner: its thread
// count (process-global, documented on the property) and, for dnn-target=opencl,
// the variables a CPU-only OpenCL device needs (never overriding the user's).
static void apply_process_settings(const pose::RunnerConfig &cfg) {
  if (cfg.threads > 0) cv::setNumThreads(cfg.threads);
  if (cfg.device == pose::DnnDevice::kOpenCL)
    for (const pose::EnvironmentDefault &e : pose::opencl_environment_defaults())
      g_setenv(e.name, e.value, FALSE);
}

// The runner (engine picked by the core), or an element error by failure kind.
static std::unique_ptr<pose::NetRunner> create_runner(GstPosePaf *self,
                                                      const pose::RunnerConfig &cfg) {
  std::string error;
  pose::CreateFailure failure = pose::CreateFailure::kNone;
  auto runner = pose::NetRunner::create(cfg, &error, &failure);
  if (runner) return runner;
  switch (failure) {
    case pose::CreateFailure::kInvalidSettings:
      GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS, ("Invalid network input size"),
                        ("%s", error.c_str()));
      break;
    case pose::CreateFailure::kNotFound:
      GST_ELEMENT_ERROR(self, RESOURCE, NOT_FOUND, ("Could not load pose model"),
                        ("%s", error.c_str()));
      break;
    case pose::CreateFailure::kOneDnnUnavailable:
      GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS, ("The oneDNN engine cannot run this model"),
                        ("%s (engine=auto falls back to OpenCV DNN)", error.c_str()));
      break;
    case pose::CreateFailure::kInt8Unavailable:
      GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS, ("INT8 is not available for this model"),
                        ("%s", error.c_str()));
      break;
    case pose::CreateFailure::kPrecisionNeedsOneDnn:
      GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS, ("Precision not available on OpenCV DNN"),
                        ("%s", error.c_str()));
      break;
    case pose::CreateFailure::kLoadFailed:
      GST_ELEMENT_ERROR(self, RESOURCE, OPEN_READ, ("Could not load pose model"),
                        ("%s", error.c_str()));
      break;
    default:
      GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS, ("Could not set up the pose network"),
                        ("%s", error.c_str()));
      break;
  }
  return nullptr;
}

// The skeleton of the output: model-type, or inferred from the channel count.
static std::optional<pose::ModelType> skeleton_of(GstPosePaf *self, const Settings &s,
                                                  int channels) {
  if (s.model_type == GST_POSE_PAF_MODEL_TYPE_AUTO) {
    const auto t = pose::model_type_from_channels(channels);
    if (!t)
      GST_ELEMENT_ERROR(self, STREAM, WRONG_TYPE, ("The model's output fits no known skeleton"),
                        ("model '%s' outputs %d channels; expected 57 (COCO-18), 78 (BODY_25) or "
                         "44 (MPI-15)",
                         s.model_file.c_str(), channels));
    return t;
  }
  const auto type = static_cast<pose::ModelType>(s.model_type);
  const int expected = pose::model_def(type).layout.num_channels;
  if (expected == channels) return type;
  GST_ELEMENT_ERROR(
      self, STREAM, WRONG_TYPE, ("The model's output does not match model-type"),
      ("model '%s' outputs %d channels but model-type %s needs %d; use "
       "model-type=auto",
       s.model_file.c_str(), channels, std::string(pose::model_def(type).name).c_str(), expected));
  return std::nullopt;
}

// One forward now, so that a config that does not fit the model, or an output
// no skeleton matches, fails the state change instead of the first frame.
static std::optional<pose::ModelType> probe_skeleton(GstPosePaf *self, const Settings &s,
                                                     pose::NetRunner &runner, int *channels) {
  std::string error;
  const std::optional<int> probed = runner.probe(&error);
  if (!probed) {
    GST_ELEMENT_ERROR(self, RESOURCE, OPEN_READ, ("Could not run the pose model"),
                      ("model '%s': %s", s.model_file.c_str(), error.c_str()));
    return std::nullopt;
  }
  *channels = *probed;
  return skeleton_of(self, s, *probed);
}

// What was loaded and which engine, precision and thread count run it (and
// why auto did not pick oneDNN), at INFO (GST_DEBUG=posepaf:4).
static void log_network(GstPosePaf *self, const Settings &s, const pose::RunnerConfig &cfg,
                        const pose::NetRunner &runner, int channels, pose::ModelType type) {
  GST_INFO_OBJECT(self, "loaded '%s': %d output channels, %s", s.model_file.c_str(), channels,
                  std::string(pose::model_def(type).name).c_str());
  const std::string &note = runner.engine_note();
  GST_INFO_OBJECT(self, "engine %s (engine=%s precision=%s): %s%s%s", runner.engine_name(),
                  pose::engine_choice_name(cfg.engine), pose::net::precision_name(cfg.precision),
                  runner.engine_description().c_str(), note.empty() ? "" : "; ", note.c_str());
}

/* --- vfuncs, in pipeline order ------------------------------------------ */

// What start() loads: one runner (one frame at a time), or a pool of them
// (frames in parallel, or always for a shared instance).
struct LoadedNetwork {
  std::unique_ptr<pose::NetRunner> runner;
  std::unique_ptr<pose::InferencePool> pool;
  int channels = 0;
};

// Loads the network, probes it and, for frames in parallel (or
// `always_pool`), makes the workers; element errors say what failed.
static bool load_network(GstPosePaf *self, const Settings &s, const pose::RunnerConfig &cfg,
                         bool always_pool, LoadedNetwork *out) {
  std::unique_ptr<pose::NetRunner> runner = create_runner(self, cfg);
  if (!runner) return false;
  int channels = 0;
  const std::optional<pose::ModelType> type = probe_skeleton(self, s, *runner, &channels);
  if (!type) return false;
  log_network(self, s, cfg, *runner, channels, *type);
  // parallel-frames, or what the chosen engine wants (NetRunner::parallel_frames,
  // docs/PERFORMANCE.md "Frames in parallel"): each worker gets its share of the cores.
  const guint frames = static_cast<guint>(runner->parallel_frames());
  const int threads = runner->threads();
  const bool parallel = frames > 1;
  if (parallel || always_pool) {
    std::vector<std::unique_ptr<pose::NetRunner>> runners;
    runners.push_back(std::move(runner));
    // The others share the first one's graph and build their engines on
    // their first frame (each in its own thread, beside the others).
    for (guint i = 1; parallel && i < frames; ++i) {
      std::string error;
      std::unique_ptr<pose::NetRunner> more = runners.front()->another(&error);
      if (!more) {
        GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS, ("Could not set up the pose network"),
                          ("parallel-frames=%u: %s", frames, error.c_str()));
        return false;
      }
      runners.push_back(std::move(more));
    }
    out->pool = std::make_unique<pose::InferencePool>(std::move(runners));
  } else {
    out->runner = std::move(runner);
  }
  GST_INFO_OBJECT(self, "%u frame(s) in parallel, %d thread(s) each", frames, threads);
  out->channels = channels;
  return true;
}

using pose_property_glue::enum_nick;

// The settings that make a network what it is (everything start() turns into
// the runner and its workers), as the user names them: a shared instance
// takes them from its first element and refuses an element that differs.
static pose::InstanceSettings instance_settings_of(const Settings &s) {
  char gap[G_ASCII_DTOSTR_BUF_SIZE];
  g_ascii_dtostr(gap, sizeof gap, s.scale_gap);
  return {
      {"model-file", s.model_file},
      {"model-config", s.model_config},
      {"engine", enum_nick(gst_pose_paf_engine_get_type(), s.engine)},
      {"precision", enum_nick(gst_pose_paf_precision_get_type(), s.precision)},
      {"net-width", std::to_string(s.net_width)},
      {"net-height", std::to_string(s.net_height)},
      {"scale-number", std::to_string(s.scale_number)},
      {"scale-gap", gap},
      {"dnn-target", enum_nick(gst_pose_paf_device_get_type(), s.device)},
      {"threads", std::to_string(s.threads)},
      {"parallel-frames", std::to_string(s.parallel_frames)},
      {"resize-mode", enum_nick(gst_pose_paf_resize_mode_get_type(), s.resize_mode)},
      {"pixel-scaling", enum_nick(gst_pose_paf_pixel_scaling_get_type(), s.pixel_scaling)},
      {"input-quantization",
       enum_nick(gst_pose_paf_input_quantization_get_type(), s.input_quantization)},
      {"model-type", enum_nick(gst_pose_paf_model_type_get_type(), s.model_type)},
  };
}

// `instance` set: the process's network of that name, loaded now by this
// element if it is the first (its settings then define it), else shared when
// the settings agree, else an element error naming both settings.
static bool join_instance(GstPosePaf *self, const Settings &s, const pose::RunnerConfig &cfg,
                          int *channels) {
  GstPosePafPrivate *priv = self->priv;
  gchar *name = gst_object_get_name(GST_OBJECT(self));
  const std::string who = name ? name : "posepaf";
  g_free(name);
  std::string error;
  auto make = [&](std::string *) -> std::shared_ptr<pose::SharedNetwork> {
    LoadedNetwork net;
    if (!load_network(self, s, cfg, true, &net)) return nullptr;  // error posted
    auto shared = std::make_shared<pose::SharedNetwork>();
    shared->pool = std::move(net.pool);
    shared->output_channels = net.channels;
    return shared;
  };
  pose::InstanceRegistry<pose::SharedNetwork>::Lease lease =
      pose::shared_networks().acquire(s.instance, who, instance_settings_of(s), make, &error);
  if (!lease.object) {
    if (!error.empty())
      GST_ELEMENT_ERROR(
          self, RESOURCE, SETTINGS,
          ("posepaf instance \"%s\" already runs other network settings", s.instance.c_str()),
          ("%s; give this element the same settings or another instance name", error.c_str()));
    return false;
  }
  priv->shared = lease.object;
  // Aliasing: the pool lives as long as the shared network does.
  priv->pool = std::shared_ptr<pose::InferencePool>(priv->shared, priv->shared->pool.get());
  priv->instance_creator = lease.creator;
  priv->networks_loaded = lease.created ? 1 : 0;
  *channels = priv->shared->output_channels;
  GST_INFO_OBJECT(self, "instance '%s' (%s by %s): %zu worker(s)", s.instance.c_str(),
                  lease.created ? "loaded" : "shared, loaded", lease.creator.c_str(),
                  priv->pool->workers());
  return true;
}

static gboolean gst_pose_paf_start(GstBaseTransform *trans) {
  GstPosePaf *self = GST_POSE_PAF(trans);
  GstPosePafPrivate *priv = self->priv;
  Settings s = priv->snapshot();
  apply_preset_size(&s);
  priv->release_network();
  priv->forget_last();
  priv->frame_index = 0;
  gst_caps_replace(&priv->refused_caps, nullptr);
  priv->frames.end_flush();
  {
    std::lock_guard<std::mutex> g(priv->lock);
    priv->reset_counters();
  }

  if (!check_model_file_set(self, s, s.preset)) return FALSE;
  // The network's own settings and thresholds: its preset's, or those of the
  // preset whose file model-file is.
  const std::optional<pose::ModelPreset> network =
      s.preset ? s.preset : pose::find_model_preset_for_file(s.model_file);
  const pose::RunnerConfig cfg = runner_config_of(s, network);
  priv->parse_defaults = network ? network->parse : pose::PresetParseThresholds();
  priv->parse_defaults_sent = false;
  apply_process_settings(cfg);
  int channels = 0;
  if (s.instance.empty()) {
    LoadedNetwork net;
    if (!load_network(self, s, cfg, false, &net)) return FALSE;
    priv->pool = std::move(net.pool);
    priv->runner = std::move(net.runner);
    priv->networks_loaded = 1;
    channels = net.channels;
  } else if (!join_instance(self, s, cfg, &channels)) {
    return FALSE;
  }
  // Probed already by whoever loaded the network: the same answer here.
  const std::optional<pose::ModelType> type = skeleton_of(self, s, channels);
  if (!type) {
    priv->release_network();
    return FALSE;
  }
  {
    std::lock_guard<std::mutex> g(priv->lock);
    priv->output_channels = static_cast<guint>(channels);
    priv->active_model_type = static_cast<GstPoseModelType>(*type);
    priv->latency.reset();
    priv->reported_latency = 0;
    priv->latency_announce.reset();
    priv->running = true;
    priv->stats_pool = priv->pool;
  }
  return TRUE;
}

static gboolean gst_pose_paf_set_caps(GstBaseTransform *trans, GstCaps *incaps,
                                      GstCaps * /*outcaps*/) {
  GstPosePaf *self = GST_POSE_PAF(trans);
  GstPosePafPrivate *priv = self->priv;
  GstVideoInfo info;
  std::string refused, why;
  std::string size_error;
  if (!gst_video_info_from_caps(&info, incaps)) {
    refused = "Unsupported video caps";
    gchar *c = gst_caps_to_string(incaps);
    why = std::string("cannot parse caps ") + c;
    g_free(c);
  } else if (GST_VIDEO_INFO_WIDTH(&info) <= 0 || GST_VIDEO_INFO_HEIGHT(&info) <= 0) {
    refused = "Video frames have no size";
    gchar *c = gst_caps_to_string(incaps);
    why = std::string("caps ") + c + " give a zero-sized frame";
    g_free(c);
  } else if (priv->active_runner() &&
             !pose::net_input_size(priv->active_runner()->config(),
                                   {GST_VIDEO_INFO_WIDTH(&info), GST_VIDEO_INFO_HEIGHT(&info)},
                                   &size_error)) {
    // The network size follows from the frame size with net-width=-1: a size
    // the runner would refuse (or could not allocate) fails negotiation, with
    // the reason, rather than the first frame.
    refused = "The frame size does not fit the network settings";
    why = size_error;
  }
  if (!refused.empty()) {
    // Upstream may offer the same caps again and again (a source retries
    // negotiation while its pad is marked for reconfiguration: 2 to 8 times
    // measured with videotestsrc): the error is posted once per caps.
    if (priv->refused_caps && gst_caps_is_equal(priv->refused_caps, incaps)) {
      GST_DEBUG_OBJECT(self, "caps refused again (error already posted): %" GST_PTR_FORMAT, incaps);
      return FALSE;
    }
    gst_caps_replace(&priv->refused_caps, incaps);
    GST_ELEMENT_ERROR(self, CORE, NEGOTIATION, ("%s", refused.c_str()), ("%s", why.c_str()));
    return FALSE;
  }
  gst_caps_replace(&priv->refused_caps, nullptr);
  priv->info = info;
  priv->have_info = true;
  // A tensor of the old geometry must not be carried onto new frames.
  priv->forget_last();
  {
    std::lock_guard<std::mutex> g(priv->lock);
    priv->latency.skip_next();
  }
  GST_DEBUG_OBJECT(self, "caps %" GST_PTR_FORMAT, incaps);
  return TRUE;
}

static gboolean gst_pose_paf_sink_event(GstBaseTransform *trans, GstEvent *event) {
  GstPosePaf *self = GST_POSE_PAF(trans);
  GstPosePafPrivate *priv = self->priv;
  GstBaseTransformClass *parent = GST_BASE_TRANSFORM_CLASS(gst_pose_paf_parent_class);
  if (priv->pool) {
    if (GST_EVENT_TYPE(event) == GST_EVENT_FLUSH_START) {
      // Out of band: wake the upstream thread and the output task, let the
      // flush reach downstream (its push returns FLUSHING), then wait for
      // the task to stop.
      priv->frames.begin_flush();
      // This stream's frames waiting in a shared instance go now (the output
      // task may be waiting for one of them).
      if (priv->stream) priv->pool->cancel_waiting(priv->stream);
      const gboolean ok = parent->sink_event(trans, event);
      priv->frames.pause_output();
      return ok;
    }
    if (GST_EVENT_TYPE(event) == GST_EVENT_FLUSH_STOP) {
      if (priv->stream) priv->pool->cancel_waiting(priv->stream);
      priv->frames.discard();
      priv->frames.end_flush();
    } else if (GST_EVENT_IS_SERIALIZED(event)) {
      // In order: after every frame that came before it.
      const GstFlowReturn ret = priv->frames.drain();
      if (GST_EVENT_TYPE(event) == GST_EVENT_EOS &&
          (ret == GST_FLOW_NOT_LINKED || ret < GST_FLOW_EOS))
        // Upstream learns a push's result from its next frame; after the last
        // one nobody else would say why frames were lost.
        GST_ELEMENT_FLOW_ERROR(self, ret);
    }
  }
  switch (GST_EVENT_TYPE(event)) {
    case GST_EVENT_FLUSH_STOP:
    case GST_EVENT_SEGMENT:
      // After a flushing seek or a new segment the next frame is from another
      // part of the stream: a frame skipped by inference-interval must not
      // carry the people of a frame before the seek, so the next one runs the
      // network. (Serialized events: no frame is in flight meanwhile.)
      priv->forget_last();
      break;
    default:
      break;
  }
  return parent->sink_event(trans, event);
}

// LATENCY: every frame that runs the network leaves posepaf that much later,
// so its per-frame inference time (LatencyEstimate: the median of recent
// frames, measured, since it depends on the model, net size, engine, threads
// and whatever else shares the cores) is added to upstream's min and max.
static gboolean gst_pose_paf_query(GstBaseTransform *trans, GstPadDirection direction,
                                   GstQuery *query) {
  GstPosePafPrivate *priv = GST_POSE_PAF(trans)->priv;
  // A decoder's DRAIN query (before it reuses its buffers): every frame out.
  if (direction == GST_PAD_SINK && GST_QUERY_TYPE(query) == GST_QUERY_DRAIN && priv->pool)
    priv->frames.drain();
  if (direction != GST_PAD_SRC || GST_QUERY_TYPE(query) != GST_QUERY_LATENCY)
    return GST_BASE_TRANSFORM_CLASS(gst_pose_paf_parent_class)->query(trans, direction, query);
  if (!GST_BASE_TRANSFORM_CLASS(gst_pose_paf_parent_class)->query(trans, direction, query))
    return FALSE;
  gboolean live = FALSE;
  GstClockTime min = 0, max = GST_CLOCK_TIME_NONE;
  gst_query_parse_latency(query, &live, &min, &max);
  GstClockTime own = 0;
  {
    std::lock_guard<std::mutex> g(priv->lock);
    own = priv->reported_latency = priv->latency.value();
    priv->latency_announce.reported(static_cast<double>(own) / GST_MSECOND);
  }
  GST_DEBUG_OBJECT(trans,
                   "latency: upstream min %" GST_TIME_FORMAT " + inference %" GST_TIME_FORMAT,
                   GST_TIME_ARGS(min), GST_TIME_ARGS(own));
  gst_query_set_latency(query, live, min + own, GST_CLOCK_TIME_IS_VALID(max) ? max + own : max);
  return TRUE;
}

// After an inference: the estimate takes the frame; when it has left the
// band around the value last reported (or announced) for long enough
// (pose::LatencyHysteresis: up 25 % and 2 ms, or down to 60 %, for 5 frames
// in a row, at most once per 30 frames), a LATENCY message asks the pipeline
// to query again. Not more often: each query redistributes the latency of a
// live pipeline, and an application may not answer at all.
static void update_latency(GstPosePaf *self, GstClockTime frame_time) {
  GstPosePafPrivate *priv = self->priv;
  bool changed = false;
  {
    std::lock_guard<std::mutex> g(priv->lock);
    priv->latency.add(frame_time);
    const GstClockTime now = priv->latency.value();
    changed = priv->latency_announce.update(static_cast<double>(now) / GST_MSECOND);
    if (changed) priv->reported_latency = now;
  }
  if (changed)
    gst_element_post_message(GST_ELEMENT(self), gst_message_new_latency(GST_OBJECT(self)));
}

// Unmaps on scope exit.
struct FrameMap {
  GstVideoFrame frame;
  bool mapped = false;
  ~FrameMap() {
    if (mapped) gst_video_frame_unmap(&frame);
  }
};

// The frame as the core's view of it (plane pointers and strides).
static bool frame_view_of(const GstVideoFrame &frame, pose::FrameView *view) {
  if (!pixel_format_of(GST_VIDEO_FRAME_FORMAT(&frame), &view->format)) return false;
  view->width = GST_VIDEO_FRAME_WIDTH(&frame);
  view->height = GST_VIDEO_FRAME_HEIGHT(&frame);
  for (guint p = 0; p < GST_VIDEO_FRAME_N_PLANES(&frame) && p < 3; ++p) {
    view->planes[p] = static_cast<const unsigned char *>(GST_VIDEO_FRAME_PLANE_DATA(&frame, p));
    view->strides[p] = static_cast<size_t>(GST_VIDEO_FRAME_PLANE_STRIDE(&frame, p));
  }
  return true;
}

// Maps the buffer read-only with the negotiated info and gives the core's
// view of it; on GST_FLOW_OK the caller unmaps `frame`, on anything else it
// is not mapped and the element error is posted.
static GstFlowReturn map_frame(GstPosePaf *self, GstBuffer *buf, GstVideoFrame *frame,
                               pose::FrameView *view) {
  if (!gst_video_frame_map(
          frame, &self->priv->info, buf,
          static_cast<GstMapFlags>(GST_MAP_READ | GST_VIDEO_FRAME_MAP_FLAG_NO_REF))) {
    GST_ELEMENT_ERROR(
        self, STREAM, FAILED, ("Could not map video frame"),
        ("buffer of %" G_GSIZE_FORMAT " bytes does not fit the caps", gst_buffer_get_size(buf)));
    return GST_FLOW_ERROR;
  }
  if (!frame_view_of(*frame, view)) {
    gst_video_frame_unmap(frame);
    GST_ELEMENT_ERROR(self, CORE, NEGOTIATION, ("Unsupported pixel format"), (nullptr));
    return GST_FLOW_NOT_NEGOTIATED;
  }
  return GST_FLOW_OK;
}

static void keep_result(GstPosePaf *self, const pose::RunResult &result, guint64 index,
                        GstClockTime took, GstClockTime forward);

// Runs the network on the frame and keeps its tensor as the last one.
static GstFlowReturn infer(GstPosePaf *self, GstBuffer *buf, guint64 index) {
  GstPosePafPrivate *priv = self->priv;
  FrameMap map;
  pose::FrameView view;
  const GstFlowReturn mapped = map_frame(self, buf, &map.frame, &view);
  if (mapped != GST_FLOW_OK) return mapped;
  map.mapped = true;
  std::string error;
  pose::RunResult result;
  const auto t0 = std::chrono::steady_clock::now();
  bool ok = false;
  try {
    ok = priv->runner->run(view, &result, &error);
  } catch (const std::exception &e) {
    error = e.what();
  }
  if (!ok) {
    GST_ELEMENT_ERROR(self, STREAM, FAILED, ("Pose network failed on a frame"),
                      ("%s", error.c_str()));
    return GST_FLOW_ERROR;
  }
  const GstClockTime took = elapsed_since(t0);
  keep_result(self, result, index, took, took);
  return GST_FLOW_OK;
}

// The tensor of frame `index` becomes the last one (what the frames that do
// not run carry), and its time goes into the latency estimate.
static void keep_result(GstPosePaf *self, const pose::RunResult &result, guint64 index,
                        GstClockTime took, GstClockTime forward) {
  GstPosePafPrivate *priv = self->priv;
  // The GBytes owns a header of the result matrix, so the tensor is shared
  // by every meta that refers to it without another copy.
  auto *keep = new cv::Mat(result.tensor);
  GBytes *bytes = g_bytes_new_with_free_func(
      keep->data, keep->total() * keep->elemSize(),
      [](gpointer p) { delete static_cast<cv::Mat *>(p); }, keep);
  priv->clear_last();
  priv->last_bytes = bytes;
  priv->last = result;  // shares the matrix data with *keep
  priv->last_source_frame = index;
  {
    std::lock_guard<std::mutex> g(priv->lock);
    priv->inference_ms = static_cast<double>(took) / GST_MSECOND;
    ++priv->frames_inferred;
    priv->forward_ms.add(static_cast<double>(forward) / GST_MSECOND);
  }
  update_latency(self, took);
}

// The last tensor as this buffer's meta (stale when this frame did not run).
static GstFlowReturn attach_meta(GstPosePaf *self, GstBuffer *buf, GstPoseModelType type,
                                 bool stale) {
  GstPosePafPrivate *priv = self->priv;
  const cv::Mat &t = priv->last.tensor;
  GstPoseTensorMeta *meta =
      gst_buffer_add_pose_tensor_meta(buf, priv->last_bytes, type, t.size[0], t.size[1], t.size[2]);
  if (!meta) {
    GST_ELEMENT_ERROR(self, STREAM, FAILED, ("Could not attach the pose tensor"), (nullptr));
    return GST_FLOW_ERROR;
  }
  const pose::CellTransform &tr = priv->last.transform;
  const pose::NetGeometry &g = priv->last.geometry;
  meta->scale_x = tr.scale_x;
  meta->offset_x = tr.offset_x;
  meta->scale_y = tr.scale_y;
  meta->offset_y = tr.offset_y;
  meta->frame_width = static_cast<guint>(g.frame_width);
  meta->frame_height = static_cast<guint>(g.frame_height);
  meta->net_width = static_cast<guint>(g.net_width);
  meta->net_height = static_cast<guint>(g.net_height);
  meta->stride = priv->last.stride;
  meta->stale = stale;
  meta->source_frame = priv->last_source_frame;
  return GST_FLOW_OK;
}

// inference-interval: whether frame `index` runs the network (the first one
// after start, a seek, a segment or caps always does).
static bool runs_network(GstPosePafPrivate *priv, guint64 index, guint interval) {
  const bool run = !priv->ran_any || interval <= 1 || index - priv->last_run_index >= interval;
  if (run) {
    priv->ran_any = true;
    priv->last_run_index = index;
  }
  return run;
}

// What every frame needs before it is processed: a network and caps, the
// current interval and skeleton, and (once per start) the parser thresholds
// event ahead of the first frame.
static GstFlowReturn prepare_frame(GstPosePaf *self, guint *interval, GstPoseModelType *type) {
  GstPosePafPrivate *priv = self->priv;
  if (!priv->active_runner() || !priv->have_info) {
    GST_ELEMENT_ERROR(self, CORE, NEGOTIATION, ("Not negotiated"),
                      ("no caps or model before data"));
    return GST_FLOW_NOT_NEGOTIATED;
  }
  {
    std::lock_guard<std::mutex> g(priv->lock);
    *interval = priv->settings.inference_interval;
    *type = priv->active_model_type;
  }
  if (!priv->parse_defaults_sent) {
    priv->parse_defaults_sent = true;
    gst_pad_push_event(GST_BASE_TRANSFORM_SRC_PAD(GST_BASE_TRANSFORM(self)),
                       gst_pose_parse_defaults_event_new(priv->parse_defaults, *type));
  }
  return GST_FLOW_OK;
}

// Counts the frames that reach posepaf, and those the base class drops as
// late (QoS) before anything else sees them.
static GstFlowReturn gst_pose_paf_submit_input_buffer(GstBaseTransform *trans, gboolean discont,
                                                      GstBuffer *input) {
  GstPosePafPrivate *priv = GST_POSE_PAF(trans)->priv;
  {
    std::lock_guard<std::mutex> g(priv->lock);
    ++priv->frames_in;
  }
  const GstFlowReturn ret = GST_BASE_TRANSFORM_CLASS(gst_pose_paf_parent_class)
                                ->submit_input_buffer(trans, discont, input);
  if (ret == GST_BASE_TRANSFORM_FLOW_DROPPED || (ret == GST_FLOW_OK && !trans->queued_buf)) {
    std::lock_guard<std::mutex> g(priv->lock);
    ++priv->dropped_qos;
  }
  return ret;
}

static GstFlowReturn gst_pose_paf_transform_ip(GstBaseTransform *trans, GstBuffer *buf) {
  GstPosePaf *self = GST_POSE_PAF(trans);
  GstPosePafPrivate *priv = self->priv;
  guint interval;
  GstPoseModelType type;
  const GstFlowReturn prepared = prepare_frame(self, &interval, &type);
  if (prepared != GST_FLOW_OK) return prepared;
  const guint64 index = priv->frame_index++;
  const bool run = runs_network(priv, index, interval);
  if (run) {
    const GstFlowReturn ret = infer(self, buf, index);
    if (ret != GST_FLOW_OK) return ret;
  }
  const GstFlowReturn ret = attach_meta(self, buf, type, !run);
  if (ret == GST_FLOW_OK) priv->count_processed();
  return ret;
}

/* --- Frames in parallel (parallel-frames > 1) ----------------------------
 *
 * The upstream thread maps each frame and hands it to the pool
 * (generate_output, at most frames_in_flight of them waiting); priv->frames
 * (posepaf_frame_queue.h) pushes them in order from the source pad's task,
 * finishing each with finish_output_frame. */

// A live frame in a shared instance is dropped when a newer frame of its
// stream arrives before a worker took it, or when it has waited this long.
static constexpr auto kLiveMaxWait = std::chrono::seconds(1);

// Shared instance: this element's stream, opened at its first frame, when
// it is known whether upstream is live (a live stream keeps one frame waiting:
// the newest).
static void open_stream(GstPosePaf *self) {
  GstPosePafPrivate *priv = self->priv;
  if (!priv->shared || priv->stream) return;
  GstQuery *q = gst_query_new_latency();
  gboolean live = FALSE;
  if (gst_pad_peer_query(GST_BASE_TRANSFORM_SINK_PAD(GST_BASE_TRANSFORM(self)), q))
    gst_query_parse_latency(q, &live, nullptr, nullptr);
  gst_query_unref(q);
  priv->live = live;
  pose::InferencePool::StreamOptions options;
  options.max_waiting = live ? 1 : 0;
  priv->stream = priv->pool->open_stream(options);
  GST_INFO_OBJECT(self, "stream %" G_GUINT64_FORMAT " of instance '%s' (%s)",
                  static_cast<guint64>(priv->stream), priv->snapshot().instance.c_str(),
                  live ? "live: the newest frame waits, older ones are dropped" : "not live");
}

// Frames this element may have between submit and push before the upstream
// thread waits: one per worker; a live stream in a shared instance gets room
// for the frames its queue drops (they are dropped, not waited for).
static size_t frames_in_flight(GstPosePafPrivate *priv) {
  const size_t workers = priv->pool->workers();
  return priv->stream && priv->live ? 2 * workers + 2 : workers;
}

static GstFlowReturn gst_pose_paf_generate_output(GstBaseTransform *trans, GstBuffer **outbuf) {
  GstPosePaf *self = GST_POSE_PAF(trans);
  GstPosePafPrivate *priv = self->priv;
  if (!priv->pool)
    return GST_BASE_TRANSFORM_CLASS(gst_pose_paf_parent_class)->generate_output(trans, outbuf);
  *outbuf = nullptr;
  GstBuffer *in = trans->queued_buf;
  trans->queued_buf = nullptr;
  if (!in) return GST_FLOW_OK;
  guint interval;
  GstPoseModelType type;
  const GstFlowReturn prepared = prepare_frame(self, &interval, &type);
  if (prepared != GST_FLOW_OK) {
    gst_buffer_unref(in);
    return prepared;
  }
  open_stream(self);
  // Room for one more: with every worker taken the upstream thread waits here.
  const GstFlowReturn room = priv->frames.wait_for_room(frames_in_flight(priv));
  if (room != GST_FLOW_OK) {
    gst_buffer_unref(in);
    return room;
  }
  auto p = std::make_unique<PosePafPendingFrame>();
  p->buffer = gst_buffer_make_writable(in);
  p->index = priv->frame_index++;
  p->type = type;
  if (runs_network(priv, p->index, interval)) {
    pose::FrameView view;
    const GstFlowReturn mapped = map_frame(self, p->buffer, &p->frame, &view);
    if (mapped != GST_FLOW_OK) return mapped;
    p->mapped = true;
    if (!priv->stream)
      p->job = priv->pool->submit(view);
    else if (priv->live)
      p->job =
          priv->pool->submit(priv->stream, view, pose::InferencePool::Clock::now() + kLiveMaxWait);
    else
      p->job = priv->pool->submit(priv->stream, view);
  }
  priv->frames.add(std::move(p));
  return GST_FLOW_OK;
}

// The frame's tensor (its own once its job is done, else the last one) as
// its meta, the buffer ready to push; an inference error is an element error.
static GstFlowReturn finish_frame(GstPosePaf *self, PosePafPendingFrame *p) {
  GstPosePafPrivate *priv = self->priv;
  if (p->job.valid()) {
    const pose::InferencePool::Outcome &o = p->job.get();
    if (o.cancelled) return GST_FLOW_FLUSHING;  // a flush or stop took it
    if (o.dropped) {
      GST_DEBUG_OBJECT(self, "frame %" G_GUINT64_FORMAT " %s", p->index, o.error.c_str());
      return GST_BASE_TRANSFORM_FLOW_DROPPED;
    }
    if (!o.ok) {
      GST_ELEMENT_ERROR(self, STREAM, FAILED, ("Pose network failed on a frame"),
                        ("%s", o.error.c_str()));
      return GST_FLOW_ERROR;
    }
    keep_result(self, o.result, p->index, static_cast<GstClockTime>(o.took.count()),
                static_cast<GstClockTime>(o.forward.count()));
  }
  // A frame skipped by inference-interval after a dropped one, with no
  // tensor before it: dropped too.
  if (!priv->last_bytes && priv->stream) return GST_BASE_TRANSFORM_FLOW_DROPPED;
  if (!priv->last_bytes) {  // cannot happen: the first frame of a stretch runs
    GST_ELEMENT_ERROR(self, STREAM, FAILED, ("No pose tensor for a frame"), (nullptr));
    return GST_FLOW_ERROR;
  }
  p->unmap();
  return attach_meta(self, p->buffer, p->type, !p->job.valid());
}

// A frame the shared instance dropped (live: replaced by a newer one, or past
// its deadline): counted, and a QoS message as for a frame late at a sink.
static void post_dropped(GstPosePaf *self, GstBuffer *buf) {
  GstPosePafPrivate *priv = self->priv;
  GstBaseTransform *trans = GST_BASE_TRANSFORM(self);
  guint64 processed, dropped;
  {
    std::lock_guard<std::mutex> g(priv->lock);
    ++priv->dropped_deadline;
    processed = priv->frames_processed;
    dropped = priv->dropped_deadline + priv->dropped_qos;
  }
  const GstClockTime ts = GST_BUFFER_PTS(buf);
  const GstClockTime running = gst_segment_to_running_time(&trans->segment, GST_FORMAT_TIME, ts);
  const GstClockTime stream_time = gst_segment_to_stream_time(&trans->segment, GST_FORMAT_TIME, ts);
  GstMessage *m = gst_message_new_qos(GST_OBJECT(self), priv->live, running, stream_time, ts,
                                      GST_BUFFER_DURATION(buf));
  gst_message_set_qos_stats(m, GST_FORMAT_BUFFERS, processed, dropped);
  gst_element_post_message(GST_ELEMENT(self), m);
}

// What the output task does with each frame (PosePafFrameQueue::Finish):
// finished and counted, ready to push; a dropped one posted as QoS.
static GstFlowReturn finish_output_frame(GstPosePaf *self, PosePafPendingFrame *p) {
  const GstFlowReturn ret = finish_frame(self, p);
  if (ret == GST_BASE_TRANSFORM_FLOW_DROPPED)
    post_dropped(self, p->buffer);
  else if (ret == GST_FLOW_OK)
    self->priv->count_processed();
  return ret;
}

static GstStateChangeReturn gst_pose_paf_change_state(GstElement *element,
                                                      GstStateChange transition) {
  GstPosePaf *self = GST_POSE_PAF(element);
  if (transition == GST_STATE_CHANGE_PAUSED_TO_READY) {
    // Before the pads deactivate: the output task must not be waiting for
    // frames while its pad's stream lock is taken.
    self->priv->frames.stop_output();
  }
  return GST_ELEMENT_CLASS(gst_pose_paf_parent_class)->change_state(element, transition);
}

static gboolean gst_pose_paf_stop(GstBaseTransform *trans) {
  GstPosePafPrivate *priv = GST_POSE_PAF(trans)->priv;
  // A shared instance's other streams go on: only this element's frames are
  // cancelled, and the network is freed with its last element.
  if (priv->pool && priv->stream) priv->pool->cancel_waiting(priv->stream);
  // change_state stopped the output task already; stopped again here in case
  // a frame that was being submitted then started it anew.
  priv->frames.stop_output();
  priv->frames.discard();
  priv->release_network();
  priv->forget_last();
  priv->last = pose::RunResult();
  priv->have_info = false;
  std::lock_guard<std::mutex> g(priv->lock);
  priv->running = false;
  priv->stats_pool.reset();
  return TRUE;
}

/* --- GObject ------------------------------------------------------------ */

static void gst_pose_paf_set_property(GObject *object, guint prop_id, const GValue *value,
                                      GParamSpec *pspec) {
  GstPosePaf *self = GST_POSE_PAF(object);
  GstPosePafPrivate *priv = self->priv;
  std::unique_lock<std::mutex> lock(priv->lock);
  if (pose_property_glue::refuse_while_running(GST_ELEMENT(self), pspec, priv->running, &lock))
    return;
  Settings &s = priv->settings;
  switch (prop_id) {
    case PROP_MODEL: {
      s.model = g_value_get_enum(value);
      s.preset = preset_of_model_value(s.model);
      if (s.preset) {
        // Empty when not installed: start() then says which file is missing.
        s.model_file = pose::find_model_file(s.preset->relative_path);
        s.model_config.clear();
      }
      break;
    }
    case PROP_MODEL_FILE: {
      const gchar *v = g_value_get_string(value);
      s.model_file = v ? v : "";
      s.model = GST_POSE_PAF_MODEL_CUSTOM;
      s.preset.reset();
      break;
    }
    case PROP_MODEL_CONFIG: {
      const gchar *v = g_value_get_string(value);
      s.model_config = v ? v : "";
      if (!s.model_config.empty()) {
        s.model = GST_POSE_PAF_MODEL_CUSTOM;
        s.preset.reset();
      }
      break;
    }
    case PROP_INPUT_QUANTIZATION:
      s.input_quantization = static_cast<GstPosePafInputQuantization>(g_value_get_enum(value));
      break;
    case PROP_MODEL_TYPE:
      s.model_type = static_cast<GstPosePafModelType>(g_value_get_enum(value));
      break;
    case PROP_NET_WIDTH:
      s.net_width = g_value_get_int(value);
      break;
    case PROP_NET_HEIGHT:
      s.net_height = g_value_get_int(value);
      s.net_height_set = true;
      break;
    case PROP_SCALE_NUMBER:
      s.scale_number = g_value_get_uint(value);
      s.scale_number_set = true;
      break;
    case PROP_SCALE_GAP:
      s.scale_gap = g_value_get_double(value);
      break;
    case PROP_DEVICE:
      if (!priv->warned_device_alias) {
        priv->warned_device_alias = true;
        GST_WARNING_OBJECT(self,
                           "property \"device\" is deprecated (one release): it is "
                           "dnn-target now, which takes the same values");
      }
      [[fallthrough]];
    case PROP_DNN_TARGET:
      s.device = static_cast<GstPosePafDevice>(g_value_get_enum(value));
      break;
    case PROP_THREADS:
      s.threads = g_value_get_int(value);
      break;
    case PROP_PARALLEL_FRAMES:
      s.parallel_frames = g_value_get_uint(value);
      break;
    case PROP_ENGINE:
      s.engine = static_cast<GstPosePafEngine>(g_value_get_enum(value));
      break;
    case PROP_PRECISION:
      s.precision = static_cast<GstPosePafPrecision>(g_value_get_enum(value));
      break;
    case PROP_INFERENCE_INTERVAL:
      s.inference_interval = g_value_get_uint(value);
      break;
    case PROP_RESIZE_MODE:
      s.resize_mode = static_cast<GstPosePafResizeMode>(g_value_get_enum(value));
      break;
    case PROP_PIXEL_SCALING:
      s.pixel_scaling = static_cast<GstPosePafPixelScaling>(g_value_get_enum(value));
      break;
    case PROP_INSTANCE: {
      const gchar *v = g_value_get_string(value);
      s.instance = v ? v : "";
      break;
    }
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
      break;
  }
}

// The `stats` property (docs/ELEMENTS.md, "posepaf statistics"). Under priv->lock.
static GstStructure *stats_of(GstPosePafPrivate *priv) {
  const pose::InferencePool *pool = priv->stats_pool.get();
  const guint workers = pool ? static_cast<guint>(pool->workers()) : (priv->running ? 1 : 0);
  const guint streams =
      priv->stats_pool && !priv->settings.instance.empty() ? priv->stats_pool->streams() : 0;
  return gst_structure_new(
      "application/x-posepaf-stats", "frames-in", G_TYPE_UINT64, priv->frames_in,
      "frames-processed", G_TYPE_UINT64, priv->frames_processed, "frames-inferred", G_TYPE_UINT64,
      priv->frames_inferred, "frames-dropped", G_TYPE_UINT64,
      priv->dropped_qos + priv->dropped_deadline, "frames-dropped-qos", G_TYPE_UINT64,
      priv->dropped_qos, "frames-dropped-deadline", G_TYPE_UINT64, priv->dropped_deadline,
      "inference-time-last", G_TYPE_DOUBLE, priv->inference_ms, "inference-time-p50", G_TYPE_DOUBLE,
      priv->forward_ms.quantile(0.5), "inference-time-p95", G_TYPE_DOUBLE,
      priv->forward_ms.quantile(0.95), "networks-loaded", G_TYPE_UINT, priv->networks_loaded,
      "workers", G_TYPE_UINT, workers, "instance", G_TYPE_STRING, priv->settings.instance.c_str(),
      "instance-creator", G_TYPE_STRING, priv->instance_creator.c_str(), "instance-streams",
      G_TYPE_UINT, streams, "instance-networks-made", G_TYPE_UINT,
      static_cast<guint>(pose::shared_networks().made()), nullptr);
}

static void gst_pose_paf_get_property(GObject *object, guint prop_id, GValue *value,
                                      GParamSpec *pspec) {
  GstPosePafPrivate *priv = GST_POSE_PAF(object)->priv;
  std::lock_guard<std::mutex> g(priv->lock);
  const Settings &s = priv->settings;
  switch (prop_id) {
    case PROP_MODEL:
      g_value_set_enum(value, s.model);
      break;
    case PROP_MODEL_FILE:
      g_value_set_string(value, s.model_file.c_str());
      break;
    case PROP_MODEL_CONFIG:
      g_value_set_string(value, s.model_config.c_str());
      break;
    case PROP_INPUT_QUANTIZATION:
      g_value_set_enum(value, s.input_quantization);
      break;
    case PROP_MODEL_TYPE:
      g_value_set_enum(value, s.model_type);
      break;
    case PROP_NET_WIDTH:
      g_value_set_int(value, s.net_width);
      break;
    case PROP_NET_HEIGHT:
      g_value_set_int(value, s.net_height);
      break;
    case PROP_SCALE_NUMBER:
      g_value_set_uint(value, s.scale_number);
      break;
    case PROP_SCALE_GAP:
      g_value_set_double(value, s.scale_gap);
      break;
    case PROP_DNN_TARGET:
    case PROP_DEVICE:
      g_value_set_enum(value, s.device);
      break;
    case PROP_THREADS:
      g_value_set_int(value, s.threads);
      break;
    case PROP_PARALLEL_FRAMES:
      g_value_set_uint(value, s.parallel_frames);
      break;
    case PROP_ENGINE:
      g_value_set_enum(value, s.engine);
      break;
    case PROP_PRECISION:
      g_value_set_enum(value, s.precision);
      break;
    case PROP_INFERENCE_INTERVAL:
      g_value_set_uint(value, s.inference_interval);
      break;
    case PROP_RESIZE_MODE:
      g_value_set_enum(value, s.resize_mode);
      break;
    case PROP_PIXEL_SCALING:
      g_value_set_enum(value, s.pixel_scaling);
      break;
    case PROP_OUTPUT_CHANNELS:
      g_value_set_uint(value, priv->output_channels);
      break;
    case PROP_ACTIVE_MODEL_TYPE:
      g_value_set_enum(value, priv->active_model_type);
      break;
    case PROP_INFERENCE_TIME:
      g_value_set_double(value, priv->inference_ms);
      break;
    case PROP_INSTANCE:
      g_value_set_string(value, s.instance.c_str());
      break;
    case PROP_STATS:
      g_value_take_boxed(value, stats_of(priv));
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
      break;
  }
}

static void gst_pose_paf_init(GstPosePaf *self) {
  self->priv = new GstPosePafPrivate(
      GST_BASE_TRANSFORM_SRC_PAD(GST_BASE_TRANSFORM(self)),
      [self](PosePafPendingFrame *p) { return finish_output_frame(self, p); });
  self->priv->settings.model_file = pose::default_model_path();
  gst_video_info_init(&self->priv->info);
  // In place and never passthrough: the buffer must be writable to carry the
  // meta; the frame data itself is only read.
  gst_base_transform_set_in_place(GST_BASE_TRANSFORM(self), TRUE);
  gst_base_transform_set_passthrough(GST_BASE_TRANSFORM(self), FALSE);
  // Live sources: frames that a syncing sink already reported late (QoS
  // events) are dropped before the network runs, as GstVideoFilter elements
  // do, so a slow network does not fall further and further behind. The base
  // class's `qos` property turns it off (every frame processed).
  gst_base_transform_set_qos_enabled(GST_BASE_TRANSFORM(self), TRUE);
}

static void gst_pose_paf_finalize(GObject *object) {
  GstPosePaf *self = GST_POSE_PAF(object);
  delete self->priv;
  self->priv = nullptr;
  G_OBJECT_CLASS(gst_pose_paf_parent_class)->finalize(object);
}

// What is loaded: the model by name or file, and how the file is read.
static void install_model_properties(GObjectClass *gobject_class) {
  g_object_class_install_property(
      gobject_class, PROP_MODEL,
      g_param_spec_enum(
          "model", "Model",
          "A model by name, resolved to a file that set-up installs (see model-file); "
          "custom = model-file as set",
          gst_pose_paf_model_get_type(), DEFAULT_MODEL, pose_property_glue::kReady));
  g_object_class_install_property(
      gobject_class, PROP_INPUT_QUANTIZATION,
      g_param_spec_enum(
          "input-quantization", "Input quantization",
          "TensorFlow Lite models with a uint8/int8 input: apply the file's input quantization, "
          "or ignore it and feed real pixel values (auto: the model preset's choice, else apply)",
          gst_pose_paf_input_quantization_get_type(), DEFAULT_INPUT_QUANTIZATION,
          pose_property_glue::kReady));
  g_object_class_install_property(
      gobject_class, PROP_MODEL_FILE,
      g_param_spec_string(
          "model-file", "Model file",
          "Network file: TensorFlow .pb, Caffe .caffemodel, ONNX .onnx, TensorFlow Lite .tflite or "
          "OpenVINO IR .xml "
          "(default: the file of model=default; setting it makes model custom)",
          nullptr, pose_property_glue::kReady));
  g_object_class_install_property(
      gobject_class, PROP_MODEL_CONFIG,
      g_param_spec_string(
          "model-config", "Model config",
          "Optional network description: Caffe .prototxt (found next to the .caffemodel if unset), "
          "TensorFlow .pbtxt text graph, or the .bin of an OpenVINO IR (found next to the .xml "
          "if unset)",
          DEFAULT_MODEL_CONFIG, pose_property_glue::kReady));
  g_object_class_install_property(
      gobject_class, PROP_MODEL_TYPE,
      g_param_spec_enum("model-type", "Model type",
                        "Skeleton of the output channels; auto infers it from the channel count",
                        gst_pose_paf_model_type_get_type(), DEFAULT_MODEL_TYPE,
                        pose_property_glue::kReady));
}

// How the network runs: its input, target, engine, threads and frame rate.
static void install_network_properties(GObjectClass *gobject_class) {
  g_object_class_install_property(
      gobject_class, PROP_NET_WIDTH,
      g_param_spec_int(
          "net-width", "Network width",
          "Network input width, a multiple of 16, or -1 to keep the frame's aspect ratio", -1,
          pose::kMaxNetSide, DEFAULT_NET_WIDTH, pose_property_glue::kReady));
  g_object_class_install_property(
      gobject_class, PROP_NET_HEIGHT,
      g_param_spec_int(
          "net-height", "Network height",
          "Network input height, a multiple of 16 (8 for OpenVINO IR); model=accurate runs at "
          "its own 544 unless this is set",
          16, pose::kMaxNetSide, DEFAULT_NET_HEIGHT, pose_property_glue::kReady));
  g_object_class_install_property(
      gobject_class, PROP_SCALE_NUMBER,
      g_param_spec_uint(
          "scale-number", "Scale number",
          "Number of scales averaged (OpenPose --scale_number); each costs a forward; "
          "model=accurate runs 2 unless this is set",
          1, 8, DEFAULT_SCALE_NUMBER, pose_property_glue::kReady));
  g_object_class_install_property(
      gobject_class, PROP_SCALE_GAP,
      g_param_spec_double("scale-gap", "Scale gap",
                          "Scale i is 1 - i * scale-gap (OpenPose --scale_gap)", 0.01, 0.99,
                          DEFAULT_SCALE_GAP, pose_property_glue::kReady));
  g_object_class_install_property(
      gobject_class, PROP_DNN_TARGET,
      g_param_spec_enum(
          "dnn-target", "DNN target",
          "OpenCV DNN target: cpu, or opencl (OpenCV's OpenCL backend: worth it on a GPU; on a "
          "CPU OpenCL device such as PoCL it is several times slower than cpu)",
          gst_pose_paf_device_get_type(), DEFAULT_DEVICE, pose_property_glue::kReady));
  // The old name, for one release: poseparse's `device` is another thing (where
  // the parse runs), so posepaf's OpenCV target has a name of its own.
  g_object_class_install_property(
      gobject_class, PROP_DEVICE,
      g_param_spec_enum(
          "device", "Device (deprecated)",
          "Deprecated alias of dnn-target (the same value), kept for one release: use dnn-target",
          gst_pose_paf_device_get_type(), DEFAULT_DEVICE,
          static_cast<GParamFlags>(pose_property_glue::kReady | G_PARAM_DEPRECATED)));
  g_object_class_install_property(
      gobject_class, PROP_THREADS,
      g_param_spec_int(
          "threads", "Threads",
          "Worker threads (0 = the engine's default, one per core). oneDNN: per element. "
          "OpenCV DNN: process-global, it also affects other OpenCV users in the process",
          0, 256, DEFAULT_THREADS, pose_property_glue::kReady));
  g_object_class_install_property(
      gobject_class, PROP_PARALLEL_FRAMES,
      g_param_spec_uint(
          "parallel-frames", "Parallel frames",
          "Frames the network runs on at once, each on its own network instance and thread(s) "
          "(threads each; with threads=0 the cores are shared out), pushed in order from "
          "posepaf's own streaming thread. More throughput on a few cores, at one frame "
          "more of latency. 1: one frame at a time, in the upstream thread. 0 (auto): 2 for "
          "oneDNN on the CPU with 2 or more cores and threads=0, else 1",
          0, MAX_PARALLEL_FRAMES, DEFAULT_PARALLEL_FRAMES, pose_property_glue::kReady));
  g_object_class_install_property(
      gobject_class, PROP_ENGINE,
      g_param_spec_enum(
          "engine", "Engine",
          "Inference engine: auto picks oneDNN when it can run the model (TensorFlow .pb, TFLite, "
          "OpenVINO IR), else OpenCV DNN; the choice and the reason are in the debug log "
          "(GST_DEBUG=posepaf:4)",
          gst_pose_paf_engine_get_type(), DEFAULT_ENGINE, pose_property_glue::kReady));
  g_object_class_install_property(
      gobject_class, PROP_PRECISION,
      g_param_spec_enum(
          "precision", "Precision",
          "Arithmetic of the oneDNN engine (auto: int8 for the INT8 OpenVINO IR, fp32 otherwise; "
          "OpenCV DNN runs fp32)",
          gst_pose_paf_precision_get_type(), DEFAULT_PRECISION, pose_property_glue::kReady));
  g_object_class_install_property(
      gobject_class, PROP_INFERENCE_INTERVAL,
      g_param_spec_uint(
          "inference-interval", "Inference interval",
          "Run the network on every N-th frame; frames in between carry the last tensor marked "
          "stale",
          1, G_MAXUINT, DEFAULT_INFERENCE_INTERVAL, pose_property_glue::kPlaying));
  g_object_class_install_property(
      gobject_class, PROP_RESIZE_MODE,
      g_param_spec_enum(
          "resize-mode", "Resize mode",
          "How frames are fitted into the network input (auto: stretch for TensorFlow/TFLite, "
          "top-left letterbox for Caffe/ONNX)",
          gst_pose_paf_resize_mode_get_type(), DEFAULT_RESIZE_MODE, pose_property_glue::kReady));
  g_object_class_install_property(
      gobject_class, PROP_PIXEL_SCALING,
      g_param_spec_enum(
          "pixel-scaling", "Pixel scaling",
          "Input value range (auto: raw 0..255 for TensorFlow/TFLite, x/256-0.5 for Caffe/ONNX)",
          gst_pose_paf_pixel_scaling_get_type(), DEFAULT_PIXEL_SCALING,
          pose_property_glue::kReady));
}

// What the element reports, and the shared instance.
static void install_status_properties(GObjectClass *gobject_class) {
  g_object_class_install_property(
      gobject_class, PROP_OUTPUT_CHANNELS,
      g_param_spec_uint("output-channels", "Output channels",
                        "Channels of the loaded model's output (0 before it is loaded)", 0,
                        G_MAXUINT, 0, pose_property_glue::kReadOnly));
  g_object_class_install_property(
      gobject_class, PROP_ACTIVE_MODEL_TYPE,
      g_param_spec_enum("active-model-type", "Active model type",
                        "The skeleton in use (model-type, or what auto inferred)",
                        GST_POSE_TYPE_MODEL_TYPE, GST_POSE_MODEL_TYPE_COCO_18,
                        pose_property_glue::kReadOnly));
  g_object_class_install_property(
      gobject_class, PROP_INFERENCE_TIME,
      g_param_spec_double("inference-time", "Inference time",
                          "Milliseconds of the last preprocess + forward (+ merge)", 0.0,
                          G_MAXDOUBLE, 0.0, pose_property_glue::kReadOnly));
  g_object_class_install_property(
      gobject_class, PROP_INSTANCE,
      g_param_spec_string(
          "instance", "Instance",
          "Share one loaded network and one inference pool with every posepaf of the process "
          "that has the same name (empty: this element's own). The first element's model "
          "settings define it; an element whose settings differ fails to start, naming both. "
          "Frames of the elements are taken in turn; a live stream's frame waits at most 1 s "
          "and only its newest frame waits (older ones are dropped, counted and posted as QoS)",
          "", pose_property_glue::kReady));
  g_object_class_install_property(
      gobject_class, PROP_STATS,
      g_param_spec_boxed(
          "stats", "Statistics",
          "Counters since start: frames-in, frames-processed, frames-inferred, frames-dropped "
          "(-qos, -deadline), inference-time-last/-p50/-p95 (ms, the forward alone, last 128 "
          "frames), networks-loaded (1 if this element loaded its network), workers, instance, "
          "instance-creator, instance-streams, instance-networks-made (docs/ELEMENTS.md)",
          GST_TYPE_STRUCTURE, pose_property_glue::kReadOnly));
}

static void gst_pose_paf_class_init(GstPosePafClass *klass) {
  GObjectClass *gobject_class = G_OBJECT_CLASS(klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS(klass);

  GST_DEBUG_CATEGORY_INIT(gst_pose_paf_debug, "posepaf", 0, "PAF pose network");

  gobject_class->set_property = gst_pose_paf_set_property;
  gobject_class->get_property = gst_pose_paf_get_property;
  gobject_class->finalize = gst_pose_paf_finalize;

  install_model_properties(gobject_class);
  install_network_properties(gobject_class);
  install_status_properties(gobject_class);

  gst_element_class_set_static_metadata(
      element_class, "PAF pose network", "Filter/Analyzer/Video",
      "Runs an OpenPose-style Part Affinity Field network and attaches its output tensor",
      "gst-pose developers");
  gst_element_class_add_static_pad_template(element_class, &sink_template);
  gst_element_class_add_static_pad_template(element_class, &src_template);

  trans_class->start = GST_DEBUG_FUNCPTR(gst_pose_paf_start);
  trans_class->set_caps = GST_DEBUG_FUNCPTR(gst_pose_paf_set_caps);
  trans_class->sink_event = GST_DEBUG_FUNCPTR(gst_pose_paf_sink_event);
  trans_class->query = GST_DEBUG_FUNCPTR(gst_pose_paf_query);
  trans_class->transform_ip = GST_DEBUG_FUNCPTR(gst_pose_paf_transform_ip);
  trans_class->submit_input_buffer = GST_DEBUG_FUNCPTR(gst_pose_paf_submit_input_buffer);
  trans_class->generate_output = GST_DEBUG_FUNCPTR(gst_pose_paf_generate_output);
  element_class->change_state = GST_DEBUG_FUNCPTR(gst_pose_paf_change_state);
  trans_class->stop = GST_DEBUG_FUNCPTR(gst_pose_paf_stop);
  trans_class->passthrough_on_same_caps = FALSE;
  trans_class->transform_ip_on_passthrough = FALSE;

  pose_property_glue::mark_plugin_api(
      {gst_pose_paf_model_get_type(), gst_pose_paf_input_quantization_get_type(),
       gst_pose_paf_model_type_get_type(), gst_pose_paf_device_get_type(),
       gst_pose_paf_resize_mode_get_type(), gst_pose_paf_pixel_scaling_get_type()});
}
