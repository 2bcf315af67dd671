/* gst-pose: posepaf's frames in parallel (posepaf_frame_queue.h).
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "posepaf_frame_queue.h"

#include <gst/base/gstbasetransform.h>

#include <utility>

GST_DEBUG_CATEGORY_EXTERN(gst_pose_paf_debug);
#define GST_CAT_DEFAULT gst_pose_paf_debug

PosePafPendingFrame::~PosePafPendingFrame() {
  unmap();  // waits for the worker first
  if (buffer) gst_buffer_unref(buffer);
}

void PosePafPendingFrame::unmap() {
  if (!mapped) return;
  if (job.valid()) job.wait();
  gst_video_frame_unmap(&frame);
  mapped = false;
}

GstBuffer *PosePafPendingFrame::take_buffer() {
  unmap();
  GstBuffer *b = buffer;
  buffer = nullptr;
  return b;
}

PosePafFrameQueue::PosePafFrameQueue(GstPad *srcpad, Finish finish)
    : srcpad_(GST_PAD(gst_object_ref(srcpad))), finish_(std::move(finish)) {}

// No task may outlive the queue it reads: stopped (and joined) here too, on
// the pad this queue holds a reference to (the element's pads are gone by
// finalize).
PosePafFrameQueue::~PosePafFrameQueue() {
  stop_output();
  discard();
  gst_object_unref(srcpad_);
}

GstFlowReturn PosePafFrameQueue::wait_for_room(size_t room) {
  std::unique_lock<std::mutex> l(lock_);
  changed_.wait(
      l, [this, room] { return flushing_ || out_ret_ != GST_FLOW_OK || pending_.size() < room; });
  if (flushing_) return GST_FLOW_FLUSHING;
  return out_ret_;
}

void PosePafFrameQueue::add(std::unique_ptr<PosePafPendingFrame> frame) {
  {
    std::lock_guard<std::mutex> l(lock_);
    pending_.push_back(std::move(frame));
  }
  changed_.notify_all();
  gst_pad_start_task(srcpad_, loop_trampoline, this, nullptr);
}

GstFlowReturn PosePafFrameQueue::drain() {
  std::unique_lock<std::mutex> l(lock_);
  changed_.wait(l, [this] {
    return flushing_ || out_ret_ != GST_FLOW_OK || (pending_.empty() && !pushing_);
  });
  return out_ret_;
}

void PosePafFrameQueue::discard() {
  std::deque<std::unique_ptr<PosePafPendingFrame>> dropped;
  {
    std::lock_guard<std::mutex> l(lock_);
    dropped.swap(pending_);
  }
  changed_.notify_all();
  // `dropped` goes here, outside the lock: each frame waits for its worker.
}

void PosePafFrameQueue::pause_output() { gst_pad_pause_task(srcpad_); }

void PosePafFrameQueue::stop_output() {
  set_flushing(true);
  gst_pad_stop_task(srcpad_);
}

void PosePafFrameQueue::set_flushing(bool flushing) {
  {
    std::lock_guard<std::mutex> l(lock_);
    flushing_ = flushing;
    if (!flushing) out_ret_ = GST_FLOW_OK;
  }
  changed_.notify_all();
}

void PosePafFrameQueue::loop_trampoline(gpointer self) {
  static_cast<PosePafFrameQueue *>(self)->loop();
}

// One frame per iteration, in order. Pauses itself when flushing or when
// downstream returned anything but OK (the upstream thread returns that on
// its next frame, from wait_for_room).
void PosePafFrameQueue::loop() {
  std::unique_ptr<PosePafPendingFrame> p;
  {
    std::unique_lock<std::mutex> l(lock_);
    changed_.wait(l, [this] { return flushing_ || !pending_.empty(); });
    if (flushing_) {
      l.unlock();
      gst_pad_pause_task(srcpad_);
      return;
    }
    p = std::move(pending_.front());
    pending_.pop_front();
    pushing_ = true;
  }
  changed_.notify_all();  // room for the next frame
  GstFlowReturn ret = finish_(p.get());
  if (ret == GST_BASE_TRANSFORM_FLOW_DROPPED)
    ret = GST_FLOW_OK;
  else if (ret == GST_FLOW_OK)
    ret = gst_pad_push(srcpad_, p->take_buffer());
  p.reset();
  {
    std::lock_guard<std::mutex> l(lock_);
    pushing_ = false;
    if (ret != GST_FLOW_OK && out_ret_ == GST_FLOW_OK) out_ret_ = ret;
  }
  changed_.notify_all();
  if (ret != GST_FLOW_OK) {
    GST_DEBUG_OBJECT(srcpad_, "output task pausing: %s", gst_flow_get_name(ret));
    gst_pad_pause_task(srcpad_);
  }
}
