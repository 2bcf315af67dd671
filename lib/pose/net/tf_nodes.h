// The TensorFlow graph in the form both TensorFlow readers produce, and the
// one mapping from it to pose::net::Graph (internal to lib/pose/net/).
//
// Two readers give the same NodeDefs: the binary GraphDef reader (tf_graph.cpp,
// a .pb) and the TensorFlow.js graph-model reader (tfjs_graph.cpp: the GraphDef
// written as JSON, its constants' values in a weights manifest and .bin). Both
// hand them to graph_from_nodes(), so each TensorFlow operator is mapped once
// (the op table is Importer::import_node in tf_graph.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "pose/net/graph.h"
#include "pose/net/tf_graph.h"

namespace pose::net::tf {

// Bounds on what a file may declare, far above any pose or landmark network's.
constexpr std::size_t kMaxNodes = 1 << 20;
constexpr std::size_t kMaxInputs = 1 << 16;
constexpr std::size_t kMaxRank = 8;
constexpr std::int64_t kMaxElements = std::int64_t{1} << 24;  // 64 MiB of floats

// tensorflow/core/framework/types.proto.
enum DataType { kDtFloat = 1, kDtInt32 = 3, kDtInt64 = 9, kDtBool = 10, kDtHalf = 19 };

struct TensorShape {
  std::vector<std::int64_t> dims;
  bool unknown_rank = false;
};

// A constant's value: tensor_content (the binary reader: a view into the
// file's bytes, which outlive the mapping), or the repeated value fields (the
// TensorFlow.js reader puts its dequantised weights in float_val, its integer
// constants in int_val).
struct Tensor {
  int dtype = 0;
  TensorShape shape;
  std::string_view content;
  std::vector<float> float_val;
  std::vector<std::int64_t> int_val;  // int_val, int64_val and half_val (bits)
};

struct AttrValue {
  std::string s;
  std::int64_t i = 0;
  float f = 0;
  bool b = false;
  int type = 0;
  bool has_list = false, has_tensor = false, has_shape = false;
  std::vector<std::int64_t> list_i;
  std::vector<std::string> list_s;  // fused_ops of _FusedConv2D / _FusedMatMul
  TensorShape shape;
  Tensor tensor;
};

struct NodeDef {
  std::string name, op;
  std::vector<std::string> inputs;
  std::map<std::string, AttrValue> attrs;
};

// IEEE half -> float (subnormals, infinities and NaN kept).
float half_to_float(std::uint16_t h);

struct MappingOptions {
  TfGraphOptions tf;
  // The graph's outputs, as tensor names ("Identity_1:0") or node names, in the
  // order the Graph's output concatenates them. Empty: the one computed node
  // that no other node reads (the binary GraphDef reader's rule).
  std::vector<std::string> outputs;
  // Graph::source, e.g. "TensorFlow GraphDef (412 nodes)".
  std::string source;
};

// Maps the nodes into *graph (validated). Returns false and sets *error, naming
// the node, on anything it does not take.
bool graph_from_nodes(std::vector<NodeDef> nodes, const MappingOptions &options, Graph *graph,
                      std::string *error);

// Names in a corrupt file may hold any bytes: messages keep printable ASCII
// (they end up in GStreamer errors, which must be UTF-8).
std::string printable(const std::string &s);

}  // namespace pose::net::tf
