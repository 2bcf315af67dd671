// Multi-person pose tracking: every person gets an id that stays with them
// from frame to frame, keypoints optionally smoothed (One Euro), and poses
// predicted for frames the network skipped (constant velocity).
//
// Per frame with detections (update()): each track's pose is predicted to the
// frame's time, tracks and detections are paired greedily by descending
// similarity (OKS of the keypoints both have, the boxes' IoU when they share
// fewer than two), pairs below min_similarity are refused. A paired track
// takes the detection's keypoints; an unpaired detection starts a new track;
// a track unpaired for more than max_lost_frames frames is dropped, so a
// person hidden for a moment comes back with their id if they reappear near
// where their motion said they would be. Ids count up from 0 and are never
// given twice by one Tracker (reset() forgets the tracks, not the count).
// Greedy rather than Hungarian assignment: with OKS, the pairs of one person
// score far above any cross pairing, so the greedy order is the optimal one in
// practice, and it is simpler and O(n^2 log n).
//
// Plain C++ (Eigen for the motion model), no GStreamer: posetrack is the glue.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pose/models.h"
#include "pose/parse/parse.h"
#include "pose/track/appearance.h"
#include "pose/track/motion.h"
#include "pose/track/one_euro.h"

namespace pose::track {

struct TrackerParams {
  // Pairs less similar than this (OKS or IoU, 0..1) are never the same person.
  float min_similarity = 0.2f;
  // Frames (calls of update() or predict()) a track may go unmatched before
  // it is dropped; within them it can be re-identified.
  int max_lost_frames = 150;
  // Matched frames before a track gets an id; until then its person has id -1
  // (1 = an id at once).
  int min_hits = 1;
  // A new person whose box lies more than this share of its area inside the
  // box of a person a track has on the same frame (a fragment or a
  // duplicate of them, or someone half hidden behind them) needs
  // overlap_min_hits matched frames before an id; > 1 = off.
  float max_new_overlap = 0.1f;
  int overlap_min_hits = 5;
  // Tracks matched on the previous update are paired before the lost ones,
  // those with an id before tentative ones (DeepSORT's matching cascade);
  // false: one greedy pass over all.
  bool recent_first = true;
  // Re-linking by appearance (update() given appearances): a detection that
  // no track took by pose goes to an unmatched track with an id whose colour
  // histogram is at least this similar (Bhattacharyya coefficient, 0..1; > 1
  // = off), when its box centre is within relink_distance sizes of the
  // track's last box centre plus relink_speed sizes per second unseen, and
  // its size is within a factor relink_size of the track's.
  float min_appearance = 0.6f;
  float relink_distance = 3.0f;
  float relink_speed = 2.0f;
  float relink_size = 1.5f;
  // A pose pair whose histograms are less similar than this is refused (a
  // neighbour's detection taking a track whose person was missed); 0 = off.
  float min_pair_appearance = 0.6f;
  // Weight of a new match's histogram in the track's (a running mean).
  float appearance_rate = 0.3f;
  // Keypoint smoothing (One Euro). Off: the output keypoints are the
  // detections'.
  bool smooth = false;
  // min_cutoff 1 Hz, beta 3 per (size / s): measured, docs/TRACKING.md.
  OneEuroParams smoothing{1.0f, 3.0f, 1.0f};
  // Motion noise relative to the person's size (the square root of the box
  // area): measurement in sizes, acceleration in sizes / s^2, the velocity
  // of a new person in sizes / s (walking is about 1.5). The prediction's
  // uncertainty widens the similarity, so a fast newcomer or a person lost
  // for a while is still found.
  float measurement_noise = 0.1f;
  float acceleration_noise = 3.0f;
  float initial_velocity_noise = 2.0f;
  // Predicted keypoints move with w * their own velocity + (1 - w) * the
  // body's (the mean of its keypoints').
  float keypoint_velocity_weight = 0.0f;
  // Lost tracks and missing keypoints are extrapolated at most this long
  // (seconds); a keypoint unseen for longer is left out of predictions.
  double max_extrapolation = 0.5;

