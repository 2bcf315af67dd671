// A GstBuffer holding a BGR cv::Mat as a packed video frame (stride as
// GstVideoInfo gives it), for the GstCheck tests that push real pictures
// through an element.
#pragma once

#include <opencv2/core.hpp>

// Include after <gst/check/gstcheck.h> (fail_unless): its macros break
// headers included after it.
#include <gst/check/gstcheck.h>
#include <gst/video/video.h>

inline GstBuffer *pose_test_bgr_buffer(const cv::Mat &bgr) {
  GstVideoInfo info;
  gst_video_info_set_format(&info, GST_VIDEO_FORMAT_BGR, bgr.cols, bgr.rows);
  GstBuffer *buf = gst_buffer_new_allocate(nullptr, GST_VIDEO_INFO_SIZE(&info), nullptr);
  GstVideoFrame f;
  fail_unless(gst_video_frame_map(&f, &info, buf, GST_MAP_WRITE));
  bgr.copyTo(cv::Mat(bgr.rows, bgr.cols, CV_8UC3, GST_VIDEO_FRAME_PLANE_DATA(&f, 0),
                     GST_VIDEO_FRAME_PLANE_STRIDE(&f, 0)));
  gst_video_frame_unmap(&f);
  return buf;
}
