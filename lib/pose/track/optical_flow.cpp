#include "pose/track/optical_flow.h"

#include <opencv2/video/tracking.hpp>
#include <utility>

namespace pose::track {

std::vector<std::vector<Keypoint>> follow_keypoints(const cv::Mat &from, const cv::Mat &to,
                                                    const std::vector<std::vector<Keypoint>> &poses,
                                                    const FlowParams &params) {
  std::vector<std::vector<Keypoint>> out;
  out.reserve(poses.size());
  for (const auto &p : poses) out.emplace_back(p.size());
  if (from.empty() || from.type() != CV_8UC1 || to.type() != CV_8UC1 || from.size() != to.size())
    return out;
  const auto inside = [&](float x, float y) {
    return x >= 0 && y >= 0 && x <= from.cols - 1 && y <= from.rows - 1;
  };
  std::vector<cv::Point2f> start, end;
  std::vector<std::pair<size_t, size_t>> index;  // (pose, keypoint)
  for (size_t i = 0; i < poses.size(); ++i)
    for (size_t k = 0; k < poses[i].size(); ++k)
      if (poses[i][k].valid && inside(poses[i][k].x, poses[i][k].y)) {
        start.emplace_back(poses[i][k].x, poses[i][k].y);
        index.emplace_back(i, k);
      }
  if (start.empty()) return out;
  std::vector<uchar> status;
  std::vector<float> error;
  cv::calcOpticalFlowPyrLK(from, to, start, end, status, error,
                           cv::Size(params.window, params.window), params.levels);
  for (size_t j = 0; j < index.size(); ++j) {
    if (!status[j] || !inside(end[j].x, end[j].y)) continue;
    const auto [i, k] = index[j];
    out[i][k] = {end[j].x, end[j].y, poses[i][k].confidence, true};
  }
  return out;
}

}  // namespace pose::track
