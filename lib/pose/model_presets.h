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
};

// Every preset, in a fixed order (posepaf's model enum values follow it).
const std::vector<ModelPreset> &model_presets();
// The default model's preset (posepaf's model-file when nothing is set).
const ModelPreset &default_model_preset();
// The alias names, "default" first (posepaf's model enum values follow this order).
const std::vector<std::string_view> &model_alias_names();
// By name, aliases included ("default", "fast", "accurate"); nullopt if unknown.
std::optional<ModelPreset> find_model_preset(std::string_view name);
// What an alias stands for ("accurate" -> "mobilenet-v2-1.4"); a plain name
// gives itself, an unknown one an empty view.
std::string_view resolve_model_alias(std::string_view name);

// The folders searched for models, in order: $GST_POSE_MODEL_DIR, the source
// tree's models/ (filled by scripts/fetch-model.sh), the installed data dir.
std::vector<std::string> model_search_dirs();
// The first existing `dir/relative_path` over model_search_dirs(); empty if
// there is none.
std::string find_model_file(std::string_view relative_path);
// The default model's file (default_model_preset()), found without
// configuration; empty if it is not installed.
std::string default_model_path();

}  // namespace pose
