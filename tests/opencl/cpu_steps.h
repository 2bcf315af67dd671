// The CPU post-processing steps chained exactly as pose::parse() chains them
// (parse.cpp), for step-wise comparison with the OpenCL path and for the
// benchmark. No gtest here.
#pragma once

#include <vector>

#include "pose/parse.h"

namespace pose::testing {

// The CPU steps exactly as pose::parse chains them (for step-wise comparison).
inline std::vector<std::vector<Peak>> cpu_peaks(const ModelDef &model, const TensorView &t,
                                                const ParseParams &params) {
  std::vector<std::vector<Peak>> peaks(static_cast<size_t>(model.num_parts()));
  for (int p = 0; p < model.num_parts(); ++p) {
    peaks[static_cast<size_t>(p)] =
        find_peaks(t.channel(model.layout.heatmap_offset + p), t.height, t.width, t.row_stride,
                   t.col_stride, params.peak_threshold, params.max_peaks_per_part, params.refine_radius);
  }
  return peaks;
}

inline std::vector<Connection> cpu_candidates(const ModelDef &model, const TensorView &t,
                                              const std::vector<std::vector<Peak>> &peaks,
                                              const ParseParams &params, float stride) {
  std::vector<Connection> out;
  for (size_t k = 0; k < model.limbs.size(); ++k) {
    const LimbDef &l = model.limbs[k];
    const int cx = model.layout.paf_offset + l.paf_x, cy = model.layout.paf_offset + l.paf_y;
    for (const Peak &a : peaks[static_cast<size_t>(l.part_a)]) {
      for (const Peak &b : peaks[static_cast<size_t>(l.part_b)]) {
        const LimbScore s = score_limb(t, cx, cy, a, b, stride, params);
        if (s.valid) out.push_back({static_cast<int>(k), a.id, b.id, s.score});
      }
    }
  }
  return out;
}

}  // namespace pose::testing
