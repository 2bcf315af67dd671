// Tracking figures on a real video, from the JSON lines of a run of
// posepaf ! poseparse ! posemeta (the network on every frame): ids per person,
// keypoint jitter with and without smoothing, and, for inference-interval 2
// and 3, how far posetrack's predictions lie from what the network finds on
// the frames it would skip (OKS), against keeping the stale poses. The
// tracker is fed exactly what posetrack would get: with interval N, the
// detections of every N-th frame. Used for docs/TRACKING.md:
//   scripts/measure-tracking.sh
// or by hand:
//   build/tests/bench/track_video_figures raw.jsonl
#include <gst/gst.h>
#include <gst/pose/pose_json.h>
#include <gst/pose/pose_meta.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <opencv2/videoio.hpp>

#include "pose/models.h"
#include "pose/track/appearance.h"
#include "pose/track/tracker.h"

namespace {

struct Frame {
  double t = 0;
  int width = 0, height = 0;
  std::vector<pose::Person> people;
  std::vector<pose::track::Appearance> appearances;  // from the video, when given
};

bool read_frames(const char *path, std::vector<Frame> *frames, std::string *error) {
  std::ifstream in(path);
  if (!in) {
    *error = std::string("cannot open ") + path;
    return false;
  }
  std::string line;
  guint n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    GstBuffer *buf = gst_buffer_new();
    GError *err = nullptr;
    GstClockTime pts = GST_CLOCK_TIME_NONE;
    GstPoseMeta *meta =
        gst_buffer_add_pose_meta_from_json(buf, line.c_str(), n, nullptr, &pts, &err);
    if (!meta) {
      *error = err ? err->message : "bad line";
      g_clear_error(&err);
      gst_buffer_unref(buf);
      return false;
    }
    Frame f;
    f.t = GST_CLOCK_TIME_IS_VALID(pts) ? static_cast<double>(pts) / GST_SECOND
                                       : frames->size() / 30.0;
    f.width = static_cast<int>(gst_pose_meta_get_width(meta));
    f.height = static_cast<int>(gst_pose_meta_get_height(meta));
    for (guint p = 0; p < gst_pose_meta_get_n_people(meta); ++p) {
      pose::Person person;
      guint nk = 0;
      const GstPoseKeypoint *kps = gst_pose_meta_get_keypoints(meta, p, &nk);
      for (guint k = 0; k < nk; ++k) {
        person.keypoints.push_back(
            {kps[k].x, kps[k].y, kps[k].confidence, kps[k].visible != FALSE});
        person.num_parts += kps[k].visible ? 1 : 0;
      }
      person.score = gst_pose_meta_get_person_score(meta, p) * person.num_parts;
      gst_pose_meta_get_person_bbox(meta, p, &person.bbox_x, &person.bbox_y, &person.bbox_w,
                                    &person.bbox_h);
      f.people.push_back(std::move(person));
    }
    frames->push_back(std::move(f));
    gst_buffer_unref(buf);
  }
  return true;
}

float size_of(const pose::Person &p) {
  return std::max(1.f, std::sqrt(std::max(1.f, p.bbox_w * p.bbox_h)));
}

// Mean |x(t+1) - 2 x(t) + x(t-1)| over keypoints of one id seen on three
// consecutive frames, in pixels and in person sizes.
struct Jitter {
  double pixels = 0, sizes = 0;
  long samples = 0;
};

