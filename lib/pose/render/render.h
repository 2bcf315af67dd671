// Skeleton drawing, as a list of primitives drawn by a renderer onto a canvas
// that views a frame's planes (packed RGB in any channel order, I420, NV12).
// Plain C++ and OpenCV: no GStreamer types (poseoverlay is the glue).
//
// Sizes follow OpenPose's CPU renderer (docs/ALGORITHM.md §7) when the
// thickness and radius are 0 ("auto"): t = max(round(sqrt(W*H) * ratio / 75), 2)
// with ratio = min(1, max(box_w / W, box_h / H)) of the person's box, lines
// max(1, round(0.75 t)) wide, joints drawn as circles of radius t / 2 and
// thickness t. A limb uses the colour of its second part.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "pose/geometry.h"
#include "pose/models.h"
#include "pose/parse/parse.h"
#include "pose/tensor.h"

namespace pose {

// What a skeleton's colours follow: OpenPose's per-part colours, or one
// colour per person id (id_colour(); untracked people, id -1, keep the part
// colours).
enum class ColourBy { kPart, kId };

// A stable, distinct colour for a person id: hues stepped by the golden angle
// (137.5 degrees: ids n and n+1 are 137.5 degrees apart, n and n+2 85, n and
// n+3 52), full saturation and value. The same id always gives the same
// colour. Ids further apart can come close (10 and 36: 25 degrees), which
// IdColours avoids for people in view together.
Rgb id_colour(int id);

// The hue of a colour in degrees [0, 360) (HSV; 0 for greys).
double hue_degrees(Rgb c);
// The distance of two hues on the colour wheel, in degrees [0, 180].
double hue_distance(double a, double b);

// WCAG 2 contrast ratio of two sRGB colours, (L1 + 0.05) / (L2 + 0.05) with
// L the relative luminance of the lighter and the darker: 1 (same) to 21.
double contrast_ratio(Rgb a, Rgb b);

struct RenderParams {
  float render_threshold = 0.05f;  // OpenPose's --render_threshold
  int line_thickness = 0;          // 0 = scale with the person
  int point_radius = 0;            // 0 = scale with the person
  double alpha = 1.0;              // 1 = opaque, 0 = invisible
  bool draw_ids = false;
  bool draw_boxes = false;
  ColourBy colour_by = ColourBy::kPart;
};

// One drawing operation in frame pixel coordinates (integers are pixel centres).
struct Primitive {
  enum class Kind { kLine, kCircle, kRect, kText };
  Kind kind = Kind::kLine;
  cv::Point2f a, b;       // line ends; circle centre = a; rect corners a, b; text origin = a
  int thickness = 1;      // -1 = filled (circles, rects)
  int radius = 0;         // circles
  double font_scale = 0;  // text
  Rgb colour{255, 255, 255};
  std::string text;
};

// One person to draw: keypoints in frame pixels, one per model part.
struct RenderPerson {
  std::vector<Keypoint> keypoints;
  int id = -1;  // shown with draw_ids; -1 = the person's index
  // colour-by=id: this person's colour (IdColours); unset: id_colour(id).
  std::optional<Rgb> colour;
};

// Id labels (draw_ids): the id in black or white, whichever contrasts more
// with the person's colour (a contrast ratio of at least kMinLabelContrast),
// on a filled box of that colour, above the person's keypoint box and kept
// inside the frame. The text is kLabelHeightRatio of the person's size
// (the larger of box height and half the box width), at least kMinLabelHeight
// pixels and at most a sixth of the frame height (or kMinLabelHeight).
constexpr double kMinLabelContrast = 4.5;
constexpr double kLabelHeightRatio = 0.12;
constexpr int kMinLabelHeight = 14;
// With draw_ids, each label is two primitives: the filled kRect box (thickness
// -1, the person's colour), then the kText in the contrasting colour.

// The colours of tracked people, one per id, as poseoverlay color-by=id draws
// them. An id keeps the colour it was first given while it is remembered (the
// kRemembered ids seen most recently). A new id takes its golden-angle hue
// (id_colour) unless that is closer than kMinHueGap degrees to one of the
// people already in view in the same frame; then it takes the first of the
// next 63 golden-angle steps from there that is not, or, if none is, the one
// farthest from them (with n in view, about 180 / n degrees or more). So two
// people seen together are far apart in hue even when their ids come close on
// the golden-angle sequence.
class IdColours {
 public:
  static constexpr double kMinHueGap = 60.0;
  static constexpr size_t kRemembered = 4096;

