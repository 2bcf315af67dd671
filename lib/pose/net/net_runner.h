// Running a PAF network: the settings checked once, the engine picked by
// net::select_engine (engine.h), then per frame preprocessing, the engine's
// forward and the multi-scale merge. No GStreamer types.
#pragma once

#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pose/geometry.h"
#include "pose/net/model_presets.h"
#include "pose/models.h"
#include "pose/net/multiscale.h"
#include "pose/net/graph.h"
#include "pose/net/engine.h"
#include "pose/net/import.h"
#include "pose/net/onednn_engine.h"
#include "pose/net/preprocess.h"

namespace pose {

using net::ModelFormat;
enum class DnnDevice { kCpu, kOpenCL };

// The preprocessing each family was trained with: TF and TFLite graphs from
// tf-pose-estimation take raw BGR (tf_pose_input_spec); Caffe and ONNX
// OpenPose models take x/256 - 0.5 letterboxed (openpose_input_spec). OpenVINO
// IR models carry their preprocessing in the graph (the Open Model Zoo's
// convert the raw BGR 0..255 input themselves): raw BGR, stretched.
InputSpec default_input_spec(ModelFormat format);
// The multiple the net input sizes must be of: 8 for OpenVINO IR (the Open
// Model Zoo's Lightweight OpenPose runs at 456x256), 16 for the others.
int net_size_multiple(ModelFormat format);

// How a model file is read (net::ImportOptions: tflite_real_input,
// emulate_quantization).
using LoadOptions = net::ImportOptions;
using net::engine_choice_name;
using net::EngineChoice;
// Why create() failed (net::EngineFailure), for callers that report failures
// by kind (posepaf turns them into GStreamer error codes and user messages);
// the sentence is in *error.
using CreateFailure = net::EngineFailure;

// Everything NetRunner::create() needs: the model and the settings.
struct RunnerConfig {
  // The model: a file (model_format() reads its extension, the importers or
  // OpenCV's readers read it) or a Graph already in memory.
  std::string model_file;
  std::string model_config;  // Caffe .prototxt, OpenVINO .bin, TF .pbtxt; usually empty
  LoadOptions load;
  std::shared_ptr<const net::Graph> graph;  // set instead of model_file

  int net_width = 432;  // -1: keep the frame's aspect ratio (multiple of size_multiple)
  int net_height = 368;
  int size_multiple = 16;  // net sizes must be multiples of it (net_size_multiple())
  int scale_number = 1;
  double scale_gap = 0.25;
  DnnDevice device = DnnDevice::kCpu;
  InputSpec input = tf_pose_input_spec();
  EngineChoice engine = EngineChoice::kAuto;
  // kAuto: what the model was quantized for (net::auto_precision), fp32 on
  // OpenCV DNN. bf16/int8 need the oneDNN engine.
  net::Precision precision = net::Precision::kAuto;
  // Worker threads of the oneDNN engine (OpenMP, per calling thread); 0 leaves
  // the default (one per core, or the cores shared between parallel frames).
  // OpenCV DNN's count is process-global (cv::setNumThreads, set by the caller).
  int threads = 0;
  // Frames in parallel (NetRunner::parallel_frames(), InferencePool): 1, one
  // frame at a time on every core (threads); 0 decides from the chosen engine
  // (net::engine_wants_parallel_frames: posepaf's parallel-frames=0); more
  // shares the cores between that many workers when threads is 0.
  int parallel_frames = 1;
  int cores = 0;  // shared between parallel frames; 0: the machine's
};

// The settings for a model file: its format read once, the size multiple and
// input preprocessing of that format (net_size_multiple, default_input_spec).
RunnerConfig runner_config_for(const std::string &model_file, const std::string &model_config = "");

// --- The network input size ------------------------------------------------
//
// The one place `net-width=-1` is resolved. Every caller asks net_input_size()
// with the frame it has: the real frame once it is known (run(), posepaf's
// caps negotiation), else kStandInFrame.

// The frame assumed where the net size is needed before any frame is known:
// validating the settings at start, the start-up probe forward, and the first
// oneDNN compilation. 4:3, the shape of VGA cameras and of most COCO images;
// with net_width == -1 the real frame replaces it as soon as it is known (a
// different size gets its own network instance), so it only decides which
// instance is built first, never what a frame's tensor is.
inline const cv::Size kStandInFrame{640, 480};

// config.net_width x config.net_height, or with net_width == -1 the frame's
// aspect ratio at net_height, the width rounded to config.size_multiple
// (resolve_net_size()). Returns nullopt and sets *error for sizes that are not
// multiples of it or over kMaxNetSide, and for a size whose scale levels
// (scale_number, scale_gap) would not all be usable inputs (scale_levels()).
std::optional<cv::Size> net_input_size(const RunnerConfig &config, cv::Size frame,
                                       std::string *error);

// The settings checks create() makes before loading anything: the net size
// (at kStandInFrame) and the scale levels it gives. For callers that want to
// report bad settings before they look at the model file.
bool check_runner_config(const RunnerConfig &config, std::string *error);

// --- OpenCL and the environment ----------------------------------------------

// Environment variables OpenCV reads once, when it first initialises OpenCL,
// that DnnDevice::kOpenCL needs where the only OpenCL device is a CPU (PoCL):
// OPENCV_OPENCL_DEVICE=:CPU:0 (OpenCV does not pick a CPU device by itself)
// and OPENCV_DNN_OPENCL_ALLOW_ALL_DEVICES=1 (without it OpenCV DNN silently
// falls back to its CPU target on a non-GPU device). The core never sets
// them: the environment belongs to the program, which sets them (without
// overriding values the user gave) before its first kOpenCL runner, as
// posepaf does for device=opencl.
struct EnvironmentDefault {
  const char *name;
  const char *value;
};
const std::vector<EnvironmentDefault> &opencl_environment_defaults();

struct RunResult {
  cv::Mat tensor;           // C x H x W CV_32F, continuous, owned (not aliased by the runner)
  NetGeometry geometry;     // of the first (base) scale
  CellTransform transform;  // cell of `tensor` -> frame pixel
  float stride = 8.0f;      // net-input pixels per output cell
};

// Preprocessing, the forward of the engine select_engine() chose, and the
// merge over scales. One engine instance per input size (engine.h): one per
// scale for multi-scale, and a new one when the frame size changes with
// net-width=-1.
class NetRunner {
 public:
  // The one way in: validates the settings (check_runner_config), then picks
  // the engine and reads the model (net::select_engine; the first engine is
  // made now, for the net size at kStandInFrame, so anything it cannot take
  // fails here). For DnnDevice::kOpenCL it fails when OpenCV finds no OpenCL
  // device (see opencl_environment_defaults()). engine kAuto falls back to
  // OpenCV DNN (why: engine_note()), except for an explicit precision kInt8,
  // which is never quietly run as float. *failure (optional) says which check
  // failed.
  static std::unique_ptr<NetRunner> create(const RunnerConfig &config, std::string *error,
                                           CreateFailure *failure = nullptr);

