// The COCO keypoint metric on hand-made cases whose AP and AR follow from
// pycocotools' definition by hand (each case says how).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "coco_eval.h"
#include "coco_mapping.h"

using namespace pose::eval;

namespace {

// A standing person inside a box at (x, y) of size w x h: 17 keypoints spread
// over the box, all labelled (v = 2).
std::vector<double> person_keypoints(double x, double y, double w, double h) {
  std::vector<double> kp;
  for (int k = 0; k < kCocoKeypoints; ++k) {
    kp.push_back(x + w * (0.2 + 0.6 * ((k * 7) % 17) / 16.0));
    kp.push_back(y + h * (0.05 + 0.9 * k / 16.0));
    kp.push_back(2);
  }
  return kp;
}

struct Builder {
  Dataset ds;
  int64_t next_ann = 100;
  Builder() { ds.categories.push_back({1, "person"}); }
  void image(int64_t id) { ds.images.push_back({id, std::to_string(id) + ".jpg", 640, 480}); }
  // A person GT with all keypoints labelled; returns its keypoints.
  const GtAnnotation &person(int64_t image_id, double x, double y, double w, double h) {
    GtAnnotation a;
    a.id = next_ann++;
    a.image_id = image_id;
    a.category_id = 1;
    a.keypoints = person_keypoints(x, y, w, h);
    a.num_keypoints = kCocoKeypoints;
    a.bbox = {x, y, w, h};
    a.area = w * h * 0.5;
    ds.annotations.push_back(a);
    return ds.annotations.back();
  }
  void crowd(int64_t image_id, double x, double y, double w, double h) {
    GtAnnotation a;
    a.id = next_ann++;
    a.image_id = image_id;
    a.category_id = 1;
    a.iscrowd = true;
    a.keypoints.assign(3 * kCocoKeypoints, 0.0);
    a.num_keypoints = 0;
    a.bbox = {x, y, w, h};
    a.area = w * h;
    ds.annotations.push_back(a);
  }
};

// A detection that reproduces a GT exactly (keypoint score 1).
Detection exact(const GtAnnotation &gt, double score) {
  Detection d;
  d.image_id = gt.image_id;
  d.keypoints = gt.keypoints;
  for (int k = 0; k < kCocoKeypoints; ++k) d.keypoints[3 * k + 2] = 1.0;
  d.score = score;
  return d;
}

Detection at(int64_t image_id, double x, double y, double w, double h, double score) {
  Detection d;
  d.image_id = image_id;
  d.keypoints = person_keypoints(x, y, w, h);
  d.score = score;
  return d;
}

EvalResult run(const Dataset &ds, const std::vector<Detection> &dets) {
  auto r = evaluate(ds, dets);
  EXPECT_TRUE(r.ok()) << r.error();
  return r.ok() ? r.take() : EvalResult{};
}

// Two large people on image 1, two medium people on image 2, nothing on 3.
Builder four_people() {
  Builder b;
  b.image(1);
  b.image(2);
  b.image(3);
  b.person(1, 10, 10, 150, 300);   // area 22500: large
  b.person(1, 300, 20, 140, 280);  // area 19600: large
  b.person(2, 50, 50, 60, 100);    // area 3000: medium
  b.person(2, 200, 60, 50, 120);   // area 3000: medium
  return b;
}

}  // namespace

TEST(CocoEvalParams, MatchPycocotools) {
  EvalParams p = EvalParams::coco_keypoints();
  ASSERT_EQ(p.iou_thresholds.size(), 10u);
  EXPECT_EQ(p.iou_thresholds[0], 0.5);
  EXPECT_EQ(p.iou_thresholds[5], 0.75);  // summarize() finds it by equality
  EXPECT_EQ(p.iou_thresholds[9], 0.95);
  ASSERT_EQ(p.recall_thresholds.size(), 101u);
  EXPECT_EQ(p.recall_thresholds[75], 0.75);
  EXPECT_EQ(p.recall_thresholds[100], 1.0);
  EXPECT_EQ(p.max_dets, 20);
  ASSERT_EQ(p.area_ranges.size(), 3u);
  EXPECT_EQ(p.area_ranges[1].lo, 1024.0);
  EXPECT_EQ(p.area_ranges[1].hi, 9216.0);
  EXPECT_DOUBLE_EQ(p.sigmas[0], 0.026);
  EXPECT_DOUBLE_EQ(p.sigmas[5], 0.079);
  EXPECT_DOUBLE_EQ(p.sigmas[16], 0.089);
}