  // Sets the colour of every person with an id >= 0 (untracked people are
  // left as they are). Call once per frame, with all of its people.
  void assign(std::vector<RenderPerson> &people);
  void clear();
  size_t remembered() const { return ids_.size(); }

 private:
  struct Entry {
    double hue = 0;
    uint64_t last_seen = 0;
  };
  std::unordered_map<int, Entry> ids_;
  uint64_t frame_ = 0;
};

// OpenPose's per-person base size t (see the header comment) for a frame of
// width x height; 2 when the person has fewer than two keypoints above 0.1.
int openpose_base_size(const RenderPerson &person, int width, int height);

// Lines (render pairs), then joints, then boxes and ids, in drawing order.
std::vector<Primitive> build_primitives(const ModelDef &model,
                                        const std::vector<RenderPerson> &people, int width,
                                        int height, const RenderParams &params);

// YUV colour conversion used for planar frames.
enum class YuvMatrix { kBt601, kBt709 };
struct YuvColour {
  uint8_t y, u, v;
};
YuvColour rgb_to_yuv(Rgb c, YuvMatrix matrix, bool full_range);

// The frame's planes as cv::Mat views (no copies; built with the planes' real
// row strides). Packed: one CV_8UC3 / CV_8UC4 plane and the index of R, G, B
// (and A or the padding byte, set to 255 where drawn; -1 if none). I420: Y, U,
// V planes (CV_8UC1, chroma half size). NV12: Y plane and interleaved UV plane
// (CV_8UC2, half size).
struct Canvas {
  enum class Kind { kPacked, kI420, kNv12 };
  Kind kind = Kind::kPacked;
  cv::Mat planes[3];
  int r_index = 0, g_index = 1, b_index = 2, a_index = -1;
  YuvMatrix matrix = YuvMatrix::kBt601;
  bool full_range = false;

  static Canvas packed(cv::Mat plane, int r_index, int g_index, int b_index, int a_index = -1);
  static Canvas i420(cv::Mat y, cv::Mat u, cv::Mat v, YuvMatrix matrix = YuvMatrix::kBt601,
                     bool full_range = false);
  static Canvas nv12(cv::Mat y, cv::Mat uv, YuvMatrix matrix = YuvMatrix::kBt601,
                     bool full_range = false);
  int width() const { return planes[0].cols; }
  int height() const { return planes[0].rows; }
};

enum class RenderStatus { kOk = 0, kBadCanvas, kBadChannel, kBadParams };
struct RenderResult {
  RenderStatus status = RenderStatus::kOk;
  std::string error;
  bool ok() const { return status == RenderStatus::kOk; }
};

// Checks that the canvas planes have the types and sizes its kind needs.
RenderResult validate_canvas(const Canvas &canvas);

// Draws the primitives in place; with alpha < 1 the drawn pixels are blended
// with what was under them (each pixel once, so overlapping limbs do not darken).
RenderResult draw_primitives(Canvas &canvas, const std::vector<Primitive> &primitives,
                             double alpha);

// One tensor channel resampled to the frame (cells -> frame with `transform`,
// bilinear) and colour-mapped (JET) into a width x height BGR image. Heatmaps
// map [0, 1] to the colour range; a signed field (a PAF component) maps |v|.
RenderResult channel_to_colour(const TensorView &tensor, int channel, bool signed_field,
                               const CellTransform &transform, int width, int height,
                               cv::Mat &bgr_out);

// Blends a frame-sized BGR image over the whole canvas: out = (1-a) in + a img.
RenderResult blend_image(Canvas &canvas, const cv::Mat &bgr, double alpha);

// Hands and faces of one person (posehand, poseface), in frame pixels; an
// empty vector is a set the person does not have.
struct RenderLandmarks {
  std::vector<Keypoint> hand_left, hand_right;  // 21 each
  std::vector<Keypoint> face;                   // 70, OpenPose's layout
};

// OpenPose's hand and face drawing: hands in its per-finger colours
// (pose/landmarks/face_layout.h), faces white, lines then joints, sized like
// the body (openpose_base_size() of each hand's or face's own box, so a small
// hand gets thin lines). Points at or below render_threshold are left out.
std::vector<Primitive> build_landmark_primitives(const std::vector<RenderLandmarks> &people,
                                                 int width, int height, const RenderParams &params);

}  // namespace pose
