// The oneDNN CPU engine: a pose::net::Graph compiled for one input size into
// oneDNN primitives (convolutions with fused activations and residual adds,
// concat, resize, pooling, per-channel affine), in FP32, BF16 or INT8.
//
// Compiled once per input size (create()): oneDNN picks the memory layouts
// (format_tag::any, blocked on AVX-512), weights are reordered into them once,
// intermediate tensors share a few buffers planned from their lifetimes, and
// forward() allocates nothing.
//
// INT8 (a graph whose convolutions carry activation ranges, Node::input_range:
// the INT8 OpenVINO IR): each such convolution's input is rounded to its
// range's grid as FakeQuantize does (one pass per value and range, shared by
// its readers) into u8, and the convolution runs u8 x s8 (weights requantised
// symmetrically per output channel, the input steps folded into them) with
// per-output-channel output scales, the activation and residual sum fused. Its
// output is u8 (the readers' step in the output scales, u8 saturation as the
// clamp) when every reader quantises it with one zero-based range, else f32.
// Convolutions whose range is not zero-based and that are padded (the first
// one, those after ELU) run in f32 on the rounded input. Other ops f32. This header has no oneDNN types: it is built
// (and reports "built without oneDNN") when libdnnl-dev is absent.
//
// Threads: Debian's oneDNN runs on OpenMP. The engine sets the OpenMP thread
// count of the calling thread to Options::threads before compiling and before
// each forward (0 leaves OpenMP's default: one per core), so two engines in two
// streaming threads each keep their own count.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pose/net/graph.h"

namespace pose::net {

enum class Precision { kAuto, kFp32, kBf16, kInt8 };

// "auto", "fp32", "bf16", "int8".
const char *precision_name(Precision p);

// True when gst-pose was built with oneDNN.
bool onednn_built();

// True when the model was quantized: (most of) its convolutions carry input
// ranges. precision=int8 needs it.
bool has_activation_ranges(const Graph &graph);

// What `auto` means for a graph: kInt8 when it has activation ranges and asks
// for its quantisation to be computed (Graph::emulate_quantization: the preset
// lightweight-openpose), kFp32 otherwise (the TFLite uint8 model too; its
// precision=int8 is explicit). Never kAuto.
Precision auto_precision(const Graph &graph);

// Whether this build and CPU can run `p` (kBf16 needs AVX512-BF16 or AMX,
// kInt8 AVX512-VNNI or better). Sets *why when not.
bool onednn_supports(Precision p, std::string *why);

// The time one kind of step took in profiled forwards (see forward_profiled).
struct StepProfile {
  std::string kind;       // "conv 1x1", "conv 3x3 dw", "concat", "reorder", ...
  int count = 0;          // steps of this kind per forward
  double seconds = 0.0;   // process CPU time (all threads), summed over forwards
  std::int64_t macs = 0;  // multiply-adds per forward (convolutions)
};

class OneDnnEngine {
 public:
  struct Options {
    Precision precision = Precision::kFp32;  // kAuto resolves with auto_precision()
    int threads = 0;                         // OpenMP threads; 0 = OpenMP's default
  };

  // Compiles `graph` (validated with validate_graph) for an input of
  // in_width x in_height. Returns nullptr and sets *error (naming the node and
  // what is unsupported) when the engine cannot take it.
  static std::unique_ptr<OneDnnEngine> create(const Graph &graph, int in_width, int in_height,
                                              const Options &options, std::string *error);
  ~OneDnnEngine();
  OneDnnEngine(const OneDnnEngine &) = delete;
  OneDnnEngine &operator=(const OneDnnEngine &) = delete;

  // input: 1 x C x in_height x in_width float, contiguous NCHW. output:
  // output_channels() x output_height() x output_width() float, contiguous.
  bool forward(const float *input, float *output, std::string *error);
  // The same, timing each step; adds into *profile (by kind).
  bool forward_profiled(const float *input, float *output, std::vector<StepProfile> *profile,
                        std::string *error);

  int input_channels() const;
  int output_channels() const;
  int output_height() const;
  int output_width() const;
  Precision precision() const;
  // "oneDNN 2.6.3 fp32, 2 threads, 84 steps, avx512_core_bf16" for logs.
  std::string describe() const;

 private:
  struct Impl;
  explicit OneDnnEngine(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pose::net
