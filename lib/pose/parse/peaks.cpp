// Peak finding on one heatmap at the network's own resolution (no upsampling):
// threshold, 3x3 local maximum with one peak per plateau, sub-cell refinement
// by a weighted mean, cap per part. See docs/ALGORITHM.md "Peaks".
#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

#include "pose/parse/parse.h"
#include "pose/parse/parse_steps.h"

namespace pose {
namespace steps {
namespace {

// A cell that is >= all its neighbours but equals at least one of them lies on
// a plateau. The plateau (8-connected cells of exactly that value) is a
// maximum only if no cell next to it is higher; it then yields one peak, at
// its first cell in raster order. The result is memoised per plateau so a big
// plateau (e.g. a saturated map) costs one flood fill, not one per cell.
class PlateauResolver {
 public:
  explicit PlateauResolver(const MapView &m) : m_(m) {}

  bool is_plateau_peak(int y, int x) {
    if (state_.empty()) state_.assign(static_cast<size_t>(m_.height) * m_.width, kUnknown);
    const size_t idx = static_cast<size_t>(y) * m_.width + x;
    if (state_[idx] == kUnknown) resolve(y * m_.width + x);
    return state_[idx] == kPeak;
  }

 private:
  enum : unsigned char { kUnknown = 0, kPeak, kNotPeak, kQueued };

  // Flood fill of the region from `start`; every cell of it gets its verdict.
  void resolve(int start) {
    const int w = m_.width;
    const float v = m_.at(start / w, start % w);
    region_.assign(1, start);
    state_[static_cast<size_t>(start)] = kQueued;
    bool maximum = true;
    int first = start;
    for (size_t i = 0; i < region_.size(); ++i) {
      const int cy = region_[i] / w, cx = region_[i] % w;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int ny = cy + dy, nx = cx + dx;
          if ((dy == 0 && dx == 0) || ny < 0 || nx < 0 || ny >= m_.height || nx >= w) continue;
          const float nv = m_.at(ny, nx);
          if (nv > v) maximum = false;
          const int n = ny * w + nx;
          if (nv == v && state_[static_cast<size_t>(n)] == kUnknown) {
            state_[static_cast<size_t>(n)] = kQueued;
            region_.push_back(n);
            first = std::min(first, n);
          }
        }
      }
    }
    for (int c : region_) state_[static_cast<size_t>(c)] = kNotPeak;
    if (maximum) state_[static_cast<size_t>(first)] = kPeak;
  }

  const MapView &m_;
  std::vector<unsigned char> state_;
  std::vector<int> region_;
};

// Weighted mean of the positive values in the (2r+1)^2 window, clipped at the
// map borders (OpenPose's refinement, applied on the net grid).
void refine(const MapView &m, int y, int x, int r, float *out_x, float *out_y) {
  const int y0 = std::max(0, y - r), y1 = std::min(m.height - 1, y + r);
  const int x0 = std::max(0, x - r), x1 = std::min(m.width - 1, x + r);
  double sw = 0, sx = 0, sy = 0;
  for (int yy = y0; yy <= y1; ++yy) {
    for (int xx = x0; xx <= x1; ++xx) {
      const float v = m.at(yy, xx);
      if (v <= 0.f) continue;
      sw += v;
      sx += v * static_cast<double>(xx);
      sy += v * static_cast<double>(yy);
    }
  }
  if (sw > 0) {
    *out_x = static_cast<float>(sx / sw);
    *out_y = static_cast<float>(sy / sw);
  } else {
    *out_x = static_cast<float>(x);
    *out_y = static_cast<float>(y);
  }
}

}  // namespace

void select_peaks(const MapView &map, int max_peaks, std::vector<PeakCandidate> *candidates) {
  PlateauResolver plateaus(map);
  std::vector<PeakCandidate> &c = *candidates;
  c.erase(std::remove_if(c.begin(), c.end(),
                         [&](const PeakCandidate &p) {
                           return p.on_plateau && !plateaus.is_plateau_peak(p.y, p.x);
                         }),
          c.end());
  if (static_cast<int>(c.size()) <= max_peaks) return;
  // Keep the best; ties go to the earlier cell so the result is deterministic.
  std::vector<size_t> order(c.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&c](size_t a, size_t b) { return c[a].value > c[b].value; });
  order.resize(static_cast<size_t>(std::max(0, max_peaks)));
  std::sort(order.begin(), order.end());
  std::vector<PeakCandidate> kept;
  kept.reserve(order.size());
  for (size_t i : order) kept.push_back(c[i]);
  c.swap(kept);
}

std::vector<Peak> to_peaks(const std::vector<PeakCandidate> &candidates) {
  std::vector<Peak> peaks(candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i) {
    peaks[i].x = candidates[i].refined_x;
    peaks[i].y = candidates[i].refined_y;
    peaks[i].score = candidates[i].value;
    peaks[i].id = static_cast<int>(i);
  }
  return peaks;
}

std::vector<std::vector<Peak>> find_all_peaks(const ModelDef &model, const TensorView &t,
                                              const ParseParams &params) {
  std::vector<std::vector<Peak>> peaks(static_cast<size_t>(model.num_parts()));
  for (int p = 0; p < model.num_parts(); ++p) {
    peaks[static_cast<size_t>(p)] = find_peaks(
        t.channel(model.layout.heatmap_offset + p), t.height, t.width, t.row_stride, t.col_stride,
        params.peak_threshold, params.max_peaks_per_part, params.refine_radius);
  }
  return peaks;
}

}  // namespace steps

std::vector<Peak> find_peaks(const float *map, int height, int width, std::ptrdiff_t row_stride,
                             std::ptrdiff_t col_stride, float threshold, int max_peaks,
                             int refine_radius) {
  if (map == nullptr || height <= 0 || width <= 0 || max_peaks <= 0) return {};
  const steps::MapView m{map, height, width, row_stride, col_stride};
  // Integer positions first; refinement only for the kept ones.
  std::vector<steps::PeakCandidate> cells;
  for (int y = 0; y < height; ++y) {
    const float *row = map + y * row_stride;
    for (int x = 0; x < width; ++x) {
      const float v = row[x * col_stride];
      if (!(v > threshold)) continue;
      // Neighbours outside the map are ignored, so edge cells can be peaks.
      bool greater_or_equal = true, has_equal = false;
      for (int dy = -1; dy <= 1 && greater_or_equal; ++dy) {
        const int ny = y + dy;
        if (ny < 0 || ny >= height) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx;
          if ((dy == 0 && dx == 0) || nx < 0 || nx >= width) continue;
          const float nv = m.at(ny, nx);
          if (nv > v) {
            greater_or_equal = false;
            break;
          }
          if (nv == v) has_equal = true;
        }
      }
      if (!greater_or_equal) continue;
      steps::PeakCandidate c;
      c.y = y, c.x = x, c.value = v, c.on_plateau = has_equal;
      cells.push_back(c);
    }
  }
  steps::select_peaks(m, max_peaks, &cells);
  const int r = std::max(0, refine_radius);
  for (steps::PeakCandidate &c : cells) steps::refine(m, c.y, c.x, r, &c.refined_x, &c.refined_y);
  return steps::to_peaks(cells);
}

}  // namespace pose
