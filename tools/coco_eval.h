// COCO keypoint evaluation: pycocotools' COCOeval(iouType='keypoints') in C++.
//
// What it reproduces, step by step (see docs/ACCURACY.md for the definition):
//  - ground truth is ignored when it is a crowd region or has num_keypoints == 0,
//    and (per area range) when its `area` lies outside the range;
//  - detections are sorted by score with a stable sort (numpy's mergesort), at
//    most max_dets (20) per image and category;
//  - OKS with the 17 COCO sigmas and the GT `area` as scale; a GT with no
//    labelled keypoint is compared by the distance of each detected keypoint to
//    its bounding box doubled on every side, as pycocotools does;
//  - greedy matching per OKS threshold (.50:.05:.95), crowd GT matchable many
//    times, matches on ignored GT ignored, unmatched detections outside the area
//    range ignored (a detection's area is the box of all its keypoints, 0,0
//    placeholders included, as COCO.loadRes computes it);
//  - 101-point interpolated precision and max recall per category and area
//    range, averaged over the entries that exist (-1 marks "no GT").
// No GLib type appears in this header; json-glib is used inside coco_eval.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pose::eval {

// A value or an error message (the error says what was wrong and where).
template <typename T>
class Expected {
 public:
  static Expected success(T value) {
    Expected e;
    e.value_ = std::move(value);
    return e;
  }
  static Expected failure(std::string message) {
    Expected e;
    e.error_ = std::move(message);
    return e;
  }
  bool ok() const { return value_.has_value(); }
  const T &value() const { return *value_; }
  T &value() { return *value_; }
  T take() { return std::move(*value_); }
  const std::string &error() const { return error_; }

 private:
  std::optional<T> value_;
  std::string error_;
};

// The 17 COCO keypoints, in the order results and ground truth use.
inline constexpr int kCocoKeypoints = 17;
extern const std::array<const char *, kCocoKeypoints> kCocoKeypointNames;
// pycocotools' kpt_oks_sigmas (per keypoint, in COCO order).
extern const std::array<double, kCocoKeypoints> kCocoSigmas;

struct ImageInfo {
  int64_t id = 0;
  std::string file_name;
  int width = 0;
  int height = 0;
};

struct Category {
  int64_t id = 0;
  std::string name;
};

struct GtAnnotation {
  int64_t id = 0;
  int64_t image_id = 0;
  int64_t category_id = 0;
  bool iscrowd = false;
  int num_keypoints = 0;  // the file's field, as pycocotools reads it
  double area = 0;
  std::array<double, 4> bbox{};   // x, y, w, h
  std::vector<double> keypoints;  // x, y, v per keypoint
};

struct Dataset {
  std::vector<ImageInfo> images;  // file order
  std::vector<Category> categories;
  std::vector<GtAnnotation> annotations;  // file order
  const ImageInfo *find_image(int64_t id) const;
};

struct Detection {
  int64_t image_id = 0;
  int64_t category_id = 1;
  std::vector<double> keypoints;  // x, y, score per keypoint (0,0,0 if missing)
  double score = 0;
};

// ---- JSON ------------------------------------------------------------------

Expected<Dataset> parse_dataset_json(std::string_view text);
Expected<Dataset> load_dataset(const std::string &path);
Expected<std::vector<Detection>> parse_results_json(std::string_view text);
Expected<std::vector<Detection>> load_results(const std::string &path);
// COCO results: a JSON list of {"image_id", "category_id", "keypoints", "score"}.
// Numbers are written in their shortest exact form, so reading the file back
// gives the same doubles (and the same AP).
std::string results_to_json(const std::vector<Detection> &detections);
// Writes results_to_json() to path; returns an error message on failure.
std::optional<std::string> save_results(const std::string &path,
                                        const std::vector<Detection> &detections);

// ---- Evaluation ------------------------------------------------------------

struct AreaRange {
  std::string label;
  double lo = 0;
  double hi = 0;
};

struct EvalParams {
  std::vector<double> sigmas;          // one per keypoint
  std::vector<double> iou_thresholds;  // OKS thresholds
  std::vector<double> recall_thresholds;
  int max_dets = 20;
  std::vector<AreaRange> area_ranges;
  // pycocotools' Params(iouType='keypoints').
  static EvalParams coco_keypoints();
};

// The ten numbers of COCOeval.summarize() for keypoints, in its order.
enum Stat { kAP = 0, kAP50, kAP75, kAPm, kAPl, kAR, kAR50, kAR75, kARm, kARl, kNumStats };

struct EvalResult {
  EvalParams params;
  std::vector<int64_t> category_ids;  // evaluated categories (sorted)
  // precision[((t * R + r) * K + k) * A + a], -1 where there is no GT.
  std::vector<double> precision;
  // recall[(t * K + k) * A + a], -1 where there is no GT.
  std::vector<double> recall;
  std::array<double, kNumStats> stats{};
  int num_images = 0;      // evaluated images
  int num_scored_gt = 0;   // non-ignored GT (all areas)
  int num_detections = 0;  // detections that took part (<= max_dets per image)

  double precision_at(int t, int r, int k, int a) const;
  double recall_at(int t, int k, int a) const;
};

// OKS between one detection and one GT, exactly as computeOks (exposed for tests).
double compute_oks(const std::vector<double> &det_keypoints, const GtAnnotation &gt,
                   const std::vector<double> &sigmas);

Expected<EvalResult> evaluate(const Dataset &dataset, const std::vector<Detection> &detections,
                              const EvalParams &params = EvalParams::coco_keypoints());

// The ten lines summarize() prints, e.g.
// " Average Precision  (AP) @[ IoU=0.50:0.95 | area=   all | maxDets= 20 ] = 0.173".
std::string format_summary(const EvalResult &result);

// numpy.linspace(start, stop, num) with numpy's arithmetic (start + i * step,
// last element exactly stop), so thresholds compare as they do in pycocotools.
std::vector<double> linspace(double start, double stop, int num);

}  // namespace pose::eval
