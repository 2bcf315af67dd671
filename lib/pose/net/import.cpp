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

bool can_import_graph(const std::string &model_file) {
  const std::string e = lower_extension(model_file);
  return e == ".tflite" || e == ".pb" || e == ".xml" || e == ".json";
}

bool import_graph(const std::string &model_file, const std::string &model_config,
                  const ImportOptions &options, Graph *graph, std::string *error) {
  std::string ignored;
  if (!error) error = &ignored;
  const std::string e = lower_extension(model_file);
  if (e == ".xml") {
    if (!read_openvino_ir(model_file, model_config, graph, error)) return false;
    graph->emulate_quantization = options.emulate_quantization;
    return true;
  }
  if (!model_config.empty()) {
    *error = "model '" + model_file + "': the graph importers take no model config ('" +
             model_config + "')";
    return false;
  }
  if (e == ".tflite") {
    TfliteImportOptions tflite;
    if (options.tflite_real_input) tflite.input_mode = TfliteInputMode::kReal;
    return read_tflite_graph(model_file, tflite, graph, error);
  }
  if (e == ".pb") {
    TfGraphOptions tf;
    tf.tensorflow_training_batch_norm = options.tf_tensorflow_batch_norm;
    return read_tf_graph(model_file, graph, error, tf);
  }
  if (e == ".json") return read_tfjs_graph(model_file, graph, error);
  *error = "model '" + model_file + "' has no graph importer for its extension (expected " +
           ".tflite, .pb, .xml or .json)";
  return false;
}

}  // namespace pose::net
