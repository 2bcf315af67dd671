// parse() end to end on the paper's ground-truth fields (field_renderer): the
// people drawn must come back, every keypoint within one frame pixel, and the
// error values for bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>

#include "field_renderer.h"
#include "pose/geometry.h"
#include "pose/parse/parse.h"

namespace pose {
namespace {

using testing::FieldOptions;
using testing::Fields;
using testing::TruthPerson;

constexpr float kTolerancePx = 1.0f;

// 200x170 frame stretched to 432x368, grid 54x46: 3.70 frame px per cell in x
// and y, with offsets: a non-trivial transform.
CellTransform frame_transform() {
  NetGeometry g;
  g.frame_width = 200, g.frame_height = 170;
  g.net_width = 432, g.net_height = 368;
  g.grid_width = 54, g.grid_height = 46;
  g.mode = ResizeMode::kStretch;
  return compute_geometry(g);
}

// Every truth person must match one parsed person: the same visible parts,
// each within tolerance in frame pixels; no extra people.
::testing::AssertionResult same_people(const std::vector<TruthPerson> &truth,
                                       const std::vector<Person> &got, const CellTransform &t) {
  if (truth.size() != got.size())
    return ::testing::AssertionFailure()
           << "expected " << truth.size() << " people, got " << got.size();
  std::vector<bool> used(got.size(), false);
  float worst = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    const TruthPerson &tp = truth[i];
    bool found = false;
    std::ostringstream why;
    for (size_t j = 0; j < got.size() && !found; ++j) {
      if (used[j]) continue;
      const Person &p = got[j];
      bool ok = p.keypoints.size() == tp.x.size();
      float person_worst = 0;
      for (size_t k = 0; ok && k < tp.x.size(); ++k) {
        if (p.keypoints[k].valid != tp.visible[k]) {
          ok = false;
          break;
        }
        if (!tp.visible[k]) continue;
        const float ex = static_cast<float>(t.to_frame_x(tp.x[k])),
                    ey = static_cast<float>(t.to_frame_y(tp.y[k]));
        const float d = std::hypot(p.keypoints[k].x - ex, p.keypoints[k].y - ey);
        person_worst = std::max(person_worst, d);
        if (d > kTolerancePx) {
          why << " person " << j << " part " << k << " off by " << d << " px;";
          ok = false;
        }
      }
      if (ok) {
        used[j] = found = true;
        worst = std::max(worst, person_worst);
      }
    }
    if (!found) {
      int visible = 0;
      for (bool v : tp.visible) visible += v;
      return ::testing::AssertionFailure()
             << "truth person " << i << " (" << visible << " visible parts, neck at " << tp.x[1]
             << "," << tp.y[1] << ") not found:" << why.str();
    }
  }
  return ::testing::AssertionSuccess() << "worst error " << worst << " px";
}

// A visible part can only be found if a chain of limbs with both ends
// visible links it to the rest of the person (e.g. BODY_25's small toe is only
// reached through the big toe): keep the largest such component.
void keep_connected(const ModelDef &m, TruthPerson &tp) {
  const int n = m.num_parts();
  std::vector<int> comp(static_cast<size_t>(n), -1);
  int best = -1, best_size = 0;
  for (int start = 0; start < n; ++start) {
    if (!tp.visible[static_cast<size_t>(start)] || comp[static_cast<size_t>(start)] >= 0) continue;
    std::vector<int> stack{start};
    comp[static_cast<size_t>(start)] = start;
    int size = 0;
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      ++size;
      for (const LimbDef &l : m.limbs) {
        const int q = l.part_a == p ? l.part_b : l.part_b == p ? l.part_a : -1;
        if (q < 0 || !tp.visible[static_cast<size_t>(q)] || comp[static_cast<size_t>(q)] >= 0)
          continue;
        comp[static_cast<size_t>(q)] = start;
        stack.push_back(q);
      }
    }
    if (size > best_size) best = start, best_size = size;
  }
  for (int p = 0; p < n; ++p)
    if (comp[static_cast<size_t>(p)] != best) tp.visible[static_cast<size_t>(p)] = false;
}