TEST(CocoOks, PerKeypointGaussian) {
  Builder b;
  b.image(1);
  GtAnnotation gt = b.person(1, 0, 0, 100, 200);
  gt.area = 10000;
  std::vector<double> d = gt.keypoints;
  EXPECT_EQ(compute_oks(d, gt, EvalParams::coco_keypoints().sigmas), 1.0);
  // Move the left shoulder (sigma .079) by 5 px; the others stay exact.
  d[3 * 5] += 3;
  d[3 * 5 + 1] += 4;
  const double var = (2 * 0.079) * (2 * 0.079);
  const double e = 25.0 / var / 10000 / 2;
  EXPECT_NEAR(compute_oks(d, gt, EvalParams::coco_keypoints().sigmas), (16 + std::exp(-e)) / 17,
              1e-15);
  // Unlabelled GT keypoints do not count: drop the shoulder label.
  gt.keypoints[3 * 5 + 2] = 0;
  EXPECT_EQ(compute_oks(d, gt, EvalParams::coco_keypoints().sigmas), 1.0);
}

TEST(CocoOks, ZeroKeypointGtUsesDoubledBox) {
  GtAnnotation gt;
  gt.keypoints.assign(3 * kCocoKeypoints, 0.0);
  gt.bbox = {100, 100, 50, 40};  // doubled box: x 50..200, y 60..180
  gt.area = 1000;
  std::vector<double> inside(3 * kCocoKeypoints, 0.0);
  for (int k = 0; k < kCocoKeypoints; ++k) {
    inside[3 * k] = 60 + k;
    inside[3 * k + 1] = 170;
  }
  const auto sigmas = EvalParams::coco_keypoints().sigmas;
  EXPECT_EQ(compute_oks(inside, gt, sigmas), 1.0);
  // Every keypoint 10 px right of the doubled box.
  std::vector<double> right = inside;
  double expect = 0;
  for (int k = 0; k < kCocoKeypoints; ++k) {
    right[3 * k] = 210;
    const double var = (2 * sigmas[k]) * (2 * sigmas[k]);
    expect += std::exp(-(100.0 / var / 1000 / 2));
  }
  EXPECT_NEAR(compute_oks(right, gt, sigmas), expect / 17, 1e-15);
}

TEST(CocoEval, PerfectResultsGiveOneExactly) {
  Builder b = four_people();
  std::vector<Detection> dets;
  double s = 0.9;
  for (const GtAnnotation &gt : b.ds.annotations) dets.push_back(exact(gt, s -= 0.1));
  EvalResult r = run(b.ds, dets);
  for (int i = 0; i < kNumStats; ++i) EXPECT_EQ(r.stats[i], 1.0) << "stat " << i;
  EXPECT_EQ(r.num_scored_gt, 4);
  EXPECT_EQ(r.num_detections, 4);
}

TEST(CocoEval, NoResultsGiveZero) {
  Builder b = four_people();
  EvalResult r = run(b.ds, {});
  for (int i = 0; i < kNumStats; ++i) EXPECT_EQ(r.stats[i], 0.0) << "stat " << i;
}

TEST(CocoEval, MissedPersonCapsRecall) {
  // 3 of 4 people found exactly: recall reaches 0.75 with precision 1, so the
  // recall thresholds 0.00..0.75 (76 of 101) give 1 and the rest 0.
  Builder b = four_people();
  std::vector<Detection> dets;
  for (int i = 0; i < 3; ++i) dets.push_back(exact(b.ds.annotations[i], 0.9 - 0.1 * i));
  EvalResult r = run(b.ds, dets);
  EXPECT_NEAR(r.stats[kAP], 76.0 / 101.0, 1e-12);
  EXPECT_NEAR(r.stats[kAP50], 76.0 / 101.0, 1e-12);
  EXPECT_EQ(r.stats[kAR], 0.75);
  // Both large people were found; one of the two medium ones was missed.
  EXPECT_EQ(r.stats[kAPl], 1.0);
  EXPECT_EQ(r.stats[kARl], 1.0);
  EXPECT_NEAR(r.stats[kAPm], 51.0 / 101.0, 1e-12);
  EXPECT_EQ(r.stats[kARm], 0.5);
}

