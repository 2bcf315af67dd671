// The wait before a camera is rebuilt: capped exponential backoff with jitter.
// The n-th attempt after a failure waits min * 2^(n-1), at most max, then a
// random part of it is taken away ("equal jitter": between half and all of
// it), so that cameras that dropped together (a switch rebooting) do not all
// come back in the same instant. Plain C++.
#pragma once

#include <cstdint>
#include <random>

namespace pose::run {

class Backoff {
 public:
  // jitter: the fraction of each delay that is random (0: none, 0.5: equal jitter).
  Backoff(double min_s, double max_s, double jitter = 0.5, uint32_t seed = std::random_device{}());

  // The delay before the next attempt, in seconds; each call is one attempt.
  double next();
  // The camera came back (delivered a frame): the next failure starts from min again.
  void reset() { attempts_ = 0; }
  int attempts() const { return attempts_; }
  // The largest delay next() can give for the current attempt count (no jitter).
  double ceiling() const;

 private:
  double min_s_, max_s_, jitter_;
  int attempts_ = 0;
  std::mt19937 rng_;
};

}  // namespace pose::run
