// A person's look, for re-linking a lost track to a person who comes back
// (docs/TRACKING.md, "Appearance"): a colour histogram of the middle of the
// person's box, compared by the Bhattacharyya coefficient. No weights to
// load and a fraction of a millisecond per person; it tells a red coat from
// a black one, not two people dressed alike, so the tracker uses it only
// together with a gate on position and size.
// Plain C++ and OpenCV, no GStreamer.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "pose/parse/parse.h"

namespace pose::track {

// An L1-normalised hue x saturation x value histogram; empty when unknown.
using Appearance = std::vector<float>;

// The appearance of `person` in `bgr` (8-bit, 3 channels, the frame the
// person's keypoints are in): the histogram of the middle half (in x) of
// their keypoint box, padded by a tenth of its height, clipped to the
// frame. Empty when that region is under 4x4 pixels or the image is not
// 8-bit BGR.
Appearance person_appearance(const cv::Mat &bgr, const Person &person);

// 1 for the same histogram, 0 for disjoint ones (the Bhattacharyya
// coefficient, sum of sqrt(a_i b_i)); 0 if either is empty or they differ in
// size.
float appearance_similarity(const Appearance &a, const Appearance &b);

}  // namespace pose::track
