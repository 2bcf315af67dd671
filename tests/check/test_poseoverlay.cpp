// poseoverlay and the drawing core (lib/pose/render): pixels on cv::Mat, then
// the element through GstHarness in every supported format.
// C++ and OpenCV headers first: gstcheck.h defines macros (fail, ...) that
// clash with member names in the standard library.
#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "pose/models.h"
#include "pose/render/render.h"

#include <gst/check/gstcheck.h>
#include <gst/check/gstharness.h>
#include <gst/video/video.h>

#include "gst/pose/pose_meta.h"
#include "gst/pose/pose_tensor_meta.h"
#include "pose_test_properties.h"

namespace {

constexpr int kW = 160, kH = 120;
// COCO Neck (1) and RShoulder (2): render pair 0, drawn in RShoulder's colour.
constexpr int kNeck = 1, kRShoulder = 2;
const pose::Rgb kLimbColour{255, 85, 0};
const pose::Rgb kNeckColour{255, 0, 0};

pose::RenderPerson two_point_person(float ax, float ay, float bx, float by, float conf = 0.9f) {
  pose::RenderPerson p;
  p.keypoints.resize(18);
  p.keypoints[kNeck] = {ax, ay, conf, true};
  p.keypoints[kRShoulder] = {bx, by, conf, true};
  return p;
}

bool is_black(const cv::Vec3b &v) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }

}  // namespace

// ---- The core on cv::Mat ---------------------------------------------------

GST_START_TEST(test_render_limb_pixels_bgr) {
  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar::all(0));
  pose::Canvas canvas = pose::Canvas::packed(img, 2, 1, 0);  // BGR
  pose::RenderParams params;
  params.line_thickness = 3;
  params.point_radius = 4;
  const auto &coco = pose::model_def(pose::ModelType::kCoco18);
  const auto prims =
      pose::build_primitives(coco, {two_point_person(20, 60, 140, 60)}, kW, kH, params);
  // One limb and two joints.
  fail_unless_equals_int(prims.size(), 3);
  fail_unless(pose::draw_primitives(canvas, prims, 1.0).ok());

  // Along the limb (away from the joints): the limb colour, 3 rows thick.
  for (int x = 30; x <= 130; x += 5) {
    for (int y = 59; y <= 61; ++y) {
      const cv::Vec3b v = img.at<cv::Vec3b>(y, x);
      fail_unless(v[2] == kLimbColour.r && v[1] == kLimbColour.g && v[0] == kLimbColour.b,
                  "limb pixel (%d,%d) is %d,%d,%d", x, y, v[2], v[1], v[0]);
    }
    fail_unless(is_black(img.at<cv::Vec3b>(57, x)) && is_black(img.at<cv::Vec3b>(63, x)),
                "pixels beside the limb at x=%d are drawn", x);
  }
  // The neck joint in the neck's colour.
  const cv::Vec3b n = img.at<cv::Vec3b>(60, 20);
  fail_unless(n[2] == kNeckColour.r && n[1] == kNeckColour.g && n[0] == kNeckColour.b);
  // Nothing far from the skeleton: every pixel farther than 6 px from the
  // segment is still black.
  int drawn_far = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double dx = x < 20 ? 20 - x : (x > 140 ? x - 140 : 0);
      if (std::hypot(dx, y - 60.0) > 6 && !is_black(img.at<cv::Vec3b>(y, x))) ++drawn_far;
    }
  fail_unless_equals_int(drawn_far, 0);
}
GST_END_TEST;

GST_START_TEST(test_render_threshold_and_missing) {
  const auto &coco = pose::model_def(pose::ModelType::kCoco18);
  pose::RenderParams params;  // render-threshold 0.05
  // Confidence 0.04 on one end: neither that joint nor the limb is drawn.
  pose::RenderPerson p = two_point_person(20, 60, 140, 60);
  p.keypoints[kRShoulder].confidence = 0.04f;
  auto prims = pose::build_primitives(coco, {p}, kW, kH, params);
  fail_unless_equals_int(prims.size(), 1);
  fail_unless(prims[0].kind == pose::Primitive::Kind::kCircle);
  // A keypoint that is not valid is never drawn, whatever its confidence.
  p.keypoints[kNeck].valid = false;
  prims = pose::build_primitives(coco, {p}, kW, kH, params);
  fail_unless_equals_int(prims.size(), 0);
  // Short keypoint vectors are tolerated (render pairs beyond them are skipped).
  pose::RenderPerson short_person;
  short_person.keypoints.resize(2);
  short_person.keypoints[1] = {10, 10, 1.f, true};
  prims = pose::build_primitives(coco, {short_person}, kW, kH, params);
  fail_unless_equals_int(prims.size(), 1);
}
GST_END_TEST;

GST_START_TEST(test_render_openpose_sizes) {
  // 640x480, person 320 px wide: ratio 0.5, t = round(sqrt(640*480) * 0.5 / 75)
  // = round(3.695) = 4; line = round(0.75 * 4) = 3, circle radius 2 ring 4.
  pose::RenderPerson p = two_point_person(100, 100, 420, 100);
  fail_unless_equals_int(pose::openpose_base_size(p, 640, 480), 4);
  const auto &coco = pose::model_def(pose::ModelType::kCoco18);
  const auto prims = pose::build_primitives(coco, {p}, 640, 480, pose::RenderParams{});
  fail_unless_equals_int(prims.size(), 3);
  fail_unless_equals_int(prims[0].thickness, 3);
  fail_unless_equals_int(prims[1].radius, 2);
  fail_unless_equals_int(prims[1].thickness, 4);
  // 1920x1080 full-height person: ratio 1, t = round(1440 / 75) = 19.
  pose::RenderPerson tall = two_point_person(900, 0, 900, 1079);
  fail_unless_equals_int(pose::openpose_base_size(tall, 1920, 1080), 19);
  // A single keypoint has an empty box: the minimum size 2.
  pose::RenderPerson one;
  one.keypoints.resize(18);
  one.keypoints[0] = {5, 5, 1.f, true};
  fail_unless_equals_int(pose::openpose_base_size(one, 1920, 1080), 2);
}
GST_END_TEST;

