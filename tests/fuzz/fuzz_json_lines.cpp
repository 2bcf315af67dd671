// libFuzzer target: the gst-pose JSON-lines reader, as poseimport
// uses it: the input is split into lines and each non-blank line is read as
// one frame. Any input must give a meta or a GError, never a crash, a hang or
// a sanitizer finding; an accepted line must hold only finite keypoints.
#include <gst/gst.h>
#include <gst/pose/pose_json.h>
#include <gst/pose/pose_meta.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "json_strict.h"

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
  gst_init(nullptr, nullptr);
  // GLib creates its quarks, types and caches lazily, on the first reads;
  // made here, they are not reported as leaks of the first input.
  GstBuffer *warm = gst_buffer_new();
  GError *err = nullptr;
  gst_buffer_add_pose_meta_from_json(warm, "{", 1, nullptr, nullptr, &err);
  g_clear_error(&err);
  gst_buffer_add_pose_meta_from_json(
      warm, "{\"frame\":0,\"width\":1,\"height\":1,\"layout\":\"coco-18\",\"people\":[]}", 1,
      nullptr, nullptr, &err);
  g_clear_error(&err);
  gst_buffer_unref(warm);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const std::string text(reinterpret_cast<const char *>(data), size);
  size_t start = 0;
  unsigned line = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string one = text.substr(start, end - start);
    ++line;
    start = end + 1;
    if (one.find_first_not_of(" \t\r") == std::string::npos) continue;
    GstBuffer *buf = gst_buffer_new();
    GError *err = nullptr;
    guint64 frame = 0;
    GstClockTime pts = 0;
    GstPoseMeta *meta =
        gst_buffer_add_pose_meta_from_json(buf, one.c_str(), line, &frame, &pts, &err);
    if (meta) {
      // What the reader accepts is RFC 8259 JSON (numbers, strings, 64-bit
      // integers): the reader's view of the line ends at its first NUL.
      if (!pose_fuzz::is_strict_json(one.c_str())) abort();
      if (gst_pose_meta_get_width(meta) == 0 || gst_pose_meta_get_height(meta) == 0) abort();
      for (guint p = 0; p < gst_pose_meta_get_n_people(meta); ++p) {
        guint n = 0;
        const GstPoseKeypoint *kps = gst_pose_meta_get_keypoints(meta, p, &n);
        for (guint k = 0; k < n; ++k)
          if (kps[k].visible && (!std::isfinite(kps[k].x) || !std::isfinite(kps[k].y))) abort();
      }
      // What was read must write back as one line that reads again.
      gchar *again = gst_pose_meta_to_json(meta, frame, pts, nullptr, 0, 0);
      GstBuffer *buf2 = gst_buffer_new();
      GError *err2 = nullptr;
      if (!gst_buffer_add_pose_meta_from_json(buf2, again, 1, nullptr, nullptr, &err2)) abort();
      gst_buffer_unref(buf2);
      g_free(again);
    } else if (!err) {
      abort();  // a failure must say why
    }
    g_clear_error(&err);
    gst_buffer_unref(buf);
    if (end == text.size()) break;
  }
  return 0;
}
