/* gst-pose: posepaf's frames in parallel (parallel-frames > 1): the frames
 * between submit and push, and the output task that pushes them in order.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * The upstream thread maps each frame, hands it to the inference pool and
 * adds it here (wait_for_room, then add); the output task on the source pad
 * takes the oldest, lets the element finish it (wait for its job, attach its
 * tensor) and pushes it, so frames leave in order while the next ones run and
 * everything downstream runs beside the network. Serialized events and the
 * DRAIN query wait until every frame before them has been pushed (drain), so
 * nothing overtakes a frame; a flush drops the frames in flight (discard).
 *
 * Threads: add/wait_for_room from the upstream thread, the loop on the source
 * pad's task, the flush calls from whoever sends FLUSH_START/STOP or changes
 * the state. One mutex guards everything; one condition signals every change.
 */
#pragma once

#include <gst/gst.h>
#include <gst/video/video.h>

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>

#include "gst/pose/pose_types.h"
#include "pose/net/inference_pool.h"

// A frame between submit and push: its buffer, mapped for the worker that
// reads it, and its job (none for a frame that inference-interval skips: it
// carries the tensor of the frame before it, known once that one is done).
struct PosePafPendingFrame {
  PosePafPendingFrame() = default;
  PosePafPendingFrame(const PosePafPendingFrame &) = delete;
  PosePafPendingFrame &operator=(const PosePafPendingFrame &) = delete;
  ~PosePafPendingFrame();
  // The worker is done with the pixels once its job is.
  void unmap();
  GstBuffer *take_buffer();

  GstBuffer *buffer = nullptr;  // owned, writable
  GstVideoFrame frame;
  bool mapped = false;
  pose::InferencePool::Job job;
  guint64 index = 0;
  GstPoseModelType type = GST_POSE_MODEL_TYPE_COCO_18;
};

class PosePafFrameQueue {
 public:
  // Called by the output task for each frame, in order: GST_FLOW_OK pushes
  // the buffer, GST_BASE_TRANSFORM_FLOW_DROPPED goes on without it (the
  // callback said why), anything else pauses the task with that flow.
  using Finish = std::function<GstFlowReturn(PosePafPendingFrame *)>;

  // `srcpad`: the element's source pad (a reference is kept).
  PosePafFrameQueue(GstPad *srcpad, Finish finish);
  ~PosePafFrameQueue();
  PosePafFrameQueue(const PosePafFrameQueue &) = delete;
  PosePafFrameQueue &operator=(const PosePafFrameQueue &) = delete;

  // Upstream thread: waits until fewer than `room` frames are in flight, so
  // that with every worker taken frames back up upstream (where a leaky
  // queue drops them), not here. GST_FLOW_FLUSHING when flushing, the output
  // task's flow once a push failed, else GST_FLOW_OK.
  GstFlowReturn wait_for_room(size_t room);
  // Upstream thread: the frame goes behind the others and the output task
  // runs (started if it was not).
  void add(std::unique_ptr<PosePafPendingFrame> frame);

  // Until every frame added has been pushed, or pushing stopped (flush, or a
  // flow error, whose frames are dropped). Returns the output task's flow.
  GstFlowReturn drain();
  // Drops the frames not pushed yet (each after its worker is done with it).
  void discard();

  // FLUSH_START: waiting threads wake and the task takes no more frames;
  // pause_output() once the flush has reached downstream (the push in
  // progress then returns FLUSHING).
  void begin_flush() { set_flushing(true); }
  void pause_output();
  // FLUSH_STOP, or start(): frames are taken again (after discard()).
  void end_flush() { set_flushing(false); }
  // PAUSED -> READY, before the pads deactivate: the task must not be
  // waiting for frames while its pad's stream lock is taken.
  void stop_output();

 private:
  static void loop_trampoline(gpointer self);
  void loop();
  void set_flushing(bool flushing);

  GstPad *srcpad_;
  Finish finish_;
  std::mutex lock_;
  std::condition_variable changed_;
  std::deque<std::unique_ptr<PosePafPendingFrame>> pending_;  // in frame order
  bool pushing_ = false;                 // the task holds a frame it took from pending_
  bool flushing_ = false;                // flush or stop: nothing is added or pushed
  GstFlowReturn out_ret_ = GST_FLOW_OK;  // the task's last push
};
