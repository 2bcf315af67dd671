/* Saved keypoints read back onto frames: the two readers poseimport uses (and
 * posemeta's deprecated mode=import, until it goes), and the attach step.
 * Errors go to the element's bus with the file and the reason.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#pragma once

#include <gst/gst.h>

#include "gst/pose/pose_meta.h"

#include <map>
#include <string>

#include "pose_enum_types.h"  // GstPoseMetaFormat (pose_enums.h)

// The frames of one JSON-lines file or one OpenPose folder, by frame index,
// from load() to clear(). Streaming thread only.
class PoseImportFrames {
 public:
  // Warnings (a repeated frame) are logged in `category`.
  explicit PoseImportFrames(GstDebugCategory *category) : category_(category) {}
  ~PoseImportFrames() { clear(); }
  PoseImportFrames(const PoseImportFrames &) = delete;
  PoseImportFrames &operator=(const PoseImportFrames &) = delete;

  // Reads the whole file (format=json) or folder (format=openpose); false
  // after posting the error on `element`. An empty file or folder is an error:
  // a run that attaches no people because of a wrong path must not look like
  // success.
  bool load(GstElement *element, GstPoseMetaFormat format, const std::string &location);
  // Puts frame `frame`'s meta on `buf` (which must be writable) in place of
  // any it had, in `width` x `height` pixels (0: as stored); returns it, or
  // nullptr when the file has no such frame (the buffer is left as it was).
  GstPoseMeta *attach(GstBuffer *buf, guint64 frame, guint width, guint height) const;
  size_t size() const { return frames_.size(); }
  void clear();

 private:
  bool load_json_lines(GstElement *element, const std::string &location);
  bool load_openpose_dir(GstElement *element, const std::string &location);
  // Takes `holder` (a bare buffer carrying the frame's meta).
  void keep(guint64 frame, GstBuffer *holder);

  GstDebugCategory *category_;
  std::map<guint64, GstBuffer *> frames_;
};
