// The models gst-pose knows by name: the shipped default and the other PAF
// models that set-up installs (scripts/fetch-model.sh), with what loading each
// one needs. posepaf's `model` property and gst-pose-eval use this table; the
// choice of the default and of the `fast` / `accurate` aliases is measured in
// docs/ACCURACY.md and docs/PERFORMANCE.md. No GStreamer types.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pose {

// Parser thresholds measured for one network (docs/ACCURACY.md); a negative
// value keeps the skeleton's default (ParseParams::defaults_for). posepaf sends
// them downstream and poseparse uses them where its own properties are unset.
struct PresetParseThresholds {
  float peak_threshold = -1.0f;
  float paf_threshold = -1.0f;
  float min_above_fraction = -1.0f;
  int min_parts = -1;
  float min_score = -1.0f;
  int refine_radius = -1;
  bool any() const {
    return peak_threshold >= 0 || paf_threshold >= 0 || min_above_fraction >= 0 || min_parts >= 0 ||
           min_score >= 0 || refine_radius >= 0;
  }
};

struct ParseParams;
// Sets the thresholds `t` has (>= 0) on *params.
void apply_preset_parse(const PresetParseThresholds &t, ParseParams *params);

struct ModelPreset {
  std::string_view name;           // "mobilenet-v2-1.4"
  std::string_view relative_path;  // under a model dir: "pinto-mobilenetv2-pose/....tflite"
  std::string_view description;    // one line for gst-inspect and --help
  // The file's input quantisation does not match what the network was trained
  // on: feed real BGR 0..255 values instead (TfliteInputMode::kReal).
  bool tflite_real_input = false;
  // OpenVINO IR: emulate the activation FakeQuantize ranges in the float
  // engine (LoadOptions::emulate_quantization), chosen by AP (docs/ACCURACY.md).
  bool emulate_quantization = false;
  // Thresholds that differ from the skeleton's defaults for this network.
  PresetParseThresholds parse;
  // The network size and scale count this preset was measured at, used where
  // posepaf's net-height / scale-number are not set; 0: posepaf's defaults.
  int net_height = 0;
  int scale_number = 0;
};

// Every preset, in a fixed order (posepaf's model enum values follow it).
const std::vector<ModelPreset> &model_presets();
// The default model's preset (posepaf's model-file when nothing is set).
const ModelPreset &default_model_preset();
// The alias names, "default" first (posepaf's model enum values follow this order).
const std::vector<std::string_view> &model_alias_names();
// By name, aliases included ("default", "fast", "accurate"); nullopt if unknown.
std::optional<ModelPreset> find_model_preset(std::string_view name);
// The preset whose file `model_file` is (its path ends with the preset's
// relative path), so that a model given by file gets its network's settings;
// the first such preset, nullopt when none.
std::optional<ModelPreset> find_model_preset_for_file(std::string_view model_file);
// What an alias stands for ("fast" -> "mobilenet-v2-small"); a plain name
// gives itself, an unknown one an empty view.
std::string_view resolve_model_alias(std::string_view name);

// The folders searched for models, in order: each of $GST_POSE_MODEL_DIR
// (':'-separated), the installed models folder found at run time
// (set_installed_model_dir), the configured <prefix>/share/gst-pose/models.
// No source-tree folder: meson test and meson devenv put the source tree's
// models/ (scripts/fetch-model.sh) in GST_POSE_MODEL_DIR.
std::vector<std::string> model_search_dirs();
// The installed models folder as the caller found it next to itself (the
// plugin from its own file name: an installation moved elsewhere or staged
// with DESTDIR); searched before the configured one. Empty: none.
void set_installed_model_dir(std::string dir);
// The first existing `dir/relative_path` over model_search_dirs(); empty if
// there is none.
std::string find_model_file(std::string_view relative_path);
// The default model's file (default_model_preset()), found without
// configuration; empty if it is not installed.
std::string default_model_path();

// For a file the model catalogue names (scripts/model-catalogue.txt: its path
// ends with a catalogued relative path, as every preset's file does), checks
// its sha256 against the catalogue's, and for an OpenVINO .xml its weights too
// (model_config, or the .bin next to it). A damaged or replaced file would
// otherwise load and quietly find nobody. False with *error naming the file
// and what to run (scripts/fetch-model.sh, gst-pose-fetch-model). Files the
// catalogue does not name pass unchecked. Results are cached by path, size and
// modification time, so a second load of the same file costs a stat().
bool verify_catalogued_model(const std::string &model_file, const std::string &model_config,
                             std::string *error);
// The catalogue's sha256 of a relative path ("tf-pose-mobilenet-v2-small/graph_opt.pb"),
// empty if it names no such file.
std::string_view catalogued_sha256(std::string_view relative_path);
// The file's sha256 as 64 lower-case hex digits; empty with *error if unreadable.
std::string file_sha256(const std::string &path, std::string *error);

}  // namespace pose
