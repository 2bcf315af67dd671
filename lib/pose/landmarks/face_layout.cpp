// The mesh -> iBUG table and the hand and face drawing tables (face_layout.h).
#include "pose/landmarks/face_layout.h"

namespace pose::landmarks {

// clang-format off
const std::array<int, 68> kMeshToIbug68 = {
    // 0-16 jaw, from the person's right (image left) over the chin (8, mesh 152)
    162, 234, 93, 58, 172, 136, 149, 148, 152, 377, 378, 365, 397, 288, 323, 454, 389,
    // 17-21 right eyebrow, outer to inner; 22-26 left eyebrow, inner to outer
    71, 63, 105, 66, 107,
    336, 296, 334, 293, 301,
    // 27-30 nose ridge, top to tip; 31-35 nostrils, right to left (33 under the tip)
    168, 197, 5, 4,
    75, 97, 2, 326, 305,
    // 36-41 right eye: outer corner, upper lid (2), inner corner, lower lid (2)
    33, 160, 158, 133, 153, 144,
    // 42-47 left eye: inner corner, upper lid (2), outer corner, lower lid (2)
    362, 385, 387, 263, 373, 380,
    // 48-59 outer lips from the right corner over the upper lip and back
    61, 39, 37, 0, 267, 269, 291, 405, 314, 17, 84, 181,
    // 60-67 inner lips from the right corner
    78, 82, 13, 312, 308, 317, 14, 87,
};
// clang-format on

std::vector<cv::Point2d> openpose_face_from_mesh(const std::vector<cv::Point2d> &mesh) {
  std::vector<cv::Point2d> out(kOpenPoseFacePoints);
  if (mesh.size() < static_cast<size_t>(kFaceMeshPoints)) return {};
  for (int i = 0; i < 68; ++i) out[i] = mesh[kMeshToIbug68[i]];
  for (int eye = 0; eye < 2; ++eye) {
    cv::Point2d sum(0, 0);
    for (int k = 0; k < 6; ++k) sum += out[36 + 6 * eye + k];
    out[68 + eye] = sum / 6.0;
  }
  return out;
}

const std::vector<std::array<int, 2>> &openpose_face_pairs() {
  static const std::vector<std::array<int, 2>> pairs = [] {
    std::vector<std::array<int, 2>> p;
    auto chain = [&](int from, int to, bool closed) {
      for (int i = from; i < to; ++i) p.push_back({i, i + 1});
      if (closed) p.push_back({to, from});
    };
    chain(0, 16, false);   // jaw
    chain(17, 21, false);  // right eyebrow
    chain(22, 26, false);  // left eyebrow
    chain(27, 30, false);  // nose ridge
    chain(31, 35, false);  // nostrils
    chain(36, 41, true);   // right eye
    chain(42, 47, true);   // left eye
    chain(48, 59, true);   // outer lips
    chain(60, 67, true);   // inner lips
    return p;
  }();
  return pairs;
}

const std::vector<std::array<int, 2>> &openpose_hand_pairs() {
  static const std::vector<std::array<int, 2>> pairs = [] {
    std::vector<std::array<int, 2>> p;
    for (int finger = 0; finger < 5; ++finger) {
      const int base = 1 + 4 * finger;
      p.push_back({0, base});
      for (int j = 0; j < 3; ++j) p.push_back({base + j, base + j + 1});
    }
    return p;
  }();
  return pairs;
}

const std::vector<std::array<unsigned char, 3>> &openpose_hand_colours() {
  // OpenPose's HAND_COLORS_RENDER: the wrist, then four shades for each
  // finger (thumb red, index yellow, middle green, ring blue, pinky magenta)
  // from the base to the tip, one per keypoint; a line takes its second
  // keypoint's colour, as for bodies.
  static const std::vector<std::array<unsigned char, 3>> colours = {
      {100, 100, 100},                                               // wrist
      {100, 0, 0},     {150, 0, 0},   {200, 0, 0},   {255, 0, 0},    // thumb
      {100, 100, 0},   {150, 150, 0}, {200, 200, 0}, {255, 255, 0},  // index
      {0, 100, 50},    {0, 150, 75},  {0, 200, 100}, {0, 255, 125},  // middle
      {0, 50, 100},    {0, 75, 150},  {0, 100, 200}, {0, 125, 255},  // ring
      {100, 0, 100},   {150, 0, 150}, {200, 0, 200}, {255, 0, 255},  // pinky
  };
  return colours;
}

}  // namespace pose::landmarks