Jitter jitter_of(const std::vector<std::vector<pose::track::TrackedPerson>> &out,
                 const std::vector<Frame> &frames) {
  Jitter j;
  for (size_t f = 2; f < out.size(); ++f) {
    for (const auto &c : out[f]) {
      if (c.id < 0) continue;
      const pose::track::TrackedPerson *b = nullptr, *a = nullptr;
      for (const auto &x : out[f - 1])
        if (x.id == c.id) b = &x;
      for (const auto &x : out[f - 2])
        if (x.id == c.id) a = &x;
      if (!a || !b) continue;
      const float size =
          c.detection >= 0 ? size_of(frames[f].people[static_cast<size_t>(c.detection)]) : 1.f;
      for (size_t k = 0; k < c.keypoints.size(); ++k) {
        if (!c.keypoints[k].valid || !b->keypoints[k].valid || !a->keypoints[k].valid) continue;
        const double ax = c.keypoints[k].x - 2.0 * b->keypoints[k].x + a->keypoints[k].x;
        const double ay = c.keypoints[k].y - 2.0 * b->keypoints[k].y + a->keypoints[k].y;
        const double acc = std::hypot(ax, ay);
        j.pixels += acc;
        j.sizes += acc / size;
        ++j.samples;
      }
    }
  }
  if (j.samples) {
    j.pixels /= j.samples;
    j.sizes /= j.samples;
  }
  return j;
}

std::vector<std::vector<pose::track::TrackedPerson>> run(const std::vector<Frame> &frames,
                                                         const pose::track::TrackerParams &params,
                                                         int interval, bool appearance = false) {
  pose::track::Tracker tracker(pose::model_def(pose::ModelType::kCoco18), params);
  std::vector<std::vector<pose::track::TrackedPerson>> out;
  for (size_t f = 0; f < frames.size(); ++f) {
    const bool seen = appearance && frames[f].appearances.size() == frames[f].people.size();
    out.push_back(f % interval == 0 ? tracker.update(frames[f].people, frames[f].t,
                                                     seen ? &frames[f].appearances : nullptr)
                                    : tracker.predict(frames[f].t));
  }
  return out;
}

// Box of a tracked person (of its output keypoints).
struct Box {
  float x, y, w, h;
};
float iou(const Box &a, const Box &b) {
  const float ix = std::max(0.f, std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x));
  const float iy = std::max(0.f, std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y));
  const float u = a.w * a.h + b.w * b.h - ix * iy;
  return u > 0 ? ix * iy / u : 0.f;
}

// The id figures: the people of consecutive frames paired greedily by
// box IoU above 0.6, and the share of those pairs whose ids differ; the
// distinct ids, and new ids per 100 frames.
struct IdFigures {
  long pairs = 0, switches = 0;
  size_t ids = 0, max_people = 0, frames = 0;
  double mean_people = 0;
};
IdFigures id_figures(const std::vector<std::vector<pose::track::TrackedPerson>> &out) {
  IdFigures r;
  std::set<int> ids;
  size_t total = 0;
  for (size_t f = 0; f < out.size(); ++f) {
    r.max_people = std::max(r.max_people, out[f].size());
    total += out[f].size();
    for (const auto &x : out[f])
      if (x.id >= 0) ids.insert(x.id);
    if (f == 0) continue;
    std::vector<std::tuple<float, size_t, size_t>> pairs;
    for (size_t i = 0; i < out[f - 1].size(); ++i)
      for (size_t j = 0; j < out[f].size(); ++j) {
        const auto &a = out[f - 1][i], &b = out[f][j];
        const float o =
            iou({a.bbox_x, a.bbox_y, a.bbox_w, a.bbox_h}, {b.bbox_x, b.bbox_y, b.bbox_w, b.bbox_h});
        if (o > 0.6f) pairs.emplace_back(o, i, j);
      }
    std::sort(pairs.begin(), pairs.end(),
              [](const auto &a, const auto &b) { return std::get<0>(a) > std::get<0>(b); });
    std::vector<bool> iu(out[f - 1].size()), ju(out[f].size());
    for (const auto &[o, i, j] : pairs) {
      if (iu[i] || ju[j]) continue;
      iu[i] = ju[j] = true;
      // A tentative person (id -1, min_hits) has no id to switch yet.
      if (out[f - 1][i].id < 0 || out[f][j].id < 0) continue;
      ++r.pairs;
      if (out[f - 1][i].id != out[f][j].id) ++r.switches;
    }
  }
  r.ids = ids.size();
  r.frames = out.size();
  r.mean_people = out.empty() ? 0 : static_cast<double>(total) / out.size();
  return r;
}

