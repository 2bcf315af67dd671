#include "pose/track/tracker.h"

#include <algorithm>
#include <cmath>
#include <string_view>
#include <tuple>

namespace pose::track {

namespace {

constexpr float kMinArea = 16.f;  // pixels^2: keeps OKS finite for a point-sized person

// Tight box of the valid keypoints; false if there are none.
bool keypoint_box(const std::vector<Keypoint> &kps, float box[4]) {
  PointBounds bounds;
  for (const Keypoint &k : kps) {
    if (k.valid) bounds.add(k.x, k.y);
  }
  box[0] = bounds.min_x;
  box[1] = bounds.min_y;
  box[2] = bounds.width();
  box[3] = bounds.height();
  return bounds.count > 0;
}

float box_iou(const float a[4], const float b[4]) {
  const float ix = std::max(0.f, std::min(a[0] + a[2], b[0] + b[2]) - std::max(a[0], b[0]));
  const float iy = std::max(0.f, std::min(a[1] + a[3], b[1] + b[3]) - std::max(a[1], b[1]));
  const float inter = ix * iy;
  const float uni = a[2] * a[3] + b[2] * b[3] - inter;
  return uni > 0 ? inter / uni : 0.f;
}

// A person's size: the square root of its box area (the side of the box
// when it is degenerate), at least 1 pixel.
float person_size(float w, float h) {
  const float area = w * h;
  return std::max(1.f, area > 0 ? std::sqrt(area) : std::max(w, h));
}

}  // namespace

std::string TrackerParams::validate() const {
  if (!(min_similarity >= 0.f && min_similarity <= 1.f))
    return "min_similarity " + std::to_string(min_similarity) + " is not in [0, 1]";
  if (max_lost_frames < 0)
    return "max_lost_frames " + std::to_string(max_lost_frames) + " is negative";
  if (min_hits < 1) return "min_hits " + std::to_string(min_hits) + " must be at least 1";
  if (overlap_min_hits < 1)
    return "overlap_min_hits " + std::to_string(overlap_min_hits) + " must be at least 1";
  if (!(max_new_overlap >= 0.f)) return "max_new_overlap must be >= 0 (> 1 = off)";
  if (!(smoothing.min_cutoff > 0.f))
    return "smoothing min_cutoff " + std::to_string(smoothing.min_cutoff) + " must be > 0 Hz";
  if (!(smoothing.beta >= 0.f))
    return "smoothing beta " + std::to_string(smoothing.beta) + " is negative";
  if (!(smoothing.derivative_cutoff > 0.f))
    return "smoothing derivative_cutoff " + std::to_string(smoothing.derivative_cutoff) +
           " must be > 0 Hz";
  if (!(measurement_noise > 0.f) || !(acceleration_noise > 0.f)) return "motion noise must be > 0";
  if (!(min_appearance >= 0.f)) return "min_appearance must be >= 0 (> 1 = off)";
  if (!(relink_distance >= 0.f) || !(relink_speed >= 0.f))
    return "relink_distance and relink_speed must be >= 0";
  if (!(relink_size >= 1.f)) return "relink_size must be >= 1";
  if (!(appearance_rate > 0.f && appearance_rate <= 1.f))
    return "appearance_rate must be in (0, 1]";
  if (!(max_extrapolation >= 0.0))
    return "max_extrapolation " + std::to_string(max_extrapolation) + " is negative";
  return {};
}

std::vector<float> oks_sigmas(const ModelDef &model) {
  // COCO's per-keypoint standard deviations (cocoapi, Ronchi and Perona 2017),
  // by body part; BODY_25's feet take the ankles' value, MPI's head top and
  // chest the ears' and hips'.
  static const std::pair<std::string_view, float> kByName[] = {
      {"Nose", 0.026f}, {"Eye", 0.025f},   {"Ear", 0.035f},   {"Shoulder", 0.079f},
      {"Neck", 0.079f}, {"Elbow", 0.072f}, {"Wrist", 0.062f}, {"Hip", 0.107f},
      {"Knee", 0.087f}, {"Ankle", 0.089f}, {"Toe", 0.089f},   {"Heel", 0.089f},
      {"Head", 0.035f}, {"Chest", 0.107f}};
  std::vector<float> sigmas;
  for (std::string_view name : model.part_names) {
    float s = 0.07f;
    for (const auto &[part, sigma] : kByName)
      if (name.find(part) != std::string_view::npos) {
        s = sigma;
        break;
      }
    sigmas.push_back(s);
  }
  return sigmas;
}

float object_keypoint_similarity(const std::vector<Keypoint> &a, const std::vector<Keypoint> &b,
                                 const std::vector<float> &sigmas, float area, int *common,
                                 const std::vector<float> *extra_variance) {
  const size_t n = std::min({a.size(), b.size(), sigmas.size()});
  const float s2 = std::max(area, kMinArea);
  float sum = 0;
  int count = 0;
  for (size_t k = 0; k < n; ++k) {
    if (!a[k].valid || !b[k].valid) continue;
    const float dx = a[k].x - b[k].x, dy = a[k].y - b[k].y;
    const float kappa = 2.f * sigmas[k];  // COCO's k_i = 2 sigma_i
    const float extra = extra_variance && k < extra_variance->size() ? (*extra_variance)[k] : 0.f;
    sum += std::exp(-(dx * dx + dy * dy) / (2.f * (s2 * kappa * kappa + extra)));
    ++count;
  }
  if (common) *common = count;
  return count > 0 ? sum / static_cast<float>(count) : 0.f;
}

Tracker::Tracker(std::vector<float> sigmas, TrackerParams params, int first_id)
    : sigmas_(std::move(sigmas)), params_(params), next_id_(first_id) {}

void Tracker::reset() {
  tracks_.clear();
  frame_ = 0;
  last_update_frame_ = -1;
}

MotionNoise Tracker::noise_for(const Track &track) const {
  MotionNoise n;
  n.measurement = params_.measurement_noise * track.size;
  n.acceleration = params_.acceleration_noise * track.size;
  n.initial_velocity = params_.initial_velocity_noise * track.size;
  return n;
}

std::vector<Keypoint> Tracker::predicted_pose(const Track &track, double t,
                                              std::vector<float> *variance) const {
  std::vector<Keypoint> out(track.keypoints.size());
  const MotionNoise noise = noise_for(track);
  if (variance) variance->assign(track.keypoints.size(), 0.f);
  // The body's velocity, the mean of its keypoints': a limb's own velocity
  // is noisier (keypoint_velocity_weight blends the two).
  Eigen::Vector2f body = Eigen::Vector2f::Zero();
  int live = 0;
  for (const KeypointTrack &kt : track.keypoints)
    if (kt.last_seen >= 0 && t - kt.last_seen <= params_.max_extrapolation) {
      body += kt.motion.velocity();
      ++live;
    }
  if (live > 0) body /= static_cast<float>(live);
  const float w = params_.keypoint_velocity_weight;
  for (size_t k = 0; k < track.keypoints.size(); ++k) {
    const KeypointTrack &kt = track.keypoints[k];
    if (kt.last_seen < 0 || t - kt.last_seen > params_.max_extrapolation) continue;
    const float dt = static_cast<float>(
        std::clamp(t - kt.motion.time(), 0.0, std::max(0.0, params_.max_extrapolation)));
    const Eigen::Vector2f p = kt.motion.predict(t, params_.max_extrapolation) +
                              (1.f - w) * dt * (body - kt.motion.velocity());
    out[k].x = p.x();
    out[k].y = p.y();
    out[k].confidence = kt.confidence;
    out[k].valid = true;
    if (variance) (*variance)[k] = kt.motion.predict_variance(t, params_.max_extrapolation, noise);
  }
  return out;
}

float Tracker::similarity(const Track &track, const std::vector<Keypoint> &predicted,
                          const std::vector<float> &variance, const Person &person) const {
  const float area = std::max(track.size * track.size, person.bbox_w * person.bbox_h);
  int common = 0;
  const float oks =
      object_keypoint_similarity(predicted, person.keypoints, sigmas_, area, &common, &variance);
  if (common >= 2) return oks;
  // Too few keypoints in common: the boxes, the track's moved by its
  // predicted keypoints (or left where it was).
  float box[4];
  if (!keypoint_box(predicted, box)) std::copy(track.box, track.box + 4, box);
  const float det[4] = {person.bbox_x, person.bbox_y, person.bbox_w, person.bbox_h};
  // A box of one keypoint has no area: pad both by a tenth of the size.
  const float pad = 0.1f * track.size;
  const float a[4] = {box[0] - pad, box[1] - pad, box[2] + 2 * pad, box[3] + 2 * pad};
  const float b[4] = {det[0] - pad, det[1] - pad, det[2] + 2 * pad, det[3] + 2 * pad};
  return box_iou(a, b);
}

void Tracker::start_track(Track &track, const Person &person, double t) {
  track.keypoints.assign(sigmas_.size(), KeypointTrack{});
  track.hits = 0;
  if (track.needed_hits < params_.min_hits) track.needed_hits = params_.min_hits;
  apply_detection(track, person, t);
}

void Tracker::apply_detection(Track &track, const Person &person, double t) {
  // The person's mean velocity gives a keypoint seen for the first time (or
  // again after a long gap) its start velocity.
  Eigen::Vector2f mean_velocity = Eigen::Vector2f::Zero();
  int moving = 0;
  for (const KeypointTrack &kt : track.keypoints)
    if (kt.last_seen >= 0 && t - kt.last_seen <= params_.max_extrapolation) {
      mean_velocity += kt.motion.velocity();
      ++moving;
    }
  if (moving > 0) mean_velocity /= static_cast<float>(moving);

  track.size = person_size(person.bbox_w, person.bbox_h);
  const MotionNoise noise = noise_for(track);
  const size_t n = std::min(track.keypoints.size(), person.keypoints.size());
  for (size_t k = 0; k < n; ++k) {
    const Keypoint &kp = person.keypoints[k];
    if (!kp.valid) continue;
    KeypointTrack &kt = track.keypoints[k];
    if (kt.last_seen < 0 || t - kt.last_seen > params_.max_extrapolation)
      kt.motion.init(kp.x, kp.y, mean_velocity.x(), mean_velocity.y(), t, noise);
    else
      kt.motion.update(kp.x, kp.y, t, noise);
    kt.last_seen = t;
    kt.confidence = kp.confidence;
  }
  track.last_detection = person.keypoints;
  ++track.hits;
  track.last_matched_frame = frame_;
  track.last_matched_time = t;
  track.score = person.mean_score();
  track.box[0] = person.bbox_x;
  track.box[1] = person.bbox_y;
  track.box[2] = person.bbox_w;
  track.box[3] = person.bbox_h;
  if (track.id < 0 && track.hits >= std::max(params_.min_hits, track.needed_hits))
    track.id = next_id_++;
}

TrackedPerson Tracker::output(Track &track, std::vector<Keypoint> keypoints, double t,
                              bool predicted) {
  TrackedPerson out;
  out.id = track.id;
  out.predicted = predicted;
  out.score = track.score;
  if (params_.smooth) {
    for (size_t k = 0; k < keypoints.size() && k < track.keypoints.size(); ++k) {
      KeypointTrack &kt = track.keypoints[k];
      if (!keypoints[k].valid) continue;
      // A keypoint back after a long absence starts afresh, not from where it
      // was.
      if (kt.last_smoothed < 0 || t - kt.last_smoothed > params_.max_extrapolation)
        kt.smoother.reset();
      kt.smoother.filter(&keypoints[k].x, &keypoints[k].y, t, params_.smoothing, track.size);
      kt.last_smoothed = t;
    }
  }
  out.keypoints = std::move(keypoints);
  float box[4] = {0, 0, 0, 0};
  keypoint_box(out.keypoints, box);
  out.bbox_x = box[0];
  out.bbox_y = box[1];
  out.bbox_w = box[2];
  out.bbox_h = box[3];
  return out;
}

void Tracker::update_appearance(Track &track, const Appearance &seen) const {
  if (seen.empty()) return;
  if (track.appearance.size() != seen.size()) {
    track.appearance = seen;
    return;
  }
  const float w = params_.appearance_rate;
  for (size_t i = 0; i < seen.size(); ++i)
    track.appearance[i] = (1.f - w) * track.appearance[i] + w * seen[i];
}

bool Tracker::within_relink_gate(const Track &track, const Person &person, double t) const {
  const float size = person_size(person.bbox_w, person.bbox_h);
  const float ratio = size / track.size;
  if (ratio > params_.relink_size || ratio * params_.relink_size < 1.f) return false;
  const float dx = (person.bbox_x + 0.5f * person.bbox_w) - (track.box[0] + 0.5f * track.box[2]);
  const float dy = (person.bbox_y + 0.5f * person.bbox_h) - (track.box[1] + 0.5f * track.box[3]);
  const float unseen = static_cast<float>(std::max(0.0, t - track.last_matched_time));
  const float reach = track.size * (params_.relink_distance + params_.relink_speed * unseen);
  return dx * dx + dy * dy <= reach * reach;
}

std::vector<TrackedPerson> Tracker::update(const std::vector<Person> &people, double t,
                                           const std::vector<Appearance> *appearances) {
  const int64_t previous_update = last_update_frame_;
  ++frame_;
  last_update_frame_ = frame_;

  // Every (tier, similarity, track, detection) pair that passes. The tracks
  // matched on the previous update come first, those with an id (tier 0)
  // before the tentative ones (1), the lost ones last (2; DeepSORT's matching
  // cascade): a lost duplicate of a person, or a lost neighbour whose
  // predicted pose drifted onto them, can then never take a person from the
  // track that had them a frame ago, nor a newcomer from an established id.
  if (appearances && appearances->size() != people.size()) appearances = nullptr;
  std::vector<std::tuple<int, float, size_t, size_t>> pairs;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    std::vector<float> variance;
    const std::vector<Keypoint> predicted = predicted_pose(tracks_[i], t, &variance);
    const bool lost = tracks_[i].last_matched_frame != previous_update;
    const int tier = !params_.recent_first ? 0 : lost ? 2 : tracks_[i].id < 0 ? 1 : 0;
    for (size_t j = 0; j < people.size(); ++j) {
      const float s = similarity(tracks_[i], predicted, variance, people[j]);
      if (!(s >= params_.min_similarity && s > 0.f)) continue;
      if (appearances && params_.min_pair_appearance > 0.f && !tracks_[i].appearance.empty() &&
          !(*appearances)[j].empty() &&
          appearance_similarity(tracks_[i].appearance, (*appearances)[j]) <
              params_.min_pair_appearance)
        continue;
      pairs.emplace_back(tier, s, i, j);
    }
  }
  // Ties (equal similarity) go to the older track, then the earlier
  // detection, so the result does not depend on the sort's whims.
  std::sort(pairs.begin(), pairs.end(), [](const auto &a, const auto &b) {
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) < std::get<0>(b);
    if (std::get<1>(a) != std::get<1>(b)) return std::get<1>(a) > std::get<1>(b);
    if (std::get<2>(a) != std::get<2>(b)) return std::get<2>(a) < std::get<2>(b);
    return std::get<3>(a) < std::get<3>(b);
  });
  std::vector<int> track_of(people.size(), -1);
  std::vector<bool> track_used(tracks_.size(), false);
  for (const auto &[tier, s, i, j] : pairs) {
    if (track_used[i] || track_of[j] >= 0) continue;
    track_used[i] = true;
    track_of[j] = static_cast<int>(i);
  }

  // What the poses left: a person back from behind someone, or whose pose
  // changed too much, is given back their track by appearance, near where
  // it was last seen.
  if (appearances && params_.min_appearance <= 1.f) {
    std::vector<std::tuple<float, size_t, size_t>> relinks;
    for (size_t i = 0; i < tracks_.size(); ++i) {
      const Track &track = tracks_[i];
      if (track_used[i] || track.id < 0 || track.appearance.empty()) continue;
      for (size_t j = 0; j < people.size(); ++j) {
        if (track_of[j] >= 0 || !within_relink_gate(track, people[j], t)) continue;
        const float a = appearance_similarity(track.appearance, (*appearances)[j]);
        if (a >= params_.min_appearance) relinks.emplace_back(a, i, j);
      }
    }
    std::sort(relinks.begin(), relinks.end(), [](const auto &a, const auto &b) {
      if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) > std::get<0>(b);
      if (std::get<1>(a) != std::get<1>(b)) return std::get<1>(a) < std::get<1>(b);
      return std::get<2>(a) < std::get<2>(b);
    });
    for (const auto &[a, i, j] : relinks) {
      if (track_used[i] || track_of[j] >= 0) continue;
      track_used[i] = true;
      track_of[j] = static_cast<int>(i);
    }
  }

  std::vector<TrackedPerson> out(people.size());
  for (size_t j = 0; j < people.size(); ++j) {
    if (track_of[j] >= 0) {
      Track &track = tracks_[static_cast<size_t>(track_of[j])];
      apply_detection(track, people[j], t);
      if (appearances) update_appearance(track, (*appearances)[j]);
      continue;
    }
    Track track;
    // Inside someone already tracked on this frame: a fragment of them more
    // often than a new person, so it must prove itself before taking an id.
    const float area = people[j].bbox_w * people[j].bbox_h;
    for (size_t k = 0; k < people.size() && params_.max_new_overlap <= 1.f; ++k) {
      if (k == j || track_of[k] < 0 || tracks_[static_cast<size_t>(track_of[k])].id < 0) continue;
      const Person &other = people[k];
      const float ix =
          std::max(0.f, std::min(people[j].bbox_x + people[j].bbox_w, other.bbox_x + other.bbox_w) -
                            std::max(people[j].bbox_x, other.bbox_x));
      const float iy =
          std::max(0.f, std::min(people[j].bbox_y + people[j].bbox_h, other.bbox_y + other.bbox_h) -
                            std::max(people[j].bbox_y, other.bbox_y));
      if (area > 0.f && ix * iy > params_.max_new_overlap * area) {
        track.needed_hits = params_.overlap_min_hits;
        break;
      }
    }
    start_track(track, people[j], t);
    if (appearances) update_appearance(track, (*appearances)[j]);
    tracks_.push_back(std::move(track));
    track_used.push_back(true);
    track_of[j] = static_cast<int>(tracks_.size() - 1);
  }
  for (size_t j = 0; j < people.size(); ++j) {
    Track &track = tracks_[static_cast<size_t>(track_of[j])];
    out[j] = output(track, people[j].keypoints, t, false);
    out[j].detection = static_cast<int>(j);
    out[j].raw = people[j].keypoints;
    out[j].score = people[j].mean_score();
  }

  // Drop tentative tracks that missed (they were probably false detections)
  // and tracks lost for too long.
  std::vector<Track> kept;
  kept.reserve(tracks_.size());
  for (size_t i = 0; i < tracks_.size(); ++i) {
    Track &track = tracks_[i];
    const bool matched = track.last_matched_frame == frame_;
    if (!matched && track.id < 0) continue;
    if (frame_ - track.last_matched_frame > params_.max_lost_frames) continue;
    kept.push_back(std::move(track));
  }
  tracks_ = std::move(kept);
  return out;
}

