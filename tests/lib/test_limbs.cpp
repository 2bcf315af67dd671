// score_limb on hand-made PAFs.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pose/parse/parse.h"
#include "pose/parse/parse_steps.h"

namespace pose {
namespace {

// A 2-channel PAF (x, y) of h x w cells, constant (vx, vy) everywhere.
struct Paf {
  int h, w;
  std::vector<float> v;
  Paf(int h_, int w_, float vx, float vy) : h(h_), w(w_), v(static_cast<size_t>(2 * h_ * w_)) {
    for (int i = 0; i < h * w; ++i) {
      v[static_cast<size_t>(i)] = vx;
      v[static_cast<size_t>(h * w + i)] = vy;
    }
  }
  TensorView view() const { return TensorView::chw(v.data(), 2, h, w); }
  float &x(int yy, int xx) { return v[static_cast<size_t>(yy * w + xx)]; }
};

Peak pk(float x, float y) {
  Peak p;
  p.x = x, p.y = y, p.score = 1.f;
  return p;
}

TEST(Limbs, AlignedFieldScoresOne) {
  Paf f(20, 30, 1.f, 0.f);
  const ParseParams params;
  // 5 cells = 40 net px -> n = round(sqrt(200)) = 14 samples.
  const LimbScore s = score_limb(f.view(), 0, 1, pk(10.3f, 7.6f), pk(15.3f, 7.6f), 8.f, params);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.samples, 14);
  EXPECT_EQ(s.above, 14);
  EXPECT_FLOAT_EQ(s.score, 1.f);
}

TEST(Limbs, SampleCountLikeOpenPose) {
  Paf f(60, 60, 0.f, 1.f);
  const ParseParams params;
  // 0.5 cells = 4 px -> sqrt(20) = 4.47 -> clamped to 5.
  EXPECT_EQ(score_limb(f.view(), 0, 1, pk(5, 5), pk(5, 5.5f), 8.f, params).samples, 5);
  // 2.5 cells = 20 px -> sqrt(100) = 10.
  EXPECT_EQ(score_limb(f.view(), 0, 1, pk(5, 5), pk(5, 7.5f), 8.f, params).samples, 10);
  // 20 cells = 160 px -> sqrt(800) = 28.3 -> clamped to 25.
  EXPECT_EQ(score_limb(f.view(), 0, 1, pk(5, 5), pk(5, 25), 8.f, params).samples, 25);
}

TEST(Limbs, WrongWayIsRejected) {
  Paf f(20, 30, 1.f, 0.f);
  const ParseParams params;
  const LimbScore s = score_limb(f.view(), 0, 1, pk(15, 7), pk(10, 7), 8.f, params);
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(s.above, 0);
  // Perpendicular: dot 0, below the threshold.
  EXPECT_FALSE(score_limb(f.view(), 0, 1, pk(10, 3), pk(10, 9), 8.f, params).valid);
}

TEST(Limbs, ScoreIsDotProductMean) {
  // Field at 60 degrees to the limb: every dot = 0.5.
  Paf f(20, 30, 0.5f, std::sqrt(3.f) / 2);
  const ParseParams params;
  const LimbScore s = score_limb(f.view(), 0, 1, pk(5, 5), pk(12, 5), 8.f, params);
  EXPECT_TRUE(s.valid);
  EXPECT_NEAR(s.score, 0.5f, 1e-6);
}

TEST(Limbs, FractionOfPassingSamples) {
  // 10 cells horizontal = 80 px -> n = 20 samples at x = 5.25, 5.75, ... (midpoints).
  // Zero the PAF at cells 9 and 10 (x in [9, 10]): the samples at 9.25, 9.75
  // and also those interpolating with them fail.
  Paf f(20, 30, 1.f, 0.f);
  for (int y = 0; y < 20; ++y) f.x(y, 9) = 0.f;
  ParseParams params;
  // Samples at 8.25..9.75 interpolate with cell 9: 8.25 -> 0.75 > 0.05 ok,
  // 8.75 -> 0.25 ok, 9.25 -> 0.25 ok, 9.75 -> 0.75 ok: all pass, mean < 1.
  LimbScore s = score_limb(f.view(), 0, 1, pk(5, 7), pk(15, 7), 8.f, params);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.samples, 20);
  EXPECT_NEAR(s.score, (16 + 0.75f + 0.25f + 0.25f + 0.75f) / 20, 1e-5);
  // A two-cell gap: the samples at 9.25 and 9.75 read 0 -> 18/20 = 0.9 < 0.95.
  for (int y = 0; y < 20; ++y) f.x(y, 10) = 0.f;
  s = score_limb(f.view(), 0, 1, pk(5, 7), pk(15, 7), 8.f, params);
  EXPECT_FALSE(s.valid);
  // With a lower fraction the limb passes; the score averages passing samples only.
  params.min_above_fraction = 0.85f;
  s = score_limb(f.view(), 0, 1, pk(5, 7), pk(15, 7), 8.f, params);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.above, 18);
  EXPECT_NEAR(s.score, (14 + 0.75f + 0.25f + 0.25f + 0.75f) / 18, 1e-5);
}

