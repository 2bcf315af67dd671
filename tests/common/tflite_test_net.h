// A TensorFlow Lite model as the OpenCV DNN engine runs it, for the tests that
// check the TFLite importer layer by layer on OpenCV DNN: the file's Graph
// (pose::net::tflite_to_graph / read_tflite_graph) built by
// pose::net::read_opencv_net (build_opencv_net, at the file's own input size
// where a padding needs one). Not in lib/: the elements reach it through
// NetRunner.
#pragma once

#include <cstddef>
#include <memory>
#include <opencv2/dnn.hpp>
#include <string>

#include "pose/net/engine.h"
#include "pose/net/tflite_graph.h"

namespace pose_test {

namespace detail {
// The Graph on OpenCV DNN; info->output_layer becomes the net's last layer
// (what forward() with no name returns).
inline cv::dnn::Net tflite_graph_net(std::shared_ptr<pose::net::Graph> graph,
                                     pose::TfliteModelInfo *info, pose::TfliteModelInfo mi,
                                     std::string *error) {
  pose::net::ModelSource model;
  model.graph = std::move(graph);
  cv::dnn::Net net = pose::net::read_opencv_net(model, error);
  if (net.empty()) return net;
  const std::vector<std::string> layers = net.getLayerNames();
  if (!layers.empty()) mi.output_layer = layers.back();
  if (info) *info = std::move(mi);
  error->clear();
  return net;
}
}  // namespace detail

// From a flatbuffer in memory (the bytes are only read during the call).
inline cv::dnn::Net tflite_net_from_buffer(const void *data, std::size_t size,
                                           pose::TfliteModelInfo *info, std::string *error,
                                           const pose::TfliteImportOptions &options = {}) {
  std::string local;
  if (!error) error = &local;
  auto graph = std::make_shared<pose::net::Graph>();
  pose::TfliteModelInfo mi;
  if (!data) {
    *error = "no data";
    return {};
  }
  if (!pose::net::tflite_to_graph(data, size, options, graph.get(), error, &mi)) return {};
  return detail::tflite_graph_net(std::move(graph), info, std::move(mi), error);
}

// From a .tflite file; *error names the file on failure.
inline cv::dnn::Net tflite_net(const std::string &path, pose::TfliteModelInfo *info,
                               std::string *error, const pose::TfliteImportOptions &options = {}) {
  std::string local;
  if (!error) error = &local;
  auto graph = std::make_shared<pose::net::Graph>();
  pose::TfliteModelInfo mi;
  if (!pose::net::read_tflite_graph(path, options, graph.get(), error, &mi)) return {};
  cv::dnn::Net net = detail::tflite_graph_net(std::move(graph), info, std::move(mi), error);
  if (net.empty()) *error = "TensorFlow Lite model '" + path + "': " + *error;
  return net;
}

inline cv::dnn::Net tflite_net(const std::string &path, std::string *error) {
  return tflite_net(path, nullptr, error);
}

}  // namespace pose_test
