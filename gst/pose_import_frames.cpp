/* Saved keypoints read back onto frames: JSON lines and OpenPose folders.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "pose_import_frames.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "gst/pose/pose_json.h"
#include "pose/io/regular_file.h"

// GST_ELEMENT_ERROR and GST_WARNING log in the owning element's category.
#define GST_CAT_DEFAULT category_

namespace {

constexpr const char *kKeypointsSuffix = "_keypoints.json";
constexpr size_t kFrameDigits = 12;

// Frame index of an OpenPose file name "<anything><12 digits>_keypoints.json".
bool openpose_frame_of(const char *name, guint64 *frame) {
  const size_t len = std::strlen(name), suffix = std::strlen(kKeypointsSuffix);
  if (len < suffix + kFrameDigits || std::strcmp(name + len - suffix, kKeypointsSuffix) != 0)
    return false;
  const char *digits = name + len - suffix - kFrameDigits;
  for (size_t i = 0; i < kFrameDigits; ++i)
    if (!g_ascii_isdigit(digits[i])) return false;
  *frame = g_ascii_strtoull(std::string(digits, kFrameDigits).c_str(), nullptr, 10);
  return true;
}

// The 1-based line of the first NUL byte in text[0, length), or 0 if none.
guint line_of_first_nul(const gchar *text, gsize length) {
  const void *nul = std::memchr(text, '\0', length);
  if (!nul) return 0;
  guint line = 1;
  for (const gchar *c = text; c < static_cast<const gchar *>(nul); ++c) line += *c == '\n';
  return line;
}

}  // namespace

void PoseImportFrames::clear() {
  for (auto &kv : frames_) gst_buffer_unref(kv.second);
  frames_.clear();
}

void PoseImportFrames::keep(guint64 frame, GstBuffer *holder) {
  auto it = frames_.find(frame);
  if (it != frames_.end()) {
    GST_WARNING("frame %" G_GUINT64_FORMAT " repeated, keeping the last", frame);
    gst_buffer_unref(it->second);
  }
  frames_[frame] = holder;
}

bool PoseImportFrames::load(GstElement *element, GstPoseMetaFormat format,
                            const std::string &location) {
  clear();
  if (location.empty()) {
    GST_ELEMENT_ERROR(element, RESOURCE, NOT_FOUND, ("No location set to import poses from"),
                      ("set location to a JSON-lines file that posemeta wrote, or (with "
                       "format=openpose) a folder of OpenPose *_keypoints.json files"));
    return false;
  }
  const bool ok = format == GST_POSE_META_FORMAT_OPENPOSE ? load_openpose_dir(element, location)
                                                          : load_json_lines(element, location);
  GST_INFO_OBJECT(element, "read %zu frames from %s", frames_.size(), location.c_str());
  return ok;
}

bool PoseImportFrames::load_json_lines(GstElement *element, const std::string &location) {
  // Only a regular file, opened without blocking: a FIFO at location would
  // hold start() (and the state change) forever.
  std::string text, why;
  if (!pose::read_regular_file(location, &text, &why)) {
    GST_ELEMENT_ERROR(element, RESOURCE, OPEN_READ,
                      ("Could not read pose metadata file: %s", why.c_str()),
                      ("poseimport reads a JSON-lines file that posemeta wrote; format=openpose "
                       "reads a folder of OpenPose files"));
    return false;
  }
  // Not a text file at all (a video given by mistake): say so, with the line
  // of the first NUL byte, instead of reading up to it.
  if (const guint line = line_of_first_nul(text.data(), text.size())) {
    GST_ELEMENT_ERROR(element, STREAM, WRONG_TYPE,
                      ("\"%s\" is not a JSON-lines file", location.c_str()),
                      ("line %u holds a NUL byte (binary data); poseimport reads the JSON lines "
                       "that posemeta writes",
                       line));
    return false;
  }
  // A file that ends without a newline may have been cut mid-line (the writer
  // killed, the disk full): that last line is reported and skipped, the frames
  // before it still attach.
  const bool ends_mid_line = !text.empty() && text.back() != '\n';
  gchar **lines = g_strsplit(text.c_str(), "\n", -1);
  const guint n_lines = g_strv_length(lines);
  bool ok = true, cut_off = false;
  GError *err = nullptr;
  for (guint i = 0; lines[i] && ok; ++i) {
    const gchar *line = g_strstrip(lines[i]);
    if (!*line) continue;  // blank lines (and the final newline) are fine
    GstBuffer *holder = gst_buffer_new();
    guint64 frame = 0;
    if (gst_buffer_add_pose_meta_from_json(holder, line, i + 1, &frame, nullptr, &err)) {
      keep(frame, holder);
      continue;
    }
    gst_buffer_unref(holder);
    if (ends_mid_line && i + 1 == n_lines && err->code == GST_POSE_JSON_ERROR_SYNTAX) {
      GST_ELEMENT_WARNING(element, STREAM, DECODE,
                          ("The last line of \"%s\" is cut off; it is skipped", location.c_str()),
                          ("%s (the file ends without a newline); the %zu frames before it "
                           "are attached",
                           err->message, frames_.size()));
      cut_off = true;
    } else {
      GST_ELEMENT_ERROR(element, STREAM, DECODE,
                        ("Malformed pose JSON in \"%s\": %s", location.c_str(), err->message),
                        (nullptr));
      ok = false;
    }
    g_clear_error(&err);
    break;
  }
  g_strfreev(lines);
  if (ok && frames_.empty()) {
    GST_ELEMENT_ERROR(element, STREAM, DECODE, ("\"%s\" holds no pose frames", location.c_str()),
                      ("the file is %s; poseimport reads the JSON lines (one frame per line) "
                       "that posemeta writes",
                       text.empty() ? "empty"
                       : cut_off    ? "one line, cut off"
                                    : "blank"));
    ok = false;
  }
  return ok;
}

bool PoseImportFrames::load_openpose_dir(GstElement *element, const std::string &location) {
  GError *err = nullptr;
  GDir *dir = g_dir_open(location.c_str(), 0, &err);
  if (!dir) {
    GST_ELEMENT_ERROR(
        element, RESOURCE, OPEN_READ,
        ("Could not open OpenPose JSON directory \"%s\": %s", location.c_str(), err->message),
        (nullptr));
    g_error_free(err);
    return false;
  }
  // Names with a frame number ("[video_]000000000042_keypoints.json") give
  // their frame; without any, the "<image>_keypoints.json" files of an image
  // export count as frames 0, 1, ... in name order (OpenPose's image_dir order).
  std::vector<std::pair<guint64, std::string>> files;
  std::vector<std::string> unnumbered;
  guint n_entries = 0;
  while (const gchar *name = g_dir_read_name(dir)) {
    ++n_entries;
    guint64 frame = 0;
    if (openpose_frame_of(name, &frame))
      files.emplace_back(frame, name);
    else if (g_str_has_suffix(name, kKeypointsSuffix))
      unnumbered.emplace_back(name);
  }
  g_dir_close(dir);
  if (files.empty()) {
    std::sort(unnumbered.begin(), unnumbered.end());
    for (size_t i = 0; i < unnumbered.size(); ++i) files.emplace_back(i, unnumbered[i]);
  }
  // Nothing to import is an error, as an empty JSON-lines file is.
  if (files.empty()) {
    GST_ELEMENT_ERROR(element, RESOURCE, NOT_FOUND,
                      ("No OpenPose keypoint files in \"%s\"", location.c_str()),
                      ("the folder %s; poseimport format=openpose reads the *_keypoints.json "
                       "files that OpenPose --write_json (or posemeta format=openpose) writes",
                       n_entries == 0 ? "is empty" : "holds no file named *_keypoints.json"));
    return false;
  }
  for (const auto &[frame, name] : files) {
    gchar *path = g_build_filename(location.c_str(), name.c_str(), nullptr);
    std::string contents, why;
    GstBuffer *holder = gst_buffer_new();
    bool ok = false;
    // Only regular files, opened without blocking: a FIFO named like a
    // keypoints file would hold start() forever. Width and height 0: filled
    // in from the video when attached.
    if (!pose::read_regular_file(path, &contents, &why)) {
      GST_ELEMENT_ERROR(
          element, RESOURCE, OPEN_READ, ("Could not read OpenPose JSON file: %s", why.c_str()),
          ("every *_keypoints.json in \"%s\" must be a regular file", location.c_str()));
    } else if (!gst_buffer_add_pose_meta_from_openpose_json(holder, contents.c_str(), nullptr, 0, 0,
                                                            &err)) {
      GST_ELEMENT_ERROR(element, STREAM, DECODE,
                        ("Could not read OpenPose JSON file \"%s\": %s", path, err->message),
                        (nullptr));
      g_clear_error(&err);
    } else {
      keep(frame, holder);
      holder = nullptr;
      ok = true;
    }
    if (holder) gst_buffer_unref(holder);
    g_free(path);
    if (!ok) return false;
  }
  return true;
}

GstPoseMeta *PoseImportFrames::attach(GstBuffer *buf, guint64 frame, guint width,
                                      guint height) const {
  auto it = frames_.find(frame);
  if (it == frames_.end()) return nullptr;
  // One meta per buffer: the imported one replaces what was there.
  while (GstPoseMeta *old = gst_buffer_get_pose_meta(buf))
    gst_buffer_remove_meta(buf, reinterpret_cast<GstMeta *>(old));
  gst_buffer_copy_into(buf, it->second, GST_BUFFER_COPY_META, 0, static_cast<gsize>(-1));
  GstPoseMeta *meta = gst_buffer_get_pose_meta(buf);
  // Coordinates are rescaled when the stored frame size differs from the
  // video's; OpenPose files carry no size, so theirs are the video's pixels.
  if (meta && width > 0 && height > 0) {
    if (gst_pose_meta_get_width(meta) == 0 || gst_pose_meta_get_height(meta) == 0)
      gst_pose_meta_set_frame_size(meta, width, height);
    else if (gst_pose_meta_get_width(meta) != width || gst_pose_meta_get_height(meta) != height)
      gst_pose_meta_scale(meta, width, height);
  }
  return meta;
}
