#include "pose/net/net_runner.h"

namespace pose {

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

RunnerConfig runner_config_for(const std::string &model_file, const std::string &model_config) {
  RunnerConfig config;
  config.model_file = model_file;
  config.model_config = model_config;
  const ModelFormat format = net::model_format(model_file, model_config);
  config.size_multiple = net_size_multiple(format);
  config.input = default_input_spec(format);
  return config;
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

std::unique_ptr<NetRunner> NetRunner::create(const RunnerConfig &config, std::string *error,
                                             CreateFailure *failure) {
  std::string local_error;
  if (!error) error = &local_error;
  if (failure) *failure = CreateFailure::kNone;
  // Sizes are validated up front so bad properties fail at start, not per frame.
  if (!check_runner_config(config, error)) {
    if (failure) *failure = CreateFailure::kInvalidSettings;
    return nullptr;
  }
  const cv::Size first = *net_input_size(config, kStandInFrame, error);
  net::ModelSource model;
  model.file = config.model_file;
  model.config = config.model_config;
  model.import = config.load;
  model.graph = config.graph;
  net::EngineRequest request;
  request.choice = config.engine;
  request.precision = config.precision;
  request.opencl = config.device == DnnDevice::kOpenCL;
  request.threads = config.threads;
  request.parallel_frames = config.parallel_frames;
  request.cores = config.cores;
  request.width = first.width;
  request.height = first.height;
  net::SelectedEngine selected;
  if (!net::select_engine(model, request, &selected, error, failure)) return nullptr;
  std::unique_ptr<NetRunner> r(new NetRunner());
  r->config_ = config;
  r->config_.precision = selected.precision;
  r->config_.threads = selected.threads;
  r->kind_ = selected.kind;
  r->make_engine_ = std::move(selected.make);
  r->precision_ = selected.precision;
  r->parallel_frames_ = selected.parallel_frames;
  r->threads_ = selected.threads;
  r->engine_note_ = std::move(selected.why);
  Instance inst;
  inst.width = first.width;
  inst.height = first.height;
  inst.engine = std::move(selected.first);
  r->instances_.push_back(std::move(inst));
  return r;
}

std::string NetRunner::engine_description() const {
  for (const Instance &i : instances_)
    if (i.engine) return i.engine->describe();
  return kind_ == net::EngineKind::kOneDnn ? "oneDNN" : "OpenCV DNN";
}

std::unique_ptr<NetRunner> NetRunner::another(std::string * /*error*/) const {
  std::unique_ptr<NetRunner> r(new NetRunner());
  r->config_ = config_;
  r->kind_ = kind_;
  r->make_engine_ = make_engine_;  // shares the model: immutable once read
  r->precision_ = precision_;
  r->parallel_frames_ = parallel_frames_;
  r->threads_ = threads_;
  r->engine_note_ = engine_note_;
  return r;
}

NetRunner::Instance *NetRunner::instance_for(int width, int height, std::string *error) {
  for (Instance &i : instances_)
    if (i.width == width && i.height == height) return &i;
  Instance inst;
  inst.width = width;
  inst.height = height;
  std::string e;
  inst.engine = make_engine_(width, height, &e);
  if (!inst.engine) {
    *error = std::string(kind_ == net::EngineKind::kOneDnn ? "oneDNN engine"
                                                           : "another network instance") +
             " for input " + std::to_string(width) + "x" + std::to_string(height) + ": " + e;
    return nullptr;
  }
  // Bounded: a stream that keeps changing size (net-width=-1) drops the oldest.
  if (instances_.size() >= kMaxInstances) instances_.erase(instances_.begin());
  instances_.push_back(std::move(inst));
  return &instances_.back();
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
    if (!inst->engine->forward(blobs_[i], &out, error)) return false;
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

}  // namespace pose
