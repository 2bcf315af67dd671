// libFuzzer target: the TensorFlow Lite importer on arbitrary bytes, then the
// OpenCV DNN build of its Graph (what the OpenCV engine runs). It must give a
// network or an error string; never crash, hang, allocate without bound or
// trip a sanitizer. (OpenCV itself is not instrumented; the importer's own
// reads of the flatbuffer are.)
#include <opencv2/core/utils/logger.hpp>

#include <cstdint>
#include <cstdlib>
#include <string>

#include "pose/net/opencv_graph.h"
#include "pose/net/tflite_graph.h"

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  std::string error;
  pose::TfliteModelInfo info;
  pose::net::Graph graph;
  if (!pose::net::tflite_to_graph(data, size, {}, &graph, &error, &info)) {
    if (error.empty()) abort();  // a failure must say why
    return 0;
  }
  // build_opencv_net catches what OpenCV throws and reports it in error.
  cv::dnn::Net net = pose::net::build_opencv_net(graph, &error);
  if (net.empty() && graph.native_width > 0 && graph.native_height > 0) {
    pose::net::OpenCvNetOptions nominal;
    nominal.input_width = graph.native_width;
    nominal.input_height = graph.native_height;
    net = pose::net::build_opencv_net(graph, nominal, &error);
  }
  if (net.empty() && error.empty()) abort();
  return 0;
}
