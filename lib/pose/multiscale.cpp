#include "pose/multiscale.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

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
      if (error)
        *error = "scale " + std::to_string(i) + " (" + std::to_string(s) +
                 ") gives a network input under 16 pixels; lower scale-number or scale-gap";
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

bool ScaleMerger::add(const cv::Mat &chw, const CellTransform &t, std::string *error) {
  if (count_ == 0 || chw.dims != 3 || sum_.dims != 3 || chw.size[0] != sum_.size[0]) {
    if (error) *error = "multi-scale outputs have different channel counts";
    return false;
  }
  const int c = sum_.size[0], h = sum_.size[1], w = sum_.size[2];
  const int sh = chw.size[1], sw = chw.size[2];
  map_x_.create(h, w, CV_32F);
  map_y_.create(h, w, CV_32F);
  for (int y = 0; y < h; ++y) {
    const float cy = static_cast<float>(t.to_cell_y(base_.to_frame_y(y)));
    float *mx = map_x_.ptr<float>(y);
    float *my = map_y_.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      mx[x] = static_cast<float>(t.to_cell_x(base_.to_frame_x(x)));
      my[x] = cy;
    }
  }
  for (int k = 0; k < c; ++k) {
    cv::Mat src(sh, sw, CV_32F, const_cast<float *>(chw.ptr<float>(k)));
    cv::Mat acc(h, w, CV_32F, sum_.ptr<float>(k));
    cv::remap(src, sampled_, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    acc += sampled_;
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
