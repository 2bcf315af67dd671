// Model and skeleton definitions (COCO-18, BODY_25, MPI-15).
//
// The data itself lives in models.cpp, one table per model; every element, the
// overlay and the docs read it from there. No GStreamer types here.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace pose {

enum class ModelType { kCoco18 = 0, kBody25 = 1, kMpi15 = 2 };

// A limb: the part pair it joins and the two PAF channels (x then y) that point
// from part_a to part_b. Channels are indices into the PAF block of the output
// (add Layout::paf_offset for the absolute channel).
struct LimbDef {
  int part_a;
  int part_b;
  int paf_x;
  int paf_y;
  // A redundant limb (e.g. COCO shoulder-ear) adds evidence to the association
  // but never creates a new person and is not drawn.
  bool redundant;
};

struct Rgb {
  uint8_t r, g, b;
};

// Where heatmaps, background and PAFs sit in the network's output channels.
struct OutputLayout {
  int num_channels;    // total channels of the output tensor
  int heatmap_offset;  // first part heatmap channel
  int background;      // background heatmap channel, -1 if none
  int paf_offset;      // first PAF channel
  int num_pafs;        // PAF channels (2 per limb)
};

// The post-processing defaults for this layout. COCO-18's were chosen by
// measurement with gst-pose-eval on the models gst-pose ships (docs/ACCURACY.md);
// BODY_25's and MPI-15's are OpenPose's (docs/ALGORITHM.md), as nothing here
// can measure those models.
struct ParseDefaults {
  float peak_threshold;      // heatmap NMS threshold
  float paf_threshold;       // per-sample PAF score threshold
  float min_above_fraction;  // fraction of samples that must pass
  int min_parts;             // people with fewer parts are dropped
  float min_score;           // people with a lower mean score are dropped
  int refine_radius;         // sub-cell peak refinement window half-size
};

struct ModelDef {
  ModelType type;
  std::string_view name;  // "coco-18", "body-25", "mpi-15"
  std::vector<std::string_view> part_names;
  std::vector<LimbDef> limbs;
  // Pairs drawn by the overlay, with OpenPose's colours (one per pair and one
  // per part).
  std::vector<std::array<int, 2>> render_pairs;
  std::vector<Rgb> render_pair_colours;
  std::vector<Rgb> part_colours;
  OutputLayout layout;
  ParseDefaults defaults;
  int num_parts() const { return static_cast<int>(part_names.size()); }
};

const ModelDef &model_def(ModelType type);
// All known models, in ModelType order.
const std::vector<const ModelDef *> &all_models();
// Infers the model from the output channel count (57, 78, 44), if unique.
std::optional<ModelType> model_type_from_channels(int channels);
// "coco-18", "body-25", "mpi-15" (also accepts "coco", "body25", "mpi").
std::optional<ModelType> model_type_from_name(std::string_view name);

}  // namespace pose
