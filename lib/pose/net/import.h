// One entry point from a model file to a pose::net::Graph, and the one place
// that reads a model file's extension (model_format):
//   .tflite  TensorFlow Lite (tflite_graph.h)
//   .pb      TensorFlow frozen GraphDef (tf_graph.h)
//   .xml     OpenVINO IR v10/v11 (openvino_ir.h); model_config is its .bin
//            (empty: the .bin next to the .xml)
//   .json    TensorFlow.js graph model (tfjs_graph.h); its weight shards are
//            the ones its manifest names, next to it
// Caffe (.caffemodel + .prototxt) and ONNX have no Graph importer: OpenCV DNN
// reads them itself (engine.h).
#pragma once

#include <string>

#include "pose/net/graph.h"

namespace pose::net {

enum class ModelFormat { kUnknown, kTensorflow, kCaffe, kOnnx, kTflite, kOpenVino, kTfjs };

// By the extension of the model file (or of the config for Caffe: a
// .caffemodel given as model_config of a .prototxt, or a .prototxt config).
ModelFormat model_format(const std::string &model_file, const std::string &model_config);
// The extensions model_format() knows, for messages (".pb, .caffemodel, ...").
const char *model_extensions();

// What a model file needs besides its name to be read as its network expects.
struct ImportOptions {
  // TensorFlow Lite files with a quantized input: feed real values straight to
  // the float graph instead of dequantising the input (TfliteInputMode::kReal;
  // ModelPreset::tflite_real_input).
  bool tflite_real_input = false;
  // Sets Graph::emulate_quantization (OpenVINO IR's activation FakeQuantize
  // ranges run as clamps and rounding by a float engine; ModelPreset::emulate_quantization).
  bool emulate_quantization = false;
};

// True when the format has a Graph importer.
bool can_import_graph(ModelFormat format);
inline bool can_import_graph(const std::string &model_file) {
  return can_import_graph(model_format(model_file, ""));
}

// Reads `model_file` (and `model_config`: the .bin of an OpenVINO IR; the other
// importers use none, and one given is an error rather than silently ignored)
// into *graph, validated.
// Returns false and sets *error, a sentence naming the file, on failure.
bool import_graph(const std::string &model_file, const std::string &model_config,
                  const ImportOptions &options, Graph *graph, std::string *error);

}  // namespace pose::net
