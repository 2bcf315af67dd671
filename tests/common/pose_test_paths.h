// Where every test finds ../shared/data and the default model: one definition
// for the core, network, TFLite and element tests. A test that needs them and
// finds an empty string exits 77 (skipped), saying which one is missing.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include "gst_pose_config.h"
#include "pose/model_presets.h"

// The shared data folder (it holds images/, video/, eval/):
// GST_POSE_SHARED_DATA_DIR, else $GST_POSE_SOURCE_ROOT/../shared/data; empty
// if neither exists.
inline std::string pose_test_shared_data_dir() {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(fs::path(GST_POSE_SHARED_DATA_DIR) / "images", ec)) return GST_POSE_SHARED_DATA_DIR;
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
  if (pose_test_default_model().empty()) return "default model not found; run scripts/fetch-model.sh";
  return nullptr;
}

// The file of a model preset ("mobilenet-v2-1.4"); empty when not installed.
inline std::string pose_test_model_file(const char *preset) {
  const auto p = pose::find_model_preset(preset);
  return p ? pose::find_model_file(p->relative_path) : std::string();
}
