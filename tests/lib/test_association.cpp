// associate() on hand-made peaks and candidates (COCO-18 limb indices).
#include <gtest/gtest.h>

#include <cmath>

#include "pose/parse/parse.h"

namespace pose {
namespace {

const ModelDef &coco() { return model_def(ModelType::kCoco18); }

// Limb index of (a, b) in the COCO table.
int limb(int a, int b) {
  const auto &l = coco().limbs;
  for (size_t k = 0; k < l.size(); ++k)
    if (l[k].part_a == a && l[k].part_b == b) return static_cast<int>(k);
  ADD_FAILURE() << "no limb " << a << "-" << b;
  return -1;
}

struct Scene {
  std::vector<std::vector<Peak>> peaks = std::vector<std::vector<Peak>>(18);
  std::vector<Connection> cands;
  // Adds a peak of `part` at (x, y) and returns its id.
  int add(int part, float x, float y, float score = 1.f) {
    auto &v = peaks[static_cast<size_t>(part)];
    Peak p;
    p.x = x, p.y = y, p.score = score, p.id = static_cast<int>(v.size());
    v.push_back(p);
    return p.id;
  }
  void connect(int a, int ia, int b, int ib, float s) { cands.push_back({limb(a, b), ia, ib, s}); }
  std::vector<Person> run(ParseParams p = {}) const { return associate(coco(), peaks, cands, p); }
};

TEST(Association, OnePersonFromAChain) {
  Scene s;
  const int neck = s.add(1, 5, 2), rsh = s.add(2, 4, 2), rel = s.add(3, 4, 4),
            rwr = s.add(4, 4, 6, 0.5f);
  s.connect(1, neck, 2, rsh, 0.9f);
  s.connect(2, rsh, 3, rel, 0.8f);
  s.connect(3, rel, 4, rwr, 0.7f);
  const auto people = s.run();
  ASSERT_EQ(people.size(), 1u);
  EXPECT_EQ(people[0].num_parts, 4);
  // Person score: peak scores plus limb scores (OpenPose).
  EXPECT_NEAR(people[0].score, 1 + 1 + 1 + 0.5f + 0.9f + 0.8f + 0.7f, 1e-5);
  EXPECT_TRUE(people[0].keypoints[4].valid);
  EXPECT_FLOAT_EQ(people[0].keypoints[4].x, 4.f);
  EXPECT_FLOAT_EQ(people[0].keypoints[4].confidence, 0.5f);
  EXPECT_FALSE(people[0].keypoints[0].valid);
  EXPECT_FLOAT_EQ(people[0].bbox_x, 4.f);
  EXPECT_FLOAT_EQ(people[0].bbox_y, 2.f);
  EXPECT_FLOAT_EQ(people[0].bbox_w, 1.f);
  EXPECT_FLOAT_EQ(people[0].bbox_h, 4.f);
}

TEST(Association, FragmentsMerge) {
  // Sorted order: elbow-wrist (0.9) and neck-shoulder (0.8) start two
  // fragments; shoulder-elbow (0.3) joins them: they share no part type.
  Scene s;
  const int neck = s.add(1, 5, 2), rsh = s.add(2, 4, 2), rel = s.add(3, 4, 4), rwr = s.add(4, 4, 6);
  s.connect(3, rel, 4, rwr, 0.9f);
  s.connect(1, neck, 2, rsh, 0.8f);
  s.connect(2, rsh, 3, rel, 0.3f);
  ParseParams p;
  p.min_parts = 4;
  const auto people = s.run(p);
  ASSERT_EQ(people.size(), 1u);
  EXPECT_EQ(people[0].num_parts, 4);
  EXPECT_NEAR(people[0].score, 4 + 0.9f + 0.8f + 0.3f, 1e-5);
}

TEST(Association, NoJoinOfTwoPeople) {
  // P0 = {neck, RShoulder, REar (through the redundant shoulder-ear limb)},
  // P1 = {neck, nose, REye}. REye1-REar0 would join them, but both have a
  // neck: skipped, although neither end has used that limb type yet.
  Scene s;
  const int n0 = s.add(1, 5, 2), s0 = s.add(2, 4, 2), r0 = s.add(16, 4, 0.5f);
  const int n1 = s.add(1, 15, 2), nose1 = s.add(0, 15, 1), e1 = s.add(14, 14.5f, 0.5f);
  s.connect(1, n0, 2, s0, 0.9f);
  s.connect(2, s0, 16, r0, 0.85f);
  s.connect(1, n1, 0, nose1, 0.9f);
  s.connect(0, nose1, 14, e1, 0.9f);
  s.connect(14, e1, 16, r0, 0.8f);
  const auto people = s.run();
  ASSERT_EQ(people.size(), 2u);
  for (const Person &p : people) EXPECT_EQ(p.num_parts, 3);
  const Person &with_ear = people[0].keypoints[16].valid ? people[0] : people[1];
  const Person &other = people[0].keypoints[16].valid ? people[1] : people[0];
  EXPECT_TRUE(with_ear.keypoints[2].valid);
  EXPECT_FALSE(other.keypoints[16].valid);
  EXPECT_TRUE(other.keypoints[14].valid);
}

TEST(Association, GreedyOrderDecides) {
  // Two arms; the best-scored candidate is a wrong one (s0-e1). It is taken
  // first, n0-s0 extends it, s0-e0 and s1-e1 then find their elbow or
  // shoulder already connected for that limb type and are skipped.
  Scene s;
  const int n0 = s.add(1, 5, 2), s0 = s.add(2, 4, 2), e0 = s.add(3, 4, 4);
  const int n1 = s.add(1, 15, 2), s1 = s.add(2, 14, 2), e1 = s.add(3, 14, 4);
  s.connect(1, n0, 2, s0, 0.9f);
  s.connect(2, s0, 3, e0, 0.9f);
  s.connect(1, n1, 2, s1, 0.9f);
  s.connect(2, s1, 3, e1, 0.85f);
  s.connect(2, s0, 3, e1, 0.95f);
  const auto people = s.run();
  ASSERT_EQ(people.size(), 1u);  // {n0, s0, e1}; {n1, s1} has 2 parts < 3
  EXPECT_EQ(people[0].num_parts, 3);
  EXPECT_FLOAT_EQ(people[0].keypoints[3].x, 14.f);
  ParseParams p;
  p.min_parts = 2;
  EXPECT_EQ(s.run(p).size(), 2u);
}

TEST(Association, OneConnectionPerPeakPerLimb) {
  // Neck 0 with two right shoulders: only the better connection is used.
  Scene s;
  const int n = s.add(1, 5, 2), a = s.add(2, 4, 2), b = s.add(2, 6, 2);
  const int e = s.add(3, 4, 4);
  s.connect(1, n, 2, a, 0.9f);
  s.connect(1, n, 2, b, 0.8f);
  s.connect(2, a, 3, e, 0.9f);
  ParseParams p;
  p.min_parts = 1;
  p.min_score = 0;
  const auto people = s.run(p);
  ASSERT_EQ(people.size(), 1u);
  EXPECT_EQ(people[0].num_parts, 3);
  EXPECT_FLOAT_EQ(people[0].keypoints[2].x, 4.f);
}

TEST(Association, RedundantLimbAddsEvidenceOnly) {
  // Head chain nose-eye-ear plus neck-shoulder; the redundant shoulder-ear
  // pair (2-16) joins the two fragments and adds its score, no keypoint.
  Scene s;
  const int nose = s.add(0, 5, 1), reye = s.add(14, 4.5f, 0.5f), rear = s.add(16, 4, 0.7f);
  const int neck = s.add(1, 5, 2), rsh = s.add(2, 4, 2);
  s.connect(0, nose, 14, reye, 0.9f);
  s.connect(14, reye, 16, rear, 0.9f);
  s.connect(1, neck, 2, rsh, 0.9f);
  s.connect(1, neck, 0, nose, 0.9f);
  s.connect(2, rsh, 16, rear, 0.6f);  // redundant: both ends in the same person now
  const auto people = s.run();
  ASSERT_EQ(people.size(), 1u);
  EXPECT_EQ(people[0].num_parts, 5);
  EXPECT_NEAR(people[0].score, 5 + 4 * 0.9f + 0.6f, 1e-5);
}

TEST(Association, RedundantLimbNeverCreatesAPerson) {
  Scene s;
  const int rsh = s.add(2, 4, 2), rear = s.add(16, 4, 0.7f);
  s.connect(2, rsh, 16, rear, 0.9f);
  ParseParams p;
  p.min_parts = 0;
  p.min_score = 0;
  EXPECT_TRUE(s.run(p).empty());
}

TEST(Association, PersonFilters) {
  Scene s;
  // Person with 3 parts of peak score 0.2 and limbs 0.3: mean (0.6 + 0.6) / 3 = 0.4.
  const int n = s.add(1, 5, 2, 0.2f), a = s.add(2, 4, 2, 0.2f), e = s.add(3, 4, 4, 0.2f);
  s.connect(1, n, 2, a, 0.3f);
  s.connect(2, a, 3, e, 0.3f);
  ParseParams p;
  p.min_score = 0.39f;
  ASSERT_EQ(s.run(p).size(), 1u);
  EXPECT_NEAR(s.run(p)[0].mean_score(), 0.4f, 1e-5);
  p.min_score = 0.41f;
  EXPECT_TRUE(s.run(p).empty());
  p.min_score = 0.f;
  p.min_parts = 4;
  EXPECT_TRUE(s.run(p).empty());
}

TEST(Association, MaxPeopleKeepsScoreTimesSqrtArea) {
  Scene s;
  ParseParams p;
  p.min_parts = 3;
  p.min_score = 0;
  // Three 3-part people: A small and confident, B big, C small and weak.
  auto person = [&](float x, float y, float size, float peak, float paf) {
    const int n = s.add(1, x, y, peak), a = s.add(2, x - size, y, peak),
              e = s.add(3, x - size, y + size, peak);
    s.connect(1, n, 2, a, paf);
    s.connect(2, a, 3, e, paf);
  };
  person(5, 2, 1, 1.0f, 1.0f);   // score 5, area 1 -> 5
  person(20, 2, 6, 0.6f, 0.6f);  // score 3, area 36 -> 18
  person(40, 2, 1, 0.3f, 0.3f);  // score 1.5, area 1 -> 1.5
  ASSERT_EQ(s.run(p).size(), 3u);
  p.max_people = 1;
  auto people = s.run(p);
  ASSERT_EQ(people.size(), 1u);
  EXPECT_FLOAT_EQ(people[0].keypoints[1].x, 20.f);
  p.max_people = 2;
  people = s.run(p);
  ASSERT_EQ(people.size(), 2u);
  // Output is ordered by person score.
  EXPECT_FLOAT_EQ(people[0].keypoints[1].x, 5.f);
  EXPECT_FLOAT_EQ(people[1].keypoints[1].x, 20.f);
}

TEST(Association, MalformedCandidatesAreIgnored) {
  Scene s;
  s.add(1, 5, 2);
  s.add(2, 4, 2);
  s.cands.push_back({99, 0, 0, 0.9f});
  s.cands.push_back({limb(1, 2), 0, 7, 0.9f});
  s.cands.push_back({limb(1, 2), -1, 0, 0.9f});
  ParseParams p;
  p.min_parts = 0;
  EXPECT_TRUE(s.run(p).empty());
}

}  // namespace
}  // namespace pose
