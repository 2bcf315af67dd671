// The oneDNN engine's private state (onednn_engine.h): the tensors and steps
// of a compiled graph, the helpers that add them, and one builder per op kind
// (onednn_builders.cpp). Included only by the pose-onednn library's sources,
// the only ones that see dnnl.hpp.
//
// How a graph is compiled (OneDnnEngine::Impl::build, onednn_engine.cpp):
//   1. plan_fusion (onednn_fusion.h) decides which nodes run as one step;
//   2. each fused op goes to the builder of its kind, which adds its oneDNN
//      primitives or hand-written kernels (onednn_kernels.h) as steps, and the
//      tensors they read and write, reordering inputs where a layout differs;
//   3. plan_memory packs the intermediate tensors into shared buffers by
//      lifetime.
#pragma once

#ifndef POSE_HAVE_ONEDNN
#error "onednn_impl.h is for the oneDNN build only"
#endif

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include <dnnl.hpp>

#include "pose/net/graph.h"
#include "pose/net/onednn_engine.h"
#include "pose/net/onednn_fusion.h"

namespace pose::net {

namespace onednn {

// dims, strides and blocks of a memory descriptor, for error messages.
std::string md_string(const dnnl::memory::desc &md);

// A new attribute object (user scratchpad, no post-ops) each time:
// dnnl::primitive_attr is a shared handle, so setting post-ops on a copy would
// change every primitive's attributes.
dnnl::primitive_attr fresh_attr();

// Builder's view of the graph being compiled: node sizes, the fusion plan,
// and the tensor that holds each op's value once built.
struct BuildContext {
  const Graph &graph;
  int in_w, in_h;  // the input size compiled for
  const std::vector<int> &heights, &widths;
  const FusionPlan &plan;
  std::vector<int> tensor_of_op;

  // The tensor holding node `node`'s value (built before its readers).
  int value(int node) const { return tensor_of_op[plan.op_of[node]]; }
};

}  // namespace onednn

struct OneDnnEngine::Impl {
  using memory = dnnl::memory;
  using dt = dnnl::memory::data_type;
  using tag = dnnl::memory::format_tag;

  struct Tensor {
    memory::desc md;
    memory mem;
    int first = -1, last = -1;  // steps that write first / read last
    bool external = false;      // the caller's input/output: not planned
  };
  struct Step {
    dnnl::primitive prim;
    bool has_prim = false;
    std::vector<std::pair<int, int> > tensor_args;  // (DNNL_ARG_*, tensor)
    std::vector<std::pair<int, memory> > const_args;
    std::function<void()> custom;
    std::string kind;
    std::int64_t macs = 0;
    std::unordered_map<int, memory> args;  // built after planning
  };
  // A tensor rounded to a range's grid (QuantizeKernel), shared by the
  // convolutions that read it with that range.
  struct Quantized {
    int from;
    QuantRange range;
    bool to_u8;
    int to;
  };

  dnnl::engine eng{dnnl::engine::kind::cpu, 0};
  dnnl::stream strm{eng};
  Options options;
  dt act = dt::f32;
  bool int8 = false;  // quantized convolutions (u8 between them where possible, else f32)
  std::vector<Tensor> tensors;
  std::vector<Step> steps;
  std::vector<std::tuple<int, memory::desc, int> > converted;  // (tensor, md) -> tensor
  std::vector<Quantized> quantized_cache;
  int input_tensor = -1, output_tensor = -1;
  int in_c = 0, out_c = 0, out_h = 0, out_w = 0;
  std::vector<std::unique_ptr<char[], void (*)(char *)> > buffers;
  memory scratchpad;
  size_t scratch_bytes = 0;
  dnnl::primitive_attr base_attr;  // no post-ops, user scratchpad: never modified

  Impl() { base_attr = onednn::fresh_attr(); }

  // --- Tensors and steps (onednn_engine.cpp) ---
  int add_tensor(const memory::desc &md, bool external = false);
  void note_scratch(const memory::desc &md);
  Step &add_step(dnnl::primitive prim, const std::string &kind);
  // A step of our own (a hand-written kernel, set in custom afterwards).
  Step &add_custom_step(const std::string &kind);
  // Records that the last step reads or writes `tensor` as argument `arg`.
  void use(Step &s, int arg, int tensor, bool writes);
  // Copies `src` into `dst` with a reorder (layout and data type conversion).
  void add_reorder(int src, int dst, const std::string &kind = "reorder");
  // Tensor `t` in layout `want`: itself, or a reordered copy (made once).
  int as(int t, const memory::desc &want);
  memory const_memory(const memory::desc &md, const void *data);
  // `t` (f32) of c x h x w rounded to `range` (QuantizeKernel), channels-last,
  // as u8 q or as float; made once per (tensor, range, kind).
  int quantized(int t, const QuantRange &range, int c, int h, int w, bool to_u8);
  // Plans the intermediate tensors into shared buffers by lifetime and
  // allocates them (the only allocation of activations).
  void plan_memory();
  bool run(const float *input, float *output, std::vector<StepProfile> *profile,
           std::string *error);

  // Compiles the graph (fusion, then one builder per fused op).
  bool build(const Graph &graph, int in_w, int in_h, std::string *error);

  // --- One builder per op kind (onednn_builders.cpp) ---
  // Each adds the steps of fused op `oi` and returns the tensor with its value.
  int build_op(onednn::BuildContext &ctx, int oi);
  int build_input(onednn::BuildContext &ctx, int oi);
  int build_convolution(onednn::BuildContext &ctx, int oi);
  int build_binary(onednn::BuildContext &ctx, int oi);  // Add, ChannelAffine
  int build_concat(onednn::BuildContext &ctx, int oi);
  int build_resize(onednn::BuildContext &ctx, int oi);
  int build_pooling(onednn::BuildContext &ctx, int oi);  // MaxPool, AvgPool
  int build_global_pool(onednn::BuildContext &ctx, int oi);
  int build_pad(onednn::BuildContext &ctx, int oi);
  int build_mean_variance_norm(onednn::BuildContext &ctx, int oi);
  // Activation `a` of tensor `src` (of `c` channels) as a step of its own: a
  // prelu primitive, or an eltwise one. Returns the output tensor.
  int activation_step(int src, const Activation &a, int c);
};

}  // namespace pose::net