void print_ids(const char *name, const IdFigures &r) {
  std::printf(
      "  %-34s: id switches %ld of %ld IoU>0.6 pairs (%.2f%%), %zu distinct ids for at most %zu "
      "people (%.2fx), %.1f new ids per 100 frames, %.2f people per frame\n",
      name, r.switches, r.pairs, 100.0 * r.switches / std::max(1L, r.pairs), r.ids, r.max_people,
      static_cast<double>(r.ids) / std::max<size_t>(1, r.max_people),
      100.0 * r.ids / std::max<size_t>(1, r.frames), r.mean_people);
}

// Greedy OKS pairing of `poses` with the network's people of a frame: the
// mean OKS over the network's people (0 for one left unpaired).
double mean_oks_against(const std::vector<std::vector<pose::Keypoint>> &poses,
                        const std::vector<pose::Person> &truth, const std::vector<float> &sigmas,
                        int *people, int *matched_05) {
  std::vector<std::tuple<float, size_t, size_t>> pairs;
  for (size_t g = 0; g < truth.size(); ++g)
    for (size_t h = 0; h < poses.size(); ++h) {
      int common = 0;
      const float oks = pose::track::object_keypoint_similarity(
          truth[g].keypoints, poses[h], sigmas, truth[g].bbox_w * truth[g].bbox_h, &common);
      if (common > 0) pairs.emplace_back(oks, g, h);
    }
  std::sort(pairs.begin(), pairs.end(),
            [](const auto &a, const auto &b) { return std::get<0>(a) > std::get<0>(b); });
  std::vector<bool> gu(truth.size()), hu(poses.size());
  double sum = 0;
  for (const auto &[s, g, h] : pairs) {
    if (gu[g] || hu[h]) continue;
    gu[g] = hu[h] = true;
    sum += s;
    if (s >= 0.5f) ++*matched_05;
  }
  *people += static_cast<int>(truth.size());
  return sum;
}

}  // namespace

