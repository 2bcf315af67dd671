// The tracker (lib/pose/track/): the One Euro filter, the constant-velocity
// motion model, OKS, the tracker's id rules on hand-made people, and the
// CLEAR MOT figures on the synthetic sequences (tests/lib/track_scenes.h),
// printed for docs/TRACKING.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <opencv2/imgproc.hpp>
#include <set>

#include "track_scenes.h"
#include "pose/track/appearance.h"
#include "pose/track/motion.h"
#include "pose/track/one_euro.h"
#include "pose/track/optical_flow.h"
#include "pose/track/tracker.h"

namespace {

using pose::Keypoint;
using pose::Person;
using pose::track::OneEuroFilter2d;
using pose::track::OneEuroParams;
using pose::track::TrackedPerson;
using pose::track::Tracker;
using pose::track::TrackerParams;

const pose::ModelDef &coco() { return pose::model_def(pose::ModelType::kCoco18); }

// A person of COCO-18 whose 18 keypoints sit on a 3 x 6 grid, spacing 20 px,
// top left at (x, y).
Person grid_person(float x, float y, float score = 0.8f) {
  Person p;
  p.keypoints.resize(18);
  for (int k = 0; k < 18; ++k)
    p.keypoints[k] = {x + 20.f * (k % 3), y + 20.f * (k / 3), 0.9f, true};
  p.num_parts = 18;
  p.score = score * 18;
  p.bbox_x = x;
  p.bbox_y = y;
  p.bbox_w = 40;
  p.bbox_h = 100;
  return p;
}

TEST(OneEuro, ConstantInputStaysPut) {
  OneEuroFilter2d f;
  OneEuroParams p;
  for (int i = 0; i < 50; ++i) {
    float x = 10, y = -3;
    f.filter(&x, &y, i / 30.0, p);
    EXPECT_FLOAT_EQ(x, 10.f);
    EXPECT_FLOAT_EQ(y, -3.f);
  }
}

TEST(OneEuro, AlphaFollowsTheCutoff) {
  // tau = 1 / (2 pi fc); fc = 1 Hz, dt = 1/30: alpha = 1 / (1 + 30 / (2 pi)).
  EXPECT_NEAR(pose::track::one_euro_alpha(1.f, 1 / 30.0), 1.0 / (1.0 + 30.0 / (2 * M_PI)), 1e-6);
}

TEST(OneEuro, CutsJitterAndBetaCutsLag) {
  // A still point with noise: the output varies much less than the input.
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.f, 2.f);
  OneEuroFilter2d still;
  OneEuroParams p{1.f, 0.f, 1.f};
  double in_var = 0, out_var = 0;
  for (int i = 0; i < 300; ++i) {
    float x = noise(rng), y = 0;
    in_var += x * x;
    still.filter(&x, &y, i / 30.0, p);
    if (i > 30) out_var += x * x;
  }
  EXPECT_LT(out_var, 0.2 * in_var);
  // A ramp of 300 px/s: with beta the filter lags less.
  auto lag = [](float beta) {
    OneEuroFilter2d f;
    OneEuroParams q{1.f, beta, 1.f};
    float x = 0, y = 0;
    for (int i = 0; i <= 60; ++i) {
      x = 10.f * i;
      y = 0;
      f.filter(&x, &y, i / 30.0, q, 100.f);
    }
    return 600.f - x;
  };
  // Without beta it is a plain low-pass filter: a ramp of v px per step lags
  // by v (1 - alpha) / alpha = 10 * 30 / (2 pi) px.
  EXPECT_NEAR(lag(0.f), 10.0 * 30.0 / (2 * M_PI), 0.5);
  EXPECT_LT(lag(1.f), 0.5f * lag(0.f));
  // A repeated timestamp returns the last output.
  OneEuroFilter2d f;
  float x = 1, y = 1;
  f.filter(&x, &y, 0.0, p);
  x = 5;
  f.filter(&x, &y, 0.0, p);
  EXPECT_FLOAT_EQ(x, 1.f);
}

