// Mapping between network-output cells and original-frame pixels.
//
// Pixel-centre convention (used everywhere in gst-pose): integer coordinates
// are pixel centres, so pixel i covers [i - 0.5, i + 0.5) and an image of width
// W spans [-0.5, W - 0.5]. A cell of the output grid with stride s covers
// net-input pixels [c*s - 0.5, (c+1)*s - 0.5), so its centre is at
// (c + 0.5) * s - 0.5 in net-input pixels.
#pragma once

#include <algorithm>

namespace pose {

// The smallest axis-aligned box around the points added to it: the one
// definition of a person's bounding box (Person::bbox_*, poseoverlay's boxes and
// line widths, gst_pose_meta_update_person_bbox()). Empty (all zero) until a
// point is added.
struct PointBounds {
  float min_x = 0, min_y = 0, max_x = 0, max_y = 0;
  int count = 0;
  void add(float x, float y) {
    if (count++ == 0) {
      min_x = max_x = x;
      min_y = max_y = y;
    } else {
      min_x = std::min(min_x, x), max_x = std::max(max_x, x);
      min_y = std::min(min_y, y), max_y = std::max(max_y, y);
    }
  }
  float width() const { return max_x - min_x; }
  float height() const { return max_y - min_y; }
};

// How the frame was fitted into the network input.
enum class ResizeMode {
  kStretch,           // scaled independently in x and y to fill the input
  kLetterboxTopLeft,  // aspect kept, padding right/bottom (OpenPose)
  kLetterboxCenter,   // aspect kept, padding split evenly
};

// x_frame = scale_x * x_cell + offset_x (same for y). Cell coordinates are
// continuous: cell (i, j) centre is (i, j).
struct CellTransform {
  double scale_x = 1.0, offset_x = 0.0;
  double scale_y = 1.0, offset_y = 0.0;
  double to_frame_x(double cx) const { return scale_x * cx + offset_x; }
  double to_frame_y(double cy) const { return scale_y * cy + offset_y; }
  double to_cell_x(double fx) const { return (fx - offset_x) / scale_x; }
  double to_cell_y(double fy) const { return (fy - offset_y) / scale_y; }
};

// Geometry of one frame -> net input -> output grid chain.
struct NetGeometry {
  int frame_width = 0, frame_height = 0;
  int net_width = 0, net_height = 0;    // network input size
  int grid_width = 0, grid_height = 0;  // output tensor size
  ResizeMode mode = ResizeMode::kStretch;
  // Filled by compute_geometry: the frame's scaled size and position inside the
  // net input (for letterbox modes; equals the net size for stretch).
  double content_x = 0, content_y = 0, content_width = 0, content_height = 0;
};

// Fills content_* and returns the cell -> frame transform. All sizes must be > 0.
CellTransform compute_geometry(NetGeometry &geometry);

}  // namespace pose
