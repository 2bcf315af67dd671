#include "pose/run/backoff.h"

#include <algorithm>
#include <cmath>

namespace pose::run {

Backoff::Backoff(double min_s, double max_s, double jitter, uint32_t seed)
    : min_s_(min_s),
      max_s_(std::max(min_s, max_s)),
      jitter_(std::clamp(jitter, 0.0, 1.0)),
      rng_(seed) {}

double Backoff::ceiling() const {
  // 2^attempts grows past any cap long before it overflows a double.
  const double grown = min_s_ * std::pow(2.0, std::min(attempts_, 60));
  return std::min(grown, max_s_);
}

double Backoff::next() {
  const double cap = ceiling();
  ++attempts_;
  std::uniform_real_distribution<double> random_part(0.0, cap * jitter_);
  return cap - random_part(rng_);
}

}  // namespace pose::run
