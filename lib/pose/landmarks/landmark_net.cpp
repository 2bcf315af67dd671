// LandmarkNet: import, engines and decoding (landmark_net.h).
#include "pose/landmarks/landmark_net.h"

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "pose/landmarks/face_layout.h"
#include "pose/net/onednn_engine.h"
#include "pose/net/opencv_graph.h"
#include "pose/net/tfjs_graph.h"

namespace pose::landmarks {

namespace {

// Where an output of the graph lies in the concatenated output, or -1.
int output_offset(const net::Graph &graph, const std::string &name, int channels) {
  int offset = 0;
  for (size_t i = 0; i < graph.output_names.size() && i < graph.output_channels.size(); ++i) {
    if (graph.output_names[i] == name) return graph.output_channels[i] == channels ? offset : -1;
    offset += graph.output_channels[i];
  }
  return -1;
}

// RGB bytes -> RGB float in [0, 1], NCHW (what both engines take).
void to_nchw(const cv::Mat &crop_rgb, std::vector<float> *blob) {
  const int n = crop_rgb.rows * crop_rgb.cols;
  blob->resize(static_cast<size_t>(3 * n));
  float *r = blob->data(), *g = r + n, *b = g + n;
  for (int y = 0; y < crop_rgb.rows; ++y) {
    const auto *px = crop_rgb.ptr<unsigned char>(y);
    for (int x = 0; x < crop_rgb.cols; ++x, px += 3) {
      const int i = y * crop_rgb.cols + x;
      r[i] = px[0] * (1.f / 255.f);
      g[i] = px[1] * (1.f / 255.f);
      b[i] = px[2] * (1.f / 255.f);
    }
  }
}

class OneDnnLandmarkNet : public LandmarkNet {
 public:
  OneDnnLandmarkNet(LandmarkKind kind, std::unique_ptr<net::OneDnnEngine> engine)
      : LandmarkNet(kind), engine_(std::move(engine)) {}
  std::string describe() const override { return engine_->describe(); }
  bool forward(const cv::Mat &crop_rgb, std::vector<float> *out, std::string *error) override {
    to_nchw(crop_rgb, &blob_);
    out->resize(static_cast<size_t>(engine_->output_channels()) * engine_->output_height() *
                engine_->output_width());
    return engine_->forward(blob_.data(), out->data(), error);
  }
  void set_offsets(int points, int presence, int handedness) {
    points_offset_ = points;
    presence_offset_ = presence;
    handedness_offset_ = handedness;
  }

 private:
  std::unique_ptr<net::OneDnnEngine> engine_;
  std::vector<float> blob_;
};

class OpenCvLandmarkNet : public LandmarkNet {
 public:
  OpenCvLandmarkNet(LandmarkKind kind, cv::dnn::Net net) : LandmarkNet(kind), net_(net) {}
  std::string describe() const override { return "OpenCV DNN " CV_VERSION " fp32"; }
  bool forward(const cv::Mat &crop_rgb, std::vector<float> *out, std::string *error) override {
    to_nchw(crop_rgb, &blob_);
    const int shape[4] = {1, 3, crop_rgb.rows, crop_rgb.cols};
    try {
      net_.setInput(cv::Mat(4, shape, CV_32F, blob_.data()));
      cv::Mat o = net_.forward();
      out->assign(o.ptr<float>(), o.ptr<float>() + o.total());
    } catch (const cv::Exception &e) {
      *error = std::string("OpenCV DNN forward failed: ") + e.what();
      return false;
    }
    return true;
  }
  void set_offsets(int points, int presence, int handedness) {
    points_offset_ = points;
    presence_offset_ = presence;
    handedness_offset_ = handedness;
  }

 private:
  cv::dnn::Net net_;
  std::vector<float> blob_;
};

}  // namespace

std::unique_ptr<LandmarkNet> LandmarkNet::load(const std::string &json_path, LandmarkKind kind,
                                               const std::string &engine, int threads,
                                               std::string *error) {
  net::Graph graph;
  if (!net::read_tfjs_graph(json_path, &graph, error)) return nullptr;
  const bool hand = kind == LandmarkKind::kHand;
  const int size = hand ? 224 : 192;
  const int points = output_offset(graph, hand ? "Identity" : "Identity_2", hand ? 63 : 1404);
  const int presence = output_offset(graph, "Identity_1", 1);
  const int handedness = hand ? output_offset(graph, "Identity_2", 1) : -1;
  if (points < 0 || presence < 0 || (hand && handedness < 0)) {
    *error = "'" + json_path + "' does not have the outputs of MediaPipe's " +
             (hand ? "hand landmark model (Identity 63, Identity_1 1, Identity_2 1)"
                   : "face mesh (Identity_1 1, Identity_2 1404)");
    return nullptr;
  }
  std::string onednn_error;
  if (engine != "opencv" && net::onednn_built()) {
    net::OneDnnEngine::Options options;
    options.threads = threads;
    auto e = net::OneDnnEngine::create(graph, size, size, options, &onednn_error);
    if (e) {
      auto n = std::make_unique<OneDnnLandmarkNet>(kind, std::move(e));
      n->set_offsets(points, presence, handedness);
      return n;
    }
  } else if (engine != "opencv") {
    onednn_error = "gst-pose was built without oneDNN";
  }
  if (engine == "onednn") {
    *error = "the oneDNN engine cannot run '" + json_path + "': " + onednn_error;
    return nullptr;
  }
  net::OpenCvNetOptions o;
  o.input_height = o.input_width = size;
  cv::dnn::Net cvnet = net::build_opencv_net(graph, o, error);
  if (cvnet.empty()) return nullptr;
  auto n = std::make_unique<OpenCvLandmarkNet>(kind, cvnet);
  n->set_offsets(points, presence, handedness);
  return n;
}

bool LandmarkNet::run(const cv::Mat &frame, int to_rgb, const std::vector<CropBox> &crops,
                      std::vector<LandmarkResult> *results, std::string *error) {
  results->clear();
  std::vector<float> out;
  cv::Mat crop;
  for (const CropBox &box : crops) {
    const CropTransform t(box, input_size());
    if (to_rgb >= 0)
      cv::cvtColor(extract_crop(frame, t), crop, to_rgb);
    else
      crop = extract_crop(frame, t);
    if (!forward(crop, &out, error)) return false;
    results->push_back(
        decode_landmarks(kind_, out, points_offset_, presence_offset_, handedness_offset_, t));
  }
  return true;
}

LandmarkResult decode_landmarks(LandmarkKind kind, const std::vector<float> &out, int points_offset,
                                int presence_offset, int handedness_offset,
                                const CropTransform &transform) {
  LandmarkResult r;
  const int n = kind == LandmarkKind::kHand ? 21 : kFaceMeshPoints;
  if (points_offset < 0 || static_cast<size_t>(points_offset + 3 * n) > out.size() ||
      presence_offset < 0 || static_cast<size_t>(presence_offset) >= out.size())
    return r;
  r.presence = out[presence_offset];
  if (handedness_offset >= 0 && static_cast<size_t>(handedness_offset) < out.size())
    r.handedness = out[handedness_offset];
  std::vector<cv::Point2d> pts(n);
  for (int i = 0; i < n; ++i)
    pts[i] = transform.model_to_frame(out[points_offset + 3 * i], out[points_offset + 3 * i + 1]);
  if (kind == LandmarkKind::kHand) {
    r.points = std::move(pts);
  } else {
    r.points = openpose_face_from_mesh(pts);
    r.mesh = std::move(pts);
  }
  return r;
}

}  // namespace pose::landmarks
