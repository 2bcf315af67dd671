// Prints the ten COCO keypoint numbers of tools/coco_eval for an annotation
// file and a results file, one per line at full precision: the C++ side of the
// cross-check in test_coco_cross_check.py.
//   coco-eval-stats ANNOTATIONS.json RESULTS.json
#include <cstdio>

#include "coco_eval.h"

int main(int argc, char **argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s ANNOTATIONS.json RESULTS.json\n", argv[0]);
    return 2;
  }
  auto dataset = pose::eval::load_dataset(argv[1]);
  if (!dataset.ok()) {
    std::fprintf(stderr, "%s\n", dataset.error().c_str());
    return 1;
  }
  auto results = pose::eval::load_results(argv[2]);
  if (!results.ok()) {
    std::fprintf(stderr, "%s\n", results.error().c_str());
    return 1;
  }
  auto evaluated = pose::eval::evaluate(dataset.value(), results.value());
  if (!evaluated.ok()) {
    std::fprintf(stderr, "%s\n", evaluated.error().c_str());
    return 1;
  }
  for (double v : evaluated.value().stats) std::printf("%.17g\n", v);
  return 0;
}