struct Case {
  ModelType type;
  const char *name;
};
class ParseSynthetic : public ::testing::TestWithParam<Case> {
 protected:
  const ModelDef &model() const { return model_def(GetParam().type); }
  ParseParams params() const {
    ParseParams p = ParseParams::defaults_for(GetParam().type);
    // MPI's OpenPose NMS threshold (0.6) applies to maps upsampled to the net
    // input, where a peak keeps its height. On the grid a Gaussian of sigma
    // 0.55 cells centred between four cells samples as low as 0.44.
    p.peak_threshold = std::min(p.peak_threshold, 0.3f);
    return p;
  }
  void check(std::vector<TruthPerson> truth, const FieldOptions &o = {}) {
    const Fields f = testing::render_fields(model(), truth, o);
    for (TruthPerson &tp : truth) keep_connected(model(), tp);
    const CellTransform t = frame_transform();
    const ParseResult r = parse(model(), f.view(), t, params(), 8.f);
    ASSERT_TRUE(r.ok()) << r.error;
    const ::testing::AssertionResult same = same_people(truth, r.people, t);
    EXPECT_TRUE(same);
    if (same) std::printf("[   info   ] %zu people, %s\n", truth.size(), same.message());
    for (const Person &p : r.people) {
      // The box is that of the valid keypoints, in frame pixels.
      float x0 = 1e9f, x1 = -1e9f;
      for (const Keypoint &k : p.keypoints)
        if (k.valid) x0 = std::min(x0, k.x), x1 = std::max(x1, k.x);
      EXPECT_FLOAT_EQ(p.bbox_x, x0);
      EXPECT_NEAR(p.bbox_w, x1 - x0, 1e-4);
      EXPECT_GT(p.mean_score(), 1.0f);  // peak ~1 and limbs ~1 per part
    }
  }
  std::mt19937 rng_{1234};
};

TEST_P(ParseSynthetic, NoPeople) { check({}); }

TEST_P(ParseSynthetic, OnePerson) {
  check({testing::template_person(model(), 20.3f, 15.6f, 2.0f, 0.2f, rng_)});
}

TEST_P(ParseSynthetic, SeveralPeople) {
  std::vector<TruthPerson> truth;
  std::uniform_real_distribution<float> sub(0.f, 1.f);
  for (int i = 0; i < 6; ++i) {
    const float x0 = 1.f + (i % 3) * 17.f + sub(rng_), y0 = 2.f + (i / 3) * 22.f + sub(rng_);
    truth.push_back(testing::template_person(model(), x0, y0, 1.5f + 0.5f * sub(rng_), 0.2f, rng_));
  }
  check(truth);
}

TEST_P(ParseSynthetic, FortyPeople) {
  // 8 x 5 people, 6.75 x 9.2 cells each: the whole grid.
  std::vector<TruthPerson> truth;
  std::uniform_real_distribution<float> sub(0.f, 0.8f);
  for (int row = 0; row < 5; ++row)
    for (int col = 0; col < 8; ++col)
      truth.push_back(testing::template_person(model(), col * 6.75f + 1.0f + sub(rng_),
                                               row * 9.2f + 0.2f + sub(rng_), 1.0f, 0.15f, rng_));
  ASSERT_EQ(truth.size(), 40u);
  check(truth);
}

TEST_P(ParseSynthetic, PeopleTouchingTheBorders) {
  std::vector<TruthPerson> truth;
  // Left edge: the right wrist (BODY_25: small toe) on the first cell column.
  truth.push_back(testing::template_person(model(), -0.6f, 10.3f, 2.0f, 0.f, rng_));
  // Top edge: the eyes on the first row.
  truth.push_back(testing::template_person(model(), 20.2f, -0.5f, 1.5f, 0.f, rng_));
  // Bottom-right corner: feet on the last row, left wrist on the last column.
  TruthPerson br =
      testing::template_person(model(), 53.f - 3.7f * 1.4f, 45.f - 7.45f * 1.4f, 1.4f, 0.f, rng_);
  truth.push_back(br);
  for (const TruthPerson &p : truth)
    for (bool v : p.visible) ASSERT_TRUE(v) << "test setup: all parts inside";
  check(truth);
}

TEST_P(ParseSynthetic, PartlyVisiblePeople) {
  std::vector<TruthPerson> truth;
  // Cut by the left border: the right arm is outside the grid.
  truth.push_back(testing::template_person(model(), -1.4f, 5.3f, 2.0f, 0.f, rng_));
  // Cut by the bottom border: legs partly outside.
  truth.push_back(testing::template_person(model(), 25.3f, 36.4f, 2.0f, 0.f, rng_));
  // Occluded left arm (wrist and elbow).
  TruthPerson occluded = testing::template_person(model(), 30.6f, 4.1f, 2.0f, 0.1f, rng_);
  occluded.visible[7] = occluded.visible[6] = false;  // LWrist, LElbow in all three models
  truth.push_back(occluded);
  int hidden = 0;
  for (const TruthPerson &p : truth)
    for (bool v : p.visible) hidden += !v;
  ASSERT_GE(hidden, 6) << "test setup: some parts must be outside";
  check(truth);
}