GST_START_TEST(test_render_alpha_blend) {
  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar::all(0));
  pose::Canvas canvas = pose::Canvas::packed(img, 2, 1, 0);
  pose::RenderParams params;
  params.line_thickness = 3;
  params.point_radius = 2;
  const auto &coco = pose::model_def(pose::ModelType::kCoco18);
  const auto prims =
      pose::build_primitives(coco, {two_point_person(20, 60, 140, 60)}, kW, kH, params);
  fail_unless(pose::draw_primitives(canvas, prims, 0.5).ok());
  const cv::Vec3b v = img.at<cv::Vec3b>(60, 80);
  // Half of 255, 85, 0 over black (rounding either way).
  fail_unless(std::abs(v[2] - 128) <= 1 && std::abs(v[1] - 43) <= 1 && v[0] == 0,
              "blended limb pixel %d,%d,%d", v[2], v[1], v[0]);
  fail_unless(is_black(img.at<cv::Vec3b>(30, 80)));
  // Alpha outside [0, 1] is an error value, not a crash.
  fail_unless(pose::draw_primitives(canvas, prims, 1.5).status == pose::RenderStatus::kBadParams);
}
GST_END_TEST;

GST_START_TEST(test_render_ids_and_boxes) {
  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar::all(0));
  pose::Canvas canvas = pose::Canvas::packed(img, 2, 1, 0);
  pose::RenderParams params;
  params.draw_boxes = true;
  params.draw_ids = true;
  pose::RenderPerson p = two_point_person(40, 40, 120, 90);
  p.id = 7;
  const auto &coco = pose::model_def(pose::ModelType::kCoco18);
  const auto prims = pose::build_primitives(coco, {p}, kW, kH, params);
  bool has_box = false, has_text = false;
  for (const auto &pr : prims) {
    if (pr.kind == pose::Primitive::Kind::kRect && pr.thickness > 0) {  // not the label's
      has_box = true;
      fail_unless(pr.a.x == 40 && pr.a.y == 40 && pr.b.x == 120 && pr.b.y == 90);
    }
    if (pr.kind == pose::Primitive::Kind::kText) {
      has_text = true;
      fail_unless(pr.text == "7");
    }
  }
  fail_unless(has_box && has_text);
  fail_unless(pose::draw_primitives(canvas, prims, 1.0).ok());
  // The box's far corner edge is drawn (away from the limb).
  fail_unless(!is_black(img.at<cv::Vec3b>(90, 60)));
  // The label sits above the box's top-left corner.
  int label = 0;
  for (int y = 20; y < 38; ++y)
    for (int x = 38; x < 60; ++x) label += !is_black(img.at<cv::Vec3b>(y, x));
  fail_unless(label > 5, "no id label drawn (%d pixels)", label);
}
GST_END_TEST;

GST_START_TEST(test_render_colour_by_id) {
  // Stable: the same id, the same colour; distinct for the first ids.
  for (int id = 0; id < 12; ++id) {
    const pose::Rgb a = pose::id_colour(id), b = pose::id_colour(id);
    fail_unless(a.r == b.r && a.g == b.g && a.b == b.b);
    for (int other = 0; other < id; ++other) {
      const pose::Rgb c = pose::id_colour(other);
      fail_unless(std::abs(a.r - c.r) + std::abs(a.g - c.g) + std::abs(a.b - c.b) > 60,
                  "ids %d and %d look alike", id, other);
    }
  }
  const auto &coco = pose::model_def(pose::ModelType::kCoco18);
  pose::RenderParams params;
  params.colour_by = pose::ColourBy::kId;
  params.draw_boxes = true;
  pose::RenderPerson tracked = two_point_person(40, 40, 120, 90), untracked = tracked;
  tracked.id = 3;
  const pose::Rgb own = pose::id_colour(3);
  for (const auto &pr : pose::build_primitives(coco, {tracked}, kW, kH, params))
    fail_unless(pr.colour.r == own.r && pr.colour.g == own.g && pr.colour.b == own.b);
  // Untracked people keep OpenPose's colours.
  const auto prims = pose::build_primitives(coco, {untracked}, kW, kH, params);
  fail_unless(prims[0].kind == pose::Primitive::Kind::kLine);
  fail_unless(prims[0].colour.r == kLimbColour.r && prims[0].colour.g == kLimbColour.g &&
              prims[0].colour.b == kLimbColour.b);
}
GST_END_TEST;

// The golden-angle sequence: ids next to each other are far apart in hue.
GST_START_TEST(test_render_id_hues_golden_angle) {
  for (int id = 0; id < 1000; ++id) {
    const double h = pose::hue_degrees(pose::id_colour(id));
    const double d1 = pose::hue_distance(h, pose::hue_degrees(pose::id_colour(id + 1)));
    const double d2 = pose::hue_distance(h, pose::hue_degrees(pose::id_colour(id + 2)));
    const double d3 = pose::hue_distance(h, pose::hue_degrees(pose::id_colour(id + 3)));
    // 137.5, 85.0 and 52.5 degrees, less the rounding to 8-bit RGB.
    fail_unless(d1 >= 136 && d2 >= 84 && d3 >= 51, "ids %d..%d: hue steps %.1f %.1f %.1f", id,
                id + 3, d1, d2, d3);
  }
}
GST_END_TEST;

