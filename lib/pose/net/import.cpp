#include "pose/net/import.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "pose/net/openvino_ir.h"
#include "pose/net/tf_graph.h"
#include "pose/net/tfjs_graph.h"
#include "pose/net/tflite_graph.h"

namespace pose::net {
namespace {

std::string lower_extension(const std::string &path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

}  // namespace

ModelFormat model_format(const std::string &model_file, const std::string &model_config) {
  const std::string e = lower_extension(model_file);
  if (e == ".pb") return ModelFormat::kTensorflow;
  if (e == ".caffemodel" || e == ".prototxt") return ModelFormat::kCaffe;
  if (e == ".onnx") return ModelFormat::kOnnx;
  if (e == ".tflite") return ModelFormat::kTflite;
  if (e == ".xml") return ModelFormat::kOpenVino;
  if (e == ".json") return ModelFormat::kTfjs;
  if (lower_extension(model_config) == ".prototxt") return ModelFormat::kCaffe;
  return ModelFormat::kUnknown;
}

const char *model_extensions() {
  return ".pb, .caffemodel, .prototxt, .onnx, .tflite, .xml or .json";
}

bool can_import_graph(ModelFormat format) {
  return format == ModelFormat::kTflite || format == ModelFormat::kTensorflow ||
         format == ModelFormat::kOpenVino || format == ModelFormat::kTfjs;
}

bool import_graph(const std::string &model_file, const std::string &model_config,
                  const ImportOptions &options, Graph *graph, std::string *error) {
  std::string ignored;
  if (!error) error = &ignored;
  const ModelFormat format = model_format(model_file, "");
  if (format == ModelFormat::kOpenVino) {
    if (!read_openvino_ir(model_file, model_config, graph, error)) return false;
    graph->emulate_quantization = options.emulate_quantization;
    return true;
  }
  if (!can_import_graph(format)) {
    *error = "model '" + model_file + "' has no graph importer for its extension (expected " +
             ".tflite, .pb, .xml or .json)";
    return false;
  }
  if (!model_config.empty()) {
    *error = "model '" + model_file + "': the graph importers take no model config ('" +
             model_config + "')";
    return false;
  }
  switch (format) {
    case ModelFormat::kTflite: {
      TfliteImportOptions tflite;
      if (options.tflite_real_input) tflite.input_mode = TfliteInputMode::kReal;
      return read_tflite_graph(model_file, tflite, graph, error);
    }
    case ModelFormat::kTensorflow:
      return read_tf_graph(model_file, graph, error);
    default:
      return read_tfjs_graph(model_file, graph, error);
  }
}

}  // namespace pose::net
