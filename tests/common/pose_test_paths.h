// Where every test finds ../shared/data and the default model: one definition
// for the core, network, TFLite and element tests. A test that needs them and
// finds an empty string exits 77 (skipped), saying which one is missing.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gst_pose_config.h"
#include "pose/net/model_presets.h"

// The build tree's test and benchmark programs are not installed: they also
// search the source tree's models/ (scripts/fetch-model.sh), after what
// GST_POSE_MODEL_DIR already holds, also when run by hand rather than by meson
// test (which sets the same). Installed programs never know this path.
inline const bool pose_test_source_models_searched = [] {
  const std::string source_models = GST_POSE_SOURCE_MODEL_DIR;
  const char *env = std::getenv("GST_POSE_MODEL_DIR");
  std::string path = env ? env : "";
  if (("::" + path + ":").find(":" + source_models + ":") == std::string::npos)
    path = path.empty() ? source_models : path + ":" + source_models;
  setenv("GST_POSE_MODEL_DIR", path.c_str(), 1);
  return true;
}();

// The shared data folder (it holds images/, video/, eval/):
// GST_POSE_SHARED_DATA_DIR, else $GST_POSE_SOURCE_ROOT/../shared/data; empty
// if neither exists.
inline std::string pose_test_shared_data_dir() {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(fs::path(GST_POSE_SHARED_DATA_DIR) / "images", ec))
    return GST_POSE_SHARED_DATA_DIR;
  if (const char *root = std::getenv("GST_POSE_SOURCE_ROOT"); root && *root) {
    const fs::path p = fs::path(root) / ".." / "shared" / "data";
    if (fs::is_directory(p / "images", ec)) return p.string();
  }
  return {};
}

// The default model's file as posepaf finds it without settings; empty when it
// is not installed (scripts/fetch-model.sh).
inline std::string pose_test_default_model() { return pose::default_model_path(); }

// Why a test that needs both cannot run ("shared data ... not found" or
// "default model not found ..."), or nullptr when both are there.
inline const char *pose_test_missing_data_or_model() {
  if (pose_test_shared_data_dir().empty()) return "shared data (../shared/data/images) not found";
  if (pose_test_default_model().empty())
    return "default model not found; run scripts/fetch-model.sh";
  return nullptr;
}

// The file of a model preset ("mobilenet-v2-1.4"); empty when not installed.
inline std::string pose_test_model_file(const char *preset) {
  const auto p = pose::find_model_preset(preset);
  return p ? pose::find_model_file(p->relative_path) : std::string();
}

// The text of a file of the source tree ("docs/METADATA.md"), for the tests
// that check a doc against the code: under $GST_POSE_SOURCE_ROOT (meson test
// sets it), else the configured source root; empty if unreadable.
inline std::string pose_test_source_text(const std::string &relative) {
  const char *env = std::getenv("GST_POSE_SOURCE_ROOT");
  const std::string root = env && *env ? env : GST_POSE_SOURCE_ROOT;
  std::ifstream in(root + "/" + relative, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return in ? text.str() : std::string();
}
