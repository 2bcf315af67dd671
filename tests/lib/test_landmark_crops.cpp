// Hand and face crops (pose/landmarks/crops.h, face_layout.h): OpenPose's
// placement rules checked on hand-computed cases, the crop rotation the hand
// model wants, and the crop <-> frame map, both as algebra and through
// cv::warpAffine on real pixels.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <set>

#include "pose/landmarks/crops.h"
#include "pose/landmarks/face_layout.h"
#include "pose/models.h"
#include "pose/render/render.h"

namespace pose::landmarks {
namespace {

std::vector<BodyPoint> empty_coco() { return std::vector<BodyPoint>(18); }

BodyPoint at(float x, float y, float c = 0.9f) { return {x, y, c, true}; }

const BodyPartIndices &coco() {
  static const BodyPartIndices p = body_part_indices(model_def(ModelType::kCoco18).part_names);
  return p;
}

TEST(LandmarkCrops, PartIndicesByName) {
  EXPECT_EQ(coco().nose, 0);
  EXPECT_EQ(coco().r_wrist, 4);
  EXPECT_EQ(coco().l_wrist, 7);
  EXPECT_EQ(coco().r_eye, 14);
  EXPECT_EQ(coco().l_ear, 17);
  const BodyPartIndices b25 = body_part_indices(model_def(ModelType::kBody25).part_names);
  EXPECT_EQ(b25.r_eye, 15);
  EXPECT_EQ(b25.l_ear, 18);
  const BodyPartIndices mpi = body_part_indices(model_def(ModelType::kMpi15).part_names);
  EXPECT_EQ(mpi.nose, 0);  // "Head"
  EXPECT_EQ(mpi.r_eye, -1);
}

// A forearm pointing straight down the frame (elbow above the wrist): OpenPose
// puts the centre a third of the forearm past the wrist, the side 1.5 times
// the longer of forearm and 0.9 upper arm; the crop turns by pi so the hand
// points up in it.
TEST(LandmarkCrops, HandBoxOpenPoseRule) {
  auto body = empty_coco();
  body[coco().r_shoulder] = at(100, 100);
  body[coco().r_elbow] = at(100, 200);  // upper arm 100
  body[coco().r_wrist] = at(100, 280);  // forearm 80 < 0.9 * 100
  auto box = hand_crop(body, coco(), HandSide::kRight, 0.1f);
  ASSERT_TRUE(box);
  EXPECT_NEAR(box->cx, 100, 1e-9);
  EXPECT_NEAR(box->cy, 280 + 0.33 * 80, 1e-9);
  EXPECT_NEAR(box->side, 1.5 * 90, 1e-9);
  EXPECT_NEAR(std::fabs(box->angle), M_PI, 1e-9);
  // The left side has no keypoints; low confidence counts as missing.
  EXPECT_FALSE(hand_crop(body, coco(), HandSide::kLeft, 0.1f));
  body[coco().r_elbow].confidence = 0.05f;
  EXPECT_FALSE(hand_crop(body, coco(), HandSide::kRight, 0.1f));
}

// The hand crop's "up" lies along elbow -> wrist, for forearms in any direction.
TEST(LandmarkCrops, HandCropPointsAlongForearm) {
  for (int deg = 0; deg < 360; deg += 15) {
    const double a = deg * M_PI / 180;
    auto body = empty_coco();
    body[coco().l_shoulder] = at(400, 300);
    body[coco().l_elbow] = at(500, 300);
    body[coco().l_wrist] =
        at(static_cast<float>(500 + 90 * std::cos(a)), static_cast<float>(300 + 90 * std::sin(a)));
    auto box = hand_crop(body, coco(), HandSide::kLeft, 0.1f);
    ASSERT_TRUE(box);
    const CropTransform t(*box, 224);
    // The wrist lies straight below the crop centre: same crop x, larger y.
    const cv::Point2d w = t.to_crop({body[coco().l_wrist].x, body[coco().l_wrist].y});
    const cv::Point2d e = t.to_crop({body[coco().l_elbow].x, body[coco().l_elbow].y});
    EXPECT_NEAR(w.x, 111.5, 1e-6) << deg;
    EXPECT_GT(w.y, 111.5) << deg;
    EXPECT_NEAR(e.x, 111.5, 1e-6) << deg;
    EXPECT_GT(e.y, w.y) << deg;
  }
}

TEST(LandmarkCrops, FaceBoxOpenPoseRule) {
  auto body = empty_coco();
  body[coco().nose] = at(200, 100);
  body[coco().neck] = at(200, 160);  // 2 * 60 = 120, centre (200, 130)
  body[coco().r_eye] = at(190, 90);
  body[coco().l_eye] = at(210, 90);  // 3 * 20 = 60, centre (200, 90)
  body[coco().r_ear] = at(180, 95);
  body[coco().l_ear] = at(220, 95);  // 2 * 40 = 80, centre (200, 95)
  auto box = face_crop(body, coco(), 0.1f);
  ASSERT_TRUE(box);
  EXPECT_NEAR(box->cx, 200, 1e-9);
  EXPECT_NEAR(box->cy, (130 + 90 + 95) / 3.0, 1e-9);
  EXPECT_NEAR(box->side, (120 + 60 + 80) / 3.0, 1e-9);
  EXPECT_NEAR(box->angle, 0, 1e-9);
  // A profile: one eye and its ear, with the nose and neck.
  body[coco().l_eye].visible = false;
  body[coco().l_ear].visible = false;
  box = face_crop(body, coco(), 0.1f);
  ASSERT_TRUE(box);
  EXPECT_NEAR(box->cx, (190 + 180 + 200) / 3.0, 1e-9);
  const double side = 0.85 * (std::hypot(10, 10) + std::hypot(20, 5) + 60);
  EXPECT_NEAR(box->side, side, 1e-9);
  EXPECT_FALSE(face_crop(empty_coco(), coco(), 0.1f));
}

// The face crop is turned by the eye line: a head tilted 30 degrees gives a
// crop whose x axis runs from the right eye to the left one.
TEST(LandmarkCrops, FaceCropLevelsTheEyes) {
  auto body = empty_coco();
  const double a = 30 * M_PI / 180;
  body[coco().r_eye] = at(300, 300);
  body[coco().l_eye] =
      at(static_cast<float>(300 + 40 * std::cos(a)), static_cast<float>(300 + 40 * std::sin(a)));
  auto box = face_crop(body, coco(), 0.1f);
  ASSERT_TRUE(box);
  EXPECT_NEAR(box->angle, a, 1e-6);
  const CropTransform t(*box, 192);
  const cv::Point2d r = t.to_crop({body[coco().r_eye].x, body[coco().r_eye].y});
  const cv::Point2d l = t.to_crop({body[coco().l_eye].x, body[coco().l_eye].y});
  EXPECT_NEAR(r.y, l.y, 1e-6);
  EXPECT_LT(r.x, l.x);
}

TEST(LandmarkCrops, TransformRoundTrip) {
  const CropBox box{321.25, 87.5, 143.0, 2.1};
  const CropTransform t(box, 224);
  // The crop centre is the box centre; the crop spans `side` frame pixels.
  const cv::Point2d c = t.to_frame({111.5, 111.5});
  EXPECT_NEAR(c.x, box.cx, 1e-9);
  EXPECT_NEAR(c.y, box.cy, 1e-9);
  const cv::Point2d a = t.to_frame({-0.5, 111.5}), b = t.to_frame({223.5, 111.5});
  EXPECT_NEAR(std::hypot(a.x - b.x, a.y - b.y), box.side, 1e-9);
  for (double u : {-3.0, 0.0, 50.25, 223.0})
    for (double v : {0.0, 17.5, 223.0}) {
      const cv::Point2d f = t.to_frame({u, v});
      const cv::Point2d back = t.to_crop(f);
      EXPECT_NEAR(back.x, u, 1e-9);
      EXPECT_NEAR(back.y, v, 1e-9);
    }
  // Model positions (corner convention): the crop's centre is N / 2.
  const cv::Point2d m = t.model_to_frame(112, 112);
  EXPECT_NEAR(m.x, box.cx, 1e-9);
  EXPECT_NEAR(m.y, box.cy, 1e-9);
}

// Real pixels: a bright dot drawn in the frame is where to_crop() says in the
// extracted crop, and the crop's brightest spot maps back onto the dot.
TEST(LandmarkCrops, WarpedPixelsMapBack) {
  cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  const cv::Point dot(402, 233);
  cv::circle(frame, dot, 3, cv::Scalar(255, 255, 255), cv::FILLED);
  for (double angle : {0.0, 0.7, -2.4, M_PI}) {
    const CropBox box{390, 250, 120, angle};
    const CropTransform t(box, 224);
    const cv::Mat crop = extract_crop(frame, t);
    ASSERT_EQ(crop.rows, 224);
    ASSERT_EQ(crop.cols, 224);
    cv::Mat grey;
    cv::cvtColor(crop, grey, cv::COLOR_RGB2GRAY);
    const cv::Moments mo = cv::moments(grey);
    ASSERT_GT(mo.m00, 0) << angle;
    const cv::Point2d found(mo.m10 / mo.m00, mo.m01 / mo.m00);
    const cv::Point2d expect = t.to_crop(dot);
    EXPECT_NEAR(found.x, expect.x, 0.3) << angle;
    EXPECT_NEAR(found.y, expect.y, 0.3) << angle;
    const cv::Point2d back = t.to_frame(found);
    EXPECT_NEAR(back.x, dot.x, 0.2) << angle;
    EXPECT_NEAR(back.y, dot.y, 0.2) << angle;
  }
  // Outside the frame is black.
  const CropTransform off(CropBox{-500, -500, 100, 0}, 64);
  EXPECT_EQ(cv::countNonZero(extract_crop(frame, off).reshape(1)), 0);
}

TEST(LandmarkFace, TableIsAPermutationOfMeshVertices) {
  std::set<int> seen;
  for (int v : kMeshToIbug68) {
    EXPECT_GE(v, 0);
    EXPECT_LT(v, kFaceMeshPoints);
    seen.insert(v);
  }
  EXPECT_EQ(seen.size(), 68u);  // no vertex used twice
  std::vector<cv::Point2d> mesh(kFaceMeshPoints);
  for (int i = 0; i < kFaceMeshPoints; ++i) mesh[i] = {double(i), -double(i)};
  const auto face = openpose_face_from_mesh(mesh);
  ASSERT_EQ(face.size(), 70u);
  EXPECT_EQ(face[8].x, 152);  // chin
  EXPECT_EQ(face[36].x, 33);  // right eye, outer corner
  // Pupils: the mean of each eye's six points.
  double sum = 0;
  for (int k = 36; k < 42; ++k) sum += kMeshToIbug68[k];
  EXPECT_NEAR(face[68].x, sum / 6, 1e-9);
  EXPECT_TRUE(openpose_face_from_mesh({}).empty());
}

TEST(LandmarkFace, DrawingTables) {
  EXPECT_EQ(openpose_hand_pairs().size(), 20u);
  EXPECT_EQ(openpose_hand_colours().size(), 21u);
  for (const auto &p : openpose_hand_pairs()) {
    EXPECT_LT(p[0], p[1]);
    EXPECT_LT(p[1], 21);
  }
  // 16 jaw + 4 + 4 brows + 3 + 4 nose + 6 + 6 eyes + 12 + 8 lips.
  EXPECT_EQ(openpose_face_pairs().size(), 63u);
}

// Drawing: a hand gives its 20 lines in OpenPose's finger colours (a line
// takes its second point's colour) and 21 joints; a face is white; points
// at the render threshold or below are left out, with the lines they end.
TEST(LandmarkRender, HandsInFingerColoursFacesWhite) {
  RenderLandmarks person;
  for (int k = 0; k < 21; ++k) person.hand_right.push_back({100.f + k, 200.f - 3 * k, 0.9f, true});
  for (int k = 0; k < 70; ++k) person.face.push_back({300.f + k, 100.f + (k % 7), 0.8f, true});
  RenderParams params;
  auto prims = build_landmark_primitives({person}, 640, 480, params);
  int lines = 0, circles = 0;
  for (const Primitive &p : prims) {
    if (p.kind == Primitive::Kind::kLine) ++lines;
    if (p.kind == Primitive::Kind::kCircle) ++circles;
  }
  EXPECT_EQ(lines, 20 + 63);
  EXPECT_EQ(circles, 21 + 70);
  // The first line is wrist -> thumb base: the thumb base's colour.
  ASSERT_FALSE(prims.empty());
  EXPECT_EQ(prims[0].colour.r, 100);
  EXPECT_EQ(prims[0].colour.g, 0);
  EXPECT_EQ(prims[0].colour.b, 0);
  const Primitive &last = prims.back();  // the face's last joint
  EXPECT_EQ(last.colour.r, 255);
  EXPECT_EQ(last.colour.g, 255);
  EXPECT_EQ(last.colour.b, 255);
  person.hand_right[8].confidence = 0.01f;  // index tip under the threshold
  person.face.clear();
  prims = build_landmark_primitives({person}, 640, 480, params);
  EXPECT_EQ(prims.size(), 19u + 20u);
}

}  // namespace
}  // namespace pose::landmarks