TEST(Motion, ConstantVelocityIsLearnedAndExtrapolationCapped) {
  pose::track::KeypointMotion m;
  pose::track::MotionNoise n;
  m.init(0, 0, 0, 0, 0.0, n);
  for (int i = 1; i <= 30; ++i) m.update(6.f * i, -3.f * i, i / 30.0, n);  // 180, -90 px/s
  EXPECT_NEAR(m.velocity().x(), 180.f, 5.f);
  EXPECT_NEAR(m.velocity().y(), -90.f, 5.f);
  const Eigen::Vector2f two_frames = m.predict(32 / 30.0, 1.0);
  EXPECT_NEAR(two_frames.x(), 192.f, 1.f);
  EXPECT_NEAR(two_frames.y(), -96.f, 1.f);
  // 10 s later, but at most 0.5 s of motion.
  const Eigen::Vector2f far = m.predict(11.0, 0.5);
  EXPECT_NEAR(far.x(), 180.f + 90.f, 3.f);
}

TEST(Similarity, OksAndSigmas) {
  const std::vector<float> s = pose::track::oks_sigmas(coco());
  ASSERT_EQ(s.size(), 18u);
  EXPECT_FLOAT_EQ(s[0], 0.026f);   // Nose
  EXPECT_FLOAT_EQ(s[1], 0.079f);   // Neck: the shoulders'
  EXPECT_FLOAT_EQ(s[8], 0.107f);   // RHip
  EXPECT_FLOAT_EQ(s[17], 0.035f);  // LEar
  const Person a = grid_person(0, 0), b = grid_person(0, 0), far = grid_person(500, 0);
  int common = 0;
  EXPECT_FLOAT_EQ(
      pose::track::object_keypoint_similarity(a.keypoints, b.keypoints, s, 4000, &common), 1.f);
  EXPECT_EQ(common, 18);
  EXPECT_LT(pose::track::object_keypoint_similarity(a.keypoints, far.keypoints, s, 4000, &common),
            1e-6f);
  std::vector<Keypoint> none(18);
  EXPECT_EQ(pose::track::object_keypoint_similarity(a.keypoints, none, s, 4000, &common), 0.f);
  EXPECT_EQ(common, 0);
}

TEST(Params, BadValuesAreNamed) {
  TrackerParams p;
  EXPECT_EQ(p.validate(), "");
  p.min_similarity = 1.5f;
  EXPECT_NE(p.validate().find("min_similarity"), std::string::npos);
  p = {};
  p.min_hits = 0;
  EXPECT_NE(p.validate().find("min_hits"), std::string::npos);
  p = {};
  p.smoothing.min_cutoff = 0;
  EXPECT_NE(p.validate().find("min_cutoff"), std::string::npos);
  p = {};
  p.max_lost_frames = -1;
  EXPECT_NE(p.validate().find("max_lost_frames"), std::string::npos);
}

TEST(Tracker, IdsFollowPeopleWhateverTheirOrder) {
  Tracker tracker(coco());
  int id_a = -1, id_b = -1;
  for (int f = 0; f < 20; ++f) {
    const Person a = grid_person(100 + 5.f * f, 100), b = grid_person(400 - 5.f * f, 100);
    // The detection order flips every frame (as poseparse's does).
    std::vector<Person> people = f % 2 ? std::vector<Person>{b, a} : std::vector<Person>{a, b};
    const auto out = tracker.update(people, f / 30.0);
    ASSERT_EQ(out.size(), 2u);
    const int got_a = out[f % 2 ? 1 : 0].id, got_b = out[f % 2 ? 0 : 1].id;
    EXPECT_FALSE(out[0].predicted);
    EXPECT_EQ(out[0].raw.size(), 18u);
    if (f == 0) {
      id_a = got_a;
      id_b = got_b;
      EXPECT_EQ(id_a, 0);
      EXPECT_EQ(id_b, 1);
    }
    EXPECT_EQ(got_a, id_a) << "frame " << f;
    EXPECT_EQ(got_b, id_b) << "frame " << f;
  }
}

