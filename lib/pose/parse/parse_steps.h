// The sequential pieces of the post-processing chain, shared by its two
// backends: the CPU path (parse.cpp, peaks.cpp, limbs.cpp) and the OpenCL path
// (opencl_postprocess.cpp), which replaces only the data-parallel parts (the
// per-cell peak test and refinement, the per-pair PAF integral) and calls
// everything here for the rest. Internal to lib/pose: not installed, no
// GStreamer types.
#pragma once

#include <cstddef>
#include <vector>

#include "pose/parse/parse.h"

namespace pose::steps {

// ---- Peaks ------------------------------------------------------------------

// A cell that passed find_peaks' local-maximum test (value > threshold, >= its
// 8 neighbours inside the map).
struct PeakCandidate {
  int y = 0, x = 0;
  float value = 0;
  bool on_plateau = false;  // equals a neighbour: the plateau rule decides
  // Sub-cell position (the refinement window's weighted mean); filled by the
  // backend, before or after select_peaks.
  float refined_x = 0, refined_y = 0;
};

// One heatmap, element strides.
struct MapView {
  const float *data = nullptr;
  int height = 0, width = 0;
  std::ptrdiff_t row_stride = 0, col_stride = 0;
  float at(int y, int x) const { return data[y * row_stride + x * col_stride]; }
};

// The rest of find_peaks, on candidates in raster order: drops plateau cells
// that are not their plateau's peak (one peak per plateau of exactly equal
// values with no higher neighbour, at its first cell in raster order), then
// keeps the max_peaks best (ties: the earlier cell), in raster order.
void select_peaks(const MapView &map, int max_peaks, std::vector<PeakCandidate> *candidates);

// Candidates -> Peaks (refined position, value, ids 0..n-1 in order).
std::vector<Peak> to_peaks(const std::vector<PeakCandidate> &candidates);

// ---- Limbs ------------------------------------------------------------------

// OpenPose's score for two peaks that nearly coincide (a limb too short for
// the PAF to be sampled meaningfully): just above its default thresholds.
inline constexpr float kClosePeakScore = 0.05f + 1e-6f;
// The close-peak distance is sqrt(W*H)/kClosePeakDivisor net-input pixels.
inline constexpr double kClosePeakDivisor = 150.0;
// OpenPose's bounds on the number of PAF samples per limb.
inline constexpr int kMinLimbSamples = 5;
inline constexpr int kMaxLimbSamples = 25;

// Two peaks closer than this (net-input pixels: length in cells * stride) get
// kClosePeakScore when their PAF integral fails.
double close_peak_distance(int height, int width, float stride);

// Every (limb, peak a, peak b) pair in the order the association expects:
// limb by limb, a-major, b-minor. score(limb index, a, b, &score) returns
// whether the pair is a candidate; the valid ones become Connections.
template <typename ScorePair>
std::vector<Connection> collect_candidates(const ModelDef &model,
                                           const std::vector<std::vector<Peak>> &peaks,
                                           ScorePair &&score) {
  std::vector<Connection> out;
  for (size_t k = 0; k < model.limbs.size(); ++k) {
    const LimbDef &l = model.limbs[k];
    for (const Peak &a : peaks[static_cast<size_t>(l.part_a)]) {
      for (const Peak &b : peaks[static_cast<size_t>(l.part_b)]) {
        float s = 0.f;
        if (score(static_cast<int>(k), a, b, &s))
          out.push_back({static_cast<int>(k), a.id, b.id, s});
      }
    }
  }
  return out;
}

// ParseParams::distance_prior on the candidates of both backends: the
// penalised scores, and the candidates they leave at or below 0 dropped.
// The map is height x width cells.
void apply_limb_priors(const ModelDef &model, const std::vector<std::vector<Peak>> &peaks,
                       const ParseParams &params, int height, int width, float stride,
                       std::vector<Connection> *candidates);

// ---- The chain --------------------------------------------------------------

// find_peaks on every part heatmap of the tensor (the CPU step).
std::vector<std::vector<Peak>> find_all_peaks(const ModelDef &model, const TensorView &tensor,
                                              const ParseParams &params);

// score_limb on every pair, as connection candidates (the CPU step).
std::vector<Connection> score_all_candidates(const ModelDef &model, const TensorView &tensor,
                                             const std::vector<std::vector<Peak>> &peaks,
                                             const ParseParams &params, float stride);

// parse() with the two data-parallel steps supplied by a backend:
// validation, peaks = find_peaks_step(), candidates = score_step(peaks),
// association, frame pixels. Exceptions of the steps propagate.
template <typename FindPeaksStep, typename ScoreStep>
ParseResult run_chain(const ModelDef &model, const TensorView &tensor,
                      const CellTransform &transform, const ParseParams &params, float stride,
                      FindPeaksStep &&find_peaks_step, ScoreStep &&score_step) {
  ParseResult result = validate_parse_input(model, tensor, transform, params, stride);
  if (!result.ok()) return result;
  const std::vector<std::vector<Peak>> peaks = find_peaks_step();
  std::vector<Connection> candidates = score_step(peaks);
  apply_limb_priors(model, peaks, params, tensor.height, tensor.width, stride, &candidates);
  result.people = associate(model, peaks, std::move(candidates), params);
  map_people_to_frame(transform, &result.people);
  return result;
}

}  // namespace pose::steps
