// Keypoints carried from one frame to another through the pixels: OpenCV's
// pyramidal Lucas-Kanade optical flow (Bouguet's implementation). posetrack
// uses it for the frames the network skipped: on the shared video it put the
// last detections closer to the network's poses than the constant-velocity
// model did, or than keeping them where they were (docs/TRACKING.md).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "pose/parse/parse.h"

namespace pose::track {

struct FlowParams {
  int window = 21;  // search window side, pixels
  int levels = 3;   // pyramid levels above the full image
};

// Moves every valid keypoint of `poses` from grey image `from` to grey image
// `to` (CV_8UC1, same size; coordinates in their pixels). A keypoint the flow
// loses (or outside the image) comes back invalid. All points go through one
// call, so the image pyramids are built once.
std::vector<std::vector<Keypoint>> follow_keypoints(const cv::Mat &from, const cv::Mat &to,
                                                    const std::vector<std::vector<Keypoint>> &poses,
                                                    const FlowParams &params = {});

}  // namespace pose::track
