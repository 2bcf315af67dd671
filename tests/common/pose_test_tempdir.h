// A temporary folder for a test's files (under g_get_tmp_dir()), removed with
// everything written into it, sub-folders included, when it goes out of scope.
// One definition for the element tests that write files.
#pragma once

#include <glib.h>
#include <glib/gstdio.h>

#include <string>

struct PoseTestTempDir {
  PoseTestTempDir() : path(g_dir_make_tmp("gst-pose-test-XXXXXX", nullptr)) {}
  ~PoseTestTempDir() {
    if (path) remove_tree(path);
    g_free(path);
  }
  PoseTestTempDir(const PoseTestTempDir &) = delete;
  PoseTestTempDir &operator=(const PoseTestTempDir &) = delete;

  // path/name
  std::string file(const std::string &name) const {
    gchar *f = g_build_filename(path, name.c_str(), nullptr);
    std::string s(f);
    g_free(f);
    return s;
  }

  static void remove_tree(const gchar *dir) {
    if (GDir *d = g_dir_open(dir, 0, nullptr)) {
      while (const gchar *n = g_dir_read_name(d)) {
        gchar *f = g_build_filename(dir, n, nullptr);
        if (g_file_test(f, G_FILE_TEST_IS_DIR) && !g_file_test(f, G_FILE_TEST_IS_SYMLINK))
          remove_tree(f);
        else
          g_unlink(f);
        g_free(f);
      }
      g_dir_close(d);
    }
    g_rmdir(dir);
  }

  gchar *path;  // null if the folder could not be made
};
