// libFuzzer target: the TensorFlow Lite importer on arbitrary bytes. It must
// return a network or an error string; never crash, hang, allocate without
// bound or trip a sanitizer. (OpenCV itself is not instrumented; the
// importer's own reads of the flatbuffer are.)
#include <opencv2/core/utils/logger.hpp>

#include <cstdint>
#include <cstdlib>
#include <string>

#include "pose/net/tflite_import.h"

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  std::string error;
  pose::TfliteModelInfo info;
  // The importer catches what OpenCV throws and reports it in error.
  cv::dnn::Net net = pose::read_tflite_net_from_buffer(data, size, &info, &error);
  if (net.empty() && error.empty()) abort();  // a failure must say why
  return 0;
}
