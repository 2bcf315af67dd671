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
// is_training = true: kMeanVarianceNorm, as OpenCV DNN computes it: per-frame
// statistics with epsilon 1e-9, then the scale over sqrt(1 + epsilon)), Relu,
// Relu6, Elu, Sigmoid, Tanh (fused into the producer when it has no other
// reader), ConcatV2 along channels, MaxPool/AvgPool, ResizeBilinear and
// ResizeNearestNeighbor with a constant size or the run-time size
// StridedSlice(Shape(t), [1], [3]) of another tensor (a zoom: the ratio of the
// two tensors' strides, as pose/tf_graph_patch.h does for OpenCV DNN).
//
// The graph's output is the one computed node no other node reads (for
// tf-pose, Openpose/concat_stage7: 19 heatmaps then 38 PAFs), as load_network()
// returns.
#pragma once

#include <cstddef>
#include <string>

#include "pose/net/graph.h"

namespace pose::net {

// From a GraphDef in memory. Returns false and sets *error (naming the node)
// on failure.
bool tf_graph_from_buffer(const void *data, std::size_t size, Graph *graph, std::string *error);

// From a .pb file; errors name the file.
bool read_tf_graph(const std::string &path, Graph *graph, std::string *error);

}  // namespace pose::net