int main(int argc, char **argv) {
  gst_init(&argc, &argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s RAW.jsonl (posepaf ! poseparse ! posemeta on every frame)\n",
                 argv[0]);
    return 2;
  }
  std::vector<Frame> frames;
  std::string error;
  if (!read_frames(argv[1], &frames, &error)) {
    std::fprintf(stderr, "%s: %s\n", argv[1], error.c_str());
    return 1;
  }
  const std::vector<float> sigmas =
      pose::track::oks_sigmas(pose::model_def(pose::ModelType::kCoco18));
  size_t max_people = 0, total_people = 0;
  for (const Frame &f : frames) {
    max_people = std::max(max_people, f.people.size());
    total_people += f.people.size();
  }
  std::printf("frames %zu, people per frame: mean %.2f, max %zu\n", frames.size(),
              static_cast<double>(total_people) / frames.size(), max_people);

  // Ids per person.
  {
    pose::track::TrackerParams p;
    const auto out = run(frames, p, 1);
    std::set<int> ids;
    for (const auto &f : out)
      for (const auto &x : f) ids.insert(x.id);
    std::printf(
        "ids: %zu distinct, %.2f per person (max people per frame), %.2f per mean people per "
        "frame\n",
        ids.size(), static_cast<double>(ids.size()) / max_people,
        ids.size() / (static_cast<double>(total_people) / frames.size()));
  }

  // The video's frames: grey for Lucas-Kanade, and each person's colour
  // histogram. JSON lines of a lower rate (posepaf behind videorate) take
  // every step-th decoded frame; other sizes are resized to the JSON's.
  std::vector<cv::Mat> gray;
  if (argc >= 3) {
    cv::VideoCapture capture(argv[2]);
    std::vector<cv::Mat> bgr;
    cv::Mat frame;
    while (capture.read(frame)) bgr.push_back(frame.clone());
    const size_t step = std::max<size_t>(
        1, static_cast<size_t>(std::lround(static_cast<double>(bgr.size()) / frames.size())));
    for (size_t f = 0; f < frames.size() && f * step < bgr.size(); ++f) {
      cv::Mat img = bgr[f * step];
      if (frames[f].width > 0 && (img.cols != frames[f].width || img.rows != frames[f].height))
        cv::resize(img, img, cv::Size(frames[f].width, frames[f].height), 0, 0, cv::INTER_AREA);
      for (const pose::Person &p : frames[f].people)
        frames[f].appearances.push_back(pose::track::person_appearance(img, p));
      cv::Mat g;
      cv::cvtColor(img, g, cv::COLOR_BGR2GRAY);
      gray.push_back(g);
    }
  }

  // The id figures (docs/ACCURACY.md "Tracking"), at the file's rate
  // and at half of it (every second frame: 50 -> 25 fps on the shared video).
  std::printf("\nid figures (network on every frame of the rate):\n");
  for (int step : {1, 2}) {
    std::vector<Frame> sub;
    for (size_t f = 0; f < frames.size(); f += static_cast<size_t>(step)) sub.push_back(frames[f]);
    const double fps = sub.size() > 1 ? (sub.size() - 1) / (sub.back().t - sub.front().t) : 0;
    // Today's defaults, then the tracker before issue 23 (one greedy pass,
    // no appearance, 30 frames of lifetime, every newcomer an id at once).
    pose::track::TrackerParams before;
    before.recent_first = false;
    before.min_appearance = 2.f;
    before.min_pair_appearance = 0.f;
    before.max_lost_frames = 30;
    before.max_new_overlap = 2.f;
    pose::track::TrackerParams no_appearance;
    no_appearance.min_appearance = 2.f;
    no_appearance.min_pair_appearance = 0.f;
    const std::pair<const char *, pose::track::TrackerParams> settings[] = {
        {"defaults", {}}, {"defaults without appearance", no_appearance}, {"before", before}};
    for (const auto &[label, tp] : settings) {
      char name[64];
      std::snprintf(name, sizeof name, "%s, %.0f fps", label, fps);
      print_ids(name, id_figures(run(sub, tp, 1, !gray.empty())));
    }
  }

  // Jitter, and how far smoothing moves keypoints from the detections.
  std::printf(
      "\nsmoothing (min-cutoff Hz, beta): jitter px, jitter in sizes, mean |out - raw| in sizes, "
      "OKS(out, raw)\n");
  struct Setting {
    bool smooth;
    float min_cutoff, beta;
  };
  for (const Setting &s :
       {Setting{false, 1, 0}, Setting{true, 1, 0}, Setting{true, 1, 1}, Setting{true, 1, 3},
        Setting{true, 1, 10}, Setting{true, 0.5f, 3}, Setting{true, 2, 3}, Setting{true, 3, 10}}) {
    pose::track::TrackerParams p;
    p.smooth = s.smooth;
    p.smoothing.min_cutoff = s.min_cutoff;
    p.smoothing.beta = s.beta;
    const auto out = run(frames, p, 1);
    const Jitter j = jitter_of(out, frames);
    double dev = 0, oks = 0;
    long n = 0, np = 0;
    for (size_t f = 0; f < out.size(); ++f)
      for (const auto &x : out[f]) {
        const float size = size_of(frames[f].people[static_cast<size_t>(x.detection)]);
        int common = 0;
        oks += pose::track::object_keypoint_similarity(x.keypoints, x.raw, sigmas, size * size,
                                                       &common);
        ++np;
        for (size_t k = 0; k < x.keypoints.size(); ++k)
          if (x.keypoints[k].valid) {
            dev += std::hypot(x.keypoints[k].x - x.raw[k].x, x.keypoints[k].y - x.raw[k].y) / size;
            ++n;
          }
      }
    if (s.smooth)
      std::printf("  smooth %.1f %4.1f: %.3f px  %.4f  %.4f  %.3f\n", s.min_cutoff, s.beta,
                  j.pixels, j.sizes, n ? dev / n : 0, np ? oks / np : 0);
    else
      std::printf("  raw         : %.3f px  %.4f\n", j.pixels, j.sizes);
  }

  // Predicted poses against the network's on the frames it would skip.
  std::printf(
      "\ninterval: mean OKS against the network's people on skipped frames (share with OKS >= "
      "0.5), predicted vs stale\n");
  for (int interval : {2, 3}) {
    pose::track::TrackerParams p;
    const auto out = run(frames, p, interval);
    int people_pred = 0, m_pred = 0, people_stale = 0, m_stale = 0;
    double sum_pred = 0, sum_stale = 0;
    for (size_t f = 0; f < frames.size(); ++f) {
      if (f % interval == 0) continue;
      std::vector<std::vector<pose::Keypoint>> pred, stale;
      for (const auto &x : out[f]) pred.push_back(x.keypoints);
      for (const auto &x : frames[f - f % interval].people) stale.push_back(x.keypoints);
      sum_pred += mean_oks_against(pred, frames[f].people, sigmas, &people_pred, &m_pred);
      sum_stale += mean_oks_against(stale, frames[f].people, sigmas, &people_stale, &m_stale);
    }
    std::printf("  %d: predicted %.3f (%.1f%%), stale %.3f (%.1f%%) over %d people\n", interval,
                sum_pred / std::max(1, people_pred), 100.0 * m_pred / std::max(1, people_pred),
                sum_stale / std::max(1, people_stale), 100.0 * m_stale / std::max(1, people_stale),
                people_pred);
  }
  if (argc < 3) return 0;

  // Lucas-Kanade: the keypoints of the last inferred frame followed through
  // the pixels to the skipped frame (a keypoint LK loses is left out).
  if (gray.size() != frames.size()) {
    std::fprintf(stderr, "%s: %zu frames decoded, the JSON lines have %zu\n", argv[2], gray.size(),
                 frames.size());
    return 1;
  }
  std::printf(
      "\nLucas-Kanade (21x21 window, 3 pyramid levels) from the last inferred frame: mean OKS "
      "(share >= 0.5)\n");
  for (int interval : {2, 3}) {
    int people = 0, matched = 0, skipped = 0;
    double sum = 0, seconds = 0;
    for (size_t f = 0; f < frames.size(); ++f) {
      if (f % interval == 0) continue;
      ++skipped;
      const std::clock_t start = std::clock();
      const size_t src = f - f % interval;
      // All keypoints of the frame in one call: one image pyramid.
      std::vector<cv::Point2f> from, to;
      std::vector<std::pair<size_t, size_t>> index;  // (person, keypoint)
      for (size_t i = 0; i < frames[src].people.size(); ++i)
        for (size_t k = 0; k < frames[src].people[i].keypoints.size(); ++k)
          if (frames[src].people[i].keypoints[k].valid) {
            from.emplace_back(frames[src].people[i].keypoints[k].x,
                              frames[src].people[i].keypoints[k].y);
            index.emplace_back(i, k);
          }
      std::vector<std::vector<pose::Keypoint>> moved;
      for (const pose::Person &p : frames[src].people) moved.emplace_back(p.keypoints.size());
      if (!from.empty()) {
        std::vector<uchar> status;
        std::vector<float> err;
        cv::calcOpticalFlowPyrLK(gray[src], gray[f], from, to, status, err, cv::Size(21, 21), 3);
        for (size_t i = 0; i < index.size(); ++i)
          if (status[i])
            moved[index[i].first][index[i].second] = {
                to[i].x, to[i].y,
                frames[src].people[index[i].first].keypoints[index[i].second].confidence, true};
      }
      seconds += static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
      sum += mean_oks_against(moved, frames[f].people, sigmas, &people, &matched);
    }
    std::printf("  %d: %.3f (%.1f%%) over %d people; %.2f ms of CPU per skipped frame\n", interval,
                sum / std::max(1, people), 100.0 * matched / std::max(1, people), people,
                1e3 * seconds / std::max(1, skipped));
  }
  return 0;
}