  // Empty if valid, else which value is wrong.
  std::string validate() const;
};

// One person of a frame as the tracker returns it.
struct TrackedPerson {
  int id = -1;             // -1 while the track is tentative (min_hits)
  bool predicted = false;  // true: from the motion model, no detection
  int detection = -1;      // index into update()'s people, -1 if predicted
  float score = 0;
  std::vector<Keypoint> keypoints;  // smoothed if smoothing is on
  std::vector<Keypoint> raw;        // the detection's keypoints (empty if predicted)
  float bbox_x = 0, bbox_y = 0, bbox_w = 0, bbox_h = 0;  // of `keypoints`
};

// Per-keypoint OKS constants (COCO's sigmas, matched by part name; 0.07 for
// parts COCO has no value for). The neck takes the shoulders' value.
std::vector<float> oks_sigmas(const ModelDef &model);

// Object keypoint similarity of two poses over the keypoints valid in both,
// with area `area` (pixels^2); `common` gets how many keypoints were compared.
// `extra_variance` (optional, one per keypoint, pixels^2) widens each
// keypoint's Gaussian by the uncertainty of a predicted position:
// exp(-d^2 / (2 (area k^2 + extra))), COCO's k = 2 sigma.
float object_keypoint_similarity(const std::vector<Keypoint> &a, const std::vector<Keypoint> &b,
                                 const std::vector<float> &sigmas, float area, int *common,
                                 const std::vector<float> *extra_variance = nullptr);

class Tracker {
 public:
  // Ids start at first_id (a caller that must replace its tracker, e.g. for
  // a new layout, passes the old one's next_id() so ids stay unique).
  Tracker(std::vector<float> sigmas, TrackerParams params, int first_id = 0);
  explicit Tracker(const ModelDef &model, TrackerParams params = {})
      : Tracker(oks_sigmas(model), params) {}

  // A frame the network ran on, at time t (seconds). Returns one entry per
  // person of `people`, in their order.
  // appearances (optional): one per person (person_appearance(); empty
  // where unknown), for re-linking a lost track by appearance.
  std::vector<TrackedPerson> update(const std::vector<Person> &people, double t,
                                    const std::vector<Appearance> *appearances = nullptr);
  // A frame without detections: the pose of every track that was matched on
  // the last update(), at time t, marked predicted. Tracks that are lost are
  // not shown.
  std::vector<TrackedPerson> predict(double t);
  // The same with positions measured otherwise (optical flow): observed[i]
  // is the pose of the i-th track predict() returns, i.e. the i-th of
  // last_detected_poses() moved to time t; its invalid keypoints are
  // predicted by the motion model. A size mismatch ignores `observed`.
  std::vector<TrackedPerson> predict(double t, const std::vector<std::vector<Keypoint>> &observed);
  // The detected keypoints, on the last update(), of the tracks predict()
  // returns, in its order.
  std::vector<std::vector<Keypoint>> last_detected_poses() const;
  // A frame that is neither tracked nor predicted: counts for max_lost_frames.
  void skip() { ++frame_; }
  // Forgets every track (after a seek or a format change); ids keep counting.
  void reset();

  void set_params(const TrackerParams &params) { params_ = params; }
  const TrackerParams &params() const { return params_; }
  size_t n_tracks() const { return tracks_.size(); }
  int next_id() const { return next_id_; }

 private:
  struct KeypointTrack {
    KeypointMotion motion;
    OneEuroFilter2d smoother;
    double last_seen = -1;      // time of its last measurement, -1 never
    double last_smoothed = -1;  // time of its last smoothed output
    float confidence = 0;
  };
  struct Track {
    int id = -1;
    int hits = 0;
    int needed_hits = 1;  // matched frames before it gets an id
    int64_t last_matched_frame = 0;
    double last_matched_time = 0;
    float size = 1;  // sqrt of the box area at the last match, pixels
    float score = 0;
    float box[4] = {0, 0, 0, 0};
    std::vector<KeypointTrack> keypoints;
    std::vector<Keypoint> last_detection;  // the keypoints of its last match
    Appearance appearance;                 // running mean of its matches' histograms
  };

  std::vector<Keypoint> predicted_pose(const Track &track, double t,
                                       std::vector<float> *variance = nullptr) const;
  float similarity(const Track &track, const std::vector<Keypoint> &predicted,
                   const std::vector<float> &variance, const Person &person) const;
  void start_track(Track &track, const Person &person, double t);
  void apply_detection(Track &track, const Person &person, double t);
  void update_appearance(Track &track, const Appearance &seen) const;
  bool within_relink_gate(const Track &track, const Person &person, double t) const;
  TrackedPerson output(Track &track, std::vector<Keypoint> keypoints, double t, bool predicted);
  MotionNoise noise_for(const Track &track) const;

  std::vector<float> sigmas_;
  TrackerParams params_;
  std::vector<Track> tracks_;
  int next_id_ = 0;
  int64_t frame_ = 0;               // calls of update() and predict()
  int64_t last_update_frame_ = -1;  // frame_ of the last update()
};

}  // namespace pose::track
