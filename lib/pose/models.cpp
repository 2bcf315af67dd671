// The model tables: keypoints, limbs with their PAF channels, render pairs and
// colours, output layout and default thresholds, for COCO-18, BODY_25 and
// MPI-15. Facts from OpenPose's poseParameters.cpp / poseParametersRender.hpp
// and tf-pose-estimation's common.py (see ../shared/docs/ALGORITHM.md §1, §7,
// §8.1); the tables are written out here, not copied code.
#include "pose/models.h"

#include <algorithm>
#include <cctype>
#include <string>

namespace pose {
namespace {

// Render pairs are the non-redundant limbs in limb order (which is OpenPose's
// drawing order), and a pair is drawn in the colour of its second part, as
// OpenPose's CPU renderer does.
void fill_render_tables(ModelDef &m) {
  m.render_pairs.clear();
  m.render_pair_colours.clear();
  for (const LimbDef &l : m.limbs) {
    if (l.redundant) continue;
    m.render_pairs.push_back({l.part_a, l.part_b});
    m.render_pair_colours.push_back(m.part_colours[static_cast<size_t>(l.part_b)]);
  }
}

ModelDef make_coco18() {
  ModelDef m;
  m.type = ModelType::kCoco18;
  m.name = "coco-18";
  m.part_names = {"Nose",   "Neck",   "RShoulder", "RElbow", "RWrist", "LShoulder",
                  "LElbow", "LWrist", "RHip",      "RKnee",  "RAnkle", "LHip",
                  "LKnee",  "LAnkle", "REye",      "LEye",   "REar",   "LEar"};
  // Pair order and PAF channels of OpenPose's COCO model, identical in tf-pose's
  // mobilenet graphs (ALGORITHM.md §1.2 and §8.1).
  m.limbs = {
      {1, 2, 12, 13, false},  {1, 5, 20, 21, false},   {2, 3, 14, 15, false},
      {3, 4, 16, 17, false},  {5, 6, 22, 23, false},   {6, 7, 24, 25, false},
      {1, 8, 0, 1, false},    {8, 9, 2, 3, false},     {9, 10, 4, 5, false},
      {1, 11, 6, 7, false},   {11, 12, 8, 9, false},   {12, 13, 10, 11, false},
      {1, 0, 28, 29, false},  {0, 14, 30, 31, false},  {14, 16, 34, 35, false},
      {0, 15, 32, 33, false}, {15, 17, 36, 37, false}, {2, 16, 18, 19, true},  // RShoulder-REar
      {5, 17, 26, 27, true},                                                   // LShoulder-LEar
  };
  m.part_colours = {{255, 0, 85},  {255, 0, 0},   {255, 85, 0}, {255, 170, 0}, {255, 255, 0},
                    {170, 255, 0}, {85, 255, 0},  {0, 255, 0},  {0, 255, 85},  {0, 255, 170},
                    {0, 255, 255}, {0, 170, 255}, {0, 85, 255}, {0, 0, 255},   {255, 0, 170},
                    {170, 0, 255}, {255, 0, 255}, {85, 0, 255}};
  m.layout = {57, 0, 18, 19, 38};
  // Measured, not OpenPose's 0.05 / 0.05 / 0.95 / radius 1: on the shipped
  // MobileNetV2 PAF models these give more pooled COCO AP and lose on no
  // evaluation set (docs/ACCURACY.md, "The defaults, and why"). Likely reason:
  // the small network's PAFs are weak, so OpenPose's 95 % rule splits real
  // limbs; and sub-cell precision counts at the AP75 end. Networks that differ
  // carry their own thresholds in their preset (pose/net/model_presets.cpp).
  m.defaults = {0.02f, 0.01f, 0.75f, 3, 0.4f, 2};
  fill_render_tables(m);
  return m;
}

ModelDef make_body25() {
  ModelDef m;
  m.type = ModelType::kBody25;
  m.name = "body-25";
  m.part_names = {"Nose",   "Neck",    "RShoulder", "RElbow", "RWrist", "LShoulder", "LElbow",
                  "LWrist", "MidHip",  "RHip",      "RKnee",  "RAnkle", "LHip",      "LKnee",
                  "LAnkle", "REye",    "LEye",      "REar",   "LEar",   "LBigToe",   "LSmallToe",
                  "LHeel",  "RBigToe", "RSmallToe", "RHeel"};
  m.limbs = {
      {1, 8, 0, 1, false},     {1, 2, 14, 15, false},   {1, 5, 22, 23, false},
      {2, 3, 16, 17, false},   {3, 4, 18, 19, false},   {5, 6, 24, 25, false},
      {6, 7, 26, 27, false},   {8, 9, 6, 7, false},     {9, 10, 2, 3, false},
      {10, 11, 4, 5, false},   {8, 12, 8, 9, false},    {12, 13, 10, 11, false},
      {13, 14, 12, 13, false}, {1, 0, 30, 31, false},   {0, 15, 32, 33, false},
      {15, 17, 36, 37, false}, {0, 16, 34, 35, false},  {16, 18, 38, 39, false},
      {2, 17, 20, 21, true},  // RShoulder-REar
      {5, 18, 28, 29, true},  // LShoulder-LEar
      {14, 19, 40, 41, false}, {19, 20, 42, 43, false}, {14, 21, 44, 45, false},
      {11, 22, 46, 47, false}, {22, 23, 48, 49, false}, {11, 24, 50, 51, false},
  };
  m.part_colours = {{255, 0, 85},  {255, 0, 0},   {255, 85, 0},  {255, 170, 0}, {255, 255, 0},
                    {170, 255, 0}, {85, 255, 0},  {0, 255, 0},   {255, 0, 0},   {0, 255, 85},
                    {0, 255, 170}, {0, 255, 255}, {0, 170, 255}, {0, 85, 255},  {0, 0, 255},
                    {255, 0, 170}, {170, 0, 255}, {255, 0, 255}, {85, 0, 255},  {0, 0, 255},
                    {0, 0, 255},   {0, 0, 255},   {0, 255, 255}, {0, 255, 255}, {0, 255, 255}};
  m.layout = {78, 0, 25, 26, 52};
  m.defaults = {0.05f, 0.05f, 0.95f, 3, 0.4f, 1};
  fill_render_tables(m);
  return m;
}

ModelDef make_mpi15() {
  ModelDef m;
  m.type = ModelType::kMpi15;
  m.name = "mpi-15";
  m.part_names = {"Head", "Neck",  "RShoulder", "RElbow", "RWrist", "LShoulder", "LElbow", "LWrist",
                  "RHip", "RKnee", "RAnkle",    "LHip",   "LKnee",  "LAnkle",    "Chest"};
  // Pair k uses PAF channels 2k, 2k+1; MPI has no redundant pairs.
  const int pairs[14][2] = {{0, 1},  {1, 2},  {2, 3}, {3, 4},  {1, 5},   {5, 6},   {6, 7},
                            {1, 14}, {14, 8}, {8, 9}, {9, 10}, {14, 11}, {11, 12}, {12, 13}};
  for (int k = 0; k < 14; ++k)
    m.limbs.push_back({pairs[k][0], pairs[k][1], 2 * k, 2 * k + 1, false});
  m.part_colours = {{255, 0, 85},  {255, 0, 0},   {255, 85, 0},  {255, 170, 0}, {255, 255, 0},
                    {170, 255, 0}, {85, 255, 0},  {43, 255, 0},  {0, 255, 0},   {0, 255, 85},
                    {0, 255, 170}, {0, 255, 255}, {0, 170, 255}, {0, 85, 255},  {0, 0, 255}};
  m.layout = {44, 0, 15, 16, 28};
  // OpenPose's MPI_15 overrides: NMS 0.6 and inter threshold 0.01 (§1.4).
  m.defaults = {0.6f, 0.01f, 0.95f, 3, 0.4f, 1};
  fill_render_tables(m);
  return m;
}

const std::vector<ModelDef> &model_table() {
  static const std::vector<ModelDef> table = {make_coco18(), make_body25(), make_mpi15()};
  return table;
}

}  // namespace

const ModelDef &model_def(ModelType type) {
  const auto &t = model_table();
  const auto i = static_cast<size_t>(type);
  return i < t.size() ? t[i] : t[0];
}

const std::vector<const ModelDef *> &all_models() {
  static const std::vector<const ModelDef *> models = [] {
    std::vector<const ModelDef *> v;
    for (const ModelDef &m : model_table()) v.push_back(&m);
    return v;
  }();
  return models;
}

std::optional<ModelType> model_type_from_channels(int channels) {
  std::optional<ModelType> found;
  for (const ModelDef &m : model_table()) {
    if (m.layout.num_channels != channels) continue;
    if (found) return std::nullopt;  // ambiguous
    found = m.type;
  }
  return found;
}

std::optional<ModelType> model_type_from_name(std::string_view name) {
  std::string n;
  for (char c : name) {
    if (c == '_' || c == '-' || c == ' ') continue;
    n += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (n == "coco18" || n == "coco") return ModelType::kCoco18;
  if (n == "body25") return ModelType::kBody25;
  if (n == "mpi15" || n == "mpi") return ModelType::kMpi15;
  return std::nullopt;
}

}  // namespace pose
