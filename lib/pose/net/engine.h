// The engines that run a network, behind one interface, and the one place that
// picks one (select_engine).
//
// A model reaches an engine one way: its file is read into a Graph
// (import_graph: TFLite, TensorFlow, OpenVINO IR, TensorFlow.js), which either
// engine runs: OpenCV DNN through build_opencv_net(), or oneDNN (OneDnnEngine).
// The exceptions are the formats OpenCV reads itself, kept behind the same
// interface on OpenCV DNN: Caffe and ONNX (no Graph importer), and a
// TensorFlow .pb on OpenCV DNN (OpenCV's own TensorFlow importer with the
// resize patch of tf_graph_patch.h: the Graph built into OpenCV DNN computes
// the same network to within 2e-4 px of keypoint position, not to the bit,
// and the accuracy fingerprint of the shipped models is kept to the bit).
//
// An Engine serves one input size (OpenCV DNN 4.6 gives wrong outputs when one
// cv::dnn::Net is fed inputs of different sizes in turn; oneDNN is compiled
// per size); EngineFactory makes one for another size. No GStreamer types.
#pragma once

#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <string>

#include "pose/net/graph.h"
#include "pose/net/import.h"
#include "pose/net/onednn_engine.h"

namespace pose::net {

enum class EngineKind { kOpenCv, kOneDnn };
const char *engine_kind_name(EngineKind kind);  // "opencv", "onednn"

// Which engine the user asked for (posepaf's `engine` property).
//   kAuto:   oneDNN when the model has a Graph and the oneDNN engine can run
//            it, OpenCV DNN otherwise (SelectedEngine::why says why)
//   kOpenCv: OpenCV DNN always (the only engine for Caffe and ONNX files)
//   kOneDnn: oneDNN or an error saying why not
enum class EngineChoice { kAuto, kOpenCv, kOneDnn };
const char *engine_choice_name(EngineChoice choice);  // "auto", "opencv", "onednn"

// Whether frames in parallel, each worker with its own engine and a share of
// the cores, beat one forward on every core (docs/PERFORMANCE.md, "Frames in
// parallel"): oneDNN's threads belong to the calling thread, so yes; OpenCV
// DNN has one process-global thread pool, so no.
bool engine_wants_parallel_frames(EngineKind kind);

// One network ready for one input size.
class Engine {
 public:
  virtual ~Engine() = default;
  virtual EngineKind kind() const = 0;
  // blob: 1 x C x H x W float, continuous, at the engine's input size. *out
  // becomes C' x H' x W' CV_32F, continuous, owned by the caller (several
  // network outputs are stacked along channels in the network's order).
  virtual bool forward(const cv::Mat &blob, cv::Mat *out, std::string *error) = 0;
  // For logs: "oneDNN 2.6.3 fp32, 2 threads, ..." or "OpenCV DNN 4.6.0 fp32,
  // CPU target, 2 threads".
  virtual std::string describe() const = 0;
  bool wants_parallel_frames() const { return engine_wants_parallel_frames(kind()); }
};

// Makes an engine of the selected kind for another input size (width x
// height); nullptr and *error on failure. Shares the model (the Graph or the
// file names), so it may be called from any thread.
using EngineFactory =
    std::function<std::unique_ptr<Engine>(int width, int height, std::string *error)>;

// Where the network comes from: a model file (read once by model_format() and
// the importers) or a Graph already in memory.
struct ModelSource {
  std::string file;
  std::string config;  // Caffe .prototxt, OpenVINO .bin, TensorFlow .pbtxt; usually empty
  ImportOptions import;
  std::shared_ptr<const Graph> graph;  // set instead of file
};

// What select_engine is asked for.
struct EngineRequest {
  EngineChoice choice = EngineChoice::kAuto;
  Precision precision = Precision::kAuto;  // bf16/int8 need oneDNN
  bool opencl = false;  // OpenCV DNN's OpenCL target (oneDNN runs on the CPU only)
  int threads = 0;      // per engine; 0: the engine's default (every core)
  // Frames in parallel: 1 one at a time; 0 decides from the engine
  // (engine_wants_parallel_frames: 2 on 2 or more cores when threads is 0, else 1).
  int parallel_frames = 1;
  int cores = 0;              // cores to share between parallel frames; 0: the machine's
  int width = 0, height = 0;  // the first engine's input size
};

// Why select_engine failed, for callers that report failures by kind (posepaf
// turns them into GStreamer error codes); the sentence is in *error.
enum class EngineFailure {
  kNone,
  kInvalidSettings,       // net size or scale levels (NetRunner: check_runner_config)
  kNotFound,              // the model file does not exist
  kOneDnnUnavailable,     // choice kOneDnn, and the oneDNN engine cannot run the model
  kInt8Unavailable,       // precision kInt8 asked for, and oneDNN cannot run it in int8
  kPrecisionNeedsOneDnn,  // bf16/int8 with choice kOpenCv (OpenCV DNN runs fp32)
  kLoadFailed,            // the model file(s) could not be read or imported
  kSetupFailed,           // backend/target/device (e.g. no OpenCL device)
};

struct SelectedEngine {
  EngineKind kind = EngineKind::kOpenCv;
  // Why this engine: empty when it is what was asked for and runs as asked,
  // else a sentence ("oneDNN not used: ...; precision=bf16 needs oneDNN,
  // running fp32", "precision auto: ...; running fp32") for logs and messages.
  std::string why;
  Precision precision = Precision::kFp32;  // resolved; kFp32 on OpenCV DNN
  int threads = 0;                         // each engine's (0: its default)
  int parallel_frames = 1;                 // resolved from the engine (>= 1)
  std::unique_ptr<Engine> first;           // for the request's width x height
  EngineFactory make;                      // for other sizes and other workers
};

// Picks the engine for `request`, reads the model and makes the first engine
// (compiled now, so anything the engine cannot take fails here). A catalogued
// model file must be the catalogued bytes (verify_catalogued_model). False
// with *error (a sentence naming the file) and *failure (optional) on failure.
bool select_engine(const ModelSource &model, const EngineRequest &request, SelectedEngine *out,
                   std::string *error, EngineFailure *failure = nullptr);

// The network as the OpenCV DNN engine reads it (OpenCV's reader for Caffe,
// ONNX and TensorFlow, else the Graph built by build_opencv_net), for tests
// and benchmarks that compare it with the Graph. An empty net and *error on
// failure.
cv::dnn::Net read_opencv_net(const ModelSource &model, std::string *error);

}  // namespace pose::net
