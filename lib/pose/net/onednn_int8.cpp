#include "pose/net/onednn_int8.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace pose::net::onednn {

namespace {

float channel_lo(const QuantRange &r, int c) {
  return r.channel_lo.empty() ? r.lo : r.channel_lo[c];
}
float channel_hi(const QuantRange &r, int c) {
  return r.channel_hi.empty() ? r.hi : r.channel_hi[c];
}

bool is_zero_based(const QuantRange &range) {
  if (range.channel_lo.empty()) return range.lo == 0.f;
  bool zero_based = true;
  for (float v : range.channel_lo) zero_based = zero_based && v == 0.f;
  return zero_based;
}

}  // namespace

Int8Conv plan_int8_conv(const QuantRange &range, bool int8, int in_channels, bool padded) {
  Int8Conv c;
  c.quantize = int8 && range.valid && range.levels >= 2;
  const bool zero_based = !c.quantize || is_zero_based(range);
  // The zero point only on a per-tensor range, and not for the first
  // convolution (few input channels, a small part of the work): its weights
  // requantised to s8 moved the output more than its f32 run does
  // (test_onednn_int8_model; docs/PERFORMANCE.md, "INT8 Lightweight OpenPose").
  if (in_channels > 4 && c.quantize && !zero_based && padded && range.channel_lo.empty() &&
      range.hi > range.lo && range.levels <= 256) {
    const float zp = std::nearbyint(-range.lo * (range.levels - 1) / (range.hi - range.lo));
    if (zp >= 0.f && zp <= static_cast<float>(range.levels - 1))
      c.src_zero_point = static_cast<int>(zp);
  }
  // (More than 256 levels do not fit u8: those stay f32 on the rounded input.)
  c.u8 = c.quantize && (zero_based || !padded || c.src_zero_point > 0) && range.levels <= 256;
  return c;
}

Int8Weights requantise_weights(const std::vector<float> &weights, std::vector<float> bias,
                               const QuantRange &range, int src_zero_point, int out_channels,
                               int in_channels, int groups, int kernel_h, int kernel_w) {
  const int oc = out_channels;
  const int per_group_in = in_channels / groups, per_group_out = oc / groups;
  const size_t k_hw = static_cast<size_t>(kernel_h) * kernel_w;
  const size_t per_out = static_cast<size_t>(per_group_in) * k_hw;
  auto chan_step = [&](int c) {
    return (channel_hi(range, c) - channel_lo(range, c)) / static_cast<float>(range.levels - 1);
  };
  // What oneDNN's q (minus the zero point) leaves out of x: lo_c, or delta.
  auto chan_lo = [&](int c) {
    return channel_lo(range, c) + chan_step(c) * static_cast<float>(src_zero_point);
  };
  Int8Weights q;
  std::vector<float> w_eff(weights.size());
  q.weights.resize(weights.size());
  q.out_scales.resize(oc);
  for (int o = 0; o < oc; ++o) {
    const int c0 = (o / per_group_out) * per_group_in;
    double lo_term = 0.0;
    float amax = 0.f;
    for (int i = 0; i < per_group_in; ++i)
      for (size_t k = 0; k < k_hw; ++k) {
        const size_t at = o * per_out + i * k_hw + k;
        lo_term += static_cast<double>(weights[at]) * chan_lo(c0 + i);
        w_eff[at] = weights[at] * chan_step(c0 + i);
        amax = std::max(amax, std::fabs(w_eff[at]));
      }
    const float ws_o = amax > 0.f ? amax / 127.f : 1.f;
    for (size_t k = 0; k < per_out; ++k) {
      const float v = std::nearbyint(w_eff[o * per_out + k] / ws_o);
      q.weights[o * per_out + k] = static_cast<std::int8_t>(std::min(std::max(v, -127.f), 127.f));
    }
    q.out_scales[o] = ws_o;
    // oneDNN 2.x adds the bias before the output scale.
    bias[o] = static_cast<float>((bias[o] + lo_term) / ws_o);
  }
  q.bias = std::move(bias);
  return q;
}

U8Output plan_u8_output(const QuantRange *readers, const std::vector<PostOp> &post,
                        int out_channels) {
  U8Output out;
  if (!readers) return out;
  for (const PostOp &p : post)
    if (p.sum || (p.act.kind != ActivationKind::kRelu && p.act.kind != ActivationKind::kClip &&
                  p.act.kind != ActivationKind::kNone))
      return out;
  const float top = static_cast<float>(readers->levels - 1);
  const bool per_channel = !readers->channel_lo.empty();
  for (int o = 0; o < out_channels; ++o)
    out.steps.push_back(per_channel ? (readers->channel_hi[o] - readers->channel_lo[o]) / top
                                    : (readers->hi - readers->lo) / top);
  for (float step : out.steps)
    if (!(step > 0.f) || readers->levels != 256) return {};
  // Per-channel steps (a depthwise reader's range): a clip then has no single
  // scaled bound, but one that contains every channel's [0, hi_c] changes
  // nothing after the saturation and is left out (plan_u8_output's caller).
  if (per_channel)
    for (const PostOp &p : post)
      if (p.act.kind == ActivationKind::kClip && !(p.act.lo <= 0.f && p.act.hi >= readers->hi))
        return {};
  out.range = readers;
  out.per_channel = per_channel;
  return out;
}

void quantisation_factors(const QuantRange &range, int c, std::vector<float> *lo,
                          std::vector<float> *inv_step, std::vector<float> *step) {
  lo->resize(c);
  inv_step->resize(c);
  step->resize(c);
  const float top = static_cast<float>(range.levels - 1);
  for (int k = 0; k < c; ++k) {
    const float l = channel_lo(range, k);
    const float hi = channel_hi(range, k);
    (*lo)[k] = l;
    (*step)[k] = (hi - l) / top;
    (*inv_step)[k] = hi > l ? top / (hi - l) : 0.f;
  }
}

}  // namespace pose::net::onednn
