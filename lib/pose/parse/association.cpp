// Greedy association of scored limb candidates into people: the paper's
// parse with redundant PAFs (Section 2.4, last paragraph), in the form of
// OpenPose's GPU-path assembly (all limb types sorted together, disjoint
// fragments merge, cycles add evidence). See docs/ALGORITHM.md "Association".
#include <algorithm>
#include <cmath>
#include <numeric>

#include "pose/parse/parse.h"

namespace pose {
namespace {

// OpenPose's global sort key adds a tenth of the two peak scores, so among
// similar PAF scores the connection between stronger peaks wins.
constexpr float kPeakScoreWeight = 0.1f;

struct Assembly {
  std::vector<int> peak;  // per part: peak id, -1 if absent
  float score = 0;        // sum of peak scores and limb scores
  int count = 0;
  bool alive = true;
};

}  // namespace

std::vector<Person> associate(const ModelDef &model, const std::vector<std::vector<Peak>> &peaks,
                              std::vector<Connection> candidates, const ParseParams &params) {
  const int num_parts = model.num_parts();
  const int num_limbs = static_cast<int>(model.limbs.size());
  std::vector<Person> out;
  if (static_cast<int>(peaks.size()) != num_parts) return out;

  auto peak_count = [&](int part) {
    return static_cast<int>(peaks[static_cast<size_t>(part)].size());
  };
  // Drop malformed candidates instead of indexing out of range.
  candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                  [&](const Connection &c) {
                                    if (c.limb < 0 || c.limb >= num_limbs) return true;
                                    const LimbDef &l = model.limbs[static_cast<size_t>(c.limb)];
                                    return c.peak_a < 0 || c.peak_a >= peak_count(l.part_a) ||
                                           c.peak_b < 0 || c.peak_b >= peak_count(l.part_b) ||
                                           !std::isfinite(c.score);
                                  }),
                   candidates.end());

  auto peak_score = [&](int part, int id) {
    return peaks[static_cast<size_t>(part)][static_cast<size_t>(id)].score;
  };
  std::vector<float> keys(candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i) {
    const Connection &c = candidates[i];
    const LimbDef &l = model.limbs[static_cast<size_t>(c.limb)];
    keys[i] = c.score +
              kPeakScoreWeight * (peak_score(l.part_a, c.peak_a) + peak_score(l.part_b, c.peak_b));
  }
  std::vector<size_t> order(candidates.size());
  std::iota(order.begin(), order.end(), size_t{0});
  // Descending key, then descending PAF score; the remaining ties go to the
  // lower limb index and peak ids, so the result never depends on sort details.
  std::sort(order.begin(), order.end(), [&](size_t i, size_t j) {
    if (keys[i] != keys[j]) return keys[i] > keys[j];
    const Connection &a = candidates[i], &b = candidates[j];
    if (a.score != b.score) return a.score > b.score;
    if (a.limb != b.limb) return a.limb < b.limb;
    if (a.peak_a != b.peak_a) return a.peak_a < b.peak_a;
    return a.peak_b < b.peak_b;
  });

  // assigned[part][peak] = assembly index or -1.
  std::vector<std::vector<int>> assigned(static_cast<size_t>(num_parts));
  for (int p = 0; p < num_parts; ++p)
    assigned[static_cast<size_t>(p)].assign(static_cast<size_t>(peak_count(p)), -1);
  // One connection per peak per limb type.
  std::vector<std::vector<char>> used_a(static_cast<size_t>(num_limbs)),
      used_b(static_cast<size_t>(num_limbs));
  for (int k = 0; k < num_limbs; ++k) {
    const LimbDef &l = model.limbs[static_cast<size_t>(k)];
    used_a[static_cast<size_t>(k)].assign(static_cast<size_t>(peak_count(l.part_a)), 0);
    used_b[static_cast<size_t>(k)].assign(static_cast<size_t>(peak_count(l.part_b)), 0);
  }
  std::vector<Assembly> people;

  for (size_t oi : order) {
    const Connection &c = candidates[oi];
    const LimbDef &l = model.limbs[static_cast<size_t>(c.limb)];
    char &ua = used_a[static_cast<size_t>(c.limb)][static_cast<size_t>(c.peak_a)];
    char &ub = used_b[static_cast<size_t>(c.limb)][static_cast<size_t>(c.peak_b)];
    if (ua || ub) continue;
    int &pa = assigned[static_cast<size_t>(l.part_a)][static_cast<size_t>(c.peak_a)];
    int &pb = assigned[static_cast<size_t>(l.part_b)][static_cast<size_t>(c.peak_b)];
    const float sa = peak_score(l.part_a, c.peak_a), sb = peak_score(l.part_b, c.peak_b);

    if (pa < 0 && pb < 0) {
      // A redundant limb only confirms or extends what the tree limbs built.
      if (l.redundant) continue;
      Assembly as;
      as.peak.assign(static_cast<size_t>(num_parts), -1);
      as.peak[static_cast<size_t>(l.part_a)] = c.peak_a;
      as.peak[static_cast<size_t>(l.part_b)] = c.peak_b;
      as.count = 2;
      as.score = sa + sb + c.score;
      pa = pb = static_cast<int>(people.size());
      people.push_back(std::move(as));
    } else if (pa >= 0 && pb >= 0) {
      if (pa == pb) {
        // Both ends already in this person (a cycle, e.g. shoulder-ear):
        // evidence for the person, no new keypoint.
        people[static_cast<size_t>(pa)].score += c.score;
      } else {
        Assembly &p1 = people[static_cast<size_t>(std::min(pa, pb))];
        Assembly &p2 = people[static_cast<size_t>(std::max(pa, pb))];
        bool disjoint = true;
        for (int p = 0; p < num_parts && disjoint; ++p)
          disjoint = p1.peak[static_cast<size_t>(p)] < 0 || p2.peak[static_cast<size_t>(p)] < 0;
        if (!disjoint) continue;  // would join two different people
        const int target = std::min(pa, pb);
        for (int p = 0; p < num_parts; ++p) {
          const int id = p2.peak[static_cast<size_t>(p)];
          if (id < 0) continue;
          p1.peak[static_cast<size_t>(p)] = id;
          assigned[static_cast<size_t>(p)][static_cast<size_t>(id)] = target;
        }
        p1.count += p2.count;
        p1.score += p2.score + c.score;
        p2.alive = false;
        p2.count = 0;
      }
    } else {
      // One end belongs to a person: attach the other if that slot is free.
      const int owner = pa >= 0 ? pa : pb;
      const int free_part = pa >= 0 ? l.part_b : l.part_a;
      const int free_peak = pa >= 0 ? c.peak_b : c.peak_a;
      Assembly &as = people[static_cast<size_t>(owner)];
      if (as.peak[static_cast<size_t>(free_part)] >= 0) continue;
      as.peak[static_cast<size_t>(free_part)] = free_peak;
      as.count += 1;
      as.score += (pa >= 0 ? sb : sa) + c.score;
      assigned[static_cast<size_t>(free_part)][static_cast<size_t>(free_peak)] = owner;
    }
    ua = ub = 1;
  }

  for (const Assembly &as : people) {
    if (!as.alive || as.count < params.min_parts || as.count <= 0) continue;
    if (as.score / as.count < params.min_score) continue;
    Person person;
    person.keypoints.resize(static_cast<size_t>(num_parts));
    for (int p = 0; p < num_parts; ++p) {
      const int id = as.peak[static_cast<size_t>(p)];
      if (id < 0) continue;
      const Peak &pk = peaks[static_cast<size_t>(p)][static_cast<size_t>(id)];
      person.keypoints[static_cast<size_t>(p)] = {pk.x, pk.y, pk.score, true};
    }
    person.num_parts = as.count;
    person.score = as.score;
    update_bbox(&person);  // in cells: max_people's rank uses it
    out.push_back(std::move(person));
  }

  if (params.max_people > 0 && static_cast<int>(out.size()) > params.max_people) {
    // OpenPose's keepTopNPeople rule: score * sqrt(box area), so a large,
    // confident person beats a small one of the same mean score.
    auto rank = [](const Person &p) { return p.score * std::sqrt(p.bbox_w * p.bbox_h); };
    std::stable_sort(out.begin(), out.end(),
                     [&](const Person &a, const Person &b) { return rank(a) > rank(b); });
    out.resize(static_cast<size_t>(params.max_people));
  }
  // Best first: the order users see in the meta and the JSON.
  std::stable_sort(out.begin(), out.end(),
                   [](const Person &a, const Person &b) { return a.score > b.score; });
  return out;
}

}  // namespace pose
