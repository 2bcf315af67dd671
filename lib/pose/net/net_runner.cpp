#include "pose/net/net_runner.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core/ocl.hpp>
#include <sstream>

#include "gst_pose_config.h"
#include "pose/net/model_presets.h"
#include "pose/net/import.h"
#include "pose/net/opencv_graph.h"
#include "pose/net/tf_graph_patch.h"
#include "pose/net/tflite_import.h"

namespace pose {
namespace fs = std::filesystem;

namespace {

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

std::optional<std::string> read_all(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

cv::dnn::Net load_tensorflow(const std::string &pb, const std::string &config, std::string *error) {
  if (!config.empty()) {
    if (!check_readable(config, "model config", error)) return {};
    return cv::dnn::readNetFromTensorflow(pb, config);
  }
  // Write the graph as text, patch the run-time-sized resizes, and read the
  // binary weights with the patched structure.
  TempFile text_file;
  if (text_file.path.empty()) {
    *error = "cannot create a temporary file for the TensorFlow graph text";
    return {};
  }
  cv::dnn::writeTextGraph(pb, text_file.path);
  auto text = read_all(text_file.path);
  if (!text || text->empty()) {
    *error = "'" + pb + "' is not a TensorFlow GraphDef (empty graph text)";
    return {};
  }
  TfGraphPatchResult patched = patch_tf_text_graph(*text);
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
  for (const auto &e : fs::directory_iterator(fs::path(weights).parent_path().empty()
                                                  ? fs::path(".")
                                                  : fs::path(weights).parent_path(),
                                              ec)) {
    if (lower_ext(e.path().string()) == ".prototxt") {
      found = e.path().string();
      ++n;
    }
  }
  return n == 1 ? found : std::string();
}

// The model's Graph from the importers, for the oneDNN engine. Sets *why when
// the format has no Graph importer or the import fails.
bool import_model_graph(const std::string &model_file, const std::string &model_config,
                        const LoadOptions &options, net::Graph *graph, std::string *why) {
  if (!net::can_import_graph(model_file)) {
    *why = "no Graph importer for '" + lower_ext(model_file) + "' model files";
    return false;
  }
  net::ImportOptions io;
  io.tflite_real_input = options.tflite_real_input;
  io.emulate_quantization = options.emulate_quantization;
  return net::import_graph(model_file, model_config, io, graph, why);
}

}  // namespace

const char *engine_choice_name(EngineChoice e) {
  switch (e) {
    case EngineChoice::kAuto:
      return "auto";
    case EngineChoice::kOpenCv:
      return "opencv";
    case EngineChoice::kOneDnn:
      return "onednn";
  }
  return "?";
}

ModelFormat model_format_from_path(const std::string &model_file, const std::string &model_config) {
  const std::string e = lower_ext(model_file);
  if (e == ".pb") return ModelFormat::kTensorflow;
  if (e == ".caffemodel" || e == ".prototxt") return ModelFormat::kCaffe;
  if (e == ".onnx") return ModelFormat::kOnnx;
  if (e == ".tflite") return ModelFormat::kTflite;
  if (e == ".xml") return ModelFormat::kOpenVino;
  if (lower_ext(model_config) == ".prototxt") return ModelFormat::kCaffe;
  return ModelFormat::kUnknown;
}

InputSpec default_input_spec(ModelFormat format) {
  switch (format) {
    case ModelFormat::kCaffe:
    case ModelFormat::kOnnx:
      return openpose_input_spec();
    default:
      return tf_pose_input_spec();
  }
}

int net_size_multiple(ModelFormat format) { return format == ModelFormat::kOpenVino ? 8 : 16; }

cv::dnn::Net load_network(const std::string &model_file, const std::string &model_config,
                          std::string *error, const LoadOptions &options) {
  std::string local_error;
  if (!error) error = &local_error;
  error->clear();
  const ModelFormat format = model_format_from_path(model_file, model_config);
  if (format == ModelFormat::kUnknown) {
    *error = "model file '" + model_file +
             "' has an unknown extension (expected .pb, .caffemodel, .prototxt, .onnx, .tflite or "
             ".xml)";
    return {};
  }
  if (!check_readable(model_file, "model file", error)) return {};
  try {
    cv::dnn::Net net;
    switch (format) {
      case ModelFormat::kTensorflow:
        net = load_tensorflow(model_file, model_config, error);
        break;
      case ModelFormat::kCaffe: {
        std::string weights = model_file, proto = model_config;
        if (lower_ext(model_file) == ".prototxt") std::swap(weights, proto);
        if (proto.empty()) proto = sibling_prototxt(weights);
        if (proto.empty()) {
          *error = "Caffe model '" + weights +
                   "' needs model-config (its pose_deploy*.prototxt); none, or several, were "
                   "found next to it";
          return {};
        }
        if (!check_readable(proto, "model config", error)) return {};
        if (!check_readable(weights, "model file", error)) return {};
        net = cv::dnn::readNetFromCaffe(proto, weights);
        break;
      }
      case ModelFormat::kOnnx:
        net = cv::dnn::readNetFromONNX(model_file);
        break;
      case ModelFormat::kTflite: {
        TfliteImportOptions tflite;
        if (options.tflite_real_input) tflite.input_mode = TfliteInputMode::kReal;
        net = read_tflite_net(model_file, nullptr, error, tflite);
        if (net.empty() && error->empty()) *error = "cannot read TensorFlow Lite model";
        if (net.empty()) *error = "model file '" + model_file + "': " + *error;
        return net;
      }
      case ModelFormat::kOpenVino: {
        net::Graph graph;
        net::ImportOptions import;
        import.emulate_quantization = options.emulate_quantization;
        if (!net::import_graph(model_file, model_config, import, &graph, error)) return {};
        net = net::build_opencv_net(graph, error);
        if (net.empty()) *error = "model file '" + model_file + "': " + *error;
        return net;
      }
      default:
        break;
    }
    if (net.empty() && error->empty())
      *error = "OpenCV DNN could not read model file '" + model_file + "'";
    return net;
  } catch (const cv::Exception &e) {
    *error = "OpenCV DNN could not read model file '" + model_file +
             (model_config.empty() ? "" : "' with config '" + model_config) + "': " + e.err;
  } catch (const std::exception &e) {
    *error = "could not read model file '" + model_file + "': " + e.what();
  }
  return {};
}

std::optional<cv::Size> net_input_size(const RunnerConfig &config, cv::Size frame,
                                       std::string *error) {
  int w = 0, h = 0;
  if (!resolve_net_size(config.net_width, config.net_height, frame.width, frame.height, &w, &h,
                        error, config.size_multiple))
    return std::nullopt;
  // Every scale must be a usable input too: a 1x1280 frame with net-width -1
  // gives a 16-pixel base whose second scale is empty. Checked here, so that
  // posepaf's caps check (which calls this) fails negotiation, not the first
  // frame.
  if (scale_levels(w, h, config.scale_number, config.scale_gap, error).empty()) return std::nullopt;
  return cv::Size(w, h);
}

bool check_runner_config(const RunnerConfig &config, std::string *error) {
  const auto size = net_input_size(config, kStandInFrame, error);
  return size &&
         !scale_levels(size->width, size->height, config.scale_number, config.scale_gap, error)
              .empty();
}

const std::vector<EnvironmentDefault> &opencl_environment_defaults() {
  static const std::vector<EnvironmentDefault> defaults = {
      {"OPENCV_OPENCL_DEVICE", ":CPU:0"},
      {"OPENCV_DNN_OPENCL_ALLOW_ALL_DEVICES", "1"},
  };
  return defaults;
}

namespace {

// Sets *failure (when asked for) and returns nullptr, for create()'s exits.
std::nullptr_t fail(CreateFailure *failure, CreateFailure kind) {
  if (failure) *failure = kind;
  return nullptr;
}

}  // namespace

std::unique_ptr<NetRunner> NetRunner::create(cv::dnn::Net net, const RunnerConfig &config,
                                             std::string *error, NetFactory factory) {
  std::string local_error;
  if (!error) error = &local_error;
  if (net.empty()) {
    *error = "no network";
    return nullptr;
  }
  // Sizes are validated up front so bad properties fail at start, not per frame.
  if (!check_runner_config(config, error)) return nullptr;
  std::unique_ptr<NetRunner> r(new NetRunner());
  r->config_ = config;
  r->factory_ = std::move(factory);
  if (config.device == DnnDevice::kOpenCL) {
    try {
      cv::ocl::setUseOpenCL(true);
      if (!cv::ocl::haveOpenCL() || !cv::ocl::useOpenCL()) {
        *error =
            "device=opencl: OpenCV found no OpenCL device (install an OpenCL ICD such as "
            "pocl-opencl-icd, or check OPENCV_OPENCL_DEVICE)";
        return nullptr;
      }
    } catch (const cv::Exception &e) {
      *error = std::string("device=opencl: ") + e.err;
      return nullptr;
    }
  }
  std::vector<std::string> names;
  if (!r->configure(net, &names, error)) return nullptr;
  r->spare_ = std::move(net);
  return r;
}

std::unique_ptr<NetRunner> NetRunner::create_onednn(const net::Graph &graph,
                                                    const RunnerConfig &config,
                                                    std::string *error) {
  if (!net::onednn_built()) {
    net::onednn_supports(net::Precision::kFp32, error);
    return nullptr;
  }
  if (config.device == DnnDevice::kOpenCL) {
    *error = "device=opencl is an OpenCV DNN target; the oneDNN engine runs on the CPU";
    return nullptr;
  }
  if (!check_runner_config(config, error)) return nullptr;
  // The first instance is compiled now, so anything the engine cannot take
  // fails here; frames of another size get their own (instance_for()).
  const cv::Size size = *net_input_size(config, kStandInFrame, error);
  auto g = std::make_shared<net::Graph>(graph);
  if (!net::validate_graph(*g, error)) return nullptr;
  net::OneDnnEngine::Options opt;
  opt.threads = config.threads;
  opt.precision =
      config.precision == net::Precision::kAuto ? net::auto_precision(*g) : config.precision;
  std::string note;
  auto engine = net::OneDnnEngine::create(*g, size.width, size.height, opt, error);
  if (!engine && config.precision == net::Precision::kAuto &&
      opt.precision != net::Precision::kFp32) {
    // auto asked for what the model was quantized for; fp32 is still oneDNN.
    note = "precision auto: " + *error + "; running fp32";
    opt.precision = net::Precision::kFp32;
    engine = net::OneDnnEngine::create(*g, size.width, size.height, opt, error);
  }
  if (!engine) return nullptr;
  std::unique_ptr<NetRunner> r(new NetRunner());
  r->config_ = config;
  r->config_.precision = opt.precision;
  r->graph_ = std::move(g);
  r->precision_ = opt.precision;
  r->engine_note_ = note;
  Instance inst;
  inst.width = size.width;
  inst.height = size.height;
  inst.onednn = std::move(engine);
  r->instances_.push_back(std::move(inst));
  return r;
}

std::unique_ptr<NetRunner> NetRunner::create_onednn(const std::string &model_file,
                                                    const std::string &model_config,
                                                    const RunnerConfig &config,
                                                    const LoadOptions &options,
                                                    std::string *error) {
  const ModelFormat format = model_format_from_path(model_file, model_config);
  std::string why;
  net::Graph graph;
  if (format == ModelFormat::kCaffe || format == ModelFormat::kOnnx)
    why = "Caffe and ONNX models run on OpenCV DNN only";
  else if (import_model_graph(model_file, model_config, options, &graph, &why)) {
    auto r = create_onednn(graph, config, &why);
    if (r) return r;
  }
  *error = "model '" + model_file + "': " + why;
  return nullptr;
}

std::unique_ptr<NetRunner> NetRunner::create_with_fallback(
    const RunnerConfig &config,
    const std::function<std::unique_ptr<NetRunner>(std::string *)> &try_onednn, NetFactory make_net,
    std::string *error, CreateFailure *failure) {
  std::string local_error;
  if (!error) error = &local_error;
  if (failure) *failure = CreateFailure::kNone;
  if (!check_runner_config(config, error)) return fail(failure, CreateFailure::kInvalidSettings);
  const bool low_precision =
      config.precision == net::Precision::kBf16 || config.precision == net::Precision::kInt8;
  const std::string precision = net::precision_name(config.precision);
  std::string note;
  if (config.engine != EngineChoice::kOpenCv) {
    std::string why;
    if (auto r = try_onednn(&why)) return r;
    if (config.engine == EngineChoice::kOneDnn) {
      *error = "engine=onednn: " + why;
      return fail(failure, CreateFailure::kOneDnnUnavailable);
    }
    if (config.precision == net::Precision::kInt8) {
      // An explicit int8 is not quietly turned into float arithmetic.
      *error = "precision=int8: " + why;
      return fail(failure, CreateFailure::kInt8Unavailable);
    }
    note = "oneDNN not used: " + why;
    if (low_precision) note += "; precision=" + precision + " needs oneDNN, running fp32";
  } else if (low_precision) {
    *error = "precision=" + precision + " needs engine=onednn (OpenCV DNN runs fp32)";
    return fail(failure, CreateFailure::kPrecisionNeedsOneDnn);
  }
  cv::dnn::Net net = make_net(error);
  if (net.empty()) return fail(failure, CreateFailure::kLoadFailed);
  // Further instances (one per input size, see the class comment) come from
  // the same source.
  auto r = create(std::move(net), config, error, std::move(make_net));
  if (!r) return fail(failure, CreateFailure::kSetupFailed);
  r->engine_note_ = note;
  return r;
}

std::unique_ptr<NetRunner> NetRunner::create(const net::Graph &graph, const RunnerConfig &config,
                                             std::string *error, CreateFailure *failure) {
  auto g = std::make_shared<const net::Graph>(graph);
  return create_with_fallback(
      config, [&](std::string *why) { return create_onednn(*g, config, why); },
      [g](std::string *e) { return net::build_opencv_net(*g, e); }, error, failure);
}

std::unique_ptr<NetRunner> NetRunner::create(const std::string &model_file,
                                             const std::string &model_config,
                                             const RunnerConfig &config, std::string *error,
                                             const LoadOptions &options, CreateFailure *failure) {
  // A catalogued model (every preset's file) must be the catalogued bytes:
  // a damaged one loads and finds nobody without a word. Settings first, as
  // create_with_fallback reports them.
  std::string local_error;
  if (!error) error = &local_error;
  if (check_runner_config(config, error) &&
      !verify_catalogued_model(model_file, model_config, error)) {
    if (failure) *failure = CreateFailure::kLoadFailed;
    return nullptr;
  }
  return create_with_fallback(
      config,
      [&](std::string *why) {
        return create_onednn(model_file, model_config, config, options, why);
      },
      [model_file, model_config, options](std::string *e) {
        return load_network(model_file, model_config, e, options);
      },
      error, failure);
}

std::string NetRunner::engine_description() const {
  if (graph_) {
    for (const Instance &i : instances_)
      if (i.onednn) return i.onednn->describe();
    return "oneDNN";
  }
  std::string s = std::string("OpenCV DNN ") + CV_VERSION + " fp32, " +
                  (config_.device == DnnDevice::kOpenCL ? "OpenCL target" : "CPU target") + ", " +
                  std::to_string(cv::getNumThreads()) + " threads";
  return s;
}

bool NetRunner::configure(cv::dnn::Net &net, std::vector<std::string> *out_names,
                          std::string *error) {
  try {
    net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net.setPreferableTarget(config_.device == DnnDevice::kOpenCL ? cv::dnn::DNN_TARGET_OPENCL
                                                                 : cv::dnn::DNN_TARGET_CPU);
    *out_names = net.getUnconnectedOutLayersNames();
  } catch (const cv::Exception &e) {
    *error = std::string("cannot configure the network: ") + e.err;
    return false;
  }
  if (out_names->empty()) {
    *error = "the network has no output layer";
    return false;
  }
  return true;
}

std::unique_ptr<NetRunner> NetRunner::another(std::string *error) const {
  if (!graph_ && !factory_) {
    *error = "this runner was made from a single network and has no way to make another";
    return nullptr;
  }
  std::unique_ptr<NetRunner> r(new NetRunner());
  r->config_ = config_;
  r->factory_ = factory_;
  r->graph_ = graph_;  // immutable once compiled: shared by every runner
  r->precision_ = precision_;
  r->engine_note_ = engine_note_;
  return r;
}

NetRunner::Instance *NetRunner::instance_for(int width, int height, std::string *error) {
  for (Instance &i : instances_)
    if (i.width == width && i.height == height) return &i;
  Instance inst;
  inst.width = width;
  inst.height = height;
  if (graph_) {
    net::OneDnnEngine::Options opt;
    opt.threads = config_.threads;
    opt.precision = precision_;
    inst.onednn = net::OneDnnEngine::create(*graph_, width, height, opt, error);
    if (!inst.onednn) {
      *error = "oneDNN engine for input " + std::to_string(width) + "x" + std::to_string(height) +
               ": " + *error;
      return nullptr;
    }
    if (instances_.size() >= kMaxInstances) instances_.erase(instances_.begin());
    instances_.push_back(std::move(inst));
    return &instances_.back();
  }
  if (!spare_.empty()) {
    inst.net = std::move(spare_);
    spare_ = cv::dnn::Net();
  } else if (factory_) {
    std::string e;
    inst.net = factory_(&e);
    if (inst.net.empty()) {
      *error = "cannot load another network instance for input " + std::to_string(width) + "x" +
               std::to_string(height) + ": " + e;
      return nullptr;
    }
  } else {
    *error = "this runner holds one network instance and cannot change its input size to " +
             std::to_string(width) + "x" + std::to_string(height);
    return nullptr;
  }
  if (!configure(inst.net, &inst.out_names, error)) return nullptr;
  // Bounded: a stream that keeps changing size (net-width=-1) drops the oldest.
  if (instances_.size() >= kMaxInstances) instances_.erase(instances_.begin());
  instances_.push_back(std::move(inst));
  return &instances_.back();
}

bool NetRunner::forward(Instance &inst, const cv::Mat &blob, cv::Mat *out_chw, std::string *error) {
  if (inst.onednn) {
    net::OneDnnEngine &e = *inst.onednn;
    if (blob.dims != 4 || blob.type() != CV_32F || !blob.isContinuous() || blob.size[0] != 1 ||
        blob.size[1] != e.input_channels() || blob.size[2] != inst.height ||
        blob.size[3] != inst.width) {
      *error = "the input blob does not fit the oneDNN engine (1x" +
               std::to_string(e.input_channels()) + "x" + std::to_string(inst.height) + "x" +
               std::to_string(inst.width) + " float expected)";
      return false;
    }
    const int sizes[] = {e.output_channels(), e.output_height(), e.output_width()};
    out_chw->create(3, sizes, CV_32F);
    return e.forward(blob.ptr<float>(), out_chw->ptr<float>(), error);
  }
  try {
    inst.net.setInput(blob);
    inst.net.forward(outs_, inst.out_names);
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

std::optional<int> NetRunner::probe(int frame_width, int frame_height, std::string *error) {
  std::string local_error;
  if (!error) error = &local_error;
  cv::Mat grey(std::max(frame_height, 16), std::max(frame_width, 16), CV_8UC3,
               cv::Scalar::all(128));
  FrameView f;
  f.format = PixelFormat::kBgr;
  f.width = grey.cols;
  f.height = grey.rows;
  f.planes[0] = grey.data;
  f.strides[0] = grey.step[0];
  RunResult r;
  const int saved = config_.scale_number;
  config_.scale_number = 1;  // one forward is enough to learn the layout
  const bool ok = run(f, &r, error);
  config_.scale_number = saved;
  if (!ok) return std::nullopt;
  return r.tensor.size[0];
}

bool NetRunner::run(const FrameView &frame, RunResult *result, std::string *error) {
  std::string local_error;
  if (!error) error = &local_error;
  const auto base = net_input_size(config_, {frame.width, frame.height}, error);
  if (!base) return false;
  std::vector<ScaleLevel> levels =
      scale_levels(base->width, base->height, config_.scale_number, config_.scale_gap, error);
  if (levels.empty()) return false;
  if (blobs_.size() < levels.size()) blobs_.resize(levels.size());

  for (size_t i = 0; i < levels.size(); ++i) {
    NetGeometry g;
    g.net_width = levels[i].net_width;
    g.net_height = levels[i].net_height;
    if (!pre_.run(frame, config_.input, g, &blobs_[i], error)) return false;
    Instance *inst = instance_for(g.net_width, g.net_height, error);
    if (!inst) return false;
    cv::Mat &out = i == 0 ? result->tensor : scratch_;
    // result->tensor must not alias a buffer the caller still holds from the
    // previous frame (it may sit in a GBytes); a fresh header each frame.
    if (i == 0) out = cv::Mat();
    if (!forward(*inst, blobs_[i], &out, error)) return false;
    if (i == 0) {
      last_width_ = g.net_width;
      last_height_ = g.net_height;
    }
    g.grid_height = out.size[1];
    g.grid_width = out.size[2];
    const CellTransform t = compute_geometry(g);
    if (i == 0) {
      result->geometry = g;
      result->transform = t;
      result->stride = static_cast<float>(g.net_height) / g.grid_height;
      if (levels.size() > 1) merger_.reset(out, t);
    } else if (!merger_.add(out, t, error)) {
      return false;
    }
  }
  if (levels.size() > 1) result->tensor = merger_.result();
  return true;
}

bool NetRunner::forward_last_blob(cv::Mat *out, std::string *error) {
  std::string local_error;
  if (!error) error = &local_error;
  Instance *inst = nullptr;
  for (Instance &i : instances_)
    if (i.width == last_width_ && i.height == last_height_) inst = &i;
  if (blobs_.empty() || blobs_[0].empty() || !inst) {
    *error = "run() has not prepared a blob yet";
    return false;
  }
  if (inst->onednn) return forward(*inst, blobs_[0], out, error);
  try {
    inst->net.setInput(blobs_[0]);
    *out = inst->net.forward(inst->out_names[0]);
  } catch (const cv::Exception &e) {
    *error = e.err;
    return false;
  }
  return true;
}

}  // namespace pose
