#include "pose/geometry.h"

#include <algorithm>
#include <cmath>

namespace pose {

CellTransform compute_geometry(NetGeometry &g) {
  CellTransform t;
  if (g.frame_width <= 0 || g.frame_height <= 0 || g.net_width <= 0 || g.net_height <= 0 ||
      g.grid_width <= 0 || g.grid_height <= 0) {
    return t;
  }
  if (g.mode == ResizeMode::kStretch) {
    g.content_x = g.content_y = 0;
    g.content_width = g.net_width;
    g.content_height = g.net_height;
  } else {
    const double s = std::min(static_cast<double>(g.net_width) / g.frame_width,
                              static_cast<double>(g.net_height) / g.frame_height);
    // The resized frame has whole pixels; the preprocessing must use the same
    // rounding (see letterbox_content_size users in posepaf).
    g.content_width = std::clamp(std::round(g.frame_width * s), 1.0, double(g.net_width));
    g.content_height = std::clamp(std::round(g.frame_height * s), 1.0, double(g.net_height));
    if (g.mode == ResizeMode::kLetterboxCenter) {
      g.content_x = std::floor((g.net_width - g.content_width) / 2);
      g.content_y = std::floor((g.net_height - g.content_height) / 2);
    } else {
      g.content_x = g.content_y = 0;
    }
  }
  // cell c -> net pixel (c + 0.5) * stride - 0.5 -> frame pixel
  // (x_net + 0.5 - content_x) * frame / content - 0.5.
  const double sx = static_cast<double>(g.net_width) / g.grid_width;
  const double sy = static_cast<double>(g.net_height) / g.grid_height;
  const double fx = g.frame_width / g.content_width;
  const double fy = g.frame_height / g.content_height;
  t.scale_x = sx * fx;
  t.offset_x = (0.5 * sx - g.content_x) * fx - 0.5;
  t.scale_y = sy * fy;
  t.offset_y = (0.5 * sy - g.content_y) * fy - 0.5;
  return t;
}

}  // namespace pose
