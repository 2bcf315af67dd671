// The core's view (pose::FrameView) of a BGR cv::Mat, for the tests that feed
// a NetRunner straight from cv::imread or a generated picture. The Mat must
// outlive every use of the view.
#pragma once

#include <opencv2/core.hpp>

#include "pose/net/preprocess.h"

inline pose::FrameView pose_test_bgr_view(const cv::Mat &bgr) {
  pose::FrameView v;
  v.format = pose::PixelFormat::kBgr;
  v.width = bgr.cols;
  v.height = bgr.rows;
  v.planes[0] = bgr.data;
  v.strides[0] = bgr.step[0];
  return v;
}
