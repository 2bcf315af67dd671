#include "pose/net/engine.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/core/ocl.hpp>
#include <opencv2/dnn.hpp>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "pose/io/regular_file.h"
#include "pose/net/model_presets.h"
#include "pose/net/opencv_graph.h"
#include "pose/net/tf_graph_patch.h"

namespace pose::net {
namespace fs = std::filesystem;

const char *engine_kind_name(EngineKind kind) {
  return kind == EngineKind::kOneDnn ? "onednn" : "opencv";
}

const char *engine_choice_name(EngineChoice choice) {
  switch (choice) {
    case EngineChoice::kAuto:
      return "auto";
    case EngineChoice::kOpenCv:
      return "opencv";
    case EngineChoice::kOneDnn:
      return "onednn";
  }
  return "?";
}

bool engine_wants_parallel_frames(EngineKind kind) { return kind == EngineKind::kOneDnn; }

namespace {

// --- OpenCV DNN ---------------------------------------------------------------

class OpenCvEngine : public Engine {
 public:
  OpenCvEngine(cv::dnn::Net net, std::vector<std::string> out_names, bool opencl)
      : net_(std::move(net)), out_names_(std::move(out_names)), opencl_(opencl) {}
  EngineKind kind() const override { return EngineKind::kOpenCv; }
  std::string describe() const override {
    return std::string("OpenCV DNN ") + CV_VERSION + " fp32, " +
           (opencl_ ? "OpenCL target" : "CPU target") + ", " + std::to_string(cv::getNumThreads()) +
           " threads";
  }
  bool forward(const cv::Mat &blob, cv::Mat *out, std::string *error) override;

 private:
  cv::dnn::Net net_;
  std::vector<std::string> out_names_;
  bool opencl_;
  std::vector<cv::Mat> outs_;
};

bool OpenCvEngine::forward(const cv::Mat &blob, cv::Mat *out_chw, std::string *error) {
  try {
    net_.setInput(blob);
    net_.forward(outs_, out_names_);
  } catch (const cv::Exception &e) {
    *error = std::string(
                 "network forward failed (does model-config match the model, and the "
                 "input size suit it?): ") +
             e.err;
    return false;
  }
  // One output: NCHW with N = 1. Several (heatmaps and PAFs apart): stacked
  // along channels in the network's output order.
  int channels = 0, h = -1, w = -1;
  for (const cv::Mat &o : outs_) {
    if (o.dims != 4 || o.size[0] != 1 || o.type() != CV_32F) {
      *error = "network output is not a 1xCxHxW float tensor";
      return false;
    }
    if (h >= 0 && (o.size[2] != h || o.size[3] != w)) {
      *error = "network outputs have different grid sizes";
      return false;
    }
    h = o.size[2];
    w = o.size[3];
    channels += o.size[1];
  }
  const int sizes[] = {channels, h, w};
  out_chw->create(3, sizes, CV_32F);
  float *dst = out_chw->ptr<float>();
  for (const cv::Mat &o : outs_) {
    const size_t n = o.total();
    if (o.isContinuous()) {
      std::copy(o.ptr<float>(), o.ptr<float>() + n, dst);
    } else {
      cv::Mat c = o.clone();
      std::copy(c.ptr<float>(), c.ptr<float>() + n, dst);
    }
    dst += n;
  }
  return true;
}

// Backend, target and output names of a freshly read net.
std::unique_ptr<Engine> make_opencv_engine(cv::dnn::Net net, bool opencl, std::string *error) {
  std::vector<std::string> out_names;
  try {
    net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net.setPreferableTarget(opencl ? cv::dnn::DNN_TARGET_OPENCL : cv::dnn::DNN_TARGET_CPU);
    out_names = net.getUnconnectedOutLayersNames();
  } catch (const cv::Exception &e) {
    *error = std::string("cannot configure the network: ") + e.err;
    return nullptr;
  }
  if (out_names.empty()) {
    *error = "the network has no output layer";
    return nullptr;
  }
  return std::make_unique<OpenCvEngine>(std::move(net), std::move(out_names), opencl);
}

// --- oneDNN -------------------------------------------------------------------

class OneDnnRunEngine : public Engine {
 public:
  OneDnnRunEngine(std::unique_ptr<OneDnnEngine> engine, int width, int height)
      : engine_(std::move(engine)), width_(width), height_(height) {}
  EngineKind kind() const override { return EngineKind::kOneDnn; }
  std::string describe() const override { return engine_->describe(); }
  bool forward(const cv::Mat &blob, cv::Mat *out, std::string *error) override {
    OneDnnEngine &e = *engine_;
    if (blob.dims != 4 || blob.type() != CV_32F || !blob.isContinuous() || blob.size[0] != 1 ||
        blob.size[1] != e.input_channels() || blob.size[2] != height_ || blob.size[3] != width_) {
      *error = "the input blob does not fit the oneDNN engine (1x" +
               std::to_string(e.input_channels()) + "x" + std::to_string(height_) + "x" +
               std::to_string(width_) + " float expected)";
      return false;
    }
    const int sizes[] = {e.output_channels(), e.output_height(), e.output_width()};
    out->create(3, sizes, CV_32F);
    return e.forward(blob.ptr<float>(), out->ptr<float>(), error);
  }