TEST(CocoEval, FalsePositiveOnEmptyImage) {
  Builder b = four_people();
  std::vector<Detection> dets;
  for (int i = 0; i < 4; ++i) dets.push_back(exact(b.ds.annotations[i], 0.8 - 0.1 * i));
  // Ranked first, the false positive on image 3 costs precision everywhere:
  // after it the running precision is 1/2, 2/3, 3/4, 4/5 at recall .25 .. 1;
  // the interpolated precision (max to the right) is 4/5 at every threshold.
  std::vector<Detection> high = dets;
  high.push_back(at(3, 100, 100, 100, 200, 0.95));
  EvalResult r = run(b.ds, high);
  EXPECT_NEAR(r.stats[kAP], 0.8, 1e-12);
  EXPECT_EQ(r.stats[kAR], 1.0);
  // Ranked last, it comes after full recall and costs nothing.
  std::vector<Detection> low = dets;
  low.push_back(at(3, 100, 100, 100, 200, 0.05));
  EXPECT_EQ(run(b.ds, low).stats[kAP], 1.0);
  // Ranked between the 2nd and 3rd hit: precision 1, 1, 2/3, 3/4, 4/5 at
  // recall .25, .5, .5, .75, 1; the envelope is 1 up to recall .5 (51
  // thresholds) and 4/5 above (50).
  std::vector<Detection> mid = dets;
  mid.push_back(at(3, 100, 100, 100, 200, 0.65));
  EXPECT_NEAR(run(b.ds, mid).stats[kAP], (51 * 1.0 + 50 * 0.8) / 101, 1e-12);
}

TEST(CocoEval, CrowdRegionAbsorbsDetections) {
  Builder b = four_people();
  b.image(4);
  b.crowd(4, 300, 100, 200, 200);  // doubled box: 100..700 x -100..500
  std::vector<Detection> dets;
  for (int i = 0; i < 4; ++i) dets.push_back(exact(b.ds.annotations[i], 0.8 - 0.1 * i));
  // Two detections inside the crowd region, ranked first: both match the crowd
  // (crowd GT can match many), are ignored, and AP stays 1.
  dets.push_back(at(4, 320, 120, 80, 150, 0.99));
  dets.push_back(at(4, 400, 150, 80, 150, 0.98));
  EvalResult r = run(b.ds, dets);
  EXPECT_EQ(r.stats[kAP], 1.0);
  EXPECT_EQ(r.num_scored_gt, 4);  // the crowd region is not a person to find
  // The same region as an ordinary (empty, non-crowd) image: two false
  // positives first, then 4 hits: precision 1/3, 2/4, 3/5, 4/6 -> 2/3 everywhere.
  Builder plain = four_people();
  plain.image(4);
  EXPECT_NEAR(run(plain.ds, dets).stats[kAP], 2.0 / 3.0, 1e-12);
  // A detection outside the doubled box of the crowd region is a false positive.
  std::vector<Detection> far = dets;
  far.resize(4);
  far.push_back(at(4, 10, 10, 50, 40, 0.99));  // x 20..40: left of 100
  // 1 FP then 4 hits: precision 0, 1/2, 2/3, 3/4, 4/5 -> 4/5 everywhere.
  EXPECT_NEAR(run(b.ds, far).stats[kAP], 0.8, 1e-12);
}

TEST(CocoEval, ZeroKeypointGtIsIgnored) {
  // A non-crowd person with no labelled keypoint is ignored as well; a
  // detection on it (inside its doubled box) is ignored, not a false positive.
  Builder b = four_people();
  GtAnnotation a;
  a.id = 999;
  a.image_id = 3;
  a.category_id = 1;
  a.keypoints.assign(3 * kCocoKeypoints, 0.0);
  a.bbox = {100, 100, 60, 120};
  a.area = 4000;
  b.ds.annotations.push_back(a);
  std::vector<Detection> dets;
  for (int i = 0; i < 4; ++i) dets.push_back(exact(b.ds.annotations[i], 0.8 - 0.1 * i));
  dets.push_back(at(3, 110, 110, 50, 100, 0.99));
  EvalResult r = run(b.ds, dets);
  EXPECT_EQ(r.stats[kAP], 1.0);
  EXPECT_EQ(r.num_scored_gt, 4);
}

