#include "pose/net/inference_pool.h"

#include <exception>
#include <utility>

namespace pose {

InferencePool::InferencePool(std::vector<std::unique_ptr<NetRunner>> runners)
    : runners_(std::move(runners)) {
  own_stream_ = scheduler_.add_stream();
  for (auto &r : runners_) threads_.emplace_back(&InferencePool::work, this, r.get());
}

InferencePool::~InferencePool() {
  std::vector<std::shared_ptr<Task>> left;
  {
    std::lock_guard<std::mutex> l(mutex_);
    stopping_ = true;
    std::vector<std::shared_ptr<Task>> expired;
    while (auto next = scheduler_.pop(Clock::time_point::min(), &expired))
      left.push_back(std::move(next->second));
  }
  cond_.notify_all();
  for (std::thread &t : threads_) t.join();
  for (auto &task : left) {
    Outcome o;
    o.error = "the inference pool was stopped before this frame ran";
    finish(*task, std::move(o));
  }
}

InferencePool::Job InferencePool::submit(const FrameView &frame) {
  return submit(own_stream_, frame);
}

InferencePool::StreamId InferencePool::open_stream(StreamOptions options) {
  std::lock_guard<std::mutex> l(mutex_);
  return scheduler_.add_stream(options);
}

void InferencePool::close_stream(StreamId id) {
  std::vector<std::shared_ptr<Task>> left;
  {
    std::lock_guard<std::mutex> l(mutex_);
    left = scheduler_.remove_stream(id);
  }
  finish_dropped(left, "cancelled: its stream was closed before it ran", true);
}

void InferencePool::cancel_waiting(StreamId id) {
  std::vector<std::shared_ptr<Task>> left;
  {
    std::lock_guard<std::mutex> l(mutex_);
    left = scheduler_.cancel(id);
  }
  finish_dropped(left, "cancelled: its stream was flushed before it ran", true);
}

InferencePool::Job InferencePool::submit(StreamId id, const FrameView &frame,
                                         std::optional<Clock::time_point> deadline) {
  auto task = std::make_shared<Task>();
  task->frame = frame;
  task->submitted = Clock::now();
  Job job = task->promise.get_future().share();
  std::vector<std::shared_ptr<Task>> dropped;
  {
    std::lock_guard<std::mutex> l(mutex_);
    dropped = scheduler_.push(id, std::move(task), deadline);
  }
  cond_.notify_one();
  finish_dropped(dropped, "dropped: a newer frame of its stream replaced it before it ran");
  return job;
}

InferencePool::StreamCounters InferencePool::counters(StreamId id) {
  std::lock_guard<std::mutex> l(mutex_);
  return scheduler_.counters(id);
}

size_t InferencePool::streams() {
  std::lock_guard<std::mutex> l(mutex_);
  return scheduler_.streams() - 1;  // not the pool's own
}

void InferencePool::finish(Task &task, Outcome outcome) {
  outcome.took =
      std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - task.submitted);
  task.promise.set_value(std::move(outcome));
}

void InferencePool::finish_dropped(std::vector<std::shared_ptr<Task>> &tasks, const char *why,
                                   bool cancelled) {
  for (auto &task : tasks) {
    Outcome o;
    o.dropped = !cancelled;
    o.cancelled = cancelled;
    o.error = why;
    finish(*task, std::move(o));
  }
}

void InferencePool::work(NetRunner *runner) {
  for (;;) {
    std::shared_ptr<Task> task;
    std::vector<std::shared_ptr<Task>> expired;
    {
      std::unique_lock<std::mutex> l(mutex_);
      cond_.wait(l, [this] { return stopping_ || !scheduler_.empty(); });
      if (stopping_) return;
      auto next = scheduler_.pop(Clock::now(), &expired);
      if (next) task = std::move(next->second);
    }
    finish_dropped(expired, "dropped: its deadline passed while it waited");
    if (!task) continue;
    Outcome o;
    const auto t0 = Clock::now();
    try {
      o.ok = runner->run(task->frame, &o.result, &o.error);
    } catch (const std::exception &e) {
      o.ok = false;
      o.error = e.what();
    }
    o.forward = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0);
    finish(*task, std::move(o));
  }
}

}  // namespace pose

namespace pose {

InstanceRegistry<SharedNetwork> &shared_networks() {
  static InstanceRegistry<SharedNetwork> registry;
  return registry;
}

}  // namespace pose