std::vector<TrackedPerson> Tracker::predict(double t) { return predict(t, {}); }

std::vector<TrackedPerson> Tracker::predict(double t,
                                            const std::vector<std::vector<Keypoint>> &observed) {
  ++frame_;
  std::vector<TrackedPerson> out;
  size_t shown = 0;
  for (const Track &track : tracks_) shown += track.last_matched_frame == last_update_frame_;
  const bool use_observed = observed.size() == shown && shown > 0;
  size_t i = 0;
  for (Track &track : tracks_) {
    if (track.last_matched_frame != last_update_frame_) continue;
    std::vector<Keypoint> pose = predicted_pose(track, t);
    if (use_observed) {
      const std::vector<Keypoint> &seen = observed[i];
      for (size_t k = 0; k < pose.size() && k < seen.size(); ++k)
        if (seen[k].valid) pose[k] = seen[k];
    }
    ++i;
    out.push_back(output(track, std::move(pose), t, true));
  }
  return out;
}

std::vector<std::vector<Keypoint>> Tracker::last_detected_poses() const {
  std::vector<std::vector<Keypoint>> poses;
  for (const Track &track : tracks_)
    if (track.last_matched_frame == last_update_frame_) poses.push_back(track.last_detection);
  return poses;
}

}  // namespace pose::track