TEST(Tracker, ShortGapKeepsTheIdLongGapAndNewPeopleGetNewIds) {
  TrackerParams p;
  p.max_lost_frames = 10;
  Tracker tracker(coco(), p);
  double t = 0;
  int f = 0;
  auto step = [&](std::vector<Person> people) { return tracker.update(people, (f++) / 30.0); };
  for (int i = 0; i < 10; ++i) step({grid_person(100 + 4.f * f, 100)});
  // Hidden for 6 frames, back where constant velocity puts it.
  for (int i = 0; i < 6; ++i) step({});
  auto out = step({grid_person(100 + 4.f * f, 100)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 0);
  // Gone for longer than max-lost-frames: the same place gives a new id.
  for (int i = 0; i < 12; ++i) step({});
  out = step({grid_person(100 + 4.f * f, 100)});
  EXPECT_EQ(out[0].id, 1);
  // reset() forgets the tracks but not the count.
  tracker.reset();
  EXPECT_EQ(tracker.n_tracks(), 0u);
  out = tracker.update({grid_person(100, 100)}, 10.0);
  EXPECT_EQ(out[0].id, 2);
  (void)t;
}

TEST(Tracker, TentativeTracksAreUntracked) {
  TrackerParams p;
  p.min_hits = 3;
  Tracker tracker(coco(), p);
  std::vector<int> ids;
  for (int f = 0; f < 4; ++f)
    ids.push_back(tracker.update({grid_person(100, 100)}, f / 30.0)[0].id);
  EXPECT_EQ(ids, (std::vector<int>{-1, -1, 0, 0}));
  // A one-frame false detection never takes an id.
  auto out = tracker.update({grid_person(100, 100), grid_person(600, 600)}, 4 / 30.0);
  EXPECT_EQ(out[1].id, -1);
  out = tracker.update({grid_person(100, 100)}, 5 / 30.0);
  out = tracker.update({grid_person(100, 100), grid_person(600, 600)}, 6 / 30.0);
  EXPECT_EQ(out[1].id, -1);
  EXPECT_EQ(tracker.next_id(), 1);
}

TEST(Tracker, PredictsSkippedFramesByConstantVelocity) {
  Tracker tracker(coco());
  for (int f = 0; f < 10; f += 2) tracker.update({grid_person(100 + 6.f * f, 50)}, f / 30.0);
  const auto pred = tracker.predict(9 / 30.0);
  ASSERT_EQ(pred.size(), 1u);
  EXPECT_TRUE(pred[0].predicted);
  EXPECT_EQ(pred[0].id, 0);
  EXPECT_EQ(pred[0].detection, -1);
  EXPECT_TRUE(pred[0].raw.empty());
  // Keypoint 0 moves 6 px a frame: at frame 9 it is at 154.
  ASSERT_TRUE(pred[0].keypoints[0].valid);
  EXPECT_NEAR(pred[0].keypoints[0].x, 154.f, 1.5f);
  EXPECT_NEAR(pred[0].keypoints[0].y, 50.f, 0.5f);
  EXPECT_NEAR(pred[0].bbox_w, 40.f, 0.5f);
}

TEST(OpticalFlow, FollowsAShiftedTexture) {
  // Smoothed noise, shifted by (3, -2) pixels: every keypoint moves by that.
  cv::Mat noise(240, 320, CV_8UC1);
  cv::RNG rng(9);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::Mat from;
  cv::GaussianBlur(noise, from, cv::Size(0, 0), 2.0);
  cv::Mat to = cv::Mat::zeros(from.size(), from.type());
  from(cv::Rect(0, 2, 317, 238)).copyTo(to(cv::Rect(3, 0, 317, 238)));
  std::vector<std::vector<Keypoint>> poses = {{{100, 100, 0.5f, true}, {}, {200, 150, 0.7f, true}},
                                              {{-5, 10, 0.9f, true}}};
  const auto moved = pose::track::follow_keypoints(from, to, poses);
  ASSERT_EQ(moved.size(), 2u);
  ASSERT_TRUE(moved[0][0].valid);
  EXPECT_NEAR(moved[0][0].x, 103.f, 0.2f);
  EXPECT_NEAR(moved[0][0].y, 98.f, 0.2f);
  EXPECT_FLOAT_EQ(moved[0][0].confidence, 0.5f);
  EXPECT_FALSE(moved[0][1].valid);  // missing stays missing
  EXPECT_NEAR(moved[0][2].x, 203.f, 0.2f);
  EXPECT_FALSE(moved[1][0].valid);  // outside the image
  // Images that do not fit give no keypoints, not a crash.
  const auto none = pose::track::follow_keypoints(from, cv::Mat(10, 10, CV_8UC1), poses);
  EXPECT_FALSE(none[0][0].valid);
}

TEST(Tracker, PredictTakesObservedKeypoints) {
  Tracker tracker(coco());
  tracker.update({grid_person(100, 50), grid_person(400, 50)}, 0.0);
  const auto last = tracker.last_detected_poses();
  ASSERT_EQ(last.size(), 2u);
  EXPECT_FLOAT_EQ(last[1][0].x, 400.f);
  // Keypoint 0 of the first person observed elsewhere; the rest from the model.
  std::vector<std::vector<Keypoint>> observed(2, std::vector<Keypoint>(18));
  observed[0][0] = {130.f, 55.f, 0.9f, true};
  const auto out = tracker.predict(1 / 30.0, observed);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FLOAT_EQ(out[0].keypoints[0].x, 130.f);
  EXPECT_NEAR(out[0].keypoints[1].x, 120.f, 0.5f);  // still (velocity 0)
  EXPECT_NEAR(out[1].keypoints[0].x, 400.f, 0.5f);
}

TEST(Tracker, SmoothingCutsJitterKeepsRaw) {
  TrackerParams p;
  p.smooth = true;
  Tracker tracker(coco(), p);
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.f, 2.f);
  double raw_var = 0, out_var = 0;
  for (int f = 0; f < 120; ++f) {
    Person a = grid_person(100, 100);
    for (Keypoint &k : a.keypoints) k.x += noise(rng);
    const auto out = tracker.update({a}, f / 30.0);
    if (f < 30) continue;
    raw_var += std::pow(out[0].raw[4].x - 120.f, 2);
    out_var += std::pow(out[0].keypoints[4].x - 120.f, 2);
  }
  EXPECT_LT(out_var, 0.3 * raw_var);
}

