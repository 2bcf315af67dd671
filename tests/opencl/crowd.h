// Synthetic crowds for the OpenCL tests and benchmark: n standing people of
// the model's skeleton on distinct slots of the grid, with jitter, rendered as
// the paper's ground-truth fields (tests/lib/field_renderer).
#pragma once

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "field_renderer.h"

namespace pose::testing {

// Slots are 5 x 8.5 cells (a template person is about 4 x 7.5), so people do
// not overlap; with 82 x 46 cells (a 656x368 net input, OpenPose's default for
// 16:9) there are 80 slots.
inline std::vector<TruthPerson> make_crowd(const ModelDef &model, int n, unsigned seed,
                                           const FieldOptions &options) {
  std::mt19937 rng(seed);
  const int cols = std::max(1, static_cast<int>((options.grid_width - 2) / 5.f));
  const int rows = std::max(1, static_cast<int>((options.grid_height - 2) / 8.5f));
  std::vector<int> slots(static_cast<size_t>(cols * rows));
  std::iota(slots.begin(), slots.end(), 0);
  std::shuffle(slots.begin(), slots.end(), rng);
  std::vector<TruthPerson> people;
  for (int i = 0; i < n && i < static_cast<int>(slots.size()); ++i) {
    const int s = slots[static_cast<size_t>(i)];
    const float x0 = 1.f + 5.f * static_cast<float>(s % cols);
    const float y0 = 0.5f + 8.5f * static_cast<float>(s / cols);
    people.push_back(template_person(model, x0, y0, 1.f, 0.3f, rng, options));
  }
  return people;
}

}  // namespace pose::testing
