// Running MediaPipe's hand landmark and face mesh networks (TensorFlow.js
// graph models, models/mediapipe-tfjs/) on crops, and turning their outputs
// into frame keypoints.
//
// The networks take RGB in [0, 1], NHWC 224 x 224 (hands) or 192 x 192
// (face mesh); their outputs, read from the files' signatures and checked in
// TensorFlow.js (models/mediapipe-tfjs/README.md):
//   hand: Identity 63 (21 x, y, z in crop pixels, corner convention),
//         Identity_1 1 (hand presence, a probability), Identity_2 1
//         (handedness: high for a right hand), Identity_3 63 (world points)
//   face: Identity 266 (contours), Identity_1 1 (face presence), Identity_2
//         1404 (468 x, y, z in crop pixels)
// The graph is imported once (pose::net::read_tfjs_graph) and run on the
// oneDNN engine, or on OpenCV DNN when oneDNN cannot take it.
#pragma once

#include <opencv2/core.hpp>

#include <memory>
#include <string>
#include <vector>

#include "pose/landmarks/crops.h"

namespace pose::landmarks {

enum class LandmarkKind { kHand, kFace };

// What one crop gave, in frame pixels.
struct LandmarkResult {
  float presence = 0;               // hand or face presence, 0..1
  float handedness = 0;             // hands: the network's P(right hand); faces: 0
  std::vector<cv::Point2d> points;  // 21 hand points, or 70 OpenPose face points
  std::vector<cv::Point2d> mesh;    // faces: the 468 mesh points (else empty)
};

class LandmarkNet {
 public:
  // Loads `json_path` (its .bin next to it). `threads`: oneDNN's OpenMP
  // threads (0: its default). `engine`: "auto", "onednn" or "opencv".
  static std::unique_ptr<LandmarkNet> load(const std::string &json_path, LandmarkKind kind,
                                           const std::string &engine, int threads,
                                           std::string *error);
  virtual ~LandmarkNet() = default;

  LandmarkKind kind() const { return kind_; }
  int input_size() const { return kind_ == LandmarkKind::kHand ? 224 : 192; }
  // "oneDNN 2.7.3 fp32, ..." or "OpenCV DNN", for logs.
  virtual std::string describe() const = 0;

  // Runs the network for each crop of `frame` (8-bit, 3 or 4 channels) and
  // maps the points back to the frame. `to_rgb` is the cv::cvtColor code
  // that turns a crop of `frame` into RGB (cv::COLOR_BGR2RGB, ...), or -1 when
  // it is RGB already: only the small crops are converted, never the frame.
  bool run(const cv::Mat &frame, int to_rgb, const std::vector<CropBox> &crops,
           std::vector<LandmarkResult> *results, std::string *error);

  // The raw outputs for one crop image (input_size() square, CV_8UC3 RGB):
  // the graph's output channels concatenated (128 for hands, 1671 for faces).
  virtual bool forward(const cv::Mat &crop_rgb, std::vector<float> *out, std::string *error) = 0;

 protected:
  explicit LandmarkNet(LandmarkKind kind) : kind_(kind) {}
  LandmarkKind kind_;
  // Offsets of the points and presence (and handedness) in forward()'s output.
  int points_offset_ = 0, presence_offset_ = 0, handedness_offset_ = -1;
};

// Decodes one crop's outputs (see forward()) with the crop's transform.
LandmarkResult decode_landmarks(LandmarkKind kind, const std::vector<float> &out, int points_offset,
                                int presence_offset, int handedness_offset,
                                const CropTransform &transform);

}  // namespace pose::landmarks