TEST(CocoEval, OksThresholdsSplitAp) {
  // Each detection's OKS is 0.72 against its GT: a hit at .50 .. .70 (5 of
  // the 10 thresholds), a miss above, so AP = 0.5, AP50 = 1, AP75 = 0.
  Builder b = four_people();
  const auto sigmas = EvalParams::coco_keypoints().sigmas;
  std::vector<Detection> dets;
  for (int i = 0; i < 4; ++i) {
    const GtAnnotation &gt = b.ds.annotations[i];
    Detection d = exact(gt, 0.9 - 0.1 * i);
    // Same shift for every keypoint in units of its own sigma: exp(-e) = .72.
    for (int k = 0; k < kCocoKeypoints; ++k) {
      const double var = (2 * sigmas[k]) * (2 * sigmas[k]);
      d.keypoints[3 * k] += std::sqrt(-std::log(0.72) * 2 * gt.area * var);
    }
    ASSERT_NEAR(compute_oks(d.keypoints, gt, sigmas), 0.72, 1e-9);
    dets.push_back(d);
  }
  EvalResult r = run(b.ds, dets);
  EXPECT_EQ(r.stats[kAP], 0.5);
  EXPECT_EQ(r.stats[kAP50], 1.0);
  EXPECT_EQ(r.stats[kAP75], 0.0);
  EXPECT_EQ(r.stats[kAR], 0.5);
  EXPECT_EQ(r.stats[kAR50], 1.0);
  EXPECT_EQ(r.stats[kAR75], 0.0);
}

TEST(CocoEval, MaxDetsKeepsTheTwentyBest) {
  Builder b;
  b.image(1);
  b.person(1, 10, 10, 100, 200);
  b.person(1, 300, 10, 100, 200);
  std::vector<Detection> dets;
  dets.push_back(exact(b.ds.annotations[0], 0.10));  // ranked 21st
  dets.push_back(exact(b.ds.annotations[1], 0.99));
  for (int i = 0; i < 19; ++i) dets.push_back(at(1, 500, 300, 30, 30, 0.5 + 0.01 * i));
  EvalResult r = run(b.ds, dets);
  // One hit first (precision 1 at recall .5), the other GT is never reached.
  EXPECT_NEAR(r.stats[kAP], 51.0 / 101.0, 1e-12);
  EXPECT_EQ(r.stats[kAR], 0.5);
  EXPECT_EQ(r.num_detections, 20);
}

TEST(CocoEval, TiesKeepResultOrder) {
  // Equal scores: stable sorts (numpy's mergesort) keep the results' order
  // within an image, and the image order (sorted ids) across images.
  Builder b = four_people();
  std::vector<Detection> hits;
  for (int i = 0; i < 4; ++i) hits.push_back(exact(b.ds.annotations[i], 0.5));
  const Detection fp = at(2, 480, 300, 60, 60, 0.5);
  // Image 2 listed FP, hit, hit: overall order hit hit FP hit hit:
  // precision 1, 1, 2/3, 3/4, 4/5 -> envelope 1 up to recall .5, then 4/5.
  std::vector<Detection> fp_first = {hits[0], hits[1], fp, hits[2], hits[3]};
  EXPECT_NEAR(run(b.ds, fp_first).stats[kAP], (51 + 50 * 0.8) / 101, 1e-12);
  // Image 2 listed hit, hit, FP: the FP comes after full recall.
  std::vector<Detection> fp_last = hits;
  fp_last.push_back(fp);
  EXPECT_EQ(run(b.ds, fp_last).stats[kAP], 1.0);
  // Across images the image id decides: an FP on image 3 listed first still
  // ranks after the hits on images 1 and 2.
  std::vector<Detection> other_image = {at(3, 480, 300, 60, 60, 0.5)};
  other_image.insert(other_image.end(), hits.begin(), hits.end());
  EXPECT_EQ(run(b.ds, other_image).stats[kAP], 1.0);
}

TEST(CocoEval, AreaRangesAndMissingEntries) {
  // Only large GT: medium AP/AR are -1 (no entry), as pycocotools prints.
  Builder b;
  b.image(1);
  b.person(1, 10, 10, 150, 300);
  b.person(1, 300, 10, 150, 300);
  std::vector<Detection> dets = {exact(b.ds.annotations[0], 0.9), exact(b.ds.annotations[1], 0.8)};
  EvalResult r = run(b.ds, dets);
  EXPECT_EQ(r.stats[kAP], 1.0);
  EXPECT_EQ(r.stats[kAPm], -1.0);
  EXPECT_EQ(r.stats[kARm], -1.0);
  EXPECT_EQ(r.stats[kAPl], 1.0);
  // An unmatched detection whose keypoint box is large counts as a false
  // positive for "large" and is ignored for "medium" (no medium GT anyway);
  // one with a medium box (30 x 50.4 = 1512) is ignored for "large".
  std::vector<Detection> with_medium_fp = dets;
  with_medium_fp.insert(with_medium_fp.begin(), at(1, 500, 350, 50, 56, 0.99));
  EvalResult m = run(b.ds, with_medium_fp);
  EXPECT_EQ(m.stats[kAPl], 1.0);
  EXPECT_NEAR(m.stats[kAP], 2.0 / 3.0, 1e-12);
}

