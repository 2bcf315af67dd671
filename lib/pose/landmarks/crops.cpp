// Crop placement and the crop <-> frame map (see crops.h).
#include "pose/landmarks/crops.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace pose::landmarks {

BodyPartIndices body_part_indices(const std::vector<std::string_view> &names) {
  BodyPartIndices p;
  for (int i = 0; i < static_cast<int>(names.size()); ++i) {
    const std::string_view n = names[i];
    if (n == "Nose" || n == "Head")
      p.nose = i;
    else if (n == "Neck")
      p.neck = i;
    else if (n == "REye")
      p.r_eye = i;
    else if (n == "LEye")
      p.l_eye = i;
    else if (n == "REar")
      p.r_ear = i;
    else if (n == "LEar")
      p.l_ear = i;
    else if (n == "RShoulder")
      p.r_shoulder = i;
    else if (n == "RElbow")
      p.r_elbow = i;
    else if (n == "RWrist")
      p.r_wrist = i;
    else if (n == "LShoulder")
      p.l_shoulder = i;
    else if (n == "LElbow")
      p.l_elbow = i;
    else if (n == "LWrist")
      p.l_wrist = i;
  }
  return p;
}

namespace {

const BodyPoint *confident(const std::vector<BodyPoint> &body, int index, float min_confidence) {
  if (index < 0 || index >= static_cast<int>(body.size())) return nullptr;
  const BodyPoint &p = body[index];
  return p.visible && p.confidence > min_confidence ? &p : nullptr;
}

double distance(const BodyPoint &a, const BodyPoint &b) {
  return std::hypot(static_cast<double>(a.x) - b.x, static_cast<double>(a.y) - b.y);
}

}  // namespace

std::optional<CropBox> hand_crop(const std::vector<BodyPoint> &body, const BodyPartIndices &parts,
                                 HandSide side, float min_confidence, double scale) {
  const bool left = side == HandSide::kLeft;
  const BodyPoint *wrist = confident(body, left ? parts.l_wrist : parts.r_wrist, min_confidence);
  const BodyPoint *elbow = confident(body, left ? parts.l_elbow : parts.r_elbow, min_confidence);
  const BodyPoint *shoulder =
      confident(body, left ? parts.l_shoulder : parts.r_shoulder, min_confidence);
  if (!wrist || !elbow || !shoulder) return std::nullopt;
  constexpr double kWristElbowRatio = 0.33;
  CropBox box;
  box.cx = wrist->x + kWristElbowRatio * (static_cast<double>(wrist->x) - elbow->x);
  box.cy = wrist->y + kWristElbowRatio * (static_cast<double>(wrist->y) - elbow->y);
  const double forearm = distance(*wrist, *elbow);
  box.side = scale * 1.5 * std::max(forearm, 0.9 * distance(*elbow, *shoulder));
  if (!(box.side >= 1.0)) return std::nullopt;
  // The crop's "up" (0, -1) must lie along elbow -> wrist: R(angle) (0, -1) =
  // (sin, -cos) = d, so angle = atan2(dx, -dy). A forearm of zero length
  // (wrist on the elbow) leaves the crop upright.
  const double dx = static_cast<double>(wrist->x) - elbow->x;
  const double dy = static_cast<double>(wrist->y) - elbow->y;
  box.angle = forearm > 0 ? std::atan2(dx, -dy) : 0.0;
  return box;
}

