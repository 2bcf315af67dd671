// Loading PAF networks (TensorFlow with the graph patch, Caffe, ONNX, TFLite,
// OpenVINO IR)
// and running them: preprocessing, forward, multi-scale merge.
//
// The only place in gst-pose that talks to OpenCV DNN. No GStreamer types.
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
#include "pose/net/onednn_engine.h"
#include "pose/net/preprocess.h"

namespace pose {

enum class ModelFormat { kUnknown, kTensorflow, kCaffe, kOnnx, kTflite, kOpenVino };
enum class DnnDevice { kCpu, kOpenCL };

// By extension of the model file (or of the config for Caffe).
ModelFormat model_format_from_path(const std::string &model_file, const std::string &model_config);
// The preprocessing each family was trained with: TF and TFLite graphs from
// tf-pose-estimation take raw BGR (tf_pose_input_spec); Caffe and ONNX
// OpenPose models take x/256 - 0.5 letterboxed (openpose_input_spec). OpenVINO
// IR models carry their preprocessing in the graph (the Open Model Zoo's
// convert the raw BGR 0..255 input themselves): raw BGR, stretched.
InputSpec default_input_spec(ModelFormat format);
// The multiple the net input sizes must be of: 8 for OpenVINO IR (the Open
// Model Zoo's Lightweight OpenPose runs at 456x256), 16 for the others.
int net_size_multiple(ModelFormat format);

// What load_network needs besides the files.
struct LoadOptions {
  // TensorFlow Lite files with a quantized input: feed real values straight to
  // the float network instead of applying the file's input quantisation
  // (TfliteInputMode::kReal; ModelPreset::tflite_real_input). No effect on
  // other formats or on float inputs.
  bool tflite_real_input = false;
  // OpenVINO IR: run the activation FakeQuantize ranges as clamps and rounding
  // (what the INT8 model computes) instead of leaving them out
  // (pose::net::Graph::emulate_quantization; ModelPreset::emulate_quantization).
  bool emulate_quantization = false;
};

// Loads a network, dispatching on the extension:
//   .pb                 TensorFlow frozen graph; patched in memory when it has
//                       run-time-sized resizes (see tf_graph_patch.h), or read
//                       with model_config (.pbtxt) when one is given
//   .caffemodel         Caffe weights + model_config (.prototxt); when
//                       model_config is empty the only .prototxt next to the
//                       weights is used. A .prototxt model_file with a
//                       .caffemodel config is accepted too.
//   .onnx               ONNX
//   .tflite             TensorFlow Lite (pose/net/tflite_import.h)
//   .xml                OpenVINO IR v10/v11 (pose/net/openvino_ir.h), weights
//                       from model_config (.bin) or the .bin next to it; run
//                       through pose::net::build_opencv_net
// Returns an empty net and sets *error (a sentence naming the file) on failure.
cv::dnn::Net load_network(const std::string &model_file, const std::string &model_config,
                          std::string *error, const LoadOptions &options = {});

// Which engine runs the network (posepaf's `engine` property).
//   kAuto:   oneDNN when the model has a Graph importer and the oneDNN engine
//            can run it, OpenCV DNN otherwise (the reason is in engine_note())
//   kOpenCv: OpenCV DNN always (the only engine for Caffe and ONNX files)
//   kOneDnn: oneDNN or an error saying why not
enum class EngineChoice { kAuto, kOpenCv, kOneDnn };
const char *engine_choice_name(EngineChoice e);  // "auto", "opencv", "onednn"

struct RunnerConfig {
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
  // the default (one per core). OpenCV DNN's count is process-global
  // (cv::setNumThreads, set by the caller).
  int threads = 0;
};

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

// Why create() failed, for callers that report failures by kind (posepaf
// turns them into GStreamer error codes and user messages); the sentence is in
// *error.
enum class CreateFailure {
  kNone,
  kInvalidSettings,       // net size or scale levels (check_runner_config)
  kOneDnnUnavailable,     // engine kOneDnn, and the oneDNN engine cannot run the model
  kInt8Unavailable,       // precision kInt8 asked for, and oneDNN cannot run it in int8
  kPrecisionNeedsOneDnn,  // bf16/int8 with engine kOpenCv (OpenCV DNN runs fp32)
  kLoadFailed,            // the model file(s) could not be read or imported
  kSetupFailed,           // backend/target/device (e.g. no OpenCL device)
};

struct RunResult {
  cv::Mat tensor;           // C x H x W CV_32F, continuous, owned (not aliased by the runner)
  NetGeometry geometry;     // of the first (base) scale
  CellTransform transform;  // cell of `tensor` -> frame pixel
  float stride = 8.0f;      // net-input pixels per output cell
};

// Makes another instance of the same network (see NetRunner).
using NetFactory = std::function<cv::dnn::Net(std::string *error)>;

// OpenCV 4.6 DNN gives wrong outputs when one cv::dnn::Net is fed inputs of
// different sizes in turn (measured on the tf-pose graph: errors up to 0.95 on a
// 1.0 range), so the runner keeps one network instance per input size: one per
// scale for multi-scale, and a new one when the frame size changes with
// net-width=-1. Instances come from the factory.
class NetRunner {
 public:
  // Configures backend/target and validates the config. For DnnDevice::kOpenCL
  // it fails when OpenCV finds no OpenCL device (see
  // opencl_environment_defaults() for a CPU-only OpenCL device). `net` serves
  // the first input size; `factory` (may be empty: then other sizes are an
  // error) makes instances for the others.
  static std::unique_ptr<NetRunner> create(cv::dnn::Net net, const RunnerConfig &config,
                                           std::string *error, NetFactory factory = nullptr);
  // Picks the engine (config.engine): oneDNN from the model's Graph when it
  // has an importer and the engine takes it, else OpenCV DNN with
  // load_network() for every instance. engine kAuto falls back to OpenCV DNN
  // (why: engine_note()), except for an explicit precision kInt8, which is
  // never quietly run as float. *failure (optional) says which check failed.
  static std::unique_ptr<NetRunner> create(const std::string &model_file,
                                           const std::string &model_config,
                                           const RunnerConfig &config, std::string *error,
                                           const LoadOptions &options = {},
                                           CreateFailure *failure = nullptr);
  // From a Graph: oneDNN (config.engine auto/onednn) or OpenCV DNN through
  // build_opencv_net() (opencv, or auto when oneDNN cannot take it), with the
  // same rules.
  static std::unique_ptr<NetRunner> create(const net::Graph &graph, const RunnerConfig &config,
                                           std::string *error, CreateFailure *failure = nullptr);

