// OpenPose-style multi-scale inference: the scales, their network sizes, and
// the merge of their outputs onto the first scale's grid.
//
// Scale i is 1 - i * gap; its net size is the base size times the scale,
// rounded down to a multiple of 16 (OpenPose's rule). Each output is resampled
// onto the base grid *by image content* (base cell -> frame pixel -> cell of
// scale i, through each scale's CellTransform), then all are averaged, as
// OpenPose's GPU resize-and-merge does. No GStreamer types here.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "pose/geometry.h"

namespace pose {

struct ScaleLevel {
  double scale = 1.0;
  int net_width = 0, net_height = 0;
};

// Returns an empty list (and sets *error) when a scale would be < 16 pixels or
// the parameters are out of range (scale_number >= 1, 0 < gap < 1).
std::vector<ScaleLevel> scale_levels(int base_net_width, int base_net_height, int scale_number,
                                     double scale_gap, std::string *error);

// Averages C x H x W float tensors of several scales on the base grid.
class ScaleMerger {
 public:
  // Starts a new frame: the base tensor is copied as the first term; its grid
  // and transform define the output.
  void reset(const cv::Mat &base_chw, const CellTransform &base_transform);
  // Resamples `chw` (bilinear in double precision, border replicated) through `transform` onto the
  // base grid and adds it. The channel counts must match.
  bool add(const cv::Mat &chw, const CellTransform &transform, std::string *error);
  // The average of everything added so far (a new C x H x W matrix).
  cv::Mat result() const;
  int count() const { return count_; }

 private:
  cv::Mat sum_;  // C x H x W
  CellTransform base_;
  int count_ = 0;
};

}  // namespace pose