// People in view together get far-apart hues, whatever their ids; an id keeps
// its colour.
GST_START_TEST(test_render_id_colours_in_view) {
  const auto hue = [](const pose::RenderPerson &p) {
    fail_unless(p.colour.has_value(), "id %d got no colour", p.id);
    return pose::hue_degrees(*p.colour);
  };
  const auto person = [](int id) {
    pose::RenderPerson p = two_point_person(10, 10, 20, 20);
    p.id = id;
    return p;
  };
  // The pair: ids 10 and 36 are 25 degrees apart on the golden-angle
  // sequence (two greens); seen together they must not be.
  fail_unless(pose::hue_distance(pose::hue_degrees(pose::id_colour(10)),
                                 pose::hue_degrees(pose::id_colour(36))) < 30);
  pose::IdColours colours;
  std::vector<pose::RenderPerson> frame = {person(10), person(36)};
  colours.assign(frame);
  const double h10 = hue(frame[0]), h36 = hue(frame[1]);
  fail_unless(pose::hue_distance(h10, h36) >= pose::IdColours::kMinHueGap,
              "ids 10 and 36 in view together: hues %.1f and %.1f", h10, h36);
  // The first id seen keeps its golden-angle colour.
  fail_unless(pose::hue_distance(h10, pose::hue_degrees(pose::id_colour(10))) < 1);
  // Later frames, in another order, with others: the same colours.
  std::vector<pose::RenderPerson> later = {person(5), person(36), person(-1), person(10)};
  colours.assign(later);
  fail_unless(pose::hue_distance(hue(later[1]), h36) < 1 &&
              pose::hue_distance(hue(later[3]), h10) < 1);
  fail_unless(!later[2].colour.has_value());  // untracked: part colours

  // A crowd arriving one per frame, all in view at the end (ids that come
  // close on the golden-angle sequence among them): every pair at least
  // 180 / 7 degrees apart (8 people: the gap that can always be had).
  pose::IdColours crowd_colours;
  const int ids[] = {10, 36, 23, 49, 2, 31, 57, 15};
  std::vector<pose::RenderPerson> crowd;
  for (int id : ids) {
    crowd.push_back(person(id));
    crowd_colours.assign(crowd);
  }
  for (size_t i = 0; i < crowd.size(); ++i)
    for (size_t j = 0; j < i; ++j) {
      const double d = pose::hue_distance(hue(crowd[i]), hue(crowd[j]));
      fail_unless(d >= 180.0 / 7 - 0.5, "ids %d and %d in view together: %.1f degrees apart",
                  crowd[i].id, crowd[j].id, d);
    }
  // Memory is bounded.
  for (int id = 0; id < 5000; ++id) {
    std::vector<pose::RenderPerson> one = {person(1000 + id)};
    crowd_colours.assign(one);
  }
  fail_unless(crowd_colours.remembered() <= pose::IdColours::kRemembered);
}
GST_END_TEST;

namespace {

// The id label's box and text primitives of a single person.
void label_primitives(const std::vector<pose::Primitive> &prims, pose::Primitive &box,
                      pose::Primitive &text) {
  bool found = false;
  for (size_t i = 0; i + 1 < prims.size(); ++i)
    if (prims[i].kind == pose::Primitive::Kind::kRect && prims[i].thickness < 0 &&
        prims[i + 1].kind == pose::Primitive::Kind::kText) {
      box = prims[i];
      text = prims[i + 1];
      found = true;
    }
  fail_unless(found, "no label (filled box, then text) among the primitives");
}

struct LabelPixels {
  cv::Rect box;
  int box_pixels = 0, text_pixels = 0, other_pixels = 0;
  int text_rows = 0;  // rows from the first to the last with text pixels
  pose::Rgb box_colour{0, 0, 0}, text_colour{0, 0, 0};
};

// Draws one person with the id label on a grey RGB frame and classifies the
// pixels inside the label's box.
LabelPixels draw_label(const pose::RenderPerson &p, int w, int h,
                       const pose::RenderParams &params) {
  cv::Mat img(h, w, CV_8UC3, cv::Scalar::all(128));
  pose::Canvas canvas = pose::Canvas::packed(img, 0, 1, 2);  // RGB
  const auto &coco = pose::model_def(pose::ModelType::kCoco18);
  const auto prims = pose::build_primitives(coco, {p}, w, h, params);
  fail_unless(pose::draw_primitives(canvas, prims, 1.0).ok());
  pose::Primitive box, text;
  label_primitives(prims, box, text);
  LabelPixels out;
  out.box = cv::Rect(cv::Point(int(box.a.x), int(box.a.y)),
                     cv::Point(int(box.b.x) + 1, int(box.b.y) + 1));
  out.box_colour = box.colour;
  out.text_colour = text.colour;
  fail_unless((out.box & cv::Rect(0, 0, w, h)) == out.box, "label box outside the frame");
  int first = -1, last = -1;
  for (int y = out.box.y; y < out.box.br().y; ++y)
    for (int x = out.box.x; x < out.box.br().x; ++x) {
      const cv::Vec3b v = img.at<cv::Vec3b>(y, x);
      if (v[0] == box.colour.r && v[1] == box.colour.g && v[2] == box.colour.b) {
        ++out.box_pixels;
      } else if (v[0] == text.colour.r && v[1] == text.colour.g && v[2] == text.colour.b) {
        ++out.text_pixels;
        if (first < 0) first = y;
        last = y;
      } else {
        ++out.other_pixels;
      }
    }
  out.text_rows = first < 0 ? 0 : last - first + 1;
  return out;
}

}  // namespace

