// One entry point from a model file to a pose::net::Graph, dispatching on the
// extension (as load_network() does for OpenCV DNN):
//   .tflite  TensorFlow Lite (tflite_graph.h)
//   .pb      TensorFlow frozen GraphDef (tf_graph.h)
//   .xml     OpenVINO IR v10/v11 (openvino_ir.h); model_config is its .bin
//            (empty: the .bin next to the .xml)
//   .json    TensorFlow.js graph model (tfjs_graph.h); its weight shards are
//            the ones its manifest names, next to it
// Other formats (Caffe, ONNX) have no Graph importer: they stay on OpenCV DNN.
#pragma once

#include <string>

#include "pose/net/graph.h"

namespace pose::net {

// What load_network()'s LoadOptions carries, for the same file.
struct ImportOptions {
  // TensorFlow Lite files with a quantized input: feed real values straight to
  // the float graph instead of dequantising the input (TfliteInputMode::kReal;
  // ModelPreset::tflite_real_input).
  bool tflite_real_input = false;
  // TensorFlow graphs: per-frame batch norms with TensorFlow's formula instead
  // of OpenCV DNN's reading (TfGraphOptions::tensorflow_training_batch_norm;
  // off gives what load_network gives).
  bool tf_tensorflow_batch_norm = false;
  // Sets Graph::emulate_quantization (OpenVINO IR's activation FakeQuantize
  // ranges run as clamps and rounding by a float engine; ModelPreset::emulate_quantization).
  bool emulate_quantization = false;
};

// True when `model_file`'s extension has a Graph importer.
bool can_import_graph(const std::string &model_file);

// Reads `model_file` (and `model_config`: the .bin of an OpenVINO IR; the other
// importers use none, and one given is an error rather than silently ignored)
// into *graph, validated.
// Returns false and sets *error, a sentence naming the file, on failure.
bool import_graph(const std::string &model_file, const std::string &model_config,
                  const ImportOptions &options, Graph *graph, std::string *error);

}  // namespace pose::net
