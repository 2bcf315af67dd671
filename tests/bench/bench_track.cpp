// pose::track::Tracker cost per frame against the number of people: update()
// (association, motion model, with and without One Euro smoothing) and
// predict() (a frame the network skipped). People of COCO-18 walking with
// keypoint noise, all keypoints visible (the most work per person). Run:
//   build/tests/bench/bench_track --benchmark_min_time=0.5
// Budget (issue 13): under 0.2 ms per frame for 10 people, smoothing on.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "pose/models.h"
#include "pose/track/tracker.h"

namespace {

constexpr int kFrames = 256;  // a sequence, replayed (the tracker sees time go on)

// kFrames frames of n people on a 1280x720 frame, each walking at its own
// speed, keypoints with 2 px of noise.
std::vector<std::vector<pose::Person>> sequence(int n) {
  std::mt19937 rng(11);
  std::normal_distribution<float> noise(0.f, 2.f);
  std::uniform_real_distribution<float> speed(-3.f, 3.f);
  std::vector<float> vx(n), vy(n);
  for (int i = 0; i < n; ++i) vx[i] = speed(rng), vy[i] = speed(rng) / 3;
  std::vector<std::vector<pose::Person>> frames(kFrames);
  for (int f = 0; f < kFrames; ++f)
    for (int i = 0; i < n; ++i) {
      pose::Person p;
      const float x0 = 60.f + 120.f * (i % 10) + vx[i] * f,
                  y0 = 100.f + 300.f * (i / 10) + vy[i] * f;
      p.keypoints.resize(18);
      for (int k = 0; k < 18; ++k)
        p.keypoints[k] = {x0 + 20.f * (k % 3) + noise(rng), y0 + 30.f * (k / 3) + noise(rng), 0.8f,
                          true};
      p.num_parts = 18;
      p.score = 0.8f * 18;
      p.bbox_x = x0;
      p.bbox_y = y0;
      p.bbox_w = 40;
      p.bbox_h = 150;
      frames[f].push_back(std::move(p));
    }
  return frames;
}

// Args: people, smoothing (0/1).
void BM_TrackUpdate(benchmark::State &state) {
  const int n = static_cast<int>(state.range(0));
  const auto frames = sequence(n);
  pose::track::TrackerParams params;
  params.smooth = state.range(1) != 0;
  pose::track::Tracker tracker(pose::model_def(pose::ModelType::kCoco18), params);
  long f = 0;
  for (auto _ : state) {
    auto out = tracker.update(frames[f % kFrames], f / 50.0);
    benchmark::DoNotOptimize(out);
    ++f;
    // Replaying the sequence: start the tracks afresh, as after a seek.
    if (f % kFrames == 0) tracker.reset();
  }
  state.counters["tracks"] = static_cast<double>(tracker.n_tracks());
  state.counters["ids"] = static_cast<double>(tracker.next_id());
}
BENCHMARK(BM_TrackUpdate)
    ->ArgsProduct({{1, 5, 10, 20, 40}, {0, 1}})
    ->ArgNames({"people", "smooth"})
    ->Unit(benchmark::kMicrosecond);

// One inferred frame, then a predicted one (inference-interval=2): the time
// of the predicted frame alone.
void BM_TrackPredict(benchmark::State &state) {
  const int n = static_cast<int>(state.range(0));
  const auto frames = sequence(n);
  pose::track::TrackerParams params;
  params.smooth = true;
  pose::track::Tracker tracker(pose::model_def(pose::ModelType::kCoco18), params);
  long f = 0;
  for (auto _ : state) {
    state.PauseTiming();
    tracker.update(frames[f % kFrames], f / 50.0);
    state.ResumeTiming();
    auto out = tracker.predict((f + 1) / 50.0);
    benchmark::DoNotOptimize(out);
    f += 2;
    if (f % kFrames == 0) tracker.reset();
  }
}
BENCHMARK(BM_TrackPredict)->Arg(10)->ArgName("people")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