TEST(CocoEval, PlaceholderKeypointsInflateTheAreaOnly) {
  // A detection with most keypoints missing (0,0,0) still matches its GT by
  // OKS on the keypoints it has, but its area (box of all keypoints, the 0,0
  // placeholders included) becomes large: unmatched it is a "large" FP.
  Builder b;
  b.image(1);
  b.person(1, 300, 200, 40, 60);  // area 1200: medium
  b.person(1, 100, 200, 40, 60);
  Detection partial = exact(b.ds.annotations[0], 0.9);
  for (int k = 5; k < kCocoKeypoints; ++k)
    for (int c = 0; c < 3; ++c) partial.keypoints[3 * k + c] = 0;
  Detection other = exact(b.ds.annotations[1], 0.8);
  EvalResult r = run(b.ds, {partial, other});
  // OKS of `partial`: 5 exact keypoints of 17 -> far below .5 once the 12
  // zeros are scored against the GT: it is a miss; no placeholder magic.
  const auto sigmas = EvalParams::coco_keypoints().sigmas;
  EXPECT_LT(compute_oks(partial.keypoints, b.ds.annotations[0], sigmas), 0.5);
  // As a false positive ranked first, with area about 329 x 217 > 96^2: it counts
  // for all and large, is ignored for medium.
  EXPECT_NEAR(r.stats[kAPm], 51.0 / 101.0, 1e-12);
  EXPECT_NEAR(r.stats[kAP], 51.0 / 101.0 * 0.5, 1e-12);
}

TEST(CocoEval, MultipleCategoriesAverage) {
  Builder b = four_people();
  b.ds.categories.push_back({2, "robot"});
  GtAnnotation robot = b.ds.annotations[0];
  robot.id = 555;
  robot.category_id = 2;
  b.ds.annotations.push_back(robot);
  b.ds.annotations.push_back(robot);
  b.ds.annotations.back().id = 556;
  b.ds.annotations.back().keypoints = person_keypoints(300, 20, 140, 280);
  std::vector<Detection> dets;
  for (int i = 0; i < 4; ++i) dets.push_back(exact(b.ds.annotations[i], 0.9));
  // Category 2: nothing found: AP 0; the mean over categories is 0.5.
  EvalResult r = run(b.ds, dets);
  EXPECT_EQ(r.stats[kAP], 0.5);
  EXPECT_EQ(r.category_ids.size(), 2u);
}

TEST(CocoEval, ErrorsAreValues) {
  Builder b = four_people();
  Detection unknown = exact(b.ds.annotations[0], 0.5);
  unknown.image_id = 424242;
  auto r = evaluate(b.ds, {unknown});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("424242"), std::string::npos) << r.error();
  Detection short_kp = exact(b.ds.annotations[0], 0.5);
  short_kp.keypoints.resize(18 * 3 - 3 * 2);
  r = evaluate(b.ds, {short_kp});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("keypoints"), std::string::npos) << r.error();
}

TEST(CocoJson, ParsesDatasetAndResults) {
  const char *gt = R"({"images": [{"id": 7, "file_name": "a.jpg", "width": 64, "height": 48}],
    "categories": [{"id": 1, "name": "person"}],
    "annotations": [{"id": 3, "image_id": 7, "category_id": 1, "iscrowd": 0, "area": 1500.5,
      "num_keypoints": 1, "bbox": [1, 2, 30, 40],
      "keypoints": [10, 20, 2, 0,0,0, 0,0,0, 0,0,0, 0,0,0, 0,0,0, 0,0,0, 0,0,0, 0,0,0,
                    0,0,0, 0,0,0, 0,0,0, 0,0,0, 0,0,0, 0,0,0, 0,0,0, 0,0,0]}]})";
  auto ds = parse_dataset_json(gt);
  ASSERT_TRUE(ds.ok()) << ds.error();
  ASSERT_EQ(ds.value().annotations.size(), 1u);
  EXPECT_EQ(ds.value().annotations[0].area, 1500.5);
  EXPECT_EQ(ds.value().annotations[0].keypoints[1], 20.0);
  ASSERT_NE(ds.value().find_image(7), nullptr);
  EXPECT_EQ(ds.value().find_image(7)->file_name, "a.jpg");

  std::vector<Detection> dets(1);
  dets[0].image_id = 7;
  dets[0].keypoints.assign(3 * kCocoKeypoints, 0.0);
  dets[0].keypoints[0] = 10.123456789012345;
  dets[0].keypoints[1] = 1.0 / 3.0;
  dets[0].keypoints[2] = 0.7f;  // a float widened to double survives exactly
  dets[0].score = 0.1 + 0.2;
  auto back = parse_results_json(results_to_json(dets));
  ASSERT_TRUE(back.ok()) << back.error();
  ASSERT_EQ(back.value().size(), 1u);
  EXPECT_EQ(back.value()[0].keypoints, dets[0].keypoints);
  EXPECT_EQ(back.value()[0].score, dets[0].score);
  EXPECT_EQ(back.value()[0].category_id, 1);

  auto r = evaluate(ds.value(), back.value());
  ASSERT_TRUE(r.ok()) << r.error();
  // Keypoint 0 is at (10.12, 0.33) against (10, 20): OKS tiny: AP 0.
  EXPECT_EQ(r.value().stats[kAP], 0.0);
}