// Labels: two colours only, text against box at a WCAG contrast of 4.5 or
// more, for light and dark person colours.
GST_START_TEST(test_render_id_label_contrast) {
  pose::RenderParams params;
  params.draw_ids = true;
  params.colour_by = pose::ColourBy::kId;
  // Ids whose golden-angle colours run from dark (blue) to light (yellow, cyan).
  for (int id = 0; id < 12; ++id) {
    pose::RenderPerson p = two_point_person(120, 100, 160, 260);
    p.id = id;
    const LabelPixels l = draw_label(p, 320, 320, params);
    const pose::Rgb want = pose::id_colour(id);
    fail_unless(l.box_colour.r == want.r && l.box_colour.g == want.g && l.box_colour.b == want.b,
                "id %d: the label box is not the person's colour", id);
    fail_unless_equals_int(l.other_pixels, 0);
    const double contrast = pose::contrast_ratio(l.box_colour, l.text_colour);
    fail_unless(contrast >= pose::kMinLabelContrast, "id %d: label contrast %.2f", id, contrast);
    const int area = l.box.area();
    fail_unless(l.text_pixels >= area / 12 && l.box_pixels >= area / 3,
                "id %d: %d text and %d box pixels of %d", id, l.text_pixels, l.box_pixels, area);
  }
  // The far people ("32", "44"): 40 px tall on 1280x720, still a
  // legible label (digits at least 14 px tall) with the promised contrast.
  pose::RenderPerson far_person = two_point_person(600, 300, 610, 340);
  far_person.id = 44;
  const LabelPixels far = draw_label(far_person, 1280, 720, params);
  fail_unless(far.text_rows >= pose::kMinLabelHeight, "far label text %d rows", far.text_rows);
  fail_unless(pose::contrast_ratio(far.box_colour, far.text_colour) >= pose::kMinLabelContrast);
  // In part colours too (the box takes the person's box colour).
  params.colour_by = pose::ColourBy::kPart;
  const LabelPixels part = draw_label(far_person, 1280, 720, params);
  fail_unless(pose::contrast_ratio(part.box_colour, part.text_colour) >= pose::kMinLabelContrast);
}
GST_END_TEST;

// Labels grow with the person; near the top edge they stay inside the frame.
GST_START_TEST(test_render_id_label_scales_with_person) {
  pose::RenderParams params;
  params.draw_ids = true;
  pose::RenderPerson small = two_point_person(300, 200, 310, 260);  // 60 px tall
  pose::RenderPerson tall = two_point_person(300, 60, 320, 460);    // 400 px tall
  small.id = tall.id = 32;
  const LabelPixels s = draw_label(small, 640, 480, params);
  const LabelPixels t = draw_label(tall, 640, 480, params);
  fail_unless(s.text_rows >= pose::kMinLabelHeight, "small person's label: %d rows", s.text_rows);
  // 12 % of 400 px: 48 px digits, against the 14 px minimum of the small one.
  fail_unless(t.text_rows >= 44 && t.text_rows >= 3 * s.text_rows - 4,
              "label rows: %d for 400 px, %d for 60 px", t.text_rows, s.text_rows);
  fail_unless(t.box.height >= 3 * s.box.height - 6);
  // Touching the top: the label is moved down into the frame, whole.
  pose::RenderPerson top = two_point_person(5, 0, 15, 60);
  top.id = 7;
  const LabelPixels tp = draw_label(top, 640, 480, params);
  fail_unless(tp.box.y >= 0 && tp.box.x >= 0 && tp.text_pixels > 0);
}
GST_END_TEST;

GST_START_TEST(test_render_yuv_colours) {
  const auto white = pose::rgb_to_yuv({255, 255, 255}, pose::YuvMatrix::kBt601, false);
  fail_unless(white.y == 235 && white.u == 128 && white.v == 128);
  const auto black = pose::rgb_to_yuv({0, 0, 0}, pose::YuvMatrix::kBt601, false);
  fail_unless(black.y == 16 && black.u == 128 && black.v == 128);
  // BT.601 limited red: 81, 90, 240.
  const auto red = pose::rgb_to_yuv({255, 0, 0}, pose::YuvMatrix::kBt601, false);
  fail_unless(std::abs(red.y - 81) <= 1 && std::abs(red.u - 90) <= 1 && std::abs(red.v - 240) <= 1,
              "red -> %d %d %d", red.y, red.u, red.v);
  // BT.709 limited red: 63, 102, 240.
  const auto red709 = pose::rgb_to_yuv({255, 0, 0}, pose::YuvMatrix::kBt709, false);
  fail_unless(std::abs(red709.y - 63) <= 1 && std::abs(red709.u - 102) <= 1 &&
              std::abs(red709.v - 240) <= 1);
}
GST_END_TEST;

GST_START_TEST(test_render_bad_canvas) {
  cv::Mat grey(kH, kW, CV_8UC1, cv::Scalar::all(0));
  pose::Canvas c = pose::Canvas::packed(grey, 0, 1, 2);
  fail_unless(pose::validate_canvas(c).status == pose::RenderStatus::kBadCanvas);
  cv::Mat y(kH, kW, CV_8UC1), u(kH, kW, CV_8UC1), v(kH / 2, kW / 2, CV_8UC1);
  pose::Canvas i = pose::Canvas::i420(y, u, v);  // U plane at full size: wrong
  const auto r = pose::draw_primitives(i, {}, 1.0);
  fail_unless(r.status == pose::RenderStatus::kBadCanvas);
  fail_unless(!r.error.empty());
}
GST_END_TEST;

GST_START_TEST(test_render_channel_view) {
  // A 10x8 grid with one hot cell (3, 2) and stride-8 cells mapped to an
  // 80x64 frame: x = 8 c + 3.5. The hot cell's frame centre is (27.5, 19.5).
  const int c = 2, h = 8, w = 10;
  std::vector<float> data(c * h * w, 0.f);
  data[1 * h * w + 2 * w + 3] = 1.f;   // channel 1
  data[0 * h * w + 2 * w + 3] = -1.f;  // channel 0, negative (a PAF component)
  const pose::TensorView view = pose::TensorView::chw(data.data(), c, h, w);
  pose::CellTransform t{8, 3.5, 8, 3.5};
  cv::Mat bgr;
  fail_unless(pose::channel_to_colour(view, 1, false, t, 80, 64, bgr).ok());
  fail_unless(bgr.type() == CV_8UC3 && bgr.cols == 80 && bgr.rows == 64);
  // JET: 1.0 is dark red (B=0, R=128), 0 is dark blue (B=128, R=0).
  const cv::Vec3b hot = bgr.at<cv::Vec3b>(20, 28), cold = bgr.at<cv::Vec3b>(60, 70);
  fail_unless(hot[2] > 100 && hot[0] < 30, "hot pixel %d,%d,%d", hot[0], hot[1], hot[2]);
  fail_unless(cold[0] > 100 && cold[2] < 30, "cold pixel %d,%d,%d", cold[0], cold[1], cold[2]);
  // A signed field shows |v|: the -1 is hot too; unsigned it clamps to 0 (cold).
  fail_unless(pose::channel_to_colour(view, 0, true, t, 80, 64, bgr).ok());
  fail_unless(bgr.at<cv::Vec3b>(20, 28)[2] > 100);
  fail_unless(pose::channel_to_colour(view, 0, false, t, 80, 64, bgr).ok());
  fail_unless(bgr.at<cv::Vec3b>(20, 28)[0] > 100);
  // Out-of-range channel: an error value.
  fail_unless(pose::channel_to_colour(view, 2, false, t, 80, 64, bgr).status ==
              pose::RenderStatus::kBadChannel);
}
GST_END_TEST;