std::optional<CropBox> face_crop(const std::vector<BodyPoint> &body, const BodyPartIndices &parts,
                                 float min_confidence, double scale) {
  const BodyPoint *nose = confident(body, parts.nose, min_confidence);
  const BodyPoint *neck = confident(body, parts.neck, min_confidence);
  const BodyPoint *l_eye = confident(body, parts.l_eye, min_confidence);
  const BodyPoint *r_eye = confident(body, parts.r_eye, min_confidence);
  const BodyPoint *l_ear = confident(body, parts.l_ear, min_confidence);
  const BodyPoint *r_ear = confident(body, parts.r_ear, min_confidence);
  double cx = 0, cy = 0, side = 0;
  int estimates = 0;
  if (neck && nose) {
    const bool profile = (l_eye != nullptr) == (l_ear != nullptr) &&
                         (r_eye != nullptr) == (r_ear != nullptr) &&
                         (l_eye != nullptr) != (r_eye != nullptr);
    if (profile) {
      const BodyPoint *eye = l_eye ? l_eye : r_eye;
      const BodyPoint *ear = l_eye ? l_ear : r_ear;
      cx += (static_cast<double>(eye->x) + ear->x + nose->x) / 3.0;
      cy += (static_cast<double>(eye->y) + ear->y + nose->y) / 3.0;
      side += 0.85 * (distance(*eye, *nose) + distance(*ear, *nose) + distance(*neck, *nose));
    } else {
      cx += (static_cast<double>(neck->x) + nose->x) / 2.0;
      cy += (static_cast<double>(neck->y) + nose->y) / 2.0;
      side += 2.0 * distance(*neck, *nose);
    }
    ++estimates;
  }
  if (l_eye && r_eye) {
    cx += (static_cast<double>(l_eye->x) + r_eye->x) / 2.0;
    cy += (static_cast<double>(l_eye->y) + r_eye->y) / 2.0;
    side += 3.0 * distance(*l_eye, *r_eye);
    ++estimates;
  }
  if (l_ear && r_ear) {
    cx += (static_cast<double>(l_ear->x) + r_ear->x) / 2.0;
    cy += (static_cast<double>(l_ear->y) + r_ear->y) / 2.0;
    side += 2.0 * distance(*l_ear, *r_ear);
    ++estimates;
  }
  if (estimates == 0) return std::nullopt;
  CropBox box;
  box.cx = cx / estimates;
  box.cy = cy / estimates;
  box.side = scale * side / estimates;
  if (!(box.side >= 1.0)) return std::nullopt;
  // The person's right eye is on the image's left in an upright frontal face:
  // right -> left eye is the crop's +x. A face seen from behind (eyes crossed
  // over, angle near pi) is left upright rather than turned over.
  if (l_eye && r_eye) {
    const double a = std::atan2(static_cast<double>(l_eye->y) - r_eye->y,
                                static_cast<double>(l_eye->x) - r_eye->x);
    if (std::fabs(a) < M_PI / 2) box.angle = a;
  }
  return box;
}

CropTransform::CropTransform(const CropBox &box, int crop_size) : size_(crop_size) {
  const double s = box.side / crop_size;
  const double c = std::cos(box.angle) * s, n = std::sin(box.angle) * s;
  const double h = (crop_size - 1) / 2.0;
  // frame = C + [c -n; n c] (u - h)
  crop_to_frame_ = (cv::Mat_<double>(2, 3) << c, -n, box.cx - c * h + n * h,  //
                    n, c, box.cy - n * h - c * h);
  cv::invertAffineTransform(crop_to_frame_, frame_to_crop_);
}

cv::Point2d CropTransform::to_frame(cv::Point2d u) const {
  const auto *m = crop_to_frame_.ptr<double>();
  return {m[0] * u.x + m[1] * u.y + m[2], m[3] * u.x + m[4] * u.y + m[5]};
}

cv::Point2d CropTransform::to_crop(cv::Point2d f) const {
  const auto *m = frame_to_crop_.ptr<double>();
  return {m[0] * f.x + m[1] * f.y + m[2], m[3] * f.x + m[4] * f.y + m[5]};
}

cv::Mat extract_crop(const cv::Mat &frame, const CropTransform &transform) {
  cv::Mat crop;
  cv::warpAffine(frame, crop, transform.crop_to_frame_matrix(),
                 cv::Size(transform.crop_size(), transform.crop_size()),
                 cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar());
  return crop;
}

}  // namespace pose::landmarks
