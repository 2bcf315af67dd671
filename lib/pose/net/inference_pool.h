// Several frames through the network at once: one NetRunner and one thread per
// worker, frames handed to whichever worker is free, each result waited for
// through its own Job, a std::shared_future (the caller keeps the Jobs in frame
// order and takes the results in that order).
//
// Why: on a CPU with few cores one forward split over all of them pays for it
// at every layer (OpenMP barriers, a thread spinning or sleeping while its
// partner finishes, a partner descheduled by the decoder or the encoder). Two
// frames side by side on one thread each have no barrier at all and keep both
// cores busy while the rest of the pipeline runs between them
// (docs/PERFORMANCE.md, "Frames in parallel"). The price is latency: a frame
// takes one single-threaded forward, and waits for the frame before it.
//
// Streams: several producers may share one pool (posepaf's `instance`, one
// stream per element). Each has its own queue and the workers take frames
// round-robin among the streams with a frame waiting (FairScheduler), so a
// fast producer cannot starve a slow one. A stream may bound its waiting
// frames (a newer one pushes the oldest out) and give each frame a deadline;
// such frames finish as `dropped` without running.
//
// No GStreamer types: posepaf's `parallel-frames` and `instance` are built on it.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "pose/net/fair_scheduler.h"
#include "pose/net/net_runner.h"

namespace pose {

class InferencePool {
 public:
  using Clock = std::chrono::steady_clock;

  struct Outcome {
    bool ok = false;
    // Not run (ok is false): pushed out of its stream's queue by a newer
    // frame or still waiting at its deadline (error says which) ...
    bool dropped = false;
    // ... or taken out by close_stream() / cancel_waiting() (a flush or stop).
    bool cancelled = false;
    RunResult result;   // owns its tensor
    std::string error;  // when !ok
    // From submit() to the result: queueing behind other frames included.
    std::chrono::nanoseconds took{0};
    // The forward alone (preprocess + forward + merge), 0 when not run.
    std::chrono::nanoseconds forward{0};
  };

  // One frame's forward: get() blocks until a worker is done with the frame,
  // whose pixels must stay valid until then (or until the pool is destroyed).
  // Every job is finished: run, dropped, cancelled or failed.
  using Job = std::shared_future<Outcome>;

  // A queued frame and the promise of its outcome.
  struct Task {
    FrameView frame;
    Clock::time_point submitted;
    std::promise<Outcome> promise;
  };
  using Scheduler = FairScheduler<std::shared_ptr<Task>>;
  using StreamId = Scheduler::StreamId;
  using StreamOptions = Scheduler::StreamOptions;
  using StreamCounters = Scheduler::Counters;

  // One worker thread per runner; each runner is used by its thread only.
  explicit InferencePool(std::vector<std::unique_ptr<NetRunner>> runners);
  // Finishes the jobs already taken by a worker, fails the others ("the pool
  // was stopped") and joins the threads.
  ~InferencePool();
  InferencePool(const InferencePool &) = delete;
  InferencePool &operator=(const InferencePool &) = delete;

  size_t workers() const { return threads_.size(); }
  // The first runner (for its configuration and engine description).
  const NetRunner &runner() const { return *runners_.front(); }

  // Queues the frame on the pool's own stream (unbounded, FIFO); never
  // blocks (the caller bounds how many frames it has in flight).
  Job submit(const FrameView &frame);

  // A producer's own queue.
  StreamId open_stream(StreamOptions options = {});
  // Its waiting frames finish as dropped ("cancelled"); frames a worker has
  // taken finish normally.
  void close_stream(StreamId id);
  // A flush: the waiting frames finish as dropped, the stream stays open.
  void cancel_waiting(StreamId id);
  // Queues the frame on the stream; never blocks. A frame pushed out of a
  // bounded queue, or still waiting at `deadline`, finishes as dropped.
  Job submit(StreamId id, const FrameView &frame, std::optional<Clock::time_point> deadline = {});
  StreamCounters counters(StreamId id);
  size_t streams();

 private:
  void work(NetRunner *runner);
  static void finish(Task &task, Outcome outcome);
  static void finish_dropped(std::vector<std::shared_ptr<Task>> &tasks, const char *why,
                             bool cancelled = false);

  std::vector<std::unique_ptr<NetRunner>> runners_;
  std::mutex mutex_;
  std::condition_variable cond_;
  Scheduler scheduler_;
  StreamId own_stream_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace pose

#include "pose/net/shared_instance.h"

namespace pose {

// A network shared by name (posepaf's `instance`): its pool, and what its
// creator learnt from its start-up probe.
struct SharedNetwork {
  std::unique_ptr<InferencePool> pool;
  int output_channels = 0;
};

// The process's shared networks, by instance name.
InstanceRegistry<SharedNetwork> &shared_networks();

}  // namespace pose
