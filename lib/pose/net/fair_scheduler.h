// Frames of several streams queued for a few workers, taken round-robin
// among the streams that have a frame waiting: one queue per stream, so a
// stream that floods its queue (a file read as fast as it decodes) gets one
// turn in each round like every other, and never starves a live camera.
//
// A stream may bound its queue (`max_waiting`): a live camera keeps only its
// newest frames, the older one is dropped to make room (a frame behind a newer
// one of the same camera is not worth running). Each frame may carry a
// deadline: one that is still waiting when its deadline passes is dropped
// when a worker would take it. Both drops are counted per stream.
//
// Not thread-safe: the caller (InferencePool) holds its own lock around every
// call. No GStreamer types.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <utility>
#include <vector>

namespace pose {

template <class Item>
class FairScheduler {
 public:
  using Clock = std::chrono::steady_clock;
  using StreamId = uint64_t;

  struct StreamOptions {
    // Frames that may wait (not yet taken by a worker); 0 = no bound (the
    // producer bounds itself, as posepaf does for a stream that is not live).
    size_t max_waiting = 0;
  };
  struct Counters {
    uint64_t queued = 0;            // push() calls
    uint64_t taken = 0;             // given to a worker by pop()
    uint64_t dropped_full = 0;      // pushed out by a newer frame (max_waiting)
    uint64_t dropped_deadline = 0;  // still waiting at its deadline
    uint64_t cancelled = 0;         // removed by cancel() or remove_stream()
  };

  StreamId add_stream(StreamOptions options = {}) {
    const StreamId id = next_id_++;
    streams_[id].options = options;
    return id;
  }
  // The stream's waiting frames, which it no longer schedules (the caller
  // fails them); its counters go with it.
  std::vector<Item> remove_stream(StreamId id) {
    std::vector<Item> left = cancel(id);
    streams_.erase(id);
    return left;
  }
  // Takes the stream's waiting frames out (a flush), counted as cancelled.
  std::vector<Item> cancel(StreamId id) {
    std::vector<Item> left;
    auto it = streams_.find(id);
    if (it == streams_.end()) return left;
    for (Entry &e : it->second.waiting) left.push_back(std::move(e.item));
    it->second.counters.cancelled += left.size();
    waiting_ -= left.size();
    it->second.waiting.clear();
    return left;
  }

  // Queues the item at the back of its stream. Returns the frames dropped to
  // make room (the oldest first), for the caller to finish as dropped. An
  // unknown stream takes nothing: the item comes back as dropped.
  std::vector<Item> push(StreamId id, Item item, std::optional<Clock::time_point> deadline = {}) {
    std::vector<Item> dropped;
    auto it = streams_.find(id);
    if (it == streams_.end()) {
      dropped.push_back(std::move(item));
      return dropped;
    }
    Stream &s = it->second;
    ++s.counters.queued;
    if (s.options.max_waiting > 0) {
      while (s.waiting.size() >= s.options.max_waiting) {
        dropped.push_back(std::move(s.waiting.front().item));
        s.waiting.pop_front();
        ++s.counters.dropped_full;
        --waiting_;
      }
    }
    s.waiting.push_back(Entry{std::move(item), deadline});
    ++waiting_;
    return dropped;
  }

  // The next frame for a worker: the oldest of the next stream in the round
  // (after the one served last) that has a frame whose deadline has not passed
  // at `now`. Frames past their deadline met on the way go to *expired.
  // nullopt when nothing is waiting.
  std::optional<std::pair<StreamId, Item>> pop(Clock::time_point now, std::vector<Item> *expired) {
    if (streams_.empty() || waiting_ == 0) return std::nullopt;
    // Streams in id order, starting after the last one served.
    auto it = streams_.upper_bound(last_served_);
    for (size_t visited = 0; visited < streams_.size(); ++visited, ++it) {
      if (it == streams_.end()) it = streams_.begin();
      Stream &s = it->second;
      while (!s.waiting.empty()) {
        Entry e = std::move(s.waiting.front());
        s.waiting.pop_front();
        --waiting_;
        if (e.deadline && *e.deadline < now) {
          ++s.counters.dropped_deadline;
          if (expired) expired->push_back(std::move(e.item));
          continue;
        }
        ++s.counters.taken;
        last_served_ = it->first;
        return std::make_pair(it->first, std::move(e.item));
      }
    }
    return std::nullopt;
  }

  bool empty() const { return waiting_ == 0; }
  size_t waiting() const { return waiting_; }
  size_t waiting(StreamId id) const {
    auto it = streams_.find(id);
    return it == streams_.end() ? 0 : it->second.waiting.size();
  }
  size_t streams() const { return streams_.size(); }
  Counters counters(StreamId id) const {
    auto it = streams_.find(id);
    return it == streams_.end() ? Counters() : it->second.counters;
  }

 private:
  struct Entry {
    Item item;
    std::optional<Clock::time_point> deadline;
  };
  struct Stream {
    StreamOptions options;
    std::deque<Entry> waiting;
    Counters counters;
  };

  std::map<StreamId, Stream> streams_;
  StreamId next_id_ = 1;
  StreamId last_served_ = 0;  // ids start at 1: the first round starts at the first stream
  size_t waiting_ = 0;
};

}  // namespace pose