TEST(Limbs, BilinearInterpolation) {
  // PAF x = column index / 10: along a horizontal limb the dots are x/10 at
  // the sample points exactly.
  Paf f(10, 20, 0.f, 0.f);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 20; ++x) f.x(y, x) = x / 10.f;
  const ParseParams params;
  const LimbScore s = score_limb(f.view(), 0, 1, pk(5.2f, 3.3f), pk(7.7f, 3.3f), 8.f, params);
  ASSERT_TRUE(s.valid);
  ASSERT_EQ(s.samples, 10);
  // Mean of x over midpoint samples = midpoint of the segment.
  EXPECT_NEAR(s.score, (5.2f + 7.7f) / 2 / 10, 1e-5);
}

TEST(Limbs, ClosePeaksRescue) {
  // No PAF at all. Grid 30x20 at stride 8 = 240x160 net px: the rescue
  // distance is sqrt(240*160)/150 = 1.306 px = 0.163 cells.
  Paf f(20, 30, 0.f, 0.f);
  const ParseParams params;
  LimbScore s = score_limb(f.view(), 0, 1, pk(5, 5), pk(5.1f, 5), 8.f, params);
  EXPECT_TRUE(s.valid);
  EXPECT_NEAR(s.score, 0.05f, 1e-5);
  s = score_limb(f.view(), 0, 1, pk(5, 5), pk(5.3f, 5), 8.f, params);
  EXPECT_FALSE(s.valid);
  // Coincident peaks have no direction: no limb.
  EXPECT_FALSE(score_limb(f.view(), 0, 1, pk(5, 5), pk(5, 5), 8.f, params).valid);
}

// The distance prior: score + min(c * H / length - 1, 0), lengths in cells,
// on the candidates of a 46-cell-high map (a 368-pixel net).
TEST(Limbs, DistancePriorPenalisesOnlyLongLimbs) {
  const ModelDef &m = model_def(ModelType::kCoco18);
  // Limb 0 joins parts 1 (Neck) and 2 (RShoulder) in COCO-18.
  ASSERT_EQ(m.limbs[0].part_a, 1);
  ASSERT_EQ(m.limbs[0].part_b, 2);
  std::vector<std::vector<Peak>> peaks(static_cast<size_t>(m.num_parts()));
  peaks[1] = {pk(10, 10)};
  peaks[2] = {pk(15, 10), pk(40, 10), pk(10, 10.1f)};  // 5, 30 and 0.1 cells away
  for (size_t i = 0; i < peaks[2].size(); ++i) peaks[2][i].id = static_cast<int>(i);
  const std::vector<Connection> all = {{0, 0, 0, 0.6f}, {0, 0, 1, 0.6f}, {0, 0, 2, 0.05f}};
  ParseParams p;
  std::vector<Connection> c = all;
  steps::apply_limb_priors(m, peaks, p, 46, 54, 8.f, &c);
  EXPECT_EQ(c.size(), 3u) << "0 = off: nothing changes";
  p.distance_prior = 0.5f;  // limbs over 23 cells are penalised
  c = all;
  steps::apply_limb_priors(m, peaks, p, 46, 54, 8.f, &c);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_FLOAT_EQ(c[0].score, 0.6f);
  EXPECT_NEAR(c[1].score, 0.6f + (0.5f * 46 / 30 - 1), 1e-5f);  // 0.367
  EXPECT_FLOAT_EQ(c[2].score, 0.05f);                           // the close-peak rescue is exempt
  p.distance_prior = 0.2f;  // 0.6 + (0.307 - 1) < 0: dropped; 5 cells: 0.6 + (1.84 - 1) ok
  c = all;
  steps::apply_limb_priors(m, peaks, p, 46, 54, 8.f, &c);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].peak_b, 0);
  EXPECT_EQ(c[1].peak_b, 2);
  // A negative or non-finite value is refused by parse().
  p.distance_prior = -1.f;
  const std::vector<float> data(static_cast<size_t>(m.layout.num_channels) * 4 * 4, 0.f);
  const ParseResult r =
      parse(m, TensorView::chw(data.data(), m.layout.num_channels, 4, 4), CellTransform{}, p);
  EXPECT_EQ(r.status, ParseStatus::kBadParams);
  EXPECT_NE(r.error.find("distance-prior"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace pose
