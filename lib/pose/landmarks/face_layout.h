// OpenPose's 70 face keypoints from MediaPipe's 468-point face mesh.
//
// OpenPose's face model gives the 68 points of the iBUG 300-W layout (jaw
// 0-16 from the person's right to left, eyebrows 17-26, nose 27-35, eyes
// 36-47, lips 48-67) and the two pupils (68 right, 69 left). The mesh has a
// vertex near each of the 68; kMeshToIbug68 names it. The table was derived
// from the mesh's published contours (MediaPipe's face_mesh_connections:
// FACEMESH_FACE_OVAL, _LIPS, _LEFT_EYE, _RIGHT_EYE, _LEFT_EYEBROW,
// _RIGHT_EYEBROW, and the nose vertices 168, 197, 5, 4 down the ridge), each
// iBUG point taking the contour vertex at its place (eye corners, mouth
// corners, chin, the jaw split at equal steps along the oval's lower half),
// and checked on the shared images (docs/HANDS_FACES.md). The mesh has no
// pupils (only the 478-point iris model has): a pupil is the mean of its
// eye's six iBUG points, a centre that is right for an eye looking ahead.
//
// "Right" and "left" are the person's, as in OpenPose: on an upright
// frontal face in an unmirrored picture the right eye is on the image's left.
#pragma once

#include <array>
#include <vector>

#include <opencv2/core.hpp>

namespace pose::landmarks {

constexpr int kFaceMeshPoints = 468;
constexpr int kOpenPoseFacePoints = 70;

// iBUG index -> mesh vertex index.
extern const std::array<int, 68> kMeshToIbug68;

// The 70 OpenPose points from 468 mesh points (in any coordinates: mapped
// point by point, pupils averaged). `mesh` must hold 468 points.
std::vector<cv::Point2d> openpose_face_from_mesh(const std::vector<cv::Point2d> &mesh);

// The lines OpenPose draws between face points (jaw, brows, nose, eyes,
// lips, each contour closed where OpenPose closes it), as index pairs.
const std::vector<std::array<int, 2>> &openpose_face_pairs();

// The 20 lines of OpenPose's hand drawing (wrist to each finger base, then
// along each finger), and the colour of each: one hue per finger, as OpenPose
// draws them, RGB.
const std::vector<std::array<int, 2>> &openpose_hand_pairs();
const std::vector<std::array<unsigned char, 3>> &openpose_hand_colours();

}  // namespace pose::landmarks
