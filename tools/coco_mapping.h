// From a model's keypoint layout to the 17 COCO keypoints results are written in.
#pragma once

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "coco_eval.h"
#include "pose/models.h"

namespace pose::eval {

// For each COCO-17 slot, the index of the same body part in the model, or -1
// where the model has none (MPI-15 has no face keypoints: its "Head" is the top
// of the head, not the nose). The match is by part name in the core model
// tables (lib/pose/models.cpp), so it follows them; for COCO-18 it gives
// [0, 15, 14, 17, 16, 5, 2, 6, 3, 7, 4, 11, 8, 12, 9, 13, 10].
std::array<int, kCocoKeypoints> coco17_from_model(const ModelDef &model);

// The same from a list of keypoint names in the model's order (e.g. a
// GstPoseLayout's); names follow the core tables ("Nose", "LEye", "RShoulder").
std::array<int, kCocoKeypoints> coco17_from_names(const std::vector<std::string_view> &names);

}  // namespace pose::eval
