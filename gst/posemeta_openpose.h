/* posemeta format=openpose: one OpenPose --write_json file per frame in a
 * folder, named after the input file as OpenPose names them, with OpenPose's
 * --keypoint_scale and --part_candidates. Errors and warnings go to the
 * element's bus.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#pragma once

#include <gst/gst.h>
#include <gst/video/video.h>

#include <string>
#include <vector>

#include "gst/pose/pose_json.h"
#include "gst/pose/pose_meta.h"

// One folder, from open() to the next open(). Streaming thread only.
class PoseMetaOpenPose {
 public:
  explicit PoseMetaOpenPose(GstElement *element) : element_(element) {}
  PoseMetaOpenPose(const PoseMetaOpenPose &) = delete;
  PoseMetaOpenPose &operator=(const PoseMetaOpenPose &) = delete;

  // Creates the folder if missing; false after posting the error.
  bool open(const std::string &folder, GstPoseKeypointScale scale, bool part_candidates);
  // Writes frame `frame`'s file. `sinkpad`'s peer is asked once per open()
  // for the input file (OpenPose names its files after it); `info` (nullable)
  // is the video's. False after posting the error.
  bool write(GstPad *sinkpad, GstBuffer *buf, const GstPoseMeta *meta, guint64 frame,
             const GstVideoInfo *info);

 private:
  void find_input(GstPad *sinkpad, const GstVideoInfo *info);
  void part_candidates_of(GstBuffer *buf, std::vector<gfloat> *candidates,
                          std::vector<guint> *counts);

  GstElement *element_;
  std::string folder_;
  GstPoseKeypointScale scale_ = GST_POSE_KEYPOINT_SCALE_PIXELS;
  bool part_candidates_ = false;
  bool input_known_ = false;
  std::string input_path_;  // empty: a stream
  bool input_is_image_ = false;
  bool warned_no_tensor_ = false;
};
