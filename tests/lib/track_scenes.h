// Synthetic sequences for the tracker: people of the field renderer moving on
// the network grid (walking, crossing, occluded, entering and leaving), with
// known ids, run through parse() and a pose::track::Tracker, and scored with
// the CLEAR MOT counts (Bernardin and Stiefelhagen 2008): misses, false
// positives, id switches, fragmentations and MOTA.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "field_renderer.h"
#include "pose/parse/parse.h"
#include "pose/track/tracker.h"

namespace pose::testing {

struct ScenePerson {
  int id = 0;
  float x0 = 0, y0 = 0;  // box corner at frame 0, cells
  float vx = 0, vy = 0;  // cells per frame
  float scale = 1.2f;
  int first_frame = 0, last_frame = 1 << 30;  // present in [first, last]
  std::vector<std::pair<int, int>> hidden;    // [from, to] frames not rendered (occluded)
};

struct Scene {
  std::string name;
  int frames = 0;
  double fps = 30;
  float jitter = 0.15f;  // per-frame keypoint noise, cells (a network's)
  FieldOptions fields{96, 46};
  std::vector<ScenePerson> people;
};

// walking, crossing, occlusion, enter_leave.
std::vector<Scene> standard_scenes();

// The truth of frame f: ids and keypoints in frame pixels (cells * 8).
struct TruthFrame {
  std::vector<int> ids;
  std::vector<std::vector<Keypoint>> keypoints;
};
constexpr float kCellPixels = 8.f;
TruthFrame truth_at(const Scene &scene, int frame);  // noiseless

// parse() of every frame, in frame pixels.
std::vector<std::vector<Person>> detect_scene(const Scene &scene, unsigned seed = 7);

struct MotMetrics {
  int truth = 0;  // ground-truth person-frames
  int misses = 0, false_positives = 0, id_switches = 0, fragmentations = 0;
  int distinct_ids = 0;       // tracker ids seen
  int people = 0;             // distinct truth ids
  double keypoint_error = 0;  // mean distance of matched keypoints to the truth, pixels
  double mota() const {
    return truth > 0 ? 1.0 - static_cast<double>(misses + false_positives + id_switches) / truth
                     : 0;
  }
};

// Runs the tracker over the detections (with `interval` > 1 only every
// interval-th frame's detections are given, the others predicted) and
// scores its output against the truth: a person and an output pose are the
// same when their OKS is at least 0.5.
MotMetrics track_and_score(const Scene &scene, const std::vector<std::vector<Person>> &detections,
                           const track::TrackerParams &params, int interval = 1);

}  // namespace pose::testing
