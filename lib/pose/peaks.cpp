// Peak finding on one heatmap at the network's own resolution (no upsampling):
// threshold, 3x3 local maximum with one peak per plateau, sub-cell refinement
// by a weighted mean, cap per part. See docs/ALGORITHM.md "Peaks".
#include <algorithm>
#include <cstddef>
#include <vector>

#include "pose/parse.h"

namespace pose {
namespace {

struct MapView {
  const float *data;
  int h, w;
  std::ptrdiff_t rs, cs;
  float at(int y, int x) const { return data[y * rs + x * cs]; }
};

// A cell that is >= all its neighbours but equals at least one of them lies on
// a plateau. The plateau (8-connected cells of exactly that value) is a
// maximum only if no cell next to it is higher; it then yields one peak, at
// its first cell in raster order. The result is memoised per plateau so a big
// plateau (e.g. a saturated map) costs one flood fill, not one per cell.
class PlateauResolver {
 public:
  explicit PlateauResolver(const MapView &m) : m_(m) {}

  bool is_plateau_peak(int y, int x) {
    if (state_.empty()) state_.assign(static_cast<size_t>(m_.h) * m_.w, kUnknown);
    const size_t idx = static_cast<size_t>(y) * m_.w + x;
    if (state_[idx] == kUnknown) resolve(y, x);
    return state_[idx] == kPeak;
  }

 private:
  enum : unsigned char { kUnknown = 0, kPeak, kNotPeak };

  void resolve(int y0, int x0) {
    const float v = m_.at(y0, x0);
    std::vector<int> region{y0 * m_.w + x0};
    std::vector<int> stack{y0 * m_.w + x0};
    std::vector<unsigned char> seen(static_cast<size_t>(m_.h) * m_.w, 0);
    seen[static_cast<size_t>(region[0])] = 1;
    bool maximum = true;
    int first = region[0];
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int cy = c / m_.w, cx = c % m_.w;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int ny = cy + dy, nx = cx + dx;
          if ((dy == 0 && dx == 0) || ny < 0 || nx < 0 || ny >= m_.h || nx >= m_.w) continue;
          const float nv = m_.at(ny, nx);
          if (nv > v) maximum = false;
          const int n = ny * m_.w + nx;
          if (nv == v && !seen[static_cast<size_t>(n)]) {
            seen[static_cast<size_t>(n)] = 1;
            region.push_back(n);
            stack.push_back(n);
            first = std::min(first, n);
          }
        }
      }
    }
    for (int c : region) state_[static_cast<size_t>(c)] = kNotPeak;
    if (maximum) state_[static_cast<size_t>(first)] = kPeak;
  }

  const MapView &m_;
  std::vector<unsigned char> state_;
};

// Weighted mean of the positive values in the (2r+1)^2 window, clipped at the
// map borders (OpenPose's refinement, applied on the net grid).
void refine(const MapView &m, int y, int x, int r, float *out_x, float *out_y) {
  const int y0 = std::max(0, y - r), y1 = std::min(m.h - 1, y + r);
  const int x0 = std::max(0, x - r), x1 = std::min(m.w - 1, x + r);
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

std::vector<Peak> find_peaks(const float *map, int height, int width, std::ptrdiff_t row_stride,
                             std::ptrdiff_t col_stride, float threshold, int max_peaks,
                             int refine_radius) {
  std::vector<Peak> peaks;
  if (map == nullptr || height <= 0 || width <= 0 || max_peaks <= 0) return peaks;
  const MapView m{map, height, width, row_stride, col_stride};
  PlateauResolver plateaus(m);
  // Integer positions first; refinement only for the kept ones.
  struct Cell {
    int y, x;
    float v;
  };
  std::vector<Cell> cells;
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
      if (has_equal && !plateaus.is_plateau_peak(y, x)) continue;
      cells.push_back({y, x, v});
    }
  }
  if (static_cast<int>(cells.size()) > max_peaks) {
    // Keep the best; ties go to the earlier cell so the result is deterministic.
    std::stable_sort(cells.begin(), cells.end(),
                     [](const Cell &a, const Cell &b) { return a.v > b.v; });
    cells.resize(static_cast<size_t>(max_peaks));
    std::sort(cells.begin(), cells.end(), [](const Cell &a, const Cell &b) {
      return a.y != b.y ? a.y < b.y : a.x < b.x;
    });
  }
  peaks.reserve(cells.size());
  const int r = std::max(0, refine_radius);
  for (const Cell &c : cells) {
    Peak p;
    refine(m, c.y, c.x, r, &p.x, &p.y);
    p.score = c.v;
    p.id = static_cast<int>(peaks.size());
    peaks.push_back(p);
  }
  return peaks;
}

}  // namespace pose