  // The oneDNN engine alone (no fallback): from a Graph, or from a model file
  // through its Graph importer. Compiled for the first input size now, so
  // anything it cannot take fails here with the reason in *error.
  static std::unique_ptr<NetRunner> create_onednn(const net::Graph &graph,
                                                  const RunnerConfig &config, std::string *error);
  static std::unique_ptr<NetRunner> create_onednn(const std::string &model_file,
                                                  const std::string &model_config,
                                                  const RunnerConfig &config,
                                                  const LoadOptions &options, std::string *error);

  // Another runner of the same network and settings, for another thread
  // (InferencePool): on oneDNN it shares this one's imported graph and builds
  // its engine on its first frame, at that frame's size; on OpenCV DNN it
  // loads its instance then, from the factory. Nullptr (and *error) for a
  // runner made without a factory from a single cv::dnn::Net.
  std::unique_ptr<NetRunner> another(std::string *error) const;

  // The engine in use: "opencv" or "onednn".
  const char *engine_name() const { return graph_ ? "onednn" : "opencv"; }
  // The precision in use (kFp32 on OpenCV DNN).
  net::Precision precision() const { return precision_; }
  // For logs: the engine, its precision and threads ("oneDNN 2.6.3 fp32, 2
  // threads, ..." or "OpenCV DNN 4.6.0 fp32"), and why auto did not pick
  // oneDNN (empty when it did or was not asked).
  std::string engine_description() const;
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

  // Forward of the blob prepared by the last run() (first scale), nothing else:
  // the baseline for overhead measurements.
  bool forward_last_blob(cv::Mat *out, std::string *error);

  const RunnerConfig &config() const { return config_; }

 private:
  struct Instance {
    int width = 0, height = 0;
    cv::dnn::Net net;
    std::vector<std::string> out_names;
    std::unique_ptr<net::OneDnnEngine> onednn;  // set when the runner uses oneDNN
  };
  static constexpr size_t kMaxInstances = 8;

  NetRunner() = default;
  // create()'s engine rule, shared by the file and Graph variants: oneDNN
  // through try_onednn unless config.engine is kOpenCv, else OpenCV DNN with
  // instances from make_net.
  static std::unique_ptr<NetRunner> create_with_fallback(
      const RunnerConfig &config,
      const std::function<std::unique_ptr<NetRunner>(std::string *)> &try_onednn,
      NetFactory make_net, std::string *error, CreateFailure *failure);
  bool configure(cv::dnn::Net &net, std::vector<std::string> *out_names, std::string *error);
  Instance *instance_for(int width, int height, std::string *error);
  bool forward(Instance &inst, const cv::Mat &blob, cv::Mat *out_chw, std::string *error);

  RunnerConfig config_;
  NetFactory factory_;
  std::shared_ptr<const net::Graph> graph_;  // oneDNN: compiled per input size
  net::Precision precision_ = net::Precision::kFp32;
  std::string engine_note_;
  cv::dnn::Net spare_;  // the net given to create(), until a size claims it
  std::vector<Instance> instances_;
  int last_width_ = 0, last_height_ = 0;  // input size of the last base-scale forward
  std::vector<cv::Mat> outs_;
  Preprocessor pre_;
  std::vector<cv::Mat> blobs_;  // one per scale, reused
  ScaleMerger merger_;
  cv::Mat scratch_;
};

}  // namespace pose
