// TensorFlow frozen GraphDef (.pb) -> pose::net::Graph, for tf-pose-estimation's
// graphs (the default model, models/tf-pose-mobilenet-v2-small/graph_opt.pb).
//
// The binary protobuf is read by a small wire-format reader of our own
// (GraphDef, NodeDef, AttrValue, TensorProto, TensorShapeProto fields only):
// the project has no protobuf dependency, and going through what OpenCV loaded
// would give OpenCV's rewritten layers (fused, re-laid-out, the run-time resize
// already patched in text) instead of the file's. Lengths are checked against
// the buffer, messages nest to a fixed depth (no recursion), and the node graph
// is walked with explicit stacks, so a malformed file is an error, never a crash.
//
// Operators: Placeholder (NHWC, the last dimension known), Const, Identity,
// Conv2D and DepthwiseConv2dNative (NHWC, SAME/VALID, strides, dilations; HWIO
// and HWCM filters -> OIHW), BiasAdd, Add/AddV2 (two tensors, or a tensor and a
// per-channel constant), Mul (by a per-channel constant), FusedBatchNorm(V3)
// (inference: folded into the convolution before it or a kChannelAffine;
// is_training = true: kMeanVarianceNorm, by default as OpenCV DNN computes it:
// per-frame statistics with epsilon 1e-9, then the scale over sqrt(1 +
// epsilon); TfGraphOptions for TensorFlow's own formula), Relu,
// Relu6, Elu, Sigmoid, Tanh (fused into the producer when it has no other
// reader), ConcatV2 along channels, MaxPool/AvgPool, ResizeBilinear and
// ResizeNearestNeighbor with a constant size or the run-time size
// StridedSlice(Shape(t), [1], [3]) of another tensor (a zoom: the ratio of the
// two tensors' strides, as pose/net/tf_graph_patch.h does for OpenCV DNN).
//
// For the TensorFlow.js landmark models (tfjs_graph.h, which feeds its JSON
// GraphDef through the same mapping: tf_nodes.h) also _FusedConv2D and
// _FusedDepthwiseConv2dNative (BiasAdd, then an activation or Prelu), MatMul and
// _FusedMatMul (1 x 1 convolutions of a pooled value), AddN, Mean over height
// and width (kGlobalAvgPool), Pad/PadV2 with zeros (kPad), Reshape (flattening
// a 1 x 1 tensor), Prelu and LeakyRelu (ActivationKind::kPrelu).
//
// The graph's output is the one computed node no other node reads (for
// tf-pose, Openpose/concat_stage7: 19 heatmaps then 38 PAFs), as load_network()
// returns.
#pragma once

#include <cstddef>
#include <string>

#include "pose/net/graph.h"

namespace pose::net {

struct TfGraphOptions {
  // FusedBatchNorm with is_training = true as TensorFlow computes it:
  // (x - mean) / sqrt(var + epsilon) * gamma + beta. The default (false) is
  // OpenCV DNN 4.6's reading, (x - mean) / sqrt(var + 1e-9) * gamma /
  // sqrt(1 + epsilon) + beta, which load_network() gives and every measured AP
  // of the default model used. The two differ by up to 0.14-0.38 on the
  // default model's heatmaps/PAFs (tfpose-p3, -apink1, -golf at 432x368):
  // channels of small variance are amplified much more by OpenCV's reading.
  // Both give the same pooled COCO AP (0.185 vs 0.184, docs/POSEPAF.md).
  bool tensorflow_training_batch_norm = false;
};

// From a GraphDef in memory. Returns false and sets *error (naming the node)
// on failure.
bool tf_graph_from_buffer(const void *data, std::size_t size, Graph *graph, std::string *error,
                          const TfGraphOptions &options = {});

// From a .pb file; errors name the file.
bool read_tf_graph(const std::string &path, Graph *graph, std::string *error,
                   const TfGraphOptions &options = {});

}  // namespace pose::net