 private:
  std::unique_ptr<OneDnnEngine> engine_;
  int width_, height_;
};

std::unique_ptr<Engine> make_onednn_engine(const Graph &graph, int width, int height,
                                           Precision precision, int threads, std::string *error) {
  OneDnnEngine::Options opt;
  opt.threads = threads;
  opt.precision = precision;
  auto e = OneDnnEngine::create(graph, width, height, opt, error);
  if (!e) return nullptr;
  return std::make_unique<OneDnnRunEngine>(std::move(e), width, height);
}

// --- Reading a model for OpenCV DNN -------------------------------------------

std::string lower_ext(const std::string &path) {
  std::string e = fs::path(path).extension().string();
  for (char &c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// A readable regular file, else a message for the user.
bool check_readable(const std::string &path, const char *what, std::string *error) {
  std::error_code ec;
  if (path.empty()) {
    *error = std::string("no ") + what + " given";
    return false;
  }
  if (!fs::exists(path, ec)) {
    *error = std::string(what) + " '" + path + "' does not exist";
    return false;
  }
  if (!fs::is_regular_file(path, ec)) {
    *error = std::string(what) + " '" + path + "' is not a regular file";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in.good()) {
    *error = std::string(what) + " '" + path + "' cannot be read (permissions?)";
    return false;
  }
  return true;
}

// RAII temporary file.
struct TempFile {
  std::string path;
  TempFile() {
    std::string templ = (fs::temp_directory_path() / "gst-pose-graph-XXXXXX").string();
    std::vector<char> buf(templ.begin(), templ.end());
    buf.push_back('\0');
    int fd = mkstemp(buf.data());
    if (fd >= 0) {
      close(fd);
      path = buf.data();
    }
  }
  ~TempFile() {
    if (!path.empty()) std::remove(path.c_str());
  }
};

// OpenCV's TensorFlow importer: the graph written as text, its run-time-sized
// resizes patched (tf_graph_patch.h), the binary weights read with the
// patched structure. Kept beside the Graph path because the two differ in the
// last bits (engine.h).
cv::dnn::Net read_tensorflow(const std::string &pb, const std::string &config, std::string *error) {
  if (!config.empty()) {
    if (!check_readable(config, "model config", error)) return {};
    return cv::dnn::readNetFromTensorflow(pb, config);
  }
  TempFile text_file;
  if (text_file.path.empty()) {
    *error = "cannot create a temporary file for the TensorFlow graph text";
    return {};
  }
  cv::dnn::writeTextGraph(pb, text_file.path);
  // Our own temporary file, written by OpenCV from a file already checked:
  // the one file reader, with no bound of its own.
  std::string text, read_error;
  if (!read_regular_file(text_file.path, &text, &read_error) || text.empty()) {
    *error = "'" + pb + "' is not a TensorFlow GraphDef (empty graph text)";
    return {};
  }
  TfGraphPatchResult patched = patch_tf_text_graph(text);
  if (!patched.ok) {
    *error = "cannot patch TensorFlow graph '" + pb + "': " + patched.error;
    return {};
  }
  if (patched.patched.empty()) return cv::dnn::readNetFromTensorflow(pb);
  {
    std::ofstream out(text_file.path, std::ios::binary | std::ios::trunc);
    out << patched.text;
    if (!out) {
      *error = "cannot write the patched TensorFlow graph text to " + text_file.path;
      return {};
    }
  }
  return cv::dnn::readNetFromTensorflow(pb, text_file.path);
}

// The single .prototxt next to a .caffemodel, if there is exactly one.
std::string sibling_prototxt(const std::string &weights) {
  std::error_code ec;
  std::string found;
  int n = 0;
  const fs::path dir =
      fs::path(weights).parent_path().empty() ? fs::path(".") : fs::path(weights).parent_path();
  for (const auto &e : fs::directory_iterator(dir, ec)) {
    if (lower_ext(e.path().string()) == ".prototxt") {
      found = e.path().string();
      ++n;
    }
  }
  return n == 1 ? found : std::string();
}

cv::dnn::Net read_caffe(const std::string &model_file, const std::string &model_config,
                        std::string *error) {
  std::string weights = model_file, proto = model_config;
  if (lower_ext(model_file) == ".prototxt") std::swap(weights, proto);
  if (proto.empty()) proto = sibling_prototxt(weights);
  if (proto.empty()) {
    *error = "Caffe model '" + weights +
             "' needs model-config (its pose_deploy*.prototxt); none, or several, were found next "
             "to it";
    return {};
  }
  if (!check_readable(proto, "model config", error)) return {};
  if (!check_readable(weights, "model file", error)) return {};
  return cv::dnn::readNetFromCaffe(proto, weights);
}

// A Graph on OpenCV DNN. Without an input size the net runs at any size; a
// padding that depends on it (SAME with stride and dilation) is resolved at
// the file's own size.
cv::dnn::Net graph_to_opencv(const Graph &graph, std::string *error) {
  cv::dnn::Net net = build_opencv_net(graph, error);
  if (net.empty() && graph.native_width > 0 && graph.native_height > 0) {
    OpenCvNetOptions nominal;
    nominal.input_height = graph.native_height;
    nominal.input_width = graph.native_width;
    net = build_opencv_net(graph, nominal, error);
  }
  return net;
}

// Whether the OpenCV engine reads this format with OpenCV's own reader
// (engine.h: Caffe, ONNX, TensorFlow) rather than from the Graph.
bool opencv_reads_itself(ModelFormat format) {
  return format == ModelFormat::kCaffe || format == ModelFormat::kOnnx ||
         format == ModelFormat::kTensorflow;
}

// The model for OpenCV DNN: OpenCV's reader for its own formats, else the
// Graph (`graph`, or imported here).
cv::dnn::Net read_for_opencv(const ModelSource &model, ModelFormat format,
                             const std::shared_ptr<const Graph> &graph, std::string *error) {
  std::string local_error;
  if (!error) error = &local_error;
  error->clear();
  try {
    cv::dnn::Net net;
    if (graph) {
      net = graph_to_opencv(*graph, error);
      if (net.empty() && !model.file.empty()) *error = "model file '" + model.file + "': " + *error;
      return net;
    }
    if (!check_readable(model.file, "model file", error)) return {};
    switch (format) {
      case ModelFormat::kTensorflow:
        net = read_tensorflow(model.file, model.config, error);
        break;
      case ModelFormat::kCaffe:
        net = read_caffe(model.file, model.config, error);
        if (!error->empty()) return {};
        break;
      case ModelFormat::kOnnx:
        net = cv::dnn::readNetFromONNX(model.file);
        break;
      default: {
        Graph g;
        if (!import_graph(model.file, model.config, model.import, &g, error)) return {};
        net = graph_to_opencv(g, error);
        if (net.empty()) *error = "model file '" + model.file + "': " + *error;
        return net;
      }
    }
    if (net.empty() && error->empty())
      *error = "OpenCV DNN could not read model file '" + model.file + "'";
    return net;
  } catch (const cv::Exception &e) {
    *error = "OpenCV DNN could not read model file '" + model.file +
             (model.config.empty() ? "" : "' with config '" + model.config) + "': " + e.err;
  } catch (const std::exception &e) {
    *error = "could not read model file '" + model.file + "': " + e.what();
  }
  return {};
}

bool fail(EngineFailure *failure, EngineFailure kind) {
  if (failure) *failure = kind;
  return false;
}

// Frames in parallel and each engine's threads for an engine of `kind`.
void share_cores(EngineKind kind, const EngineRequest &request, SelectedEngine *out) {
  const int cores = request.cores > 0
                        ? request.cores
                        : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  int frames = request.parallel_frames;
  if (frames <= 0)
    frames = engine_wants_parallel_frames(kind) && request.threads == 0 && cores >= 2 ? 2 : 1;
  out->parallel_frames = frames;
  out->threads = frames > 1 && request.threads == 0 ? std::max(1, cores / frames) : request.threads;
}

// The oneDNN engine for the first size, or nullptr with *why.
std::unique_ptr<Engine> try_onednn(const std::shared_ptr<const Graph> &graph,
                                   const EngineRequest &request, SelectedEngine *out,
                                   std::string *why) {
  if (!onednn_built()) {
    onednn_supports(Precision::kFp32, why);
    return nullptr;
  }
  if (request.opencl) {
    *why = "device=opencl is an OpenCV DNN target; the oneDNN engine runs on the CPU";
    return nullptr;
  }
  share_cores(EngineKind::kOneDnn, request, out);
  Precision precision =
      request.precision == Precision::kAuto ? auto_precision(*graph) : request.precision;
  auto engine =
      make_onednn_engine(*graph, request.width, request.height, precision, out->threads, why);
  if (!engine && request.precision == Precision::kAuto && precision != Precision::kFp32) {
    // auto asked for what the model was quantized for; fp32 is still oneDNN.
    out->why = "precision auto: " + *why + "; running fp32";
    precision = Precision::kFp32;
    engine =
        make_onednn_engine(*graph, request.width, request.height, precision, out->threads, why);
  }
  if (!engine) return nullptr;
  out->precision = precision;
  return engine;
}

}  // namespace

bool select_engine(const ModelSource &model, const EngineRequest &request, SelectedEngine *out,
                   std::string *error, EngineFailure *failure) {
  std::string local_error;
  if (!error) error = &local_error;
  if (failure) *failure = EngineFailure::kNone;
  *out = SelectedEngine();
  const bool from_file = !model.graph;
  const ModelFormat format =
      from_file ? model_format(model.file, model.config) : ModelFormat::kUnknown;
  if (from_file) {
    std::error_code ec;
    if (model.file.empty()) {
      *error = "no model file given";
      return fail(failure, EngineFailure::kNotFound);
    }
    if (!fs::exists(model.file, ec)) {
      *error = "model file '" + model.file + "' does not exist";
      return fail(failure, EngineFailure::kNotFound);
    }
    if (format == ModelFormat::kUnknown) {
      *error = "model file '" + model.file + "' has an unknown extension (expected " +
               model_extensions() + ")";
      return fail(failure, EngineFailure::kLoadFailed);
    }
    // A catalogued model (every preset's file) must be the catalogued bytes:
    // a damaged one loads and finds nobody without a word.
    if (!verify_catalogued_model(model.file, model.config, error))
      return fail(failure, EngineFailure::kLoadFailed);
  }
  const bool low_precision =
      request.precision == Precision::kBf16 || request.precision == Precision::kInt8;
  const std::string precision = precision_name(request.precision);
  // The Graph, read once (and validated: import_graph validates what it reads):
  // for oneDNN, and for OpenCV DNN where it reads the Graph.
  std::shared_ptr<const Graph> graph;
  if (model.graph) {
    auto g = std::make_shared<Graph>(*model.graph);
    if (!validate_graph(*g, error)) return fail(failure, EngineFailure::kLoadFailed);
    graph = std::move(g);
  }
  std::string graph_error;
  const auto import = [&] {
    if (graph || !graph_error.empty()) return;
    auto g = std::make_shared<Graph>();
    if (!can_import_graph(format)) {
      graph_error = format == ModelFormat::kCaffe || format == ModelFormat::kOnnx
                        ? "Caffe and ONNX models run on OpenCV DNN only"
                        : "no Graph importer for '" + lower_ext(model.file) + "' model files";
    } else if (import_graph(model.file, model.config, model.import, g.get(), &graph_error)) {
      graph = std::move(g);
    }
  };

  if (request.choice != EngineChoice::kOpenCv) {
    import();
    std::string why = graph_error;
    if (graph) {
      if (auto engine = try_onednn(graph, request, out, &why)) {
        out->kind = EngineKind::kOneDnn;
        out->first = std::move(engine);
        const Precision p = out->precision;
        const int threads = out->threads;
        out->make = [graph, p, threads](int w, int h, std::string *e) {
          return make_onednn_engine(*graph, w, h, p, threads, e);
        };
        return true;
      }
    }
    if (from_file) why = "model '" + model.file + "': " + why;
    if (request.choice == EngineChoice::kOneDnn) {
      *error = "engine=onednn: " + why;
      return fail(failure, EngineFailure::kOneDnnUnavailable);
    }
    if (request.precision == Precision::kInt8) {
      // An explicit int8 is not quietly turned into float arithmetic.
      *error = "precision=int8: " + why;
      return fail(failure, EngineFailure::kInt8Unavailable);
    }
    out->why = "oneDNN not used: " + why;
    if (low_precision) out->why += "; precision=" + precision + " needs oneDNN, running fp32";
  } else if (low_precision) {
    *error = "precision=" + precision + " needs engine=onednn (OpenCV DNN runs fp32)";
    return fail(failure, EngineFailure::kPrecisionNeedsOneDnn);
  }

  // OpenCV DNN.
  out->kind = EngineKind::kOpenCv;
  out->precision = Precision::kFp32;
  share_cores(EngineKind::kOpenCv, request, out);
  if (from_file && !opencv_reads_itself(format)) {
    import();
    if (!graph) {
      *error = graph_error;
      return fail(failure, EngineFailure::kLoadFailed);
    }
  }
  if (from_file && opencv_reads_itself(format)) graph = nullptr;
  if (request.opencl) {
    try {
      cv::ocl::setUseOpenCL(true);
      if (!cv::ocl::haveOpenCL() || !cv::ocl::useOpenCL()) {
        *error =
            "device=opencl: OpenCV found no OpenCL device (install an OpenCL ICD such as "
            "pocl-opencl-icd, or check OPENCV_OPENCL_DEVICE)";
        return fail(failure, EngineFailure::kSetupFailed);
      }
    } catch (const cv::Exception &e) {
      *error = std::string("device=opencl: ") + e.err;
      return fail(failure, EngineFailure::kSetupFailed);
    }
  }
  const bool opencl = request.opencl;
  // Every instance (one per input size, engine.h) reads the same source.
  out->make = [model, format, graph, opencl](int, int, std::string *e) -> std::unique_ptr<Engine> {
    cv::dnn::Net net = read_for_opencv(model, format, graph, e);
    if (net.empty()) return nullptr;
    return make_opencv_engine(std::move(net), opencl, e);
  };
  cv::dnn::Net net = read_for_opencv(model, format, graph, error);
  if (net.empty()) return fail(failure, EngineFailure::kLoadFailed);
  out->first = make_opencv_engine(std::move(net), opencl, error);
  if (!out->first) return fail(failure, EngineFailure::kSetupFailed);
  return true;
}

cv::dnn::Net read_opencv_net(const ModelSource &model, std::string *error) {
  const ModelFormat format =
      model.graph ? ModelFormat::kUnknown : model_format(model.file, model.config);
  if (!model.graph && format == ModelFormat::kUnknown) {
    if (error)
      *error = "model file '" + model.file + "' has an unknown extension (expected " +
               model_extensions() + ")";
    return {};
  }
  return read_for_opencv(model, format, model.graph, error);
}

}  // namespace pose::net
