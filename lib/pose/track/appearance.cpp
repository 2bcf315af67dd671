#include "pose/track/appearance.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace pose::track {
namespace {

// 12 hues x 4 saturations x 4 values: coarse enough that the light and pose
// changes of a few seconds stay in the same bins, fine enough to tell
// clothes apart. Value is kept because dark and white clothes have no
// meaningful hue.
constexpr int kHueBins = 12, kSatBins = 4, kValBins = 4;

}  // namespace

Appearance person_appearance(const cv::Mat &bgr, const Person &person) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return {};
  // The middle half in x: arms and the background beside the body widen a
  // keypoint box more than they tell about the person.
  const float cx = person.bbox_x + 0.5f * person.bbox_w;
  const float pad = 0.1f * person.bbox_h;
  const int x0 = std::max(0, static_cast<int>(std::floor(cx - 0.25f * person.bbox_w)));
  const int x1 = std::min(bgr.cols, static_cast<int>(std::ceil(cx + 0.25f * person.bbox_w)));
  const int y0 = std::max(0, static_cast<int>(std::floor(person.bbox_y - pad)));
  const int y1 =
      std::min(bgr.rows, static_cast<int>(std::ceil(person.bbox_y + person.bbox_h + pad)));
  if (x1 - x0 < 4 || y1 - y0 < 4) return {};
  cv::Mat hsv;
  cv::cvtColor(bgr(cv::Rect(x0, y0, x1 - x0, y1 - y0)), hsv, cv::COLOR_BGR2HSV);
  const int channels[] = {0, 1, 2};
  const int sizes[] = {kHueBins, kSatBins, kValBins};
  const float hue_range[] = {0, 180}, sat_range[] = {0, 256}, val_range[] = {0, 256};
  const float *ranges[] = {hue_range, sat_range, val_range};
  cv::Mat hist;
  cv::calcHist(&hsv, 1, channels, cv::Mat(), hist, 3, sizes, ranges);
  cv::normalize(hist, hist, 1.0, 0.0, cv::NORM_L1);
  const float *h = hist.ptr<float>();
  return Appearance(h, h + hist.total());
}

float appearance_similarity(const Appearance &a, const Appearance &b) {
  if (a.empty() || a.size() != b.size()) return 0.f;
  double bc = 0;
  for (size_t i = 0; i < a.size(); ++i) bc += std::sqrt(static_cast<double>(a[i]) * b[i]);
  return static_cast<float>(std::clamp(bc, 0.0, 1.0));
}

}  // namespace pose::track
