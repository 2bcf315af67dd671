#include "pose/net/multiscale.h"

#include <algorithm>
#include <cmath>

namespace pose {

std::vector<ScaleLevel> scale_levels(int base_w, int base_h, int scale_number, double scale_gap,
                                     std::string *error) {
  std::vector<ScaleLevel> levels;
  if (scale_number < 1) {
    if (error) *error = "scale-number must be at least 1";
    return levels;
  }
  if (scale_number > 1 && !(scale_gap > 0.0 && scale_gap < 1.0)) {
    if (error) *error = "scale-gap must be in (0, 1) when scale-number > 1";
    return levels;
  }
  for (int i = 0; i < scale_number; ++i) {
    const double s = 1.0 - i * scale_gap;
    ScaleLevel l;
    l.scale = s;
    // Rounded down to a multiple of 16 (the first scale is the base size, which
    // is already one).
    l.net_width = i == 0 ? base_w : static_cast<int>(std::floor(base_w * s / 16.0)) * 16;
    l.net_height = i == 0 ? base_h : static_cast<int>(std::floor(base_h * s / 16.0)) * 16;
    if (s <= 0.0 || l.net_width < 16 || l.net_height < 16) {
      if (error) {
        const std::string base = std::to_string(base_w) + "x" + std::to_string(base_h);
        *error = "scale " + std::to_string(i) + " (" + std::to_string(s) + ") of the " + base +
                 " network input gives " + std::to_string(l.net_width) + "x" +
                 std::to_string(l.net_height) + ", under 16 pixels; ";
        // A base input at the 16-pixel minimum comes from the frame's shape
        // (net-width -1 on a very narrow or flat frame), not from the scales.
        if (std::min(base_w, base_h) < 32)
          *error +=
              "the base input is that small because of the frame's aspect ratio (with "
              "net-width -1 it follows the frame): set net-width to a multiple of 16 (the "
              "frame is then letterboxed), or scale-number=1";
        else
          *error += "lower scale-number or scale-gap";
      }
      levels.clear();
      return levels;
    }
    levels.push_back(l);
  }
  return levels;
}

void ScaleMerger::reset(const cv::Mat &base_chw, const CellTransform &base_transform) {
  base_chw.convertTo(sum_, CV_32F);
  base_ = base_transform;
  count_ = 1;
}

namespace {

// Bilinear taps of one axis, with the border replicated. The transforms are
// axis-aligned, so the 2-D resampling is separable; computed in double
// (cv::remap quantises positions to 1/32 cell).
struct Tap {
  int i0, i1;
  float w1;
};

void axis_taps(int n_out, int n_in, double scale_in, double offset_in, std::vector<Tap> *taps) {
  taps->resize(n_out);
  for (int i = 0; i < n_out; ++i) {
    double p = scale_in * i + offset_in;
    p = std::min(std::max(p, 0.0), static_cast<double>(n_in - 1));
    const int i0 = static_cast<int>(std::floor(p));
    const int i1 = std::min(i0 + 1, n_in - 1);
    (*taps)[i] = Tap{i0, i1, static_cast<float>(p - i0)};
  }
}

}  // namespace

bool ScaleMerger::add(const cv::Mat &chw, const CellTransform &t, std::string *error) {
  if (count_ == 0 || chw.dims != 3 || sum_.dims != 3 || chw.size[0] != sum_.size[0] ||
      chw.type() != CV_32F || !chw.isContinuous()) {
    if (error) *error = "multi-scale outputs have different channel counts";
    return false;
  }
  const int c = sum_.size[0], h = sum_.size[1], w = sum_.size[2];
  const int sh = chw.size[1], sw = chw.size[2];
  // base cell -> frame -> cell of this scale, as one affine map per axis.
  std::vector<Tap> tx, ty;
  axis_taps(w, sw, base_.scale_x / t.scale_x, (base_.offset_x - t.offset_x) / t.scale_x, &tx);
  axis_taps(h, sh, base_.scale_y / t.scale_y, (base_.offset_y - t.offset_y) / t.scale_y, &ty);
  for (int k = 0; k < c; ++k) {
    const float *src = chw.ptr<float>(k);
    float *acc = sum_.ptr<float>(k);
    for (int y = 0; y < h; ++y) {
      const Tap &a = ty[y];
      const float *r0 = src + static_cast<size_t>(a.i0) * sw;
      const float *r1 = src + static_cast<size_t>(a.i1) * sw;
      float *out = acc + static_cast<size_t>(y) * w;
      for (int x = 0; x < w; ++x) {
        const Tap &b = tx[x];
        const float top = r0[b.i0] + (r0[b.i1] - r0[b.i0]) * b.w1;
        const float bottom = r1[b.i0] + (r1[b.i1] - r1[b.i0]) * b.w1;
        out[x] += top + (bottom - top) * a.w1;
      }
    }
  }
  ++count_;
  return true;
}

cv::Mat ScaleMerger::result() const {
  cv::Mat out;
  if (count_ == 0) return out;
  sum_.convertTo(out, CV_32F, 1.0 / count_);
  return out;
}

}  // namespace pose
