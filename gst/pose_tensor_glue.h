/* The GstPoseTensorMeta that posepaf attaches, as the core library's types:
 * one conversion for every element that reads the tensor (poseparse,
 * poseoverlay, posemeta's part candidates).
 */
#pragma once

#include <cstddef>

#include "gst/pose/pose_tensor_meta.h"
#include "pose/geometry.h"
#include "pose/tensor.h"

// The tensor's floats, strides in elements; valid while the meta is.
static inline pose::TensorView gst_pose_tensor_view(const GstPoseTensorMeta *tm) {
  pose::TensorView view;
  view.data = tm->data;
  view.channels = static_cast<int>(tm->channels);
  view.height = static_cast<int>(tm->height);
  view.width = static_cast<int>(tm->width);
  view.channel_stride = static_cast<std::ptrdiff_t>(tm->channel_stride);
  view.row_stride = static_cast<std::ptrdiff_t>(tm->row_stride);
  view.col_stride = static_cast<std::ptrdiff_t>(tm->col_stride);
  return view;
}

// Cells -> pixels of the frame of tm->frame_width x tm->frame_height.
static inline pose::CellTransform gst_pose_tensor_cell_transform(const GstPoseTensorMeta *tm) {
  pose::CellTransform transform;
  transform.scale_x = tm->scale_x;
  transform.offset_x = tm->offset_x;
  transform.scale_y = tm->scale_y;
  transform.offset_y = tm->offset_y;
  return transform;
}
