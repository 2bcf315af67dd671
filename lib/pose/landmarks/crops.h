// Where the hand and face crops go, from a person's body keypoints, and the
// affine map between a crop and the frame.
//
// Placement is OpenPose's (its hand and face detectors, which also start from
// the body keypoints; facts from its docs and source, re-implemented):
//   hand: centre = wrist + 0.33 * (wrist - elbow), side = 1.5 * max(|wrist -
//         elbow|, 0.9 * |elbow - shoulder|); needs wrist, elbow and shoulder.
//   face: the mean of up to three estimates, each a centre and a side:
//         neck and nose: centre (neck + nose) / 2, side 2 * |neck - nose| (for a
//         profile, one eye and its ear visible, the mean of nose, eye and ear
//         with side 0.85 * (|eye - nose| + |ear - nose| + |neck - nose|));
//         both eyes: their midpoint, 3 * |eye - eye|; both ears: their
//         midpoint, 2 * |ear - ear|.
// The landmark networks then want their crops turned (MediaPipe's hand model:
// wrist at the bottom, fingers up), so a hand crop is rotated to have the
// forearm (elbow -> wrist) point up, and a face crop to have the eye line
// (right eye -> left eye on the person) level. OpenPose itself does not
// rotate: its hand network was trained on upright boxes.
//
// Coordinates: frame pixels with pixel centres at integers (pose/geometry.h).
// Crop pixels the same way, inside an N x N crop.
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <string_view>
#include <vector>

namespace pose::landmarks {

// One body keypoint as the landmark code reads it.
struct BodyPoint {
  float x = 0, y = 0, confidence = 0;
  bool visible = false;
};

// The body parts the crops use, as indices into a layout (-1: the layout has
// none). Found by name, so COCO-18, BODY_25 and MPI-15 all work (MPI has no
// eyes or ears: its faces come from neck and head alone).
struct BodyPartIndices {
  int nose = -1, neck = -1, r_eye = -1, l_eye = -1, r_ear = -1, l_ear = -1;
  int r_shoulder = -1, r_elbow = -1, r_wrist = -1;
  int l_shoulder = -1, l_elbow = -1, l_wrist = -1;
};
// From the layout's keypoint names (OpenPose's: "Nose", "RWrist", ...; MPI's
// "Head" counts as the nose).
BodyPartIndices body_part_indices(const std::vector<std::string_view> &names);

enum class HandSide { kLeft = 0, kRight = 1 };

// A square crop of the frame: its centre, side, and rotation. `angle` (radians)
// is where the crop's +x axis lies in the frame: 0 is upright, pi/2 means the
// crop's +x points down the frame (clockwise on screen).
struct CropBox {
  double cx = 0, cy = 0;
  double side = 0;
  double angle = 0;
};

// OpenPose's hand box for one side, rotated so the forearm points up in the
// crop, or nullopt when wrist, elbow or shoulder are missing or below
// `min_confidence`, or the box is degenerate (side below 1 pixel).
std::optional<CropBox> hand_crop(const std::vector<BodyPoint> &body, const BodyPartIndices &parts,
                                 HandSide side, float min_confidence, double scale = 1.0);

// OpenPose's face box, turned by the eye line when both eyes are confident,
// or nullopt when no estimate has its parts above `min_confidence`.
std::optional<CropBox> face_crop(const std::vector<BodyPoint> &body, const BodyPartIndices &parts,
                                 float min_confidence, double scale = 1.0);

// The map between an N x N crop of `box` and the frame. Crop pixel centre u
// (0..N-1) lies at frame C + (side / N) * R(angle) * (u - (N - 1) / 2).
class CropTransform {
 public:
  CropTransform(const CropBox &box, int crop_size);
  cv::Point2d to_frame(cv::Point2d crop) const;
  cv::Point2d to_crop(cv::Point2d frame) const;
  // Landmark models give positions in [0, N] with pixel i covering [i, i+1)
  // (corner convention): this maps one of those to frame pixels.
  cv::Point2d model_to_frame(double mx, double my) const { return to_frame({mx - 0.5, my - 0.5}); }
  // crop -> frame as a 2x3 CV_64F matrix, for cv::warpAffine(WARP_INVERSE_MAP).
  const cv::Mat &crop_to_frame_matrix() const { return crop_to_frame_; }
  int crop_size() const { return size_; }

 private:
  int size_;
  cv::Mat crop_to_frame_;  // 2x3
  cv::Mat frame_to_crop_;  // 2x3
};

// Cuts the crop out of `frame` (any type cv::warpAffine takes) with bilinear
// sampling; outside the frame is black (constant 0), as MediaPipe pads.
cv::Mat extract_crop(const cv::Mat &frame, const CropTransform &transform);

}  // namespace pose::landmarks
