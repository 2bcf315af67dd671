// From heatmaps and PAFs to people: peak finding, limb scoring and the paper's
// greedy association (Cao et al., TPAMI, Sections 2.2-2.4), designed to run
// on the network's own grid (see docs/ALGORITHM.md for every step and default).
// Plain C++: no GStreamer types.
#pragma once

#include <string>
#include <vector>

#include "pose/geometry.h"
#include "pose/models.h"
#include "pose/tensor.h"

namespace pose {

// Larger refinement windows mix in neighbouring people; 8 cells is already 64
// net pixels. ParseParams::refine_radius must not exceed it.
inline constexpr int kMaxRefineRadius = 8;

// A default-constructed ParseParams holds OpenPose's values; use
// defaults_for() for the layout's defaults (COCO-18's differ, by measurement).
struct ParseParams {
  float peak_threshold = 0.05f;      // heatmap value a peak must exceed
  float paf_threshold = 0.05f;       // per-sample PAF.direction threshold
  float min_above_fraction = 0.95f;  // fraction of samples above paf_threshold
  int min_parts = 3;                 // people with fewer parts are dropped
  float min_score = 0.4f;            // ... or with a lower person score / part count
  int max_people = 0;                // 0 = no limit; else keep the best (OpenPose)
  int max_peaks_per_part = 127;      // cap per heatmap (OpenPose's default)
  // Refinement window half-size in cells for the sub-pixel peak position,
  // 0 .. kMaxRefineRadius.
  int refine_radius = 1;
  // The distance prior of the paper's public code and tf-pose, on the scored
  // candidates of both backends (docs/ALGORITHM.md, "Distance prior"): the
  // score becomes score + min(distance_prior * map height / length - 1, 0),
  // and the candidate must stay above 0. 0 = off (OpenPose); they use 0.5.
  float distance_prior = 0.f;

  static ParseParams defaults_for(ModelType type);
};

// One heatmap peak, in continuous cell coordinates (cell centre = integer).
struct Peak {
  float x = 0, y = 0;
  float score = 0;  // heatmap value at the peak
  int id = 0;       // index in the part's peak list
};

struct Keypoint {
  float x = 0, y = 0;    // frame pixels (or cells before transform)
  float confidence = 0;  // heatmap value of the peak, 0 if missing
  bool valid = false;
};

struct Person {
  std::vector<Keypoint> keypoints;  // one per part of the model
  // OpenPose's person score: the sum of its part (peak) and limb (PAF) scores.
  // GstPoseMeta's `score` is mean_score(); the sum and OpenPose's normalised
  // score (sum / (parts + limbs of the model)) are in the meta too
  // (docs/METADATA.md, "Scores").
  float score = 0;
  int num_parts = 0;  // parts found (valid keypoints)
  // Bounding box of the valid keypoints (frame pixels).
  float bbox_x = 0, bbox_y = 0, bbox_w = 0, bbox_h = 0;
  // What min_score is compared with, and GstPoseMeta's person score.
  float mean_score() const { return num_parts > 0 ? score / num_parts : 0.f; }
};

enum class ParseStatus {
  kOk = 0,
  kEmptyTensor,      // null data or zero-sized dimension
  kChannelMismatch,  // channel count does not fit the model's layout
  kNonFinite,        // NaN or infinity in the maps
  kBadParams,        // a threshold out of range
};

struct ParseResult {
  ParseStatus status = ParseStatus::kOk;
  std::string error;  // human-readable reason when status != kOk
  std::vector<Person> people;
  bool ok() const { return status == ParseStatus::kOk; }
};

// ---- The steps, exposed for tests and for the OpenCL path -----------------

// Peaks of one heatmap (h x w, element strides): value > threshold, >= its 8
// neighbours (plateaus give one peak), refined to sub-cell precision by the
// weighted mean of the (2r+1)^2 window. At most max_peaks, best first if capped,
// then returned in raster order with ids 0..n-1.
std::vector<Peak> find_peaks(const float *map, int height, int width, std::ptrdiff_t row_stride,
                             std::ptrdiff_t col_stride, float threshold, int max_peaks,
                             int refine_radius = 1);

// Line integral of the PAF between two points (cell coordinates), Eq. 10-11 by
// sampling: n samples, PAF bilinearly interpolated at each. `sample_step` is the
// net-input-pixel size of a cell (the stride), used for OpenPose's sample count.
// The channels are absolute tensor channels (layout.paf_offset + LimbDef::paf_x
// / paf_y). Samples are visited from the middle of the limb and scoring stops
// once the limb can no longer pass, so `above` of a rejected limb may count
// only the samples visited.
struct LimbScore {
  float score = 0;  // mean of the passing samples' dot products (OpenPose)
  int samples = 0;
  int above = 0;       // samples with dot product > paf_threshold
  bool valid = false;  // above / samples >= min_above_fraction and score > 0
};
LimbScore score_limb(const TensorView &tensor, int paf_x_channel, int paf_y_channel, const Peak &a,
                     const Peak &b, float stride, const ParseParams &params);

// A scored connection candidate between peak ids of part_a and part_b.
struct Connection {
  int limb = 0;  // index into ModelDef::limbs
  int peak_a = 0, peak_b = 0;
  float score = 0;  // limb score (sorting key adds the peak scores, see .cpp)
};

// Greedy association of all candidates into people (cell coordinates), then the
// per-person filters and max_people. peaks[p] are the peaks of part p.
std::vector<Person> associate(const ModelDef &model, const std::vector<std::vector<Peak>> &peaks,
                              std::vector<Connection> candidates, const ParseParams &params);

// Input checks of parse(), in its order and with its messages: an ok result
// (no people) or the error. Shared by every backend so none can differ.
ParseResult validate_parse_input(const ModelDef &model, const TensorView &tensor,
                                 const CellTransform &transform, const ParseParams &params,
                                 float stride);

// Sets the person's box from its valid keypoints (zero if none).
void update_bbox(Person *person);

// Cells -> frame pixels for every valid keypoint, and each person's box.
void map_people_to_frame(const CellTransform &transform, std::vector<Person> *people);

// ---- The whole post-processing --------------------------------------------

// tensor: the raw network output (layout per model.layout). stride: net-input
// pixels per output cell (8 for all supported models). transform: cells ->
// frame pixels (compute_geometry); keypoints and boxes come out in frame pixels.
ParseResult parse(const ModelDef &model, const TensorView &tensor, const CellTransform &transform,
                  const ParseParams &params, float stride = 8.f);

const char *parse_status_name(ParseStatus status);

}  // namespace pose
