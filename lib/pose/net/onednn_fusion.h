// The oneDNN engine's fusion pass (onednn_engine.h): which Graph nodes run as
// one oneDNN step. A plain plan, decided without oneDNN, so that it is tested
// on small graphs (tests/net/test_onednn_fusion.cpp) and the builders
// (onednn_builders.cpp) only turn each FusedOp into primitives.
//
// What folds into what:
//   - an Activation into the convolution, channel affine, add or
//     mean-variance norm it reads, when that is its only reader (a post-op);
//   - a convolution with no activation of its own whose only reader is an Add:
//     run at the Add with a sum post-op (the other operand copied into its
//     output first);
//   - a ChannelAffine after a convolution with nothing fused yet: into the
//     convolution's weights and bias;
//   - a depthwise 1x1 convolution with no activation (a per-channel scale and
//     shift) whose only reader is an unpadded convolution, neither padded:
//     into that reader's weights and bias (not in INT8, where the reader
//     quantises the scaled value with its own range).
#pragma once

#include <vector>

#include "pose/net/graph.h"

namespace pose::net::onednn {

// One entry of a fused chain after a convolution/binary: an activation or the
// residual sum (in that order of application).
struct PostOp {
  bool sum = false;
  Activation act;
};

// A unit of work after the fusions: a node, plus what was fused into it.
struct FusedOp {
  int node = -1;                     // the node giving the attributes
  std::vector<float> weights, bias;  // convolutions: possibly folded copies
  int sum_value = -1;                // convolution + Add: the other operand's node
  int src_node = -1;                 // convolutions: the input's node, if not inputs[0]
  std::vector<PostOp> post;          // applied in order after the op itself
};

struct FusionPlan {
  std::vector<FusedOp> ops;  // in execution order (the graph's node order)
  std::vector<int> op_of;    // node -> the op that holds its value (-1: none)
};

// The plan for `graph` at the node sizes `heights` x `widths` (infer_sizes);
// `int8`: precision=int8 (no scale folds into readers).
FusionPlan plan_fusion(const Graph &graph, const std::vector<int> &heights,
                       const std::vector<int> &widths, bool int8);

// The one zero-based range (per tensor, or per channel with lo 0) with which
// every reader of op `op`'s value quantises it, when all its readers are
// convolutions doing so and the value is not the graph's output; else null.
// (Such a value can be written as u8 by its producer.)
const QuantRange *readers_range(const Graph &graph, const FusionPlan &plan, int op);

}  // namespace pose::net::onednn