TEST(CocoJson, MalformedInputIsAnError) {
  auto a = parse_dataset_json("{\"images\": [");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().find("malformed JSON"), std::string::npos) << a.error();
  a = parse_dataset_json(R"({"images": [], "categories": []})");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().find("annotations"), std::string::npos) << a.error();
  a = parse_dataset_json(R"({"images": [{"id": 1}], "categories": [{"id": 1}],
      "annotations": [{"id": 1, "image_id": 1, "category_id": 1, "iscrowd": 0,
      "num_keypoints": 0, "bbox": [0, 0, 1, 1], "keypoints": []}]})");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().find("\"area\""), std::string::npos) << a.error();
  auto d = parse_results_json(R"([{"image_id": 1, "category_id": 1, "score": "high",
      "keypoints": [1, 2, 3]}])");
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().find("results[0]: \"score\""), std::string::npos) << d.error();
  d = parse_results_json(R"({"image_id": 1})");
  ASSERT_FALSE(d.ok());
  auto missing = load_dataset("/nonexistent/annotations.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("/nonexistent/annotations.json"), std::string::npos);
}

TEST(CocoSummary, PycocotoolsFormat) {
  Builder b = four_people();
  std::vector<Detection> dets;
  for (int i = 0; i < 3; ++i) dets.push_back(exact(b.ds.annotations[i], 0.9 - 0.1 * i));
  std::string s = format_summary(run(b.ds, dets));
  EXPECT_EQ(s.substr(0, s.find('\n')),
            " Average Precision  (AP) @[ IoU=0.50:0.95 | area=   all | maxDets= 20 ] = 0.752");
  EXPECT_NE(
      s.find(" Average Precision  (AP) @[ IoU=0.50      | area=   all | maxDets= 20 ] = 0.752\n"),
      std::string::npos)
      << s;
  EXPECT_NE(
      s.find(" Average Recall     (AR) @[ IoU=0.50:0.95 | area= large | maxDets= 20 ] = 1.000\n"),
      std::string::npos)
      << s;
  EXPECT_NE(
      s.find(" Average Recall     (AR) @[ IoU=0.50:0.95 | area=medium | maxDets= 20 ] = 0.500\n"),
      std::string::npos)
      << s;
}

TEST(CocoMapping, Coco18ToCoco17) {
  auto map = coco17_from_model(pose::model_def(pose::ModelType::kCoco18));
  std::array<int, kCocoKeypoints> expect = {0, 15, 14, 17, 16, 5, 2,  6, 3,
                                            7, 4,  11, 8,  12, 9, 13, 10};
  EXPECT_EQ(map, expect);
  auto body25 = coco17_from_model(pose::model_def(pose::ModelType::kBody25));
  std::array<int, kCocoKeypoints> expect25 = {0, 16, 15, 18, 17, 5,  2,  6, 3,
                                              7, 4,  12, 9,  13, 10, 14, 11};
  EXPECT_EQ(body25, expect25);
  auto mpi = coco17_from_model(pose::model_def(pose::ModelType::kMpi15));
  std::array<int, kCocoKeypoints> expect_mpi = {-1, -1, -1, -1, -1, 5, 2,  6, 3,
                                                7,  4,  11, 8,  12, 9, 13, 10};
  EXPECT_EQ(mpi, expect_mpi);
}