// ---- The element -----------------------------------------------------------

namespace {

struct FormatCase {
  const char *format;
};

// A black frame of the format (YUV black: Y 16, U = V = 128).
GstBuffer *black_frame(const GstVideoInfo *info) {
  GstBuffer *buf = gst_buffer_new_allocate(nullptr, GST_VIDEO_INFO_SIZE(info), nullptr);
  GstVideoFrame f;
  fail_unless(gst_video_frame_map(&f, info, buf, GST_MAP_WRITE));
  const GstVideoFormat fmt = GST_VIDEO_INFO_FORMAT(info);
  if (fmt == GST_VIDEO_FORMAT_I420 || fmt == GST_VIDEO_FORMAT_NV12) {
    for (guint p = 0; p < GST_VIDEO_FRAME_N_PLANES(&f); ++p) {
      const int rows = p == 0 ? kH : (kH + 1) / 2;
      auto *d = static_cast<guint8 *>(GST_VIDEO_FRAME_PLANE_DATA(&f, p));
      memset(d, p == 0 ? 16 : 128, rows * GST_VIDEO_FRAME_PLANE_STRIDE(&f, p));
    }
  } else {
    memset(GST_VIDEO_FRAME_PLANE_DATA(&f, 0), 0, kH * GST_VIDEO_FRAME_PLANE_STRIDE(&f, 0));
  }
  gst_video_frame_unmap(&f);
  return buf;
}

void add_person(GstBuffer *buf, float ax, float ay, float bx, float by) {
  GstPoseMeta *meta = gst_buffer_add_pose_meta_from_name(buf, "coco-18", kW, kH);
  fail_unless(meta != nullptr);
  const guint p = gst_pose_meta_add_person(meta, 0, 1.f);
  GstPoseKeypoint a = {ax, ay, 0.9f, TRUE}, b = {bx, by, 0.9f, TRUE};
  fail_unless(gst_pose_meta_set_keypoint(meta, p, kNeck, &a));
  fail_unless(gst_pose_meta_set_keypoint(meta, p, kRShoulder, &b));
}

// The (R, G, B) of packed pixel (x, y), or Y and U/V (at the chroma pixel
// covering it) for YUV formats.
std::vector<int> pixel(GstVideoFrame *f, int x, int y) {
  const GstVideoFormat fmt = GST_VIDEO_FRAME_FORMAT(f);
  const auto *p0 = static_cast<const guint8 *>(GST_VIDEO_FRAME_PLANE_DATA(f, 0));
  const int s0 = GST_VIDEO_FRAME_PLANE_STRIDE(f, 0);
  if (fmt == GST_VIDEO_FORMAT_I420 || fmt == GST_VIDEO_FORMAT_NV12) {
    const int cx = x / 2, cy = y / 2;
    const auto *p1 = static_cast<const guint8 *>(GST_VIDEO_FRAME_PLANE_DATA(f, 1));
    const int s1 = GST_VIDEO_FRAME_PLANE_STRIDE(f, 1);
    if (fmt == GST_VIDEO_FORMAT_NV12)
      return {p0[y * s0 + x], p1[cy * s1 + 2 * cx], p1[cy * s1 + 2 * cx + 1]};
    const auto *p2 = static_cast<const guint8 *>(GST_VIDEO_FRAME_PLANE_DATA(f, 2));
    const int s2 = GST_VIDEO_FRAME_PLANE_STRIDE(f, 2);
    return {p0[y * s0 + x], p1[cy * s1 + cx], p2[cy * s2 + cx]};
  }
  const int ps = GST_VIDEO_FRAME_COMP_PSTRIDE(f, 0);
  const guint8 *px = p0 + y * s0 + x * ps;
  return {px[GST_VIDEO_FRAME_COMP_OFFSET(f, 0)], px[GST_VIDEO_FRAME_COMP_OFFSET(f, 1)],
          px[GST_VIDEO_FRAME_COMP_OFFSET(f, 2)]};
}

}  // namespace

static const char *kFormats[] = {"BGRx", "BGRA", "RGBx", "RGBA", "xRGB", "ARGB",
                                 "xBGR", "ABGR", "BGR",  "RGB",  "I420", "NV12"};

