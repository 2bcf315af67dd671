#include "pose/inference_pool.h"

#include <exception>
#include <utility>

namespace pose {

const InferencePool::Outcome &InferencePool::Job::wait() {
  std::unique_lock<std::mutex> l(mutex);
  cond.wait(l, [this] { return finished; });
  return outcome;
}

bool InferencePool::Job::done() {
  std::lock_guard<std::mutex> l(mutex);
  return finished;
}

InferencePool::InferencePool(std::vector<std::unique_ptr<NetRunner>> runners)
    : runners_(std::move(runners)) {
  for (auto &r : runners_) threads_.emplace_back(&InferencePool::work, this, r.get());
}

InferencePool::~InferencePool() {
  std::deque<std::shared_ptr<Job>> left;
  {
    std::lock_guard<std::mutex> l(mutex_);
    stopping_ = true;
    left.swap(queue_);
  }
  cond_.notify_all();
  for (std::thread &t : threads_) t.join();
  for (auto &job : left) {
    Outcome o;
    o.error = "the inference pool was stopped before this frame ran";
    finish(*job, std::move(o));
  }
}

std::shared_ptr<InferencePool::Job> InferencePool::submit(const FrameView &frame) {
  auto job = std::make_shared<Job>();
  job->frame = frame;
  job->submitted = std::chrono::steady_clock::now();
  {
    std::lock_guard<std::mutex> l(mutex_);
    queue_.push_back(job);
  }
  cond_.notify_one();
  return job;
}

void InferencePool::finish(Job &job, Outcome outcome) {
  outcome.took = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::steady_clock::now() - job.submitted);
  {
    std::lock_guard<std::mutex> l(job.mutex);
    job.outcome = std::move(outcome);
    job.finished = true;
  }
  job.cond.notify_all();
}

void InferencePool::work(NetRunner *runner) {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock<std::mutex> l(mutex_);
      cond_.wait(l, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    Outcome o;
    try {
      o.ok = runner->run(job->frame, &o.result, &o.error);
    } catch (const std::exception &e) {
      o.ok = false;
      o.error = e.what();
    }
    finish(*job, std::move(o));
  }
}

}  // namespace pose
