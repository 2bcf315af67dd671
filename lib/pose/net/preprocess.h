// Frame -> network input blob: colour conversion, resize (stretch or
// letterbox, using compute_geometry's rounding), value scaling, HWC -> NCHW.
//
// Pure OpenCV; the GStreamer glue fills a FrameView from a mapped GstVideoFrame
// (plane pointers and strides, so padded rows are handled).
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "pose/geometry.h"

namespace pose {

enum class PixelFormat { kBgr, kRgb, kBgrx, kRgbx, kBgra, kRgba, kI420, kNv12, kGray8 };

// A frame in memory; only planes[0..n) are used (n = 1 packed, 2 NV12, 3 I420).
struct FrameView {
  PixelFormat format = PixelFormat::kBgr;
  int width = 0, height = 0;
  const unsigned char *planes[3] = {nullptr, nullptr, nullptr};
  size_t strides[3] = {0, 0, 0};  // bytes per row
};

// What a model family wants as input values: value = pixel * scale + offset,
// per BGR channel, after the resize; padding pixels get pad_pixel first.
struct InputSpec {
  double scale = 1.0;
  double offset = 0.0;
  double pad_pixel = 0.0;  // raw 0..255 value of letterbox padding
  ResizeMode mode = ResizeMode::kStretch;
  bool swap_rb = false;  // feed RGB instead of BGR
};

// tf-pose-estimation: BGR 0..255 as read by OpenCV, stretched to the net size.
InputSpec tf_pose_input_spec();
// OpenPose Caffe models: BGR x/256 - 0.5, top-left letterbox, padding 0 (-0.5).
InputSpec openpose_input_spec();

// The largest network input side accepted, set or derived: 4096 is ten times
// the usual 368-432 and already needs about 4 GB per forward; a derived width
// has no other bound (a 1280x1 frame at net-height 368 would ask for 471,040).
inline constexpr int kMaxNetSide = 4096;

// The network input size for a frame: net_width == -1 keeps the frame's aspect
// ratio with the width rounded to a multiple of `multiple` (OpenPose's -1x368).
// Returns false (and sets *error) for sizes that are not multiples of it and
// for sides over kMaxNetSide. 16
// for most models; 8 where the network allows it (OpenVINO IR models, whose
// own sizes such as 456x256 are multiples of 8 only: net_size_multiple()).
bool resolve_net_size(int net_width, int net_height, int frame_width, int frame_height,
                      int *out_width, int *out_height, std::string *error, int multiple = 16);

// Reusable preprocessing state: buffers are kept across frames so the per-frame
// cost is the conversion itself, not allocation.
class Preprocessor {
 public:
  // Writes a 1x3xHxW CV_32F blob for geometry.net_width x net_height into
  // *blob (reallocated only when the size changes). geometry must have frame
  // and net sizes and mode set; compute_geometry() fills its content box,
  // which is what the resize uses. Returns false with *error on bad input.
  bool run(const FrameView &frame, const InputSpec &spec, NetGeometry &geometry, cv::Mat *blob,
           std::string *error);

 private:
  cv::Mat bgr_full_, resized_, bgr_content_, canvas_, even_y_;
  cv::Mat uv_, small_y_, small_uv_;
};

}  // namespace pose
