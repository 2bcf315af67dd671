// libFuzzer target: the OpenPose --write_json reader (poseimport
// format=openpose reads one such file per frame). Any input gives a meta or a
// GError; never a crash, a hang or a sanitizer finding.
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
  gst_buffer_add_pose_meta_from_openpose_json(warm, "{", nullptr, 1, 1, &err);
  g_clear_error(&err);
  gst_buffer_add_pose_meta_from_openpose_json(warm, "{\"people\":[]}", nullptr, 1, 1, &err);
  g_clear_error(&err);
  gst_buffer_unref(warm);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  // The element reads the file with g_file_get_contents: the text ends at the
  // first NUL for json-glib, but the pre-scan must see the whole file; the
  // API takes a C string, so the fuzzer's bytes are given as one.
  const std::string text(reinterpret_cast<const char *>(data), size);
  // The last byte picks the layout argument, so both paths are fuzzed.
  const char *layouts[] = {nullptr, "coco-18", "body-25", "mpi-15"};
  const char *layout = layouts[size ? data[size - 1] % 4 : 0];
  GstBuffer *buf = gst_buffer_new();
  GError *err = nullptr;
  GstPoseMeta *meta =
      gst_buffer_add_pose_meta_from_openpose_json(buf, text.c_str(), layout, 640, 480, &err);
  if (meta) {
    if (!pose_fuzz::is_strict_json(text.c_str())) abort();  // accepted means JSON
    for (guint p = 0; p < gst_pose_meta_get_n_people(meta); ++p) {
      guint n = 0;
      const GstPoseKeypoint *kps = gst_pose_meta_get_keypoints(meta, p, &n);
      for (guint k = 0; k < n; ++k)
        if (kps[k].visible && (!std::isfinite(kps[k].x) || !std::isfinite(kps[k].y))) abort();
    }
    gchar *again = gst_pose_meta_to_openpose_json(meta);
    GstBuffer *buf2 = gst_buffer_new();
    GError *err2 = nullptr;
    if (!gst_buffer_add_pose_meta_from_openpose_json(buf2, again, layout, 640, 480, &err2)) abort();
    gst_buffer_unref(buf2);
    g_free(again);
  } else if (!err) {
    abort();
  }
  g_clear_error(&err);
  gst_buffer_unref(buf);
  return 0;
}
