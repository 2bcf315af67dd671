// parse(): validation, then peaks -> limb candidates -> association -> frame
// pixels. The steps live in peaks.cpp, limbs.cpp and association.cpp, the
// chain in parse_steps.h (shared with the OpenCL backend); this file checks
// the input and runs the chain with the CPU steps.
#include "pose/parse/parse.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "pose/parse/parse_steps.h"

namespace pose {
namespace {

ParseResult failure(ParseStatus status, std::string message) {
  ParseResult r;
  r.status = status;
  r.error = std::move(message);
  return r;
}

std::string layout_text(const ModelDef &m) {
  return std::to_string(m.layout.num_channels) + " (" + std::to_string(m.num_parts()) +
         " heatmaps" + (m.layout.background >= 0 ? " + background" : "") + " + " +
         std::to_string(m.layout.num_pafs) + " PAFs)";
}

std::string check_params(const ParseParams &p, float stride) {
  auto finite = [](float v) { return std::isfinite(v); };
  if (!finite(p.peak_threshold)) return "peak-threshold must be a finite number";
  if (!finite(p.paf_threshold)) return "paf-threshold must be a finite number";
  if (!(p.min_above_fraction >= 0.f && p.min_above_fraction <= 1.f))
    return "min-above-fraction must be in [0, 1], got " + std::to_string(p.min_above_fraction);
  if (p.min_parts < 0) return "min-parts must be >= 0, got " + std::to_string(p.min_parts);
  if (!finite(p.min_score)) return "min-score must be a finite number";
  if (p.max_people < 0)
    return "max-people must be >= 0 (0 = no limit), got " + std::to_string(p.max_people);
  if (p.max_peaks_per_part < 1)
    return "max-peaks-per-part must be >= 1, got " + std::to_string(p.max_peaks_per_part);
  if (p.refine_radius < 0 || p.refine_radius > kMaxRefineRadius)
    return "refine-radius must be in [0, " + std::to_string(kMaxRefineRadius) + "], got " +
           std::to_string(p.refine_radius);
  if (!(p.distance_prior >= 0.f && std::isfinite(p.distance_prior)))
    return "distance-prior must be a finite number >= 0 (0 = off), got " +
           std::to_string(p.distance_prior);
  if (!(std::isfinite(stride) && stride > 0.f))
    return "stride must be > 0, got " + std::to_string(stride);
  return {};
}

// First non-finite value of the channels the parse reads, or false.
bool find_non_finite(const TensorView &t, int first, int last, int *bad_c, int *bad_y, int *bad_x) {
  for (int c = first; c < last; ++c) {
    const float *ch = t.channel(c);
    for (int y = 0; y < t.height; ++y) {
      const float *row = ch + y * t.row_stride;
      // A branch-free accumulation the compiler vectorises: inf - inf and any
      // NaN give NaN, so one NaN check per row is enough.
      float acc = 0.f;
      for (int x = 0; x < t.width; ++x) acc += row[x * t.col_stride] * 0.f;
      if (acc == acc) continue;
      for (int x = 0; x < t.width; ++x) {
        if (!std::isfinite(row[x * t.col_stride])) {
          *bad_c = c, *bad_y = y, *bad_x = x;
          return true;
        }
      }
    }
  }
  return false;
}

}  // namespace

ParseParams ParseParams::defaults_for(ModelType type) {
  const ParseDefaults &d = model_def(type).defaults;
  ParseParams p;
  p.peak_threshold = d.peak_threshold;
  p.paf_threshold = d.paf_threshold;
  p.min_above_fraction = d.min_above_fraction;
  p.min_parts = d.min_parts;
  p.min_score = d.min_score;
  p.refine_radius = d.refine_radius;
  return p;
}

const char *parse_status_name(ParseStatus status) {
  switch (status) {
    case ParseStatus::kOk:
      return "ok";
    case ParseStatus::kEmptyTensor:
      return "empty-tensor";
    case ParseStatus::kChannelMismatch:
      return "channel-mismatch";
    case ParseStatus::kNonFinite:
      return "non-finite";
    case ParseStatus::kBadParams:
      return "bad-params";
  }
  return "unknown";
}

ParseResult validate_parse_input(const ModelDef &model, const TensorView &tensor,
                                 const CellTransform &transform, const ParseParams &params,
                                 float stride) {
  if (tensor.data == nullptr)
    return failure(ParseStatus::kEmptyTensor, "tensor has no data (null pointer)");
  if (tensor.channels <= 0 || tensor.height <= 0 || tensor.width <= 0)
    return failure(ParseStatus::kEmptyTensor,
                   "tensor has an empty dimension: " + std::to_string(tensor.channels) + " x " +
                       std::to_string(tensor.height) + " x " + std::to_string(tensor.width) +
                       " (channels x height x width)");
  if (tensor.channels != model.layout.num_channels)
    return failure(ParseStatus::kChannelMismatch,
                   "model " + std::string(model.name) + " expects " + layout_text(model) +
                       " channels, the tensor has " + std::to_string(tensor.channels));
  if (std::string e = check_params(params, stride); !e.empty())
    return failure(ParseStatus::kBadParams, e);
  if (!(std::isfinite(transform.scale_x) && std::isfinite(transform.scale_y) &&
        std::isfinite(transform.offset_x) && std::isfinite(transform.offset_y) &&
        transform.scale_x != 0 && transform.scale_y != 0))
    return failure(ParseStatus::kBadParams, "cell transform must have finite, non-zero scales");

  int bc = 0, by = 0, bx = 0;
  if (find_non_finite(tensor, 0, tensor.channels, &bc, &by, &bx)) {
    const float v = tensor.at(bc, by, bx);
    return failure(ParseStatus::kNonFinite,
                   std::string("tensor value ") + (std::isnan(v) ? "NaN" : "infinity") +
                       " at channel " + std::to_string(bc) + ", y " + std::to_string(by) + ", x " +
                       std::to_string(bx) + ": the network output must be finite");
  }
  return {};
}

void update_bbox(Person *person) {
  PointBounds box;
  for (const Keypoint &kp : person->keypoints) {
    if (kp.valid) box.add(kp.x, kp.y);
  }
  person->bbox_x = box.min_x, person->bbox_y = box.min_y;
  person->bbox_w = box.width(), person->bbox_h = box.height();
}

void map_people_to_frame(const CellTransform &transform, std::vector<Person> *people) {
  for (Person &person : *people) {
    for (Keypoint &kp : person.keypoints) {
      if (!kp.valid) continue;
      kp.x = static_cast<float>(transform.to_frame_x(kp.x));
      kp.y = static_cast<float>(transform.to_frame_y(kp.y));
    }
    update_bbox(&person);
  }
}

ParseResult parse(const ModelDef &model, const TensorView &tensor, const CellTransform &transform,
                  const ParseParams &params, float stride) {
  return steps::run_chain(
      model, tensor, transform, params, stride,
      [&] { return steps::find_all_peaks(model, tensor, params); },
      [&](const std::vector<std::vector<Peak>> &peaks) {
        return steps::score_all_candidates(model, tensor, peaks, params, stride);
      });
}

}  // namespace pose
