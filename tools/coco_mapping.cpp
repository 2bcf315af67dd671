#include "coco_mapping.h"

namespace pose::eval {
namespace {

// The core tables' name for each COCO-17 keypoint, in COCO order.
constexpr std::array<std::string_view, kCocoKeypoints> kModelNames = {
    "Nose",   "LEye",   "REye", "LEar", "REar",  "LShoulder", "RShoulder", "LElbow", "RElbow",
    "LWrist", "RWrist", "LHip", "RHip", "LKnee", "RKnee",     "LAnkle",    "RAnkle"};

}  // namespace

std::array<int, kCocoKeypoints> coco17_from_names(const std::vector<std::string_view> &names) {
  std::array<int, kCocoKeypoints> map{};
  for (int k = 0; k < kCocoKeypoints; ++k) {
    map[k] = -1;
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == kModelNames[k]) map[k] = static_cast<int>(i);
  }
  return map;
}

std::array<int, kCocoKeypoints> coco17_from_model(const ModelDef &model) {
  return coco17_from_names(model.part_names);
}

}  // namespace pose::eval