GST_START_TEST(test_element_formats) {
  const char *format = kFormats[__i__];
  GstHarness *h = gst_harness_new("poseoverlay");
  g_object_set(h->element, "line-thickness", 4, "point-radius", 3, NULL);
  gchar *caps =
      g_strdup_printf("video/x-raw,format=%s,width=%d,height=%d,framerate=30/1", format, kW, kH);
  gst_harness_set_src_caps_str(h, caps);
  GstVideoInfo info;
  GstCaps *c = gst_caps_from_string(caps);
  fail_unless(gst_video_info_from_caps(&info, c));
  gst_caps_unref(c);
  g_free(caps);

  // A limb from (20, 60) to (140, 60), 4 px wide (rows 58..61 with LINE_8).
  GstBuffer *in = black_frame(&info);
  add_person(in, 20, 60, 140, 60);
  fail_unless_equals_int(gst_harness_push(h, in), GST_FLOW_OK);
  GstBuffer *out = gst_harness_pull(h);
  fail_unless(out != nullptr);
  GstVideoFrame f;
  fail_unless(gst_video_frame_map(&f, &info, out, GST_MAP_READ));

  const bool yuv = GST_VIDEO_INFO_IS_YUV(&info);
  const auto want =
      yuv ? std::vector<int>{pose::rgb_to_yuv(kLimbColour, pose::YuvMatrix::kBt601, false).y,
                             pose::rgb_to_yuv(kLimbColour, pose::YuvMatrix::kBt601, false).u,
                             pose::rgb_to_yuv(kLimbColour, pose::YuvMatrix::kBt601, false).v}
          : std::vector<int>{kLimbColour.r, kLimbColour.g, kLimbColour.b};
  const auto black = yuv ? std::vector<int>{16, 128, 128} : std::vector<int>{0, 0, 0};
  for (int x = 32; x <= 128; x += 8) {
    const auto v = pixel(&f, x, 60);
    fail_unless(v == want, "%s: limb pixel (%d,60) = %d,%d,%d, want %d,%d,%d", format, x, v[0],
                v[1], v[2], want[0], want[1], want[2]);
    // Far from the limb: untouched, luma and chroma.
    fail_unless(pixel(&f, x, 20) == black, "%s: pixel (%d,20) drawn", format, x);
    fail_unless(pixel(&f, x, 100) == black, "%s: pixel (%d,100) drawn", format, x);
  }
  // Count drawn pixels farther than 8 px from the segment: none.
  int far = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double dx = x < 20 ? 20 - x : (x > 140 ? x - 140 : 0);
      if (std::hypot(dx, y - 60.0) > 8 && pixel(&f, x, y) != black) ++far;
    }
  fail_unless_equals_int(far, 0);
  if (GST_VIDEO_INFO_HAS_ALPHA(&info)) {
    // Drawn pixels are opaque.
    const int ps = GST_VIDEO_FRAME_COMP_PSTRIDE(&f, 0);
    const auto *p0 = static_cast<const guint8 *>(GST_VIDEO_FRAME_PLANE_DATA(&f, 0));
    const int a =
        p0[60 * GST_VIDEO_FRAME_PLANE_STRIDE(&f, 0) + 80 * ps + GST_VIDEO_FRAME_COMP_OFFSET(&f, 3)];
    fail_unless_equals_int(a, 255);
  }
  gst_video_frame_unmap(&f);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

// The defaults are the renderer's (pose::RenderParams), and with each drawing
// property at either end of its range a person is drawn without an error.
GST_START_TEST(test_element_property_defaults_and_ranges_are_the_cores) {
  const pose::RenderParams core;
  fail_unless_equals_float(pose_test_property_default("poseoverlay", "render-threshold"),
                           core.render_threshold);
  fail_unless_equals_int(pose_test_property_default("poseoverlay", "line-thickness"),
                         core.line_thickness);
  fail_unless_equals_int(pose_test_property_default("poseoverlay", "point-radius"),
                         core.point_radius);
  fail_unless_equals_float(pose_test_property_default("poseoverlay", "alpha"), core.alpha);
  fail_unless_equals_int(pose_test_property_default("poseoverlay", "draw-ids"), core.draw_ids);
  fail_unless_equals_int(pose_test_property_default("poseoverlay", "draw-boxes"), core.draw_boxes);
  const bool ok = pose_test_each_range_end(
      "poseoverlay",
      {"render-threshold", "line-thickness", "point-radius", "alpha", "channel-alpha"},
      [](const std::string &setting) {
        GstHarness *h =
            gst_harness_new_parse(("poseoverlay draw-ids=true draw-boxes=true " + setting).c_str());
        gst_harness_set_src_caps_str(h,
                                     "video/x-raw,format=BGRx,width=160,height=120,framerate=30/1");
        GstVideoInfo info;
        gst_video_info_set_format(&info, GST_VIDEO_FORMAT_BGRx, kW, kH);
        GstBuffer *in = black_frame(&info);
        add_person(in, 40, 40, 100, 80);
        const GstFlowReturn ret = gst_harness_push(h, in);
        if (ret == GST_FLOW_OK) gst_buffer_unref(gst_harness_pull(h));
        gst_harness_teardown(h);
        if (ret != GST_FLOW_OK)
          g_printerr("poseoverlay %s: flow %s\n", setting.c_str(), gst_flow_get_name(ret));
        return ret == GST_FLOW_OK;
      });
  fail_unless(ok, "a property value in range is refused by the renderer (see above)");
}
GST_END_TEST;

