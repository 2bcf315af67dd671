/* posemeta format=openpose: OpenPose --write_json files, one per frame.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "posemeta_openpose.h"

#include <glib/gstdio.h>

#include <cerrno>

#include "gst/pose/pose_tensor_meta.h"
#include "pose/models.h"
#include "pose/parse/parse.h"
#include "pose_tensor_glue.h"

GST_DEBUG_CATEGORY_EXTERN(gst_pose_meta_export_debug);
#define GST_CAT_DEFAULT gst_pose_meta_export_debug

bool PoseMetaOpenPose::open(const std::string &folder, GstPoseKeypointScale scale,
                            bool part_candidates) {
  folder_ = folder;
  scale_ = scale;
  part_candidates_ = part_candidates;
  input_known_ = false;
  input_path_.clear();
  input_is_image_ = false;
  warned_no_tensor_ = false;
  if (g_mkdir_with_parents(folder.c_str(), 0755) != 0 || g_access(folder.c_str(), W_OK) != 0) {
    GST_ELEMENT_ERROR(
        element_, RESOURCE, OPEN_WRITE,
        ("Could not create or write to directory \"%s\": %s", folder.c_str(), g_strerror(errno)),
        (nullptr));
    return false;
  }
  return true;
}

// OpenPose's --part_candidates: every heatmap peak of each part, from the
// tensor meta posepaf attached (poseparse keeps it unless drop-tensor=true),
// found as poseparse finds them with the model's default threshold.
void PoseMetaOpenPose::part_candidates_of(GstBuffer *buf, std::vector<gfloat> *candidates,
                                          std::vector<guint> *counts) {
  GstPoseTensorMeta *tm = gst_buffer_get_pose_tensor_meta(buf);
  const int model_index = tm ? static_cast<int>(tm->model_type) : -1;
  if (model_index < 0 || model_index >= static_cast<int>(pose::all_models().size())) {
    if (!warned_no_tensor_) {
      warned_no_tensor_ = true;
      GST_ELEMENT_WARNING(element_, STREAM, FORMAT,
                          ("part-candidates needs the pose tensor of posepaf on the buffers"),
                          ("no GstPoseTensorMeta: keep posepaf upstream and poseparse "
                           "drop-tensor=false; the files get empty part candidates"));
    }
    return;
  }
  const auto model = static_cast<pose::ModelType>(model_index);
  const pose::ModelDef &def = pose::model_def(model);
  const pose::ParseParams params = pose::ParseParams::defaults_for(model);
  const pose::TensorView view = gst_pose_tensor_view(tm);
  const pose::CellTransform to_frame = gst_pose_tensor_cell_transform(tm);
  for (int part = 0; part < def.num_parts(); ++part) {
    const int channel = def.layout.heatmap_offset + part;
    std::vector<pose::Peak> peaks;
    if (channel < view.channels)
      peaks = pose::find_peaks(view.channel(channel), view.height, view.width, view.row_stride,
                               view.col_stride, params.peak_threshold, params.max_peaks_per_part,
                               params.refine_radius);
    for (const pose::Peak &pk : peaks) {
      candidates->push_back(static_cast<gfloat>(to_frame.to_frame_x(pk.x)));
      candidates->push_back(static_cast<gfloat>(to_frame.to_frame_y(pk.y)));
      candidates->push_back(pk.score);
    }
    counts->push_back(static_cast<guint>(peaks.size()));
  }
}

// The input file of the stream, as OpenPose names its output after it.
void PoseMetaOpenPose::find_input(GstPad *sinkpad, const GstVideoInfo *info) {
  if (input_known_) return;
  input_known_ = true;
  GstQuery *query = gst_query_new_uri();
  if (gst_pad_peer_query(sinkpad, query)) {
    gchar *uri = nullptr;
    gst_query_parse_uri(query, &uri);
    if (uri && g_str_has_prefix(uri, "file:")) {
      gchar *path = g_filename_from_uri(uri, nullptr, nullptr);
      if (path) input_path_ = path;
      g_free(path);
    }
    g_free(uri);
  }
  gst_query_unref(query);
  // A decoded still image has frame rate 0/1.
  input_is_image_ = !input_path_.empty() && info && GST_VIDEO_INFO_FPS_N(info) == 0;
  GST_INFO_OBJECT(element_, "OpenPose file names from %s (%s)",
                  input_path_.empty() ? "a stream" : input_path_.c_str(),
                  input_is_image_ ? "image" : "video");
}

bool PoseMetaOpenPose::write(GstPad *sinkpad, GstBuffer *buf, const GstPoseMeta *meta,
                             guint64 frame, const GstVideoInfo *info) {
  find_input(sinkpad, info);
  const guint width = info ? GST_VIDEO_INFO_WIDTH(info) : 0;
  const guint height = info ? GST_VIDEO_INFO_HEIGHT(info) : 0;
  std::vector<gfloat> candidates;
  std::vector<guint> counts;
  if (part_candidates_) part_candidates_of(buf, &candidates, &counts);
  gchar *text =
      gst_pose_meta_to_openpose_json_full(meta, scale_, width, height, candidates.data(),
                                          counts.data(), static_cast<guint>(counts.size()));
  // An image gives "<image>_keypoints.json", only frame 0 of it (more frames
  // with a still-image frame rate get the video form).
  gchar *name = gst_pose_openpose_json_filename_for_input(
      input_path_.empty() ? nullptr : input_path_.c_str(), input_is_image_ && frame == 0, frame);
  gchar *path = g_build_filename(folder_.c_str(), name, nullptr);
  GError *err = nullptr;
  const bool ok = g_file_set_contents(path, text, -1, &err);
  if (!ok) {
    GST_ELEMENT_ERROR(element_, RESOURCE, WRITE, ("Could not write \"%s\": %s", path, err->message),
                      (nullptr));
    g_error_free(err);
  }
  g_free(path);
  g_free(name);
  g_free(text);
  return ok;
}
