// parse() time against the number of people, on the paper's ground-truth
// fields (tests/lib/field_renderer) at the tf-pose grid of 54x46 cells
// (432x368 net input), COCO-18, single thread. Run directly:
//   build/tests/bench/bench_parse --benchmark_min_time=0.5
// or through meson: meson test -C build --benchmark bench_parse
// TODO(lead): a real-model benchmark (network output of tfpose-p3.jpg through
// the net runner) belongs next to this one once the loader exists.
#include <benchmark/benchmark.h>

#include <random>

#include "field_renderer.h"
#include "pose/parse.h"

namespace {

using pose::testing::TruthPerson;

// N people on the 8 x 5 layout of the 40-person test, spread over the slots.
pose::testing::Fields scene(const pose::ModelDef &m, int people) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> sub(0.f, 0.8f);
  std::vector<TruthPerson> truth;
  for (int i = 0; i < people; ++i) {
    const int slot = (i * 40) / people;
    const int row = slot / 8, col = slot % 8;
    truth.push_back(pose::testing::template_person(m, col * 6.75f + 1.0f + sub(rng), row * 9.2f + 0.2f + sub(rng),
                                                   1.0f, 0.15f, rng));
  }
  return pose::testing::render_fields(m, truth);
}

void BM_Parse(benchmark::State &state) {
  const pose::ModelDef &m = pose::model_def(pose::ModelType::kCoco18);
  const int n = static_cast<int>(state.range(0));
  const pose::testing::Fields f = scene(m, n);
  const pose::ParseParams params;
  const pose::CellTransform t;
  size_t found = 0;
  for (auto _ : state) {
    pose::ParseResult r = pose::parse(m, f.view(), t, params, 8.f);
    found = r.people.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["people_found"] = static_cast<double>(found);
  if (static_cast<int>(found) != n) state.SkipWithError("wrong number of people found");
}
BENCHMARK(BM_Parse)->Arg(1)->Arg(5)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMicrosecond);

// The peak step alone (all 18 heatmaps), to see where the time goes.
void BM_FindPeaks(benchmark::State &state) {
  const pose::ModelDef &m = pose::model_def(pose::ModelType::kCoco18);
  const pose::testing::Fields f = scene(m, static_cast<int>(state.range(0)));
  const pose::TensorView v = f.view();
  for (auto _ : state) {
    for (int p = 0; p < m.num_parts(); ++p)
      benchmark::DoNotOptimize(pose::find_peaks(v.channel(p), v.height, v.width, v.row_stride, v.col_stride, 0.05f, 127));
  }
}
BENCHMARK(BM_FindPeaks)->Arg(1)->Arg(10)->Arg(40)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
