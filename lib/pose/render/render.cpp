// Skeleton drawing: primitives from people, a renderer for packed and planar
// frames, and the heatmap / PAF channel view. See render.h.
#include "pose/render/render.h"

#include "pose/landmarks/face_layout.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <utility>

namespace pose {
namespace {

// Keypoints with a lower confidence are left out of the size rectangle, as in
// OpenPose's renderKeypointsCpu (getKeypointsRectangle's threshold).
constexpr float kSizeRectThreshold = 0.1f;
// OpenPose's divisor of sqrt(W * H) for the base size.
constexpr double kBaseSizeDivisor = 75.0;
constexpr int kMinBaseSize = 2;

struct PersonSize {
  int base = kMinBaseSize;
  double ratio = 0;
};

bool drawable(const Keypoint &k, float threshold) { return k.valid && k.confidence > threshold; }

PersonSize person_size(const RenderPerson &person, int width, int height) {
  PointBounds box;
  for (const Keypoint &k : person.keypoints) {
    if (drawable(k, kSizeRectThreshold)) box.add(k.x, k.y);
  }
  PersonSize s;
  if (box.count == 0 || width <= 0 || height <= 0) return s;
  s.ratio = std::min(1.0, std::max(double(box.width()) / width, double(box.height()) / height));
  s.base = std::max(
      static_cast<int>(std::lround(std::sqrt(double(width) * height) * s.ratio / kBaseSizeDivisor)),
      kMinBaseSize);
  return s;
}

// Box / id colour: cycles through the model's part colours by person id so that
// a tracked id keeps its colour.
Rgb person_colour(const ModelDef &model, int id) {
  if (model.part_colours.empty()) return {255, 255, 255};
  const size_t n = model.part_colours.size();
  // A stride coprime with the table size spreads neighbouring ids apart.
  return model.part_colours[(static_cast<size_t>(std::max(id, 0)) * 7) % n];
}

}  // namespace

namespace {

// The golden angle as a fraction of the turn: 1 - 1/phi = 0.382 (stepping by
// 1/phi = 0.618 of a turn is the same step the other way round).
constexpr double kGoldenTurn = 0.6180339887498949;
constexpr double kFirstHue = 0.1;  // id 0: orange (36 degrees)

double golden_hue(int id) { return std::fmod(kFirstHue + std::max(id, 0) * kGoldenTurn, 1.0); }

// S = V = 1; `turn` in [0, 1) (the HSV to RGB conversion, plainly).
Rgb hue_colour(double turn) {
  const double h = (turn - std::floor(turn)) * 6.0;
  const int sector = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const auto c = [](double v) { return static_cast<uint8_t>(std::lround(255.0 * v)); };
  switch (sector) {
    case 0:
      return {255, c(f), 0};
    case 1:
      return {c(1 - f), 255, 0};
    case 2:
      return {0, 255, c(f)};
    case 3:
      return {0, c(1 - f), 255};
    case 4:
      return {c(f), 0, 255};
    default:
      return {255, 0, c(1 - f)};
  }
}

}  // namespace

Rgb id_colour(int id) { return hue_colour(golden_hue(id)); }

double hue_degrees(Rgb c) {
  const int mx = std::max({c.r, c.g, c.b}), mn = std::min({c.r, c.g, c.b});
  if (mx == mn) return 0.0;
  const double d = mx - mn;
  double h;
  if (mx == c.r)
    h = std::fmod((c.g - c.b) / d + 6.0, 6.0);
  else if (mx == c.g)
    h = (c.b - c.r) / d + 2.0;
  else
    h = (c.r - c.g) / d + 4.0;
  return std::fmod(h * 60.0, 360.0);
}

double hue_distance(double a, double b) {
  const double d = std::fmod(std::fabs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

namespace {

double relative_luminance(Rgb c) {
  const auto lin = [](uint8_t v) {
    const double s = v / 255.0;
    return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
  };
  return 0.2126 * lin(c.r) + 0.7152 * lin(c.g) + 0.0722 * lin(c.b);
}

}  // namespace

double contrast_ratio(Rgb a, Rgb b) {
  const double la = relative_luminance(a), lb = relative_luminance(b);
  return (std::max(la, lb) + 0.05) / (std::min(la, lb) + 0.05);
}

void IdColours::clear() {
  ids_.clear();
  frame_ = 0;
}

void IdColours::assign(std::vector<RenderPerson> &people) {
  ++frame_;
  std::vector<double> in_view;  // hues (turns) of the people of this frame so far
  // Known ids first: they keep their colour, and new ones keep clear of them.
  for (RenderPerson &p : people) {
    if (p.id < 0) continue;
    auto it = ids_.find(p.id);
    if (it == ids_.end()) continue;
    it->second.last_seen = frame_;
    in_view.push_back(it->second.hue);
    p.colour = hue_colour(it->second.hue);
  }
  const auto gap_to_view = [&](double hue) {
    double gap = 180.0;
    for (double v : in_view) gap = std::min(gap, hue_distance(hue * 360.0, v * 360.0));
    return gap;
  };
  for (RenderPerson &p : people) {
    if (p.id < 0 || p.colour) continue;
    auto it = ids_.find(p.id);
    if (it != ids_.end()) {  // the same id twice in one frame
      p.colour = hue_colour(it->second.hue);
      continue;
    }
    // Its own golden-angle hue if that is clear of everyone in view, else the
    // golden-angle step farthest from them. n hues in view leave a gap of
    // 360 / n at least, whose middle is 180 / n from both ends: 64 golden-angle
    // steps leave no gap wider than about 9 degrees, so one is near it.
    constexpr int kSteps = 64;
    double best = golden_hue(p.id), best_gap = gap_to_view(best);
    for (int k = 1; k < kSteps && best_gap < kMinHueGap; ++k) {
      const double hue = std::fmod(golden_hue(p.id) + k * kGoldenTurn, 1.0);
      const double gap = gap_to_view(hue);
      if (gap > best_gap) best = hue, best_gap = gap;
    }
    if (ids_.size() >= kRemembered) {  // forget the id seen longest ago
      auto oldest = ids_.begin();
      for (auto e = ids_.begin(); e != ids_.end(); ++e)
        if (e->second.last_seen < oldest->second.last_seen) oldest = e;
      ids_.erase(oldest);
    }
    ids_[p.id] = {best, frame_};
    in_view.push_back(best);
    p.colour = hue_colour(best);
  }
}

namespace {

// 3x4 matrix: (Y, U, V) = M * (R, G, B, 1), values 0..255.
std::array<double, 12> yuv_matrix(YuvMatrix matrix, bool full_range) {
  const double kr = matrix == YuvMatrix::kBt709 ? 0.2126 : 0.299;
  const double kb = matrix == YuvMatrix::kBt709 ? 0.0722 : 0.114;
  const double kg = 1.0 - kr - kb;
  const double ys = full_range ? 255.0 / 255.0 : 219.0 / 255.0;
  const double cs = full_range ? 255.0 / 255.0 : 224.0 / 255.0;
  const double yo = full_range ? 0.0 : 16.0;
  // Pb = (B - Y) / (2 (1 - kb)), Pr = (R - Y) / (2 (1 - kr)).
  const double ub = 0.5, ur = -0.5 * kr / (1 - kb), ug = -0.5 * kg / (1 - kb);
  const double vr = 0.5, vg = -0.5 * kg / (1 - kr), vb = -0.5 * kb / (1 - kr);
  return {kr * ys, kg * ys, kb * ys, yo,     //
          ur * cs, ug * cs, ub * cs, 128.0,  //
          vr * cs, vg * cs, vb * cs, 128.0};
}

uint8_t clamp_u8(double v) { return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

cv::Point to_plane(cv::Point2f p, double scale) {
  if (scale == 1.0) return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
  // Pixel centres: frame pixels 2j and 2j+1 share chroma pixel j, whose centre
  // is at frame x = 2j + 0.5.
  return {static_cast<int>(std::lround((p.x - 0.5) * scale)),
          static_cast<int>(std::lround((p.y - 0.5) * scale))};
}

int scale_width(int w, double scale) {
  if (w < 0 || scale == 1.0) return w;
  return std::max(1, static_cast<int>(std::lround(w * scale)));
}

void draw_one(cv::Mat &m, const Primitive &p, double scale, const cv::Scalar &colour,
              cv::Point origin) {
  const cv::Point a = to_plane(p.a, scale) - origin;
  const cv::Point b = to_plane(p.b, scale) - origin;
  const int t = scale_width(p.thickness, scale);
  switch (p.kind) {
    case Primitive::Kind::kLine:
      cv::line(m, a, b, colour, std::max(1, t), cv::LINE_8);
      break;
    case Primitive::Kind::kCircle:
      cv::circle(m, a, std::max(0, static_cast<int>(std::lround(p.radius * scale))), colour, t,
                 cv::LINE_8);
      break;
    case Primitive::Kind::kRect:
      cv::rectangle(m, a, b, colour, t, cv::LINE_8);
      break;
    case Primitive::Kind::kText:
      cv::putText(m, p.text, a, cv::FONT_HERSHEY_SIMPLEX, p.font_scale * scale, colour,
                  std::max(1, t), cv::LINE_8);
      break;
  }
}

// Plane-space bounds of a primitive, generous enough for its thickness.
cv::Rect bounds(const Primitive &p, double scale) {
  const cv::Point a = to_plane(p.a, scale), b = to_plane(p.b, scale);
  const int t = std::max(1, scale_width(std::abs(p.thickness), scale));
  int pad = t / 2 + 2;
  cv::Rect r(std::min(a.x, b.x), std::min(a.y, b.y), std::abs(a.x - b.x) + 1,
             std::abs(a.y - b.y) + 1);
  if (p.kind == Primitive::Kind::kCircle) {
    pad += static_cast<int>(std::lround(p.radius * scale)) + t / 2 + 1;
  } else if (p.kind == Primitive::Kind::kText) {
    int baseline = 0;
    const cv::Size s =
        cv::getTextSize(p.text, cv::FONT_HERSHEY_SIMPLEX, p.font_scale * scale, t, &baseline);
    r = cv::Rect(a.x, a.y - s.height, s.width + 1, s.height + baseline + 1);
  }
  return cv::Rect(r.x - pad, r.y - pad, r.width + 2 * pad, r.height + 2 * pad);
}

void draw_plane(cv::Mat &plane, double scale, const std::vector<Primitive> &primitives,
                const std::vector<cv::Scalar> &colours, double alpha) {
  if (alpha >= 1.0) {
    for (size_t i = 0; i < primitives.size(); ++i)
      draw_one(plane, primitives[i], scale, colours[i], {0, 0});
    return;
  }
  // Draw everything on a copy of the touched region, then blend once.
  cv::Rect roi;
  for (const Primitive &p : primitives) roi |= bounds(p, scale);
  roi &= cv::Rect(0, 0, plane.cols, plane.rows);
  if (roi.empty()) return;
  cv::Mat target = plane(roi);
  cv::Mat drawn = target.clone();
  for (size_t i = 0; i < primitives.size(); ++i)
    draw_one(drawn, primitives[i], scale, colours[i], roi.tl());
  cv::addWeighted(target, 1.0 - alpha, drawn, alpha, 0.0, target);
}

}  // namespace

namespace {

// The id label of a person (see render.h): its filled box, then its text.
std::pair<Primitive, Primitive> id_label(const std::string &text, const PointBounds &box,
                                         Rgb colour, int width, int height) {
  const double size = std::max(double(box.height()), 0.5 * box.width());
  const int max_height = std::max(kMinLabelHeight, height / 6);
  const int text_h = std::clamp(static_cast<int>(std::lround(kLabelHeightRatio * size)),
                                kMinLabelHeight, max_height);
  // Hershey simplex: the digits' height at scale 1 (thickness grows them by
  // about its half on each side, which the padding covers).
  int baseline = 0;
  const int thickness = std::max(1, static_cast<int>(std::lround(text_h / 9.0)));
  const double unit_h = cv::getTextSize("0", cv::FONT_HERSHEY_SIMPLEX, 1.0, 1, &baseline).height;
  const double scale = text_h / unit_h;
  const cv::Size text_size =
      cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
  const int pad = std::max(2, text_h / 5) + thickness / 2;
  const int box_w = text_size.width + 2 * pad, box_h = text_h + 2 * pad;
  // Above the keypoint box's top-left corner; inside the frame where it fits.
  int x0 = static_cast<int>(std::lround(box.min_x));
  int y0 = static_cast<int>(std::lround(box.min_y)) - 2 - box_h;
  x0 = std::clamp(x0, 0, std::max(0, width - box_w));
  y0 = std::clamp(y0, 0, std::max(0, height - box_h));
  Primitive back;
  back.kind = Primitive::Kind::kRect;
  back.a = {float(x0), float(y0)};
  back.b = {float(x0 + box_w - 1), float(y0 + box_h - 1)};
  back.thickness = -1;
  back.colour = colour;
  Primitive label;
  label.kind = Primitive::Kind::kText;
  label.text = text;
  label.font_scale = scale;
  label.thickness = thickness;
  label.a = label.b = {float(x0 + pad), float(y0 + pad + text_h)};  // baseline origin
  const Rgb black{0, 0, 0}, white{255, 255, 255};
  label.colour = contrast_ratio(colour, black) >= contrast_ratio(colour, white) ? black : white;
  return {back, label};
}

}  // namespace

int openpose_base_size(const RenderPerson &person, int width, int height) {
  return person_size(person, width, height).base;
}

std::vector<Primitive> build_primitives(const ModelDef &model,
                                        const std::vector<RenderPerson> &people, int width,
                                        int height, const RenderParams &params) {
  std::vector<Primitive> lines, joints, extras;
  for (size_t index = 0; index < people.size(); ++index) {
    const RenderPerson &person = people[index];
    const auto &kps = person.keypoints;
    const auto ok = [&](int part) {
      return part >= 0 && static_cast<size_t>(part) < kps.size() &&
             drawable(kps[static_cast<size_t>(part)], params.render_threshold);
    };
    const PersonSize size = person_size(person, width, height);
    const bool by_id = params.colour_by == ColourBy::kId && person.id >= 0;
    const Rgb own = !by_id          ? Rgb{255, 255, 255}
                    : person.colour ? *person.colour
                                    : id_colour(person.id);
    const int line_w = params.line_thickness > 0
                           ? params.line_thickness
                           : std::max(1, static_cast<int>(std::lround(0.75 * size.base)));

    for (size_t k = 0; k < model.render_pairs.size(); ++k) {
      const auto &pair = model.render_pairs[k];
      if (!ok(pair[0]) || !ok(pair[1])) continue;
      Primitive p;
      p.kind = Primitive::Kind::kLine;
      p.a = {kps[pair[0]].x, kps[pair[0]].y};
      p.b = {kps[pair[1]].x, kps[pair[1]].y};
      p.thickness = line_w;
      p.colour = by_id                                  ? own
                 : k < model.render_pair_colours.size() ? model.render_pair_colours[k]
                                                        : Rgb{255, 255, 255};
      lines.push_back(p);
    }

    PointBounds box;
    for (int part = 0; part < static_cast<int>(kps.size()); ++part) {
      if (!ok(part)) continue;
      const Keypoint &k = kps[static_cast<size_t>(part)];
      box.add(k.x, k.y);
      Primitive p;
      p.kind = Primitive::Kind::kCircle;
      p.a = p.b = {k.x, k.y};
      if (params.point_radius > 0) {
        p.radius = params.point_radius;
        p.thickness = -1;
      } else {
        // OpenPose: radius t/2 with a ring of width t (a disc of radius ~t);
        // tiny people get a thin ring.
        p.radius = size.base / 2;
        p.thickness = size.ratio > 0.05 ? size.base : 1;
      }
      p.colour = by_id ? own
                 : static_cast<size_t>(part) < model.part_colours.size()
                     ? model.part_colours[static_cast<size_t>(part)]
                     : Rgb{255, 255, 255};
      joints.push_back(p);
    }
    if (box.count == 0) continue;

    const int id = person.id >= 0 ? person.id : static_cast<int>(index);
    const Rgb colour = by_id ? own : person_colour(model, id);
    if (params.draw_boxes) {
      Primitive p;
      p.kind = Primitive::Kind::kRect;
      p.a = {box.min_x, box.min_y};
      p.b = {box.max_x, box.max_y};
      p.thickness = std::max(1, line_w / 2);
      p.colour = colour;
      extras.push_back(p);
    }
    if (params.draw_ids) {
      const auto label = id_label(std::to_string(id), box, colour, width, height);
      extras.push_back(label.first);
      extras.push_back(label.second);
    }
  }
  std::vector<Primitive> all;
  all.reserve(lines.size() + joints.size() + extras.size());
  all.insert(all.end(), lines.begin(), lines.end());
  all.insert(all.end(), joints.begin(), joints.end());
  all.insert(all.end(), extras.begin(), extras.end());
  return all;
}

YuvColour rgb_to_yuv(Rgb c, YuvMatrix matrix, bool full_range) {
  const auto m = yuv_matrix(matrix, full_range);
  const double r = c.r, g = c.g, b = c.b;
  return {clamp_u8(m[0] * r + m[1] * g + m[2] * b + m[3]),
          clamp_u8(m[4] * r + m[5] * g + m[6] * b + m[7]),
          clamp_u8(m[8] * r + m[9] * g + m[10] * b + m[11])};
}

Canvas Canvas::packed(cv::Mat plane, int r_index, int g_index, int b_index, int a_index) {
  Canvas c;
  c.kind = Kind::kPacked;
  c.planes[0] = plane;
  c.r_index = r_index;
  c.g_index = g_index;
  c.b_index = b_index;
  c.a_index = a_index;
  return c;
}

Canvas Canvas::i420(cv::Mat y, cv::Mat u, cv::Mat v, YuvMatrix matrix, bool full_range) {
  Canvas c;
  c.kind = Kind::kI420;
  c.planes[0] = y;
  c.planes[1] = u;
  c.planes[2] = v;
  c.matrix = matrix;
  c.full_range = full_range;
  return c;
}

Canvas Canvas::nv12(cv::Mat y, cv::Mat uv, YuvMatrix matrix, bool full_range) {
  Canvas c;
  c.kind = Kind::kNv12;
  c.planes[0] = y;
  c.planes[1] = uv;
  c.matrix = matrix;
  c.full_range = full_range;
  return c;
}

RenderResult validate_canvas(const Canvas &c) {
  const auto bad = [](const std::string &why) {
    return RenderResult{RenderStatus::kBadCanvas, why};
  };
  const cv::Mat &p0 = c.planes[0];
  if (p0.empty() || p0.depth() != CV_8U) return bad("first plane is empty or not 8-bit");
  const cv::Size chroma((p0.cols + 1) / 2, (p0.rows + 1) / 2);
  switch (c.kind) {
    case Canvas::Kind::kPacked: {
      const int ch = p0.channels();
      if (ch != 3 && ch != 4) return bad("packed plane must have 3 or 4 channels");
      for (int i : {c.r_index, c.g_index, c.b_index}) {
        if (i < 0 || i >= ch) return bad("colour channel index out of range");
      }
      if (c.a_index >= ch) return bad("alpha channel index out of range");
      if (c.r_index == c.g_index || c.r_index == c.b_index || c.g_index == c.b_index)
        return bad("colour channel indices must differ");
      return {};
    }
    case Canvas::Kind::kI420:
      if (p0.type() != CV_8UC1) return bad("I420 luma plane must be CV_8UC1");
      for (int i : {1, 2}) {
        if (c.planes[i].type() != CV_8UC1 || c.planes[i].size() != chroma)
          return bad("I420 chroma planes must be CV_8UC1 of half size (rounded up)");
      }
      return {};
    case Canvas::Kind::kNv12:
      if (p0.type() != CV_8UC1) return bad("NV12 luma plane must be CV_8UC1");
      if (c.planes[1].type() != CV_8UC2 || c.planes[1].size() != chroma)
        return bad("NV12 chroma plane must be CV_8UC2 of half size (rounded up)");
      return {};
  }
  return bad("unknown canvas kind");
}

RenderResult draw_primitives(Canvas &canvas, const std::vector<Primitive> &primitives,
                             double alpha) {
  if (!(alpha >= 0.0 && alpha <= 1.0))
    return {RenderStatus::kBadParams, "alpha must be within [0, 1]"};
  RenderResult v = validate_canvas(canvas);
  if (!v.ok()) return v;
  if (primitives.empty() || alpha == 0.0) return {};

  std::vector<cv::Scalar> colours(primitives.size());
  if (canvas.kind == Canvas::Kind::kPacked) {
    for (size_t i = 0; i < primitives.size(); ++i) {
      cv::Scalar s(255, 255, 255, 255);  // padding / alpha byte: opaque
      s[canvas.r_index] = primitives[i].colour.r;
      s[canvas.g_index] = primitives[i].colour.g;
      s[canvas.b_index] = primitives[i].colour.b;
      colours[i] = s;
    }
    draw_plane(canvas.planes[0], 1.0, primitives, colours, alpha);
    return {};
  }

  std::vector<YuvColour> yuv(primitives.size());
  for (size_t i = 0; i < primitives.size(); ++i)
    yuv[i] = rgb_to_yuv(primitives[i].colour, canvas.matrix, canvas.full_range);
  for (size_t i = 0; i < primitives.size(); ++i) colours[i] = cv::Scalar(yuv[i].y);
  draw_plane(canvas.planes[0], 1.0, primitives, colours, alpha);
  if (canvas.kind == Canvas::Kind::kI420) {
    for (size_t i = 0; i < primitives.size(); ++i) colours[i] = cv::Scalar(yuv[i].u);
    draw_plane(canvas.planes[1], 0.5, primitives, colours, alpha);
    for (size_t i = 0; i < primitives.size(); ++i) colours[i] = cv::Scalar(yuv[i].v);
    draw_plane(canvas.planes[2], 0.5, primitives, colours, alpha);
  } else {
    for (size_t i = 0; i < primitives.size(); ++i) colours[i] = cv::Scalar(yuv[i].u, yuv[i].v);
    draw_plane(canvas.planes[1], 0.5, primitives, colours, alpha);
  }
  return {};
}

RenderResult channel_to_colour(const TensorView &tensor, int channel, bool signed_field,
                               const CellTransform &transform, int width, int height,
                               cv::Mat &bgr_out) {
  if (!tensor.data || tensor.channels <= 0 || tensor.height <= 0 || tensor.width <= 0)
    return {RenderStatus::kBadChannel, "empty tensor"};
  if (channel < 0 || channel >= tensor.channels)
    return {RenderStatus::kBadChannel, "channel " + std::to_string(channel) +
                                           " out of range (tensor has " +
                                           std::to_string(tensor.channels) + " channels)"};
  if (width <= 0 || height <= 0) return {RenderStatus::kBadParams, "frame size must be > 0"};
  if (!(transform.scale_x > 0) || !(transform.scale_y > 0) || !std::isfinite(transform.offset_x) ||
      !std::isfinite(transform.offset_y))
    return {RenderStatus::kBadParams, "cell-to-frame transform must have positive finite scales"};

  cv::Mat cells(tensor.height, tensor.width, CV_32F);
  for (int y = 0; y < tensor.height; ++y) {
    float *row = cells.ptr<float>(y);
    for (int x = 0; x < tensor.width; ++x) {
      const float v = tensor.at(channel, y, x);
      row[x] = std::isfinite(v) ? (signed_field ? std::fabs(v) : v) : 0.f;
    }
  }
  // Integer coordinates are pixel centres in both grids, which is also
  // warpAffine's convention, so the transform applies as it is.
  const cv::Matx23d m(transform.scale_x, 0, transform.offset_x, 0, transform.scale_y,
                      transform.offset_y);
  cv::Mat frame;
  cv::warpAffine(cells, frame, m, cv::Size(width, height), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                 cv::Scalar(0));
  cv::Mat u8;
  frame.convertTo(u8, CV_8U, 255.0);  // saturates outside [0, 1]
  cv::applyColorMap(u8, bgr_out, cv::COLORMAP_JET);
  return {};
}

RenderResult blend_image(Canvas &canvas, const cv::Mat &bgr, double alpha) {
  if (!(alpha >= 0.0 && alpha <= 1.0))
    return {RenderStatus::kBadParams, "alpha must be within [0, 1]"};
  RenderResult v = validate_canvas(canvas);
  if (!v.ok()) return v;
  if (bgr.type() != CV_8UC3 || bgr.cols != canvas.width() || bgr.rows != canvas.height())
    return {RenderStatus::kBadParams, "overlay image must be CV_8UC3 of the frame size"};
  if (alpha == 0.0) return {};

  if (canvas.kind == Canvas::Kind::kPacked) {
    cv::Mat &plane = canvas.planes[0];
    cv::Mat overlay = plane.clone();  // keeps the alpha / padding byte as it was
    const int from_to[] = {0, canvas.b_index, 1, canvas.g_index, 2, canvas.r_index};
    cv::mixChannels(&bgr, 1, &overlay, 1, from_to, 3);
    cv::addWeighted(plane, 1.0 - alpha, overlay, alpha, 0.0, plane);
    return {};
  }
  // BGR -> YUV with the canvas's matrix (columns reordered for B, G, R input).
  const auto k = yuv_matrix(canvas.matrix, canvas.full_range);
  const cv::Matx34f m(k[2], k[1], k[0], k[3], k[6], k[5], k[4], k[7], k[10], k[9], k[8], k[11]);
  cv::Mat yuv;
  cv::transform(bgr, yuv, m);
  cv::Mat ch[3];
  cv::split(yuv, ch);
  cv::Mat &y = canvas.planes[0];
  cv::addWeighted(y, 1.0 - alpha, ch[0], alpha, 0.0, y);
  const cv::Size chroma = canvas.planes[1].size();
  cv::Mat u, vv;
  cv::resize(ch[1], u, chroma, 0, 0, cv::INTER_AREA);
  cv::resize(ch[2], vv, chroma, 0, 0, cv::INTER_AREA);
  if (canvas.kind == Canvas::Kind::kI420) {
    cv::addWeighted(canvas.planes[1], 1.0 - alpha, u, alpha, 0.0, canvas.planes[1]);
    cv::addWeighted(canvas.planes[2], 1.0 - alpha, vv, alpha, 0.0, canvas.planes[2]);
  } else {
    cv::Mat uv;
    cv::merge(std::vector<cv::Mat>{u, vv}, uv);
    cv::addWeighted(canvas.planes[1], 1.0 - alpha, uv, alpha, 0.0, canvas.planes[1]);
  }
  return {};
}

// ---- Hands and faces ------------------------------------------------------

std::vector<Primitive> build_landmark_primitives(const std::vector<RenderLandmarks> &people,
                                                 int width, int height,
                                                 const RenderParams &params) {
  std::vector<Primitive> lines, joints;
  const auto &hand_pairs = landmarks::openpose_hand_pairs();
  const auto &hand_colours = landmarks::openpose_hand_colours();
  const auto add_set = [&](const std::vector<Keypoint> &kps,
                           const std::vector<std::array<int, 2>> &pairs, bool hand) {
    if (kps.empty()) return;
    RenderPerson as_person;
    as_person.keypoints = kps;
    const int base = openpose_base_size(as_person, width, height);
    const int line_w = params.line_thickness > 0
                           ? params.line_thickness
                           : std::max(1, static_cast<int>(std::lround(0.5 * base)));
    const auto ok = [&](int k) {
      return k >= 0 && static_cast<size_t>(k) < kps.size() &&
             drawable(kps[static_cast<size_t>(k)], params.render_threshold);
    };
    const auto colour = [&](int k) {
      if (!hand) return Rgb{255, 255, 255};
      const auto &c = hand_colours[static_cast<size_t>(k) % hand_colours.size()];
      return Rgb{c[0], c[1], c[2]};
    };
    for (const auto &pair : pairs) {
      if (!ok(pair[0]) || !ok(pair[1])) continue;
      Primitive p;
      p.kind = Primitive::Kind::kLine;
      p.a = {kps[pair[0]].x, kps[pair[0]].y};
      p.b = {kps[pair[1]].x, kps[pair[1]].y};
      p.thickness = line_w;
      p.colour = colour(pair[1]);  // a line takes its second point's colour
      lines.push_back(p);
    }
    for (int k = 0; k < static_cast<int>(kps.size()); ++k) {
      if (!ok(k)) continue;
      Primitive p;
      p.kind = Primitive::Kind::kCircle;
      p.a = p.b = {kps[k].x, kps[k].y};
      p.radius = params.point_radius > 0 ? params.point_radius : std::max(1, base / 2);
      p.thickness = -1;
      p.colour = colour(k);
      joints.push_back(p);
    }
  };
  for (const RenderLandmarks &person : people) {
    add_set(person.hand_left, hand_pairs, true);
    add_set(person.hand_right, hand_pairs, true);
    add_set(person.face, landmarks::openpose_face_pairs(), false);
  }
  lines.insert(lines.end(), joints.begin(), joints.end());
  return lines;
}

}  // namespace pose