TEST_P(ParseSynthetic, CrossingLimbs) {
  // Two people whose right forearms (same limb type, same PAF channels) cross
  // at about 100 degrees; the averaged PAF at the crossing still points along
  // both limbs enough to pass.
  TruthPerson a = testing::template_person(model(), 10.f, 5.f, 1.5f, 0.f, rng_);
  TruthPerson b = testing::template_person(model(), 24.f, 5.f, 1.5f, 0.f, rng_);
  const ModelDef &m = model();
  auto part = [&](const char *name) {
    for (int i = 0; i < m.num_parts(); ++i)
      if (m.part_names[static_cast<size_t>(i)] == name) return static_cast<size_t>(i);
    return size_t{0};
  };
  const size_t el = part("RElbow"), wr = part("RWrist");
  a.x[wr] = b.x[el] - 2.3f, a.y[wr] = a.y[el] + 6.1f;
  b.x[wr] = a.x[el] + 2.6f, b.y[wr] = b.y[el] + 6.3f;
  // Segments a: el_a -> wr_a and b: el_b -> wr_b really intersect.
  const float ax = a.x[el], ay = a.y[el], adx = a.x[wr] - ax, ady = a.y[wr] - ay;
  const float bx = b.x[el], by = b.y[el], bdx = b.x[wr] - bx, bdy = b.y[wr] - by;
  const float den = adx * bdy - ady * bdx;
  const float ta = ((bx - ax) * bdy - (by - ay) * bdx) / den,
              tb = ((bx - ax) * ady - (by - ay) * adx) / den;
  ASSERT_TRUE(ta > 0 && ta < 1 && tb > 0 && tb < 1) << "test setup: limbs must cross";
  check({a, b});
}

INSTANTIATE_TEST_SUITE_P(Models, ParseSynthetic,
                         ::testing::Values(Case{ModelType::kCoco18, "coco18"},
                                           Case{ModelType::kBody25, "body25"},
                                           Case{ModelType::kMpi15, "mpi15"}),
                         [](const ::testing::TestParamInfo<Case> &i) {
                           return std::string(i.param.name);
                         });

TEST(ParseSyntheticHwc, SameResultFromHwcLayout) {
  const ModelDef &m = model_def(ModelType::kCoco18);
  std::mt19937 rng(7);
  const Fields f =
      testing::render_fields(m, {testing::template_person(m, 12.2f, 9.7f, 2.f, 0.2f, rng)});
  std::vector<float> hwc(f.data.size());
  for (int c = 0; c < f.channels; ++c)
    for (int y = 0; y < f.height; ++y)
      for (int x = 0; x < f.width; ++x)
        hwc[(static_cast<size_t>(y) * f.width + x) * f.channels + c] =
            f.data[(static_cast<size_t>(c) * f.height + y) * f.width + x];
  const CellTransform t = frame_transform();
  const ParseResult a = parse(m, f.view(), t, ParseParams{}, 8.f);
  const ParseResult b =
      parse(m, TensorView::hwc(hwc.data(), f.channels, f.height, f.width), t, ParseParams{}, 8.f);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a.people.size(), 1u);
  ASSERT_EQ(b.people.size(), 1u);
  for (size_t k = 0; k < a.people[0].keypoints.size(); ++k) {
    EXPECT_FLOAT_EQ(a.people[0].keypoints[k].x, b.people[0].keypoints[k].x);
    EXPECT_FLOAT_EQ(a.people[0].keypoints[k].y, b.people[0].keypoints[k].y);
  }
}

TEST(ParseSyntheticOptions, MaxPeopleAndThresholds) {
  const ModelDef &m = model_def(ModelType::kCoco18);
  std::mt19937 rng(3);
  std::vector<TruthPerson> truth = {testing::template_person(m, 3.f, 3.f, 1.f, 0.f, rng),
                                    testing::template_person(m, 20.f, 3.f, 3.f, 0.f, rng),
                                    testing::template_person(m, 40.f, 3.f, 1.5f, 0.f, rng)};
  const Fields f = testing::render_fields(m, truth);
  ParseParams p;
  p.max_people = 1;
  ParseResult r = parse(m, f.view(), CellTransform{}, p);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.people.size(), 1u);
  EXPECT_NEAR(r.people[0].keypoints[1].x, truth[1].x[1], 0.05f);  // the biggest person
  // A peak threshold above the heatmap maximum: nothing.
  p = ParseParams{};
  p.peak_threshold = 1.0f;
  r = parse(m, f.view(), CellTransform{}, p);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.people.empty());
  // A PAF threshold above the PAF magnitude: no limbs, no people.
  p = ParseParams{};
  p.paf_threshold = 1.0f;
  r = parse(m, f.view(), CellTransform{}, p);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.people.empty());
  // Requiring all 18 parts drops nobody here; 19 drops everybody.
  p = ParseParams{};
  p.min_parts = 18;
  EXPECT_EQ(parse(m, f.view(), CellTransform{}, p).people.size(), 3u);
  p.min_parts = 19;
  EXPECT_TRUE(parse(m, f.view(), CellTransform{}, p).people.empty());
}

