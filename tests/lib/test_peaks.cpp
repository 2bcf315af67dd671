// find_peaks, checked by hand on small maps.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pose/parse/parse.h"

namespace pose {
namespace {

struct Map {
  int h, w;
  std::vector<float> v;
  Map(int h_, int w_) : h(h_), w(w_), v(static_cast<size_t>(h_) * w_, 0.f) {}
  float &at(int y, int x) { return v[static_cast<size_t>(y) * w + x]; }
  std::vector<Peak> peaks(float thr = 0.05f, int max = 127, int r = 1) const {
    return find_peaks(v.data(), h, w, w, 1, thr, max, r);
  }
};

TEST(Peaks, SingleCellPeakIsExact) {
  Map m(8, 10);
  m.at(3, 4) = 0.9f;
  m.at(3, 3) = m.at(3, 5) = 0.3f;  // symmetric neighbours: no shift
  const auto p = m.peaks();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_FLOAT_EQ(p[0].x, 4.f);
  EXPECT_FLOAT_EQ(p[0].y, 3.f);
  EXPECT_FLOAT_EQ(p[0].score, 0.9f);
  EXPECT_EQ(p[0].id, 0);
}

TEST(Peaks, WeightedMeanByHand) {
  Map m(8, 10);
  m.at(3, 4) = 0.8f;
  m.at(3, 5) = 0.4f;  // x = (4*0.8 + 5*0.4 + 4*0.2) / 1.4 = 4.285714
  m.at(4, 4) = 0.2f;  // y = (3*0.8 + 3*0.4 + 4*0.2) / 1.4 = 3.142857
  const auto p = m.peaks();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NEAR(p[0].x, (4 * 0.8 + 5 * 0.4 + 4 * 0.2) / 1.4, 1e-5);
  EXPECT_NEAR(p[0].y, (3 * 0.8 + 3 * 0.4 + 4 * 0.2) / 1.4, 1e-5);
  // Radius 0: the integer cell.
  const auto p0 = m.peaks(0.05f, 127, 0);
  ASSERT_EQ(p0.size(), 1u);
  EXPECT_FLOAT_EQ(p0[0].x, 4.f);
  EXPECT_FLOAT_EQ(p0[0].y, 3.f);
}

TEST(Peaks, PeakExactlyBetweenTwoCells) {
  // Two equal cells: a plateau of two, one peak, refined to the midpoint.
  Map m(8, 10);
  m.at(5, 5) = m.at(5, 6) = 0.8f;
  const auto p = m.peaks();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_FLOAT_EQ(p[0].x, 5.5f);
  EXPECT_FLOAT_EQ(p[0].y, 5.f);
  EXPECT_FLOAT_EQ(p[0].score, 0.8f);
}

TEST(Peaks, GaussianBetweenCells) {
  // A sampled Gaussian centred at (6.5, 4.25), sigma 0.55 cells (the test fields').
  Map m(10, 14);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 14; ++x)
      m.at(y, x) =
          std::exp(-((x - 6.5f) * (x - 6.5f) + (y - 4.25f) * (y - 4.25f)) / (2 * 0.55f * 0.55f));
  const auto p = m.peaks();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NEAR(p[0].x, 6.5f, 0.03f);
  EXPECT_NEAR(p[0].y, 4.25f, 0.03f);
}

TEST(Peaks, PlateauGivesOnePeak) {
  Map m(8, 10);
  for (int y = 2; y <= 3; ++y)
    for (int x = 4; x <= 5; ++x) m.at(y, x) = 0.7f;
  const auto p = m.peaks();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_FLOAT_EQ(p[0].x, 4.5f);  // the window of the first cell covers the whole plateau
  EXPECT_FLOAT_EQ(p[0].y, 2.5f);
  // A big plateau (a saturated map): one peak.
  Map big(8, 10);
  for (float &v : big.v) v = 1.f;
  EXPECT_EQ(big.peaks().size(), 1u);
}

TEST(Peaks, PlateauNextToHigherCellIsNotAPeak) {
  Map m(8, 10);
  m.at(2, 2) = m.at(2, 3) = m.at(2, 4) = 0.5f;
  m.at(3, 5) = 0.9f;  // touches the plateau's last cell diagonally
  const auto p = m.peaks();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_FLOAT_EQ(p[0].score, 0.9f);
}

TEST(Peaks, ThresholdIsStrict) {
  Map m(6, 6);
  m.at(1, 1) = 0.05f;
  m.at(4, 4) = 0.0501f;
  const auto p = m.peaks(0.05f);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_FLOAT_EQ(p[0].x, 4.f);
  EXPECT_TRUE(m.peaks(0.06f).empty());
}

TEST(Peaks, BorderAndCornerCellsCount) {
  Map m(6, 7);
  m.at(0, 0) = 0.6f;
  m.at(5, 3) = 0.7f;
  m.at(2, 6) = 0.8f;
  const auto p = m.peaks();
  ASSERT_EQ(p.size(), 3u);
  // Raster order, ids 0..n-1.
  EXPECT_FLOAT_EQ(p[0].x, 0.f);
  EXPECT_FLOAT_EQ(p[0].y, 0.f);
  EXPECT_FLOAT_EQ(p[1].x, 6.f);
  EXPECT_FLOAT_EQ(p[1].y, 2.f);
  EXPECT_FLOAT_EQ(p[2].x, 3.f);
  EXPECT_FLOAT_EQ(p[2].y, 5.f);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(p[static_cast<size_t>(i)].id, i);
}

TEST(Peaks, CapKeepsBestInRasterOrder) {
  Map m(10, 10);
  m.at(1, 1) = 0.3f;
  m.at(1, 5) = 0.9f;
  m.at(4, 2) = 0.5f;
  m.at(7, 7) = 0.8f;
  m.at(8, 2) = 0.2f;
  const auto p = m.peaks(0.05f, 3);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_FLOAT_EQ(p[0].score, 0.9f);
  EXPECT_FLOAT_EQ(p[1].score, 0.5f);
  EXPECT_FLOAT_EQ(p[2].score, 0.8f);
  EXPECT_EQ(p[2].id, 2);
}

TEST(Peaks, NegativeValuesDoNotPullTheRefinement) {
  Map m(6, 6);
  for (float &v : m.v) v = -0.3f;  // raw network output can be negative
  m.at(2, 2) = 0.6f;
  m.at(2, 3) = 0.2f;
  const auto p = m.peaks();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NEAR(p[0].x, (2 * 0.6 + 3 * 0.2) / 0.8, 1e-5);
  EXPECT_FLOAT_EQ(p[0].y, 2.f);
}

TEST(Peaks, StridedHwcMap) {
  // Channel 1 of a 3-channel HWC map.
  const int h = 5, w = 6, c = 3;
  std::vector<float> hwc(static_cast<size_t>(h) * w * c, 0.f);
  hwc[(2 * w + 4) * c + 1] = 0.7f;
  hwc[(1 * w + 1) * c + 0] = 0.9f;  // other channel, ignored
  const auto p = find_peaks(hwc.data() + 1, h, w, w * c, c, 0.05f, 127, 1);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_FLOAT_EQ(p[0].x, 4.f);
  EXPECT_FLOAT_EQ(p[0].y, 2.f);
}

TEST(Peaks, EmptyInputs) {
  EXPECT_TRUE(find_peaks(nullptr, 4, 4, 4, 1, 0.05f, 10).empty());
  float v = 1.f;
  EXPECT_TRUE(find_peaks(&v, 1, 1, 1, 1, 0.05f, 0).empty());
  EXPECT_EQ(find_peaks(&v, 1, 1, 1, 1, 0.05f, 1).size(), 1u);
}

}  // namespace
}  // namespace pose
