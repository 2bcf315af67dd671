// The oneDNN engine's hand-written steps (onednn_engine.h): what oneDNN 2.6
// has no primitive for, or none accurate enough. Plain loops on raw buffers,
// parallel with OpenMP (the runtime oneDNN itself runs on); each kernel is set
// up once when the engine is compiled, so that running it allocates nothing.
//   QuantizeKernel         FakeQuantize's rounding to a range's grid (INT8)
//   ResizeKernel           resize modes oneDNN's resampling does not have
//   PadKernel              zero padding of channels and borders
//   MeanVarianceNormKernel per-frame normalisation per channel
// Built (onednn_kernels.cpp) only with oneDNN.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pose/net/graph.h"

namespace pose::net::onednn {

// `v` after activation `a`; `c`: v's channel (PReLU's slope).
float apply_activation(const Activation &a, float v, int c);

// Rounds a channels-last f32 tensor of c x h x w to the grid of `range` as
// FakeQuantize does: q = round((clamp(x, lo_c, hi_c) - lo_c) / step_c),
// written as u8 q (to_u8) or as the float lo_c + step_c * q.
class QuantizeKernel {
 public:
  QuantizeKernel(const QuantRange &range, int c, int h, int w, bool to_u8);
  // `out`: u8 or float, as to_u8 said.
  void run(const float *x, void *out) const;

 private:
  std::vector<float> lo_, inv_step_, step_;  // per channel, repeated over a run of pixels
  float top_ = 0.f;                          // levels - 1
  int run_ = 0;                              // values per run (channels x pixels)
  std::size_t runs_ = 0, tail_ = 0;          // whole runs, values after them
  bool to_u8_ = false;
};

// Bilinear or nearest resize of c planes (plain NCHW f32) from ih x iw to
// oh x ow with the graph's sample positions (ResizeCoordinates); nearest is
// bilinear with both taps on the cell that holds the position.
class ResizeKernel {
 public:
  ResizeKernel(int c, int ih, int iw, int oh, int ow, ResizeCoordinates mode, bool bilinear);
  void run(const float *in, float *out) const;

 private:
  int c_, ih_, iw_, oh_, ow_;
  std::vector<int> y0_, y1_, x0_, x1_;  // the two source rows / columns of each output one
  std::vector<float> wy_, wx_;          // the weight of the second
};

// Zero padding of a plain NCHW f32 tensor: input plane c goes to output
// plane c + channels_begin, at (top, left).
class PadKernel {
 public:
  PadKernel(int ic, int ih, int iw, int oc, int oh, int ow, int channels_begin, int top, int left);
  void run(const float *in, float *out) const;

 private:
  int ic_, ih_, iw_, oc_, oh_, ow_, c0_, top_, left_;
};

// Mean-variance normalisation of each channel over the frame, then a
// per-channel scale and shift and the activations, in NHWC (channels_last)
// or NCHW f32. Sums of x and x^2 in double, on `threads` OpenMP threads.
class MeanVarianceNormKernel {
 public:
  MeanVarianceNormKernel(int c, int h, int w, bool channels_last, const Node &node,
                         std::vector<Activation> activations, int threads);
  // Not const: it writes its per-thread partial sums (one frame at a time).
  void run(const float *x, float *y);

 private:
  void accumulate(const float *x, double *sx, double *sq, int t, int k) const;
  void normalise(const float *x, float *y, const float *a, const float *b, int t, int k) const;

  int c_;
  std::size_t hw_;
  bool channels_last_;
  std::vector<float> scale_, shift_;
  std::vector<Activation> acts_;
  bool clamps_only_ = true;  // ReLU / clip chains (all the models have) as one clamp
  float lo_, hi_;
  float eps_;
  int threads_;
  std::vector<double> sums_;  // per thread: sums of x, then of x^2, per channel
  std::vector<float> ab_;     // per channel: the factor, then the offset
};

}  // namespace pose::net::onednn
