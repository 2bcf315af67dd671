// compute_geometry: cell centres to frame pixels, checked against values
// computed by hand from the pixel-centre convention in geometry.h:
// cell c centre -> net pixel (c + 0.5) * 8 - 0.5 -> frame pixel
// (x_net + 0.5 - content_x) * frame / content - 0.5.
#include <gtest/gtest.h>

#include "pose/geometry.h"

namespace pose {
namespace {

NetGeometry hd(ResizeMode mode) {
  NetGeometry g;
  g.frame_width = 1280, g.frame_height = 720;
  g.net_width = 432, g.net_height = 368;
  g.grid_width = 54, g.grid_height = 46;
  g.mode = mode;
  return g;
}

TEST(Geometry, Stretch) {
  NetGeometry g = hd(ResizeMode::kStretch);
  const CellTransform t = compute_geometry(g);
  EXPECT_DOUBLE_EQ(g.content_width, 432);
  EXPECT_DOUBLE_EQ(g.content_height, 368);
  // x: cell 0 -> net 3.5 -> 4 * 1280/432 - 0.5 = 11.35185...
  EXPECT_NEAR(t.to_frame_x(0), 11.351852, 1e-5);
  // cell 53 -> net 427.5 -> 428 * 1280/432 - 0.5 = 1267.648...
  EXPECT_NEAR(t.to_frame_x(53), 1267.648148, 1e-5);
  // y: cell 0 -> 4 * 720/368 - 0.5 = 7.326087; cell 45 -> 364 * 720/368 - 0.5
  EXPECT_NEAR(t.to_frame_y(0), 7.326087, 1e-5);
  EXPECT_NEAR(t.to_frame_y(45), 711.673913, 1e-5);
  // The grid's outer edges map to the frame's outer edges.
  EXPECT_NEAR(t.to_frame_x(-0.5), -0.5, 1e-9);
  EXPECT_NEAR(t.to_frame_x(53.5), 1279.5, 1e-9);
  EXPECT_NEAR(t.to_cell_x(t.to_frame_x(17.25)), 17.25, 1e-9);
}

TEST(Geometry, LetterboxTopLeft) {
  NetGeometry g = hd(ResizeMode::kLetterboxTopLeft);
  const CellTransform t = compute_geometry(g);
  // s = min(432/1280, 368/720) = 0.3375 -> content 432 x 243 at (0, 0).
  EXPECT_DOUBLE_EQ(g.content_width, 432);
  EXPECT_DOUBLE_EQ(g.content_height, 243);
  EXPECT_DOUBLE_EQ(g.content_x, 0);
  EXPECT_DOUBLE_EQ(g.content_y, 0);
  EXPECT_NEAR(t.to_frame_x(0), 11.351852, 1e-5);
  // y: cell 0 -> net 3.5 -> 4 * 720/243 - 0.5 = 11.351852
  EXPECT_NEAR(t.to_frame_y(0), 11.351852, 1e-5);
  // cell 30 -> net 243.5 -> 244 * 720/243 - 0.5 = 722.462963 (below the content)
  EXPECT_NEAR(t.to_frame_y(30), 722.462963, 1e-5);
}

TEST(Geometry, LetterboxCenter) {
  NetGeometry g = hd(ResizeMode::kLetterboxCenter);
  const CellTransform t = compute_geometry(g);
  // content 432 x 243, y offset floor((368 - 243) / 2) = 62.
  EXPECT_DOUBLE_EQ(g.content_y, 62);
  EXPECT_DOUBLE_EQ(g.content_x, 0);
  // cell 0 -> net 3.5 -> (4 - 62) * 720/243 - 0.5 = -172.351852
  EXPECT_NEAR(t.to_frame_y(0), -172.351852, 1e-5);
  // cell 10 -> net 83.5 -> (84 - 62) * 720/243 - 0.5 = 64.685185
  EXPECT_NEAR(t.to_frame_y(10), 64.685185, 1e-5);
  EXPECT_NEAR(t.to_frame_x(0), 11.351852, 1e-5);

  // Portrait frame: padding on x.
  NetGeometry p;
  p.frame_width = 360, p.frame_height = 640;
  p.net_width = 432, p.net_height = 368;
  p.grid_width = 54, p.grid_height = 46;
  p.mode = ResizeMode::kLetterboxCenter;
  const CellTransform tp = compute_geometry(p);
  // s = min(1.2, 0.575) = 0.575 -> content round(207) x 368, x offset floor(225/2) = 112.
  EXPECT_DOUBLE_EQ(p.content_width, 207);
  EXPECT_DOUBLE_EQ(p.content_x, 112);
  // cell 20 -> net 163.5 -> (164 - 112) * 360/207 - 0.5 = 89.934783
  EXPECT_NEAR(tp.to_frame_x(20), 89.934783, 1e-5);
  // cell 0 in y -> net 3.5 -> 4 * 640/368 - 0.5 = 6.456522
  EXPECT_NEAR(tp.to_frame_y(0), 6.456522, 1e-5);
}

TEST(Geometry, InvalidSizesGiveIdentity) {
  NetGeometry g;
  const CellTransform t = compute_geometry(g);
  EXPECT_DOUBLE_EQ(t.scale_x, 1.0);
  EXPECT_DOUBLE_EQ(t.offset_x, 0.0);
}

}  // namespace
}  // namespace pose
