#include "track_scenes.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

namespace pose::testing {

namespace {

ScenePerson walker(int id, float x0, float y0, float vx, float vy, int first_frame = 0) {
  ScenePerson p;
  p.id = id;
  p.x0 = x0;
  p.y0 = y0;
  p.vx = vx;
  p.vy = vy;
  p.first_frame = first_frame;
  return p;
}

const ModelDef &coco() { return model_def(ModelType::kCoco18); }

bool present(const ScenePerson &p, int f) {
  if (f < p.first_frame || f > p.last_frame) return false;
  for (const auto &[a, b] : p.hidden)
    if (f >= a && f <= b) return false;
  return true;
}

// The people rendered on frame f (cells), with their ids; jitter 0 = truth.
std::vector<std::pair<int, TruthPerson>> people_at(const Scene &scene, int f, float jitter,
                                                   std::mt19937 &rng) {
  std::vector<std::pair<int, TruthPerson>> out;
  for (const ScenePerson &p : scene.people) {
    if (!present(p, f)) continue;
    TruthPerson t = template_person(coco(), p.x0 + p.vx * f, p.y0 + p.vy * f, p.scale, jitter, rng,
                                    scene.fields);
    if (std::count(t.visible.begin(), t.visible.end(), true) < 3) continue;  // off the grid
    out.emplace_back(p.id, std::move(t));
  }
  return out;
}

}  // namespace

std::vector<Scene> standard_scenes() {
  std::vector<Scene> scenes;
  {
    // Three people walking side by side at different speeds.
    Scene s;
    s.name = "walking";
    s.frames = 150;
    s.people = {walker(0, 5, 2, 0.20f, 0), walker(1, 10, 16, 0.30f, 0.02f),
                walker(2, 70, 30, -0.25f, 0)};
    scenes.push_back(s);
  }
  {
    // Two people walking towards each other on nearly the same line, crossing
    // (the nearer one hides most of the other for a few frames).
    Scene s;
    s.name = "crossing";
    s.frames = 200;
    s.people = {walker(0, 4, 15, 0.4f, 0), walker(1, 84, 17, -0.4f, 0)};
    // While they overlap, the one behind is hidden.
    s.people[1].hidden = {{96, 104}};
    scenes.push_back(s);
  }
  {
    // A person walking behind a pillar: gone for 12 frames (0.4 s), back
    // further along the same line; a second one stands still.
    Scene s;
    s.name = "occlusion";
    s.frames = 150;
    s.people = {walker(0, 4, 8, 0.5f, 0), walker(1, 60, 30, 0, 0)};
    s.people[0].hidden = {{70, 81}};
    scenes.push_back(s);
  }
  {
    // People entering at the left edge and leaving at the right, one after
    // the other, and one leaving at the bottom: every one a new id.
    Scene s;
    s.name = "enter_leave";
    s.frames = 260;
    s.people = {walker(0, -6, 4, 0.6f, 0), walker(1, -6, 20, 0.5f, 0, 60),
                walker(2, -6, 34, 0.7f, 0, 120), walker(3, 40, 20, 0, 0.25f)};
    scenes.push_back(s);
  }
  return scenes;
}

TruthFrame truth_at(const Scene &scene, int frame) {
  std::mt19937 rng(1);
  TruthFrame out;
  for (auto &[id, t] : people_at(scene, frame, 0.f, rng)) {
    out.ids.push_back(id);
    std::vector<Keypoint> kps(t.x.size());
    for (size_t k = 0; k < kps.size(); ++k) {
      if (!t.visible[k]) continue;
      kps[k] = {t.x[k] * kCellPixels, t.y[k] * kCellPixels, 1.f, true};
    }
    out.keypoints.push_back(std::move(kps));
  }
  return out;
}

std::vector<std::vector<Person>> detect_scene(const Scene &scene, unsigned seed) {
  std::mt19937 rng(seed);
  const ParseParams params = ParseParams::defaults_for(ModelType::kCoco18);
  CellTransform transform;
  transform.scale_x = transform.scale_y = kCellPixels;
  std::vector<std::vector<Person>> out;
  for (int f = 0; f < scene.frames; ++f) {
    std::vector<TruthPerson> truth;
    for (auto &[id, t] : people_at(scene, f, scene.jitter, rng)) truth.push_back(std::move(t));
    const Fields fields = render_fields(coco(), truth, scene.fields);
    ParseResult r = parse(coco(), fields.view(), transform, params, 8.f);
    out.push_back(std::move(r.people));
  }
  return out;
}

MotMetrics track_and_score(const Scene &scene, const std::vector<std::vector<Person>> &detections,
                           const track::TrackerParams &params, int interval) {
  track::Tracker tracker(coco(), params);
  const std::vector<float> sigmas = track::oks_sigmas(coco());
  MotMetrics m;
  std::map<int, int> last_id;       // truth id -> tracker id of its last match
  std::map<int, bool> was_tracked;  // truth id -> matched on its previous frame
  std::set<int> truth_ids, hyp_ids;
  double error_sum = 0;
  long error_n = 0;
  for (int f = 0; f < scene.frames; ++f) {
    const double t = f / scene.fps;
    const std::vector<track::TrackedPerson> out =
        f % interval == 0 ? tracker.update(detections[static_cast<size_t>(f)], t)
                          : tracker.predict(t);
    const TruthFrame truth = truth_at(scene, f);
    m.truth += static_cast<int>(truth.ids.size());

    // Pairs (OKS >= 0.5), the previous frame's correspondences first (CLEAR
    // MOT), then the best remaining.
    std::vector<std::tuple<float, size_t, size_t>> pairs;
    for (size_t g = 0; g < truth.ids.size(); ++g) {
      float box[4] = {1e9f, 1e9f, -1e9f, -1e9f};
      for (const Keypoint &k : truth.keypoints[g])
        if (k.valid) {
          box[0] = std::min(box[0], k.x), box[1] = std::min(box[1], k.y);
          box[2] = std::max(box[2], k.x), box[3] = std::max(box[3], k.y);
        }
      const float area = (box[2] - box[0]) * (box[3] - box[1]);
      for (size_t h = 0; h < out.size(); ++h) {
        int common = 0;
        const float oks = track::object_keypoint_similarity(truth.keypoints[g], out[h].keypoints,
                                                            sigmas, area, &common);
        if (oks < 0.5f) continue;
        const auto it = last_id.find(truth.ids[g]);
        const bool kept = it != last_id.end() && it->second == out[h].id && out[h].id >= 0;
        pairs.emplace_back(oks + (kept ? 1.f : 0.f), g, h);
      }
    }
    std::sort(pairs.begin(), pairs.end(),
              [](const auto &a, const auto &b) { return std::get<0>(a) > std::get<0>(b); });
    std::vector<bool> g_used(truth.ids.size(), false), h_used(out.size(), false);
    for (const auto &[s, g, h] : pairs) {
      if (g_used[g] || h_used[h]) continue;
      g_used[g] = h_used[h] = true;
      for (size_t k = 0; k < truth.keypoints[g].size() && k < out[h].keypoints.size(); ++k) {
        const Keypoint &a = truth.keypoints[g][k], &b = out[h].keypoints[k];
        if (!a.valid || !b.valid) continue;
        error_sum += std::hypot(a.x - b.x, a.y - b.y);
        ++error_n;
      }
      const int gid = truth.ids[g], hid = out[h].id;
      const auto it = last_id.find(gid);
      if (it != last_id.end() && it->second != hid) ++m.id_switches;
      if (it != last_id.end() && !was_tracked[gid]) ++m.fragmentations;
      last_id[gid] = hid;
      hyp_ids.insert(hid);
    }
    for (size_t g = 0; g < truth.ids.size(); ++g) {
      truth_ids.insert(truth.ids[g]);
      if (!g_used[g]) ++m.misses;
      was_tracked[truth.ids[g]] = g_used[g];
    }
    for (size_t h = 0; h < out.size(); ++h)
      if (!h_used[h]) ++m.false_positives;
  }
  m.distinct_ids = static_cast<int>(hyp_ids.size());
  m.keypoint_error = error_n > 0 ? error_sum / error_n : 0;
  m.people = static_cast<int>(truth_ids.size());
  return m;
}

}  // namespace pose::testing