GST_START_TEST(test_element_no_meta_passes_frame) {
  GstHarness *h = gst_harness_new("poseoverlay");
  gst_harness_set_src_caps_str(h, "video/x-raw,format=BGRx,width=160,height=120,framerate=30/1");
  GstVideoInfo info;
  gst_video_info_set_format(&info, GST_VIDEO_FORMAT_BGRx, kW, kH);
  GstBuffer *in = black_frame(&info);
  fail_unless_equals_int(gst_harness_push(h, in), GST_FLOW_OK);
  GstBuffer *out = gst_harness_pull(h);
  GstMapInfo m;
  fail_unless(gst_buffer_map(out, &m, GST_MAP_READ));
  gsize nonzero = 0;
  for (gsize i = 0; i < m.size; ++i) nonzero += m.data[i] != 0;
  fail_unless_equals_int(nonzero, 0);
  gst_buffer_unmap(out, &m);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_element_render_threshold_property) {
  GstHarness *h = gst_harness_new("poseoverlay");
  g_object_set(h->element, "render-threshold", 0.95f, NULL);  // above the 0.9 of add_person
  gst_harness_set_src_caps_str(h, "video/x-raw,format=RGB,width=160,height=120,framerate=30/1");
  GstVideoInfo info;
  gst_video_info_set_format(&info, GST_VIDEO_FORMAT_RGB, kW, kH);
  GstBuffer *in = black_frame(&info);
  add_person(in, 20, 60, 140, 60);
  fail_unless_equals_int(gst_harness_push(h, in), GST_FLOW_OK);
  GstBuffer *out = gst_harness_pull(h);
  GstMapInfo m;
  fail_unless(gst_buffer_map(out, &m, GST_MAP_READ));
  gsize nonzero = 0;
  for (gsize i = 0; i < m.size; ++i) nonzero += m.data[i] != 0;
  fail_unless_equals_int(nonzero, 0);
  gst_buffer_unmap(out, &m);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_element_color_by_id) {
  GstHarness *h = gst_harness_new("poseoverlay");
  g_object_set(h->element, "line-thickness", 3, "point-radius", 1, NULL);
  gst_util_set_object_arg(G_OBJECT(h->element), "color-by", "id");
  gst_harness_set_src_caps_str(h, "video/x-raw,format=RGB,width=160,height=120,framerate=30/1");
  GstVideoInfo info;
  gst_video_info_set_format(&info, GST_VIDEO_FORMAT_RGB, kW, kH);
  GstBuffer *in = black_frame(&info);
  add_person(in, 20, 60, 140, 60);
  gst_pose_meta_set_person_id(gst_buffer_get_pose_meta(in), 0, 5);
  fail_unless_equals_int(gst_harness_push(h, in), GST_FLOW_OK);
  GstBuffer *out = gst_harness_pull(h);
  GstVideoFrame frame;
  fail_unless(gst_video_frame_map(&frame, &info, out, GST_MAP_READ));
  // The middle of the limb has the id's colour, not the limb's.
  const std::vector<int> px = pixel(&frame, 80, 60);
  const pose::Rgb want = pose::id_colour(5);
  fail_unless(px[0] == want.r && px[1] == want.g && px[2] == want.b, "(%d, %d, %d)", px[0], px[1],
              px[2]);
  gst_video_frame_unmap(&frame);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

// The element remembers ids across frames: two people in view together get
// hues far apart (on the pixels), and each keeps its colour on the next frame.
GST_START_TEST(test_element_color_by_id_people_in_view) {
  GstHarness *h = gst_harness_new("poseoverlay");
  g_object_set(h->element, "line-thickness", 3, "point-radius", 1, NULL);
  gst_util_set_object_arg(G_OBJECT(h->element), "color-by", "id");
  gst_harness_set_src_caps_str(h, "video/x-raw,format=RGB,width=160,height=120,framerate=30/1");
  GstVideoInfo info;
  gst_video_info_set_format(&info, GST_VIDEO_FORMAT_RGB, kW, kH);
  std::vector<int> first[2];
  for (int frame_no = 0; frame_no < 2; ++frame_no) {
    GstBuffer *in = black_frame(&info);
    GstPoseMeta *meta = gst_buffer_add_pose_meta_from_name(in, "coco-18", kW, kH);
    // Two adjacent people, ids 10 and 36 (the same green on the golden-angle
    // sequence alone); on the second frame listed the other way round.
    const int ids[2] = {frame_no == 0 ? 10 : 36, frame_no == 0 ? 36 : 10};
    for (int i = 0; i < 2; ++i) {
      const float y = ids[i] == 10 ? 40.f : 80.f;
      const guint p = gst_pose_meta_add_person(meta, 0, 1.f);
      GstPoseKeypoint a = {20, y, 0.9f, TRUE}, b = {140, y, 0.9f, TRUE};
      fail_unless(gst_pose_meta_set_keypoint(meta, p, kNeck, &a));
      fail_unless(gst_pose_meta_set_keypoint(meta, p, kRShoulder, &b));
      gst_pose_meta_set_person_id(meta, p, ids[i]);
    }
    fail_unless_equals_int(gst_harness_push(h, in), GST_FLOW_OK);
    GstBuffer *out = gst_harness_pull(h);
    GstVideoFrame frame;
    fail_unless(gst_video_frame_map(&frame, &info, out, GST_MAP_READ));
    const std::vector<int> p10 = pixel(&frame, 80, 40), p36 = pixel(&frame, 80, 80);
    gst_video_frame_unmap(&frame);
    gst_buffer_unref(out);
    const auto rgb = [](const std::vector<int> &v) {
      return pose::Rgb{uint8_t(v[0]), uint8_t(v[1]), uint8_t(v[2])};
    };
    const double d = pose::hue_distance(pose::hue_degrees(rgb(p10)), pose::hue_degrees(rgb(p36)));
    fail_unless(d >= pose::IdColours::kMinHueGap, "frame %d: ids 10 and 36 %.1f degrees apart",
                frame_no, d);
    if (frame_no == 0) {
      first[0] = p10;
      first[1] = p36;
    } else {
      fail_unless(p10 == first[0] && p36 == first[1], "an id changed colour between frames");
    }
  }
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_element_meta_size_rescaled) {
  // The meta refers to a 80x60 frame: coordinates are scaled to 160x120.
  GstHarness *h = gst_harness_new("poseoverlay");
  g_object_set(h->element, "line-thickness", 2, "point-radius", 1, NULL);
  gst_harness_set_src_caps_str(h, "video/x-raw,format=RGB,width=160,height=120,framerate=30/1");
  GstVideoInfo info;
  gst_video_info_set_format(&info, GST_VIDEO_FORMAT_RGB, kW, kH);
  GstBuffer *in = black_frame(&info);
  GstPoseMeta *meta = gst_buffer_add_pose_meta_from_name(in, "coco-18", kW / 2, kH / 2);
  const guint p = gst_pose_meta_add_person(meta, 0, 1.f);
  GstPoseKeypoint a = {10, 40, 0.9f, TRUE}, b = {70, 40, 0.9f, TRUE};
  gst_pose_meta_set_keypoint(meta, p, kNeck, &a);
  gst_pose_meta_set_keypoint(meta, p, kRShoulder, &b);
  fail_unless_equals_int(gst_harness_push(h, in), GST_FLOW_OK);
  GstBuffer *out = gst_harness_pull(h);
  GstVideoFrame f;
  fail_unless(gst_video_frame_map(&f, &info, out, GST_MAP_READ));
  fail_unless(pixel(&f, 80, 80) == (std::vector<int>{kLimbColour.r, kLimbColour.g, kLimbColour.b}));
  fail_unless(pixel(&f, 80, 40) == (std::vector<int>{0, 0, 0}));
  gst_video_frame_unmap(&f);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

namespace {
GstBuffer *frame_with_tensor(const GstVideoInfo *info) {
  GstBuffer *buf = black_frame(info);
  // 57 channels (COCO) on a 15 x 20 grid, stride 8: frame x = 8 c + 3.5.
  const int c = 57, gh = 15, gw = 20;
  std::vector<float> data(c * gh * gw, 0.f);
  data[1 * gh * gw + 7 * gw + 10] = 1.f;  // Neck heatmap, cell (10, 7) -> (83.5, 59.5)
  GBytes *bytes = g_bytes_new(data.data(), data.size() * sizeof(float));
  GstPoseTensorMeta *tm =
      gst_buffer_add_pose_tensor_meta(buf, bytes, GST_POSE_MODEL_TYPE_COCO_18, c, gh, gw);
  g_bytes_unref(bytes);
  fail_unless(tm != nullptr);
  tm->scale_x = tm->scale_y = 8;
  tm->offset_x = tm->offset_y = 3.5;
  tm->frame_width = kW;
  tm->frame_height = kH;
  tm->stride = 8;
  return buf;
}
}  // namespace

GST_START_TEST(test_element_show_channel) {
  GstHarness *h = gst_harness_new("poseoverlay");
  g_object_set(h->element, "show-channel", 1, "channel-alpha", 1.0, NULL);
  gst_harness_set_src_caps_str(h, "video/x-raw,format=BGRx,width=160,height=120,framerate=30/1");
  GstVideoInfo info;
  gst_video_info_set_format(&info, GST_VIDEO_FORMAT_BGRx, kW, kH);
  fail_unless_equals_int(gst_harness_push(h, frame_with_tensor(&info)), GST_FLOW_OK);
  GstBuffer *out = gst_harness_pull(h);
  GstVideoFrame f;
  fail_unless(gst_video_frame_map(&f, &info, out, GST_MAP_READ));
  const auto hot = pixel(&f, 84, 60), cold = pixel(&f, 10, 10);
  // JET: hot -> red dominant, cold -> blue dominant.
  fail_unless(hot[0] > 100 && hot[2] < 30, "hot %d,%d,%d", hot[0], hot[1], hot[2]);
  fail_unless(cold[2] > 100 && cold[0] < 30, "cold %d,%d,%d", cold[0], cold[1], cold[2]);
  gst_video_frame_unmap(&f);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}
GST_END_TEST;

GST_START_TEST(test_element_show_channel_out_of_range) {
  GstHarness *h = gst_harness_new("poseoverlay");
  g_object_set(h->element, "show-channel", 57, NULL);
  gst_harness_set_src_caps_str(h, "video/x-raw,format=BGRx,width=160,height=120,framerate=30/1");
  GstVideoInfo info;
  gst_video_info_set_format(&info, GST_VIDEO_FORMAT_BGRx, kW, kH);
  fail_unless_equals_int(gst_harness_push(h, frame_with_tensor(&info)), GST_FLOW_ERROR);
  gst_harness_teardown(h);
}
GST_END_TEST;

static Suite *poseoverlay_suite(void) {
  Suite *s = suite_create("poseoverlay");
  TCase *core = tcase_create("render");
  tcase_add_test(core, test_render_limb_pixels_bgr);
  tcase_add_test(core, test_render_threshold_and_missing);
  tcase_add_test(core, test_render_openpose_sizes);
  tcase_add_test(core, test_render_alpha_blend);
  tcase_add_test(core, test_render_ids_and_boxes);
  tcase_add_test(core, test_render_yuv_colours);
  tcase_add_test(core, test_render_colour_by_id);
  tcase_add_test(core, test_render_id_hues_golden_angle);
  tcase_add_test(core, test_render_id_colours_in_view);
  tcase_add_test(core, test_render_id_label_contrast);
  tcase_add_test(core, test_render_id_label_scales_with_person);
  tcase_add_test(core, test_render_bad_canvas);
  tcase_add_test(core, test_render_channel_view);
  suite_add_tcase(s, core);
  TCase *el = tcase_create("element");
  tcase_add_loop_test(el, test_element_formats, 0, G_N_ELEMENTS(kFormats));
  tcase_add_test(el, test_element_no_meta_passes_frame);
  tcase_add_test(el, test_element_property_defaults_and_ranges_are_the_cores);
  tcase_add_test(el, test_element_render_threshold_property);
  tcase_add_test(el, test_element_meta_size_rescaled);
  tcase_add_test(el, test_element_color_by_id);
  tcase_add_test(el, test_element_color_by_id_people_in_view);
  tcase_add_test(el, test_element_show_channel);
  tcase_add_test(el, test_element_show_channel_out_of_range);
  suite_add_tcase(s, el);
  return s;
}

int main(int argc, char **argv) {
  // No fork per test: forking a process that already runs OpenCV / GStreamer
  // threads can deadlock the child under AddressSanitizer, and costs seconds
  // per test otherwise.
  g_setenv("CK_FORK", "no", FALSE);
  gst_check_init(&argc, &argv);
  return gst_check_run_suite(poseoverlay_suite(), "poseoverlay", __FILE__);
}
