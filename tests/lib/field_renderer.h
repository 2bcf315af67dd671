// Ground-truth fields of the paper (Cao et al., TPAMI, Sections 3.2-3.3),
// rendered on the network grid for tests and benchmarks: one Gaussian per
// visible keypoint, aggregated by max; PAFs of unit vectors within a limb width
// of each limb, averaged where limbs of the same type overlap. The output has
// the model's channel layout (heatmaps, background, PAFs), CHW.
#pragma once

#include <random>
#include <vector>

#include "pose/models.h"
#include "pose/tensor.h"

namespace pose::testing {

// A person in continuous cell coordinates (cell centre = integer).
struct TruthPerson {
  std::vector<float> x, y;
  std::vector<bool> visible;
};

struct FieldOptions {
  int grid_width = 54, grid_height = 46;
  // Gaussian sigma in cells. 0.55 makes the 3x3 weighted-mean refinement
  // accurate to about 0.03 cells for an interior peak (see test_peaks).
  float sigma = 0.55f;
  // Cells within this distance of the limb segment (a capsule) carry the
  // unit vector; >= 0.71 keeps all four bilinear taps of an on-limb sample
  // inside the limb.
  float limb_width = 1.0f;
  float peak_value = 1.0f;
  float paf_magnitude = 1.0f;
};

struct Fields {
  std::vector<float> data;  // channels x height x width
  int channels = 0, height = 0, width = 0;
  TensorView view() const { return TensorView::chw(data.data(), channels, height, width); }
};

Fields render_fields(const ModelDef &model, const std::vector<TruthPerson> &people,
                     const FieldOptions &options = {});

// A standing person of the model's skeleton whose box starts at (x0, y0) cells,
// about 4 x 7.5 cells at scale 1, each keypoint moved by up to +-jitter cells.
// Keypoints outside the cell-centre extent [0, w-1] x [0, h-1] are marked
// invisible (a network sees nothing of them either).
TruthPerson template_person(const ModelDef &model, float x0, float y0, float scale, float jitter,
                            std::mt19937 &rng, const FieldOptions &options = {});

// Marks keypoints outside [0, w-1] x [0, h-1] invisible.
void clip_to_grid(TruthPerson &person, const FieldOptions &options);

}  // namespace pose::testing