// ---- Error values ---------------------------------------------------------

TEST(ParseErrors, EmptyTensor) {
  const ModelDef &m = model_def(ModelType::kCoco18);
  ParseResult r = parse(m, TensorView{}, CellTransform{}, ParseParams{});
  EXPECT_EQ(r.status, ParseStatus::kEmptyTensor);
  EXPECT_FALSE(r.error.empty());
  std::vector<float> d(57 * 4, 0.f);
  r = parse(m, TensorView::chw(d.data(), 57, 0, 4), CellTransform{}, ParseParams{});
  EXPECT_EQ(r.status, ParseStatus::kEmptyTensor);
  EXPECT_NE(r.error.find("57 x 0 x 4"), std::string::npos) << r.error;
  EXPECT_STREQ(parse_status_name(r.status), "empty-tensor");
}

TEST(ParseErrors, ChannelMismatchNamesBothCounts) {
  const ModelDef &m = model_def(ModelType::kCoco18);
  std::vector<float> d(44 * 46 * 54, 0.f);
  const ParseResult r =
      parse(m, TensorView::chw(d.data(), 44, 46, 54), CellTransform{}, ParseParams{});
  EXPECT_EQ(r.status, ParseStatus::kChannelMismatch);
  EXPECT_NE(r.error.find("57"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("44"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("coco-18"), std::string::npos) << r.error;
  EXPECT_TRUE(r.people.empty());
}

TEST(ParseErrors, NonFiniteValues) {
  const ModelDef &m = model_def(ModelType::kCoco18);
  std::vector<float> d(57 * 46 * 54, 0.f);
  d[(30 * 46 + 7) * 54 + 9] = std::numeric_limits<float>::quiet_NaN();
  ParseResult r = parse(m, TensorView::chw(d.data(), 57, 46, 54), CellTransform{}, ParseParams{});
  EXPECT_EQ(r.status, ParseStatus::kNonFinite);
  EXPECT_NE(r.error.find("NaN at channel 30, y 7, x 9"), std::string::npos) << r.error;
  d[(30 * 46 + 7) * 54 + 9] = 0.f;
  d[(2 * 46 + 45) * 54 + 53] = -std::numeric_limits<float>::infinity();
  r = parse(m, TensorView::chw(d.data(), 57, 46, 54), CellTransform{}, ParseParams{});
  EXPECT_EQ(r.status, ParseStatus::kNonFinite);
  EXPECT_NE(r.error.find("infinity at channel 2, y 45, x 53"), std::string::npos) << r.error;
}

TEST(ParseErrors, BadParams) {
  const ModelDef &m = model_def(ModelType::kCoco18);
  std::vector<float> d(57 * 46 * 54, 0.f);
  const TensorView v = TensorView::chw(d.data(), 57, 46, 54);
  auto status_with = [&](auto change) {
    ParseParams p;
    change(p);
    return parse(m, v, CellTransform{}, p);
  };
  ParseResult r = status_with([](ParseParams &p) { p.min_above_fraction = 1.5f; });
  EXPECT_EQ(r.status, ParseStatus::kBadParams);
  EXPECT_NE(r.error.find("min-above-fraction"), std::string::npos) << r.error;
  EXPECT_EQ(status_with([](ParseParams &p) { p.peak_threshold = NAN; }).status,
            ParseStatus::kBadParams);
  EXPECT_EQ(status_with([](ParseParams &p) { p.max_people = -1; }).status, ParseStatus::kBadParams);
  EXPECT_EQ(status_with([](ParseParams &p) { p.max_peaks_per_part = 0; }).status,
            ParseStatus::kBadParams);
  EXPECT_EQ(status_with([](ParseParams &p) { p.refine_radius = -1; }).status,
            ParseStatus::kBadParams);
  EXPECT_EQ(status_with([](ParseParams &p) { p.min_parts = -2; }).status, ParseStatus::kBadParams);
  EXPECT_EQ(parse(m, v, CellTransform{}, ParseParams{}, 0.f).status, ParseStatus::kBadParams);
  CellTransform zero;
  zero.scale_x = 0;
  EXPECT_EQ(parse(m, v, zero, ParseParams{}).status, ParseStatus::kBadParams);
  // All-zero maps with good parameters: fine, nobody.
  r = parse(m, v, CellTransform{}, ParseParams{});
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.people.empty());
}

}  // namespace
}  // namespace pose