// ---- Appearance ----------------------------------------------------------------

// A 640x360 grey street with each person's box filled in their colour (BGR).
cv::Mat street(const std::vector<std::pair<Person, cv::Scalar>> &people) {
  cv::Mat img(360, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  for (const auto &[p, colour] : people)
    cv::rectangle(img,
                  cv::Rect(static_cast<int>(p.bbox_x), static_cast<int>(p.bbox_y),
                           static_cast<int>(p.bbox_w), static_cast<int>(p.bbox_h)),
                  colour, cv::FILLED);
  return img;
}

const cv::Scalar kRed(30, 30, 200), kBlue(200, 60, 20);

TEST(Appearance, SamePersonSimilarOthersNot) {
  const Person a = grid_person(100, 100), b = grid_person(300, 120);
  const cv::Mat img = street({{a, kRed}, {b, kBlue}});
  const pose::track::Appearance ha = pose::track::person_appearance(img, a);
  const pose::track::Appearance hb = pose::track::person_appearance(img, b);
  ASSERT_FALSE(ha.empty());
  float sum = 0;
  for (float v : ha) sum += v;
  EXPECT_NEAR(sum, 1.f, 1e-4f);
  // The same red person elsewhere on another frame.
  const Person a2 = grid_person(420, 200);
  const cv::Mat img2 = street({{a2, kRed}});
  EXPECT_GT(pose::track::appearance_similarity(ha, pose::track::person_appearance(img2, a2)), 0.9f);
  EXPECT_LT(pose::track::appearance_similarity(ha, hb), 0.3f);
  EXPECT_NEAR(pose::track::appearance_similarity(ha, ha), 1.f, 1e-4f);
  // Unknown: a box under 4x4 pixels, a grey image, an empty histogram.
  Person dot = a;
  dot.bbox_w = dot.bbox_h = 2;
  EXPECT_TRUE(pose::track::person_appearance(img, dot).empty());
  EXPECT_TRUE(pose::track::person_appearance(cv::Mat(360, 640, CV_8UC1), a).empty());
  EXPECT_EQ(pose::track::appearance_similarity(ha, {}), 0.f);
}

// Runs a sequence of frames (people with their colours) through a tracker,
// with appearances or without; the ids per frame.
std::vector<std::vector<int>> track_colours(
    const std::vector<std::vector<std::pair<Person, cv::Scalar>>> &frames, bool appearance,
    TrackerParams p = {}) {
  Tracker tracker(coco(), p);
  std::vector<std::vector<int>> ids;
  for (size_t f = 0; f < frames.size(); ++f) {
    std::vector<Person> people;
    std::vector<pose::track::Appearance> looks;
    const cv::Mat img = street(frames[f]);
    for (const auto &[person, colour] : frames[f]) {
      people.push_back(person);
      looks.push_back(pose::track::person_appearance(img, person));
    }
    const auto out = tracker.update(people, f / 30.0, appearance ? &looks : nullptr);
    ids.emplace_back();
    for (const auto &x : out) ids.back().push_back(x.id);
  }
  return ids;
}

TEST(Appearance, OccludedPersonComesBackWithTheirId) {
  // Walks right for 10 frames, hidden for k frames, back 2 sizes behind where
  // they were last seen (they turned round behind the obstacle): too far from
  // the motion model's prediction for the pose to match, within the
  // re-link gate. A blue bystander stays in view throughout.
  for (int hidden : {5, 20, 60}) {
    std::vector<std::vector<std::pair<Person, cv::Scalar>>> frames;
    const Person bystander = grid_person(500, 200);
    for (int f = 0; f < 10; ++f)
      frames.push_back({{grid_person(100 + 4.f * f, 100), kRed}, {bystander, kBlue}});
    for (int f = 0; f < hidden; ++f) frames.push_back({{bystander, kBlue}});
    for (int f = 0; f < 5; ++f)
      frames.push_back({{grid_person(10 - 4.f * f, 100), kRed}, {bystander, kBlue}});
    const auto with = track_colours(frames, true);
    const auto without = track_colours(frames, false);
    for (size_t f = frames.size() - 5; f < frames.size(); ++f) {
      EXPECT_EQ(with[f][0], with[0][0]) << "hidden " << hidden << " frame " << f;
      EXPECT_EQ(with[f][1], with[0][1]) << "hidden " << hidden << " frame " << f;
    }
    // Without appearance the pose alone cannot tell: a new id (this is what
    // the test exercises).
    EXPECT_NE(without.back()[0], without[0][0]) << "hidden " << hidden;
  }
}

TEST(Appearance, PeopleWhoCrossAndTurnBackKeepTheirIds) {
  // Red walks right, blue left; they meet, blue is hidden behind red for 4
  // frames, and both turn back. The motion model carries each track on
  // through the other person; colours do not let it.
  std::vector<std::vector<std::pair<Person, cv::Scalar>>> frames;
  float xr = 100, xb = 300;
  for (int f = 0; f < 40; ++f) {
    const float v = f < 20 ? 5.f : -5.f;
    xr += v;
    xb -= v;
    std::vector<std::pair<Person, cv::Scalar>> frame;
    frame.push_back({grid_person(xr, 100), kRed});
    if (!(f >= 18 && f < 22)) frame.push_back({grid_person(xb, 100), kBlue});
    frames.push_back(frame);
  }
  const auto ids = track_colours(frames, true);
  ASSERT_EQ(ids[0].size(), 2u);
  for (size_t f = 0; f < frames.size(); ++f) {
    EXPECT_EQ(ids[f][0], ids[0][0]) << "frame " << f;
    if (ids[f].size() > 1) EXPECT_EQ(ids[f][1], ids[0][1]) << "frame " << f;
  }
  // By pose alone the tracks follow the motion through each other: the ids
  // end up swapped or new (what the test exercises).
  const auto blind = track_colours(frames, false);
  EXPECT_FALSE(blind.back()[0] == blind[0][0] && blind.back()[1] == blind[0][1]);
}

TEST(Tracker, RecentTracksArePairedFirst) {
  // A person seen twice at once (a duplicate detection) leaves a second
  // track; when that one is lost and predicted onto the person, the track
  // that had them on the previous frame keeps them.
  auto run = [](bool recent_first) {
    TrackerParams p;
    p.recent_first = recent_first;
    Tracker tracker(coco(), p);
    std::vector<int> ids;
    for (int f = 0; f < 30; ++f) {
      // The network's jitter: 3 px either way.
      const float x = 100 + 2.f * f + (f % 2 ? 3.f : -3.f);
      std::vector<Person> people{grid_person(x, 100)};
      if (f == 5) people.push_back(grid_person(x + 2, 101));  // the duplicate
      ids.push_back(tracker.update(people, f / 30.0)[0].id);
    }
    return ids;
  };
  // On the duplicate's frame either detection may keep the id; after it, the
  // id the person had.
  const std::vector<int> ids = run(true);
  for (size_t f = 0; f < ids.size(); ++f)
    if (f != 5) EXPECT_EQ(ids[f], ids[0]) << "frame " << f;
  const std::vector<int> one_pass = run(false);
  EXPECT_NE(std::set<int>(one_pass.begin() + 6, one_pass.end()).size(), 1u)
      << "one greedy pass: the tracks take the person in turn (what the test exercises)";
}

TEST(Tracker, NewPersonInsideATrackedOneWaitsForAnId) {
  Tracker tracker(coco());
  const Person big = grid_person(100, 100);
  Person fragment = grid_person(110, 130);
  fragment.bbox_w = 20;
  fragment.bbox_h = 40;
  tracker.update({big}, 0.0);
  std::vector<int> frag_ids;
  for (int f = 1; f <= TrackerParams().overlap_min_hits; ++f)
    frag_ids.push_back(tracker.update({big, fragment}, f / 30.0)[1].id);
  // min_hits = 1 for people on their own; overlap_min_hits for this one.
  for (int i = 0; i + 1 < TrackerParams().overlap_min_hits; ++i) EXPECT_EQ(frag_ids[i], -1);
  EXPECT_EQ(frag_ids.back(), 1);
  // Someone alone gets an id at once.
  EXPECT_EQ(tracker.update({big, fragment, grid_person(500, 100)}, 1.0)[2].id, 2);
}

// The synthetic sequences: figures printed for docs/TRACKING.md, and the
// bounds a regression would break.
TEST(Scenes, ClearMotFigures) {
  for (const pose::testing::Scene &scene : pose::testing::standard_scenes()) {
    const auto detections = pose::testing::detect_scene(scene);
    for (int interval : {1, 2, 3}) {
      for (bool smooth : {false, true}) {
        TrackerParams p;
        p.smooth = smooth;
        const pose::testing::MotMetrics m =
            pose::testing::track_and_score(scene, detections, p, interval);
        std::printf(
            "scene %-12s interval %d smooth %d: people %d ids %d truth %d misses %d fp %d "
            "idsw %d frag %d MOTA %.3f keypoint error %.2f px\n",
            scene.name.c_str(), interval, smooth, m.people, m.distinct_ids, m.truth, m.misses,
            m.false_positives, m.id_switches, m.fragmentations, m.mota(), m.keypoint_error);
        const std::string where =
            scene.name + " interval " + std::to_string(interval) + (smooth ? " smoothed" : "");
        EXPECT_EQ(m.id_switches, 0) << where;
        EXPECT_EQ(m.distinct_ids, m.people) << where;
        EXPECT_GE(m.mota(), interval == 1 ? 0.95 : 0.9) << where;
      }
    }
  }
}

}  // namespace
