// TensorFlow Lite flatbuffer -> cv::dnn::Net, as the file's pose::net::Graph
// (net/tflite_graph.cpp) built by build_opencv_net() (net/opencv_graph.cpp):
// one reader, one Net builder. See tflite_import.h and docs/TFLITE.md for the
// operator coverage and the layout conventions.
#include "pose/net/tflite_import.h"

#include <iterator>
#include <string>
#include <vector>

#include "pose/net/opencv_graph.h"
#include "pose/net/tflite_graph.h"
#include "pose/net/tflite_reader.h"

namespace pose {
namespace {

using namespace tflite_detail;  // NOLINT: the reader is this file's vocabulary

// Names of BuiltinOperator values 0..116 as the public schema spells them
// (empty where the schema has a hole).
constexpr const char *kOperatorNames[] = {
    "ADD",
    "AVERAGE_POOL_2D",
    "CONCATENATION",
    "CONV_2D",
    "DEPTHWISE_CONV_2D",
    "DEPTH_TO_SPACE",
    "DEQUANTIZE",
    "EMBEDDING_LOOKUP",
    "FLOOR",
    "FULLY_CONNECTED",
    "HASHTABLE_LOOKUP",
    "L2_NORMALIZATION",
    "L2_POOL_2D",
    "LOCAL_RESPONSE_NORMALIZATION",
    "LOGISTIC",
    "LSH_PROJECTION",
    "LSTM",
    "MAX_POOL_2D",
    "MUL",
    "RELU",
    "RELU_N1_TO_1",
    "RELU6",
    "RESHAPE",
    "RESIZE_BILINEAR",
    "RNN",
    "SOFTMAX",
    "SPACE_TO_DEPTH",
    "SVDF",
    "TANH",
    "CONCAT_EMBEDDINGS",
    "SKIP_GRAM",
    "CALL",
    "CUSTOM",
    "EMBEDDING_LOOKUP_SPARSE",
    "PAD",
    "UNIDIRECTIONAL_SEQUENCE_RNN",
    "GATHER",
    "BATCH_TO_SPACE_ND",
    "SPACE_TO_BATCH_ND",
    "TRANSPOSE",
    "MEAN",
    "SUB",
    "DIV",
    "SQUEEZE",
    "UNIDIRECTIONAL_SEQUENCE_LSTM",
    "STRIDED_SLICE",
    "BIDIRECTIONAL_SEQUENCE_RNN",
    "EXP",
    "TOPK_V2",
    "SPLIT",
    "LOG_SOFTMAX",
    "DELEGATE",
    "BIDIRECTIONAL_SEQUENCE_LSTM",
    "CAST",
    "PRELU",
    "MAXIMUM",
    "ARG_MAX",
    "MINIMUM",
    "LESS",
    "NEG",
    "PADV2",
    "GREATER",
    "GREATER_EQUAL",
    "LESS_EQUAL",
    "SELECT",
    "SLICE",
    "SIN",
    "TRANSPOSE_CONV",
    "SPARSE_TO_DENSE",
    "TILE",
    "EXPAND_DIMS",
    "EQUAL",
    "NOT_EQUAL",
    "LOG",
    "SUM",
    "SQRT",
    "RSQRT",
    "SHAPE",
    "POW",
    "ARG_MIN",
    "FAKE_QUANT",
    "REDUCE_PROD",
    "REDUCE_MAX",
    "PACK",
    "LOGICAL_OR",
    "ONE_HOT",
    "LOGICAL_AND",
    "LOGICAL_NOT",
    "UNPACK",
    "REDUCE_MIN",
    "FLOOR_DIV",
    "REDUCE_ANY",
    "SQUARE",
    "ZEROS_LIKE",
    "FILL",
    "FLOOR_MOD",
    "RANGE",
    "RESIZE_NEAREST_NEIGHBOR",
    "LEAKY_RELU",
    "SQUARED_DIFFERENCE",
    "MIRROR_PAD",
    "ABS",
    "SPLIT_V",
    "UNIQUE",
    "CEIL",
    "REVERSE_V2",
    "ADD_N",
    "GATHER_ND",
    "COS",
    "WHERE",
    "RANK",
    "ELU",
    "REVERSE_SEQUENCE",
    "MATRIX_DIAG",
    "QUANTIZE",
    "MATRIX_SET_DIAG",
    "ROUND",
};

}  // namespace

const char *tflite_model_kind_name(TfliteModelKind kind) {
  switch (kind) {
    case TfliteModelKind::kFloat:
      return "float";
    case TfliteModelKind::kWeightQuantized:
      return "weight-quantized";
    case TfliteModelKind::kFullyQuantized:
      return "fully-quantized";
  }
  return "unknown";
}

std::string tflite_operator_name(int builtin_code) {
  constexpr int n = static_cast<int>(std::size(kOperatorNames));
  if (builtin_code >= 0 && builtin_code < n && kOperatorNames[builtin_code][0])
    return kOperatorNames[builtin_code];
  return "BUILTIN_" + std::to_string(builtin_code);
}

cv::dnn::Net read_tflite_net_from_buffer(const void *data, std::size_t size, TfliteModelInfo *info,
                                         std::string *error, const TfliteImportOptions &options) {
  if (!data) {
    if (error) *error = "no data";
    return cv::dnn::Net();
  }
  net::Graph graph;
  TfliteModelInfo mi;
  std::string detail;
  if (!net::tflite_to_graph(data, size, options, &graph, &detail, &mi)) {
    if (error) *error = detail;
    return cv::dnn::Net();
  }
  // Without an input size the net runs at any size; a padding that depends on
  // it (SAME with stride and dilation) is resolved at the file's own size.
  cv::dnn::Net net = net::build_opencv_net(graph, &detail);
  if (net.empty()) {
    net::OpenCvNetOptions nominal;
    nominal.input_height = mi.input_height();
    nominal.input_width = mi.input_width();
    net = net::build_opencv_net(graph, nominal, &detail);
  }
  if (net.empty()) {
    if (error) *error = detail;
    return net;
  }
  // forward() with no name returns the last layer: the output (build_opencv_net
  // adds an Identity when the output node is not last).
  const std::vector<std::string> layers = net.getLayerNames();
  if (!layers.empty()) mi.output_layer = layers.back();
  if (info) *info = std::move(mi);
  if (error) error->clear();
  return net;
}

cv::dnn::Net read_tflite_net(const std::string &path, TfliteModelInfo *info, std::string *error,
                             const TfliteImportOptions &options) {
  std::size_t size = 0;
  std::vector<std::uint64_t> storage;
  try {
    storage = read_model_file(path, &size);
  } catch (const TfliteError &e) {
    if (error) *error = e.what();
    return cv::dnn::Net();
  }
  std::string detail;
  cv::dnn::Net net = read_tflite_net_from_buffer(storage.data(), size, info, &detail, options);
  if (error)
    *error = net.empty() ? "TensorFlow Lite model '" + path + "': " + detail : std::string();
  return net;
}

cv::dnn::Net read_tflite_net(const std::string &path, std::string *error) {
  return read_tflite_net(path, nullptr, error);
}

}  // namespace pose
