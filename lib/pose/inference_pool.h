// Several frames through the network at once: one NetRunner and one thread per
// worker, frames handed to whichever worker is free, each result waited for
// through its own Job (the caller keeps the Jobs in frame order and takes the
// results in that order).
//
// Why: on a CPU with few cores one forward split over all of them pays for it
// at every layer (OpenMP barriers, a thread spinning or sleeping while its
// partner finishes, a partner descheduled by the decoder or the encoder). Two
// frames side by side on one thread each have no barrier at all and keep both
// cores busy while the rest of the pipeline runs between them
// (docs/PERFORMANCE.md, "Frames in parallel"). The price is latency: a frame
// takes one single-threaded forward, and waits for the frame before it.
//
// No GStreamer types: posepaf's `parallel-frames` is built on it.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "pose/net_runner.h"

namespace pose {

class InferencePool {
 public:
  struct Outcome {
    bool ok = false;
    RunResult result;   // owns its tensor
    std::string error;  // when !ok
    // From submit() to the result: queueing behind other frames included.
    std::chrono::nanoseconds took{0};
  };

  // One frame's forward. The frame's pixels must stay valid until wait()
  // returns (or the pool is destroyed).
  class Job {
   public:
    // Blocks until the worker is done with the frame.
    const Outcome &wait();
    bool done();

   private:
    friend class InferencePool;
    FrameView frame;
    std::chrono::steady_clock::time_point submitted;
    std::mutex mutex;
    std::condition_variable cond;
    bool finished = false;
    Outcome outcome;
  };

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

  // Queues the frame for the next free worker; never blocks (the caller
  // bounds how many frames it has in flight).
  std::shared_ptr<Job> submit(const FrameView &frame);

 private:
  void work(NetRunner *runner);
  static void finish(Job &job, Outcome outcome);

  std::vector<std::unique_ptr<NetRunner>> runners_;
  std::mutex mutex_;
  std::condition_variable cond_;
  std::deque<std::shared_ptr<Job>> queue_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace pose
