// Percentiles of the last N durations (posepaf's inference-time statistics):
// a fixed ring, so a long run neither grows nor averages away a slowdown.
// No GStreamer types; not thread-safe (the caller locks).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace pose {

class RecentDurations {
 public:
  explicit RecentDurations(size_t capacity = 128) : capacity_(capacity) {}
  void add(double ms) {
    if (values_.size() < capacity_)
      values_.push_back(ms);
    else
      values_[next_] = ms;
    next_ = (next_ + 1) % capacity_;
  }
  void clear() {
    values_.clear();
    next_ = 0;
  }
  size_t size() const { return values_.size(); }
  // The q-quantile (0..1) of the values kept, nearest rank; 0 when empty.
  double quantile(double q) const {
    if (values_.empty()) return 0.0;
    std::vector<double> sorted = values_;
    const size_t rank = std::min(sorted.size() - 1, static_cast<size_t>(q * sorted.size()));
    std::nth_element(sorted.begin(), sorted.begin() + rank, sorted.end());
    return sorted[rank];
  }

 private:
  size_t capacity_;
  std::vector<double> values_;
  size_t next_ = 0;
};

}  // namespace pose

namespace pose {

// When to announce a new latency (posepaf's LATENCY message): each message
// makes the pipeline query and redistribute its latency, so only a change
// that matters and lasts is announced.
//   - The first estimate is announced at once (nothing was reported before).
//   - Up: the estimate is more than 25 % and more than 2 ms above the value
//     last reported, for 5 estimates in a row (a latency reported too low
//     makes a live sink drop frames as late).
//   - Down: it is below 60 % of the value last reported, for 5 in a row (too
//     high only delays the pipeline).
//   - Never two announcements fewer than 30 estimates apart.
// A steady run, with the scatter of a shared machine, announces once or
// twice (the first estimate rests on one frame, the median may correct it).
class LatencyHysteresis {
 public:
  static constexpr double kRise = 1.25, kRiseMinMs = 2.0, kFall = 0.6;
  static constexpr int kSustain = 5, kMinSpacing = 30;

  void reset() { *this = LatencyHysteresis(); }
  // The value answered to a LATENCY query (the reference of the band).
  void reported(double ms) { reported_ms_ = ms; }
  double reported() const { return reported_ms_; }
  // A new estimate; true when it should be announced (it then becomes the
  // value reported).
  bool update(double estimate_ms) {
    ++since_last_;
    if (!announced_any_) {
      if (estimate_ms <= 0) return false;
      return announce(estimate_ms);
    }
    const bool rise = estimate_ms > reported_ms_ * kRise && estimate_ms - reported_ms_ > kRiseMinMs;
    const bool fall = estimate_ms < reported_ms_ * kFall;
    outside_ = rise || fall ? outside_ + 1 : 0;
    if (outside_ >= kSustain && since_last_ >= kMinSpacing) return announce(estimate_ms);
    return false;
  }

 private:
  bool announce(double ms) {
    announced_any_ = true;
    reported_ms_ = ms;
    outside_ = 0;
    since_last_ = 0;
    return true;
  }
  bool announced_any_ = false;
  double reported_ms_ = 0;
  int outside_ = 0;
  int since_last_ = 0;
};

}  // namespace pose
