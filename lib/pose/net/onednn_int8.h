// The oneDNN engine's INT8 arithmetic for one convolution (onednn_engine.h,
// "INT8"), without oneDNN types: how its input is quantised, its weights
// requantised, and whether it writes u8 for its readers.
//
// The input x of a convolution with range [lo_c, hi_c] and `levels` steps is
// x = lo_c + step_c * q, q = 0 .. levels - 1 (FakeQuantize's grid). A u8
// convolution takes q (minus a zero point zp) and folds the rest:
//   - step_c into the weights, which are then quantised symmetrically per
//     output channel to s8 (scale ws_o = max |w step| / 127, the output scale);
//   - what q - zp leaves out of x, lo_c + step_c * zp, into the bias.
// A zero-based range (lo_c = 0) needs nothing more. One that is not zero-based
// cannot run padded with zp = 0 (oneDNN pads q with 0, which means lo, not 0):
// with a per-tensor range such a convolution takes zp = round(-lo / step), so
// that the padding is a real 0 up to delta = lo + step * zp (|delta| <= step / 2;
// the IR's ranges put 0 close to the grid), exact inside the image (the gain:
// docs/PERFORMANCE.md, "INT8 Lightweight OpenPose"); otherwise it runs in f32
// on the input rounded to the grid.
#pragma once

#include <cstdint>
#include <vector>

#include "pose/net/graph.h"
#include "pose/net/onednn_fusion.h"

namespace pose::net::onednn {

// How one convolution runs in precision=int8.
struct Int8Conv {
  bool quantize = false;   // its input is rounded to its range's grid
  bool u8 = false;         // ... and it runs u8 x s8 (else f32 on the rounded input)
  int src_zero_point = 0;  // zp > 0: a padded u8 convolution on a non-zero-based range
};

// `int8`: the engine's precision is int8; `in_channels`: the convolution's
// input channels; `padded`: it has padding.
Int8Conv plan_int8_conv(const QuantRange &range, bool int8, int in_channels, bool padded);

// The s8 weights, the per-output-channel output scales and the bias (in the
// units oneDNN 2.x adds it: before the output scale) of a u8 convolution.
struct Int8Weights {
  std::vector<std::int8_t> weights;
  std::vector<float> out_scales;
  std::vector<float> bias;
};

// `weights` in (o, i, kh, kw) order (groups: o's inputs are its group's
// in_channels / groups), `bias` one per output channel.
Int8Weights requantise_weights(const std::vector<float> &weights, std::vector<float> bias,
                               const QuantRange &range, int src_zero_point, int out_channels,
                               int in_channels, int groups, int kernel_h, int kernel_w);

// When a u8 convolution writes u8 for its readers: they all quantise its
// value with one zero-based range (readers_range), every post-op is a ReLU or
// clip (scaled with the steps), and the range has 256 levels with a positive
// step per output channel. Then the output scale takes 1 / step, u8
// saturation is FakeQuantize's clamp and oneDNN's conversion its rounding.
struct U8Output {
  const QuantRange *range = nullptr;  // null: the convolution writes f32
  std::vector<float> steps;           // one per output channel
  bool per_channel = false;           // steps differ per channel (a depthwise reader's range)
};
U8Output plan_u8_output(const QuantRange *readers, const std::vector<PostOp> &post,
                        int out_channels);

// The factors with which the hand-written quantisation rounds a tensor of `c`
// channels to `range` (onednn_kernels.h, QuantizeKernel): lo_c, 1 / step_c
// (0 for an empty range) and step_c.
void quantisation_factors(const QuantRange &range, int c, std::vector<float> *lo,
                          std::vector<float> *inv_step, std::vector<float> *step);

}  // namespace pose::net::onednn