  // Another runner of the same network and settings, for another thread
  // (InferencePool): it shares this one's model (the Graph or the files) and
  // makes its engine on its first frame, at that frame's size.
  std::unique_ptr<NetRunner> another(std::string *error) const;

  // The engine in use.
  net::EngineKind engine_kind() const { return kind_; }
  const char *engine_name() const { return net::engine_kind_name(kind_); }
  // The precision in use (kFp32 on OpenCV DNN).
  net::Precision precision() const { return precision_; }
  // Frames the engine wants in parallel (config.parallel_frames, or decided
  // from the engine), each worker a runner from another() with threads()
  // threads.
  int parallel_frames() const { return parallel_frames_; }
  int threads() const { return threads_; }
  // For logs: the engine, its precision and threads ("oneDNN 2.6.3 fp32, 2
  // threads, ..." or "OpenCV DNN 4.6.0 fp32, CPU target, 2 threads").
  std::string engine_description() const;
  // Why this engine or precision (empty when it is what was asked for).
  const std::string &engine_note() const { return engine_note_; }

  // Runs one forward on a mid-grey frame of the given size (kStandInFrame
  // when none is given) and returns the output channel count (checks that the
  // model and its config fit together).
  std::optional<int> probe(int frame_width, int frame_height, std::string *error);
  std::optional<int> probe(std::string *error) {
    return probe(kStandInFrame.width, kStandInFrame.height, error);
  }

  // Preprocess + forward (+ merge over scales). Buffers are reused.
  bool run(const FrameView &frame, RunResult *result, std::string *error);

  const RunnerConfig &config() const { return config_; }

 private:
  friend struct NetRunnerTestAccess;  // tests/net/net_test_hooks.h
  struct Instance {
    int width = 0, height = 0;
    std::unique_ptr<net::Engine> engine;
  };
  static constexpr size_t kMaxInstances = 8;

  NetRunner() = default;
  Instance *instance_for(int width, int height, std::string *error);

  RunnerConfig config_;
  net::EngineKind kind_ = net::EngineKind::kOpenCv;
  net::EngineFactory make_engine_;  // shared by another()'s runners
  net::Precision precision_ = net::Precision::kFp32;
  int parallel_frames_ = 1, threads_ = 0;
  std::string engine_note_;
  std::vector<Instance> instances_;
  int last_width_ = 0, last_height_ = 0;  // input size of the last base-scale forward
  Preprocessor pre_;
  std::vector<cv::Mat> blobs_;  // one per scale, reused
  ScaleMerger merger_;
  cv::Mat scratch_;
};

}  // namespace pose
