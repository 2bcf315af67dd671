// A plain-loop reference executor for pose::net::Graph, written from the
// definitions in lib/pose/net/graph.h and nothing else: the oracle the importer
// tests (and any engine test) compare against. Slow on purpose (no blocking, no
// vectorisation): run it on small inputs.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pose/net/graph.h"

namespace pose_test {

struct RefTensor {
  int c = 0, h = 0, w = 0;
  std::vector<float> data;  // CHW
  float &at(int ch, int y, int x) { return data[(static_cast<size_t>(ch) * h + y) * w + x]; }
  float at(int ch, int y, int x) const { return data[(static_cast<size_t>(ch) * h + y) * w + x]; }
};

// `c`: the channel of v (PReLU's slope).
inline float ref_activate(const pose::net::Activation &a, float v, int c = 0) {
  using pose::net::ActivationKind;
  switch (a.kind) {
    case ActivationKind::kNone:
      return v;
    case ActivationKind::kRelu:
      return v > 0 ? v : 0;
    case ActivationKind::kClip:
      return std::min(std::max(v, a.lo), a.hi);
    case ActivationKind::kElu:
      return v > 0 ? v : a.alpha * (std::exp(v) - 1);
    case ActivationKind::kSigmoid:
      return 1 / (1 + std::exp(-v));
    case ActivationKind::kTanh:
      return std::tanh(v);
    case ActivationKind::kPrelu:
      return v > 0 ? v : v * a.slope[a.slope.size() == 1 ? 0 : c];
  }
  return v;
}

inline float ref_per_channel(const std::vector<float> &v, int c, float fallback) {
  if (v.empty()) return fallback;
  return v.size() == 1 ? v[0] : v[c];
}

// Source coordinate of output cell `o` along an axis of `in` cells zoomed to `out`.
inline float ref_resize_coord(pose::net::ResizeCoordinates mode, int o, int in, int out) {
  using pose::net::ResizeCoordinates;
  const float scale = static_cast<float>(out) / in;
  switch (mode) {
    case ResizeCoordinates::kAsymmetric:
      return o / scale;
    case ResizeCoordinates::kHalfPixel:
      return std::max((o + 0.5f) / scale - 0.5f, 0.0f);
    case ResizeCoordinates::kAlignCorners:
      return out > 1 ? o * static_cast<float>(in - 1) / (out - 1) : 0.0f;
  }
  return 0;
}

// Runs `graph` on `input` (channels x h x w of the graph input). Returns the
// output node's tensor; *error on a structural problem.
inline bool run_reference(const pose::net::Graph &graph, const RefTensor &input, RefTensor *output,
                          std::string *error) {
  using namespace pose::net;
  std::vector<int> hs, ws;
  if (!infer_sizes(graph, input.h, input.w, &hs, &ws, error)) return false;
  std::vector<RefTensor> v(graph.nodes.size());
  for (size_t id = 0; id < graph.nodes.size(); ++id) {
    const Node &n = graph.nodes[id];
    RefTensor &o = v[id];
    o.c = n.op == OpKind::kInput ? input.c : n.channels;
    o.h = hs[id];
    o.w = ws[id];
    o.data.assign(static_cast<size_t>(o.c) * o.h * o.w, 0.0f);
    const RefTensor *x = n.inputs.empty() ? nullptr : &v[n.inputs[0]];
    switch (n.op) {
      case OpKind::kInput:
        o = input;
        break;
      case OpKind::kConvolution: {
        int t, l, b, r;
        resolve_padding(n, x->h, x->w, &t, &l, &b, &r);
        const int icg = x->c / n.groups, ocg = n.channels / n.groups;
        for (int oc = 0; oc < o.c; ++oc) {
          const int g = oc / ocg;
          for (int oy = 0; oy < o.h; ++oy)
            for (int ox = 0; ox < o.w; ++ox) {
              double s = n.bias.empty() ? 0.0 : n.bias[oc];
              for (int ic = 0; ic < icg; ++ic)
                for (int ky = 0; ky < n.kernel_h; ++ky) {
                  const int iy = oy * n.stride_h - t + ky * n.dilation_h;
                  if (iy < 0 || iy >= x->h) continue;
                  for (int kx = 0; kx < n.kernel_w; ++kx) {
                    const int ix = ox * n.stride_w - l + kx * n.dilation_w;
                    if (ix < 0 || ix >= x->w) continue;
                    s += static_cast<double>(
                             n.weights[((static_cast<size_t>(oc) * icg + ic) * n.kernel_h + ky) *
                                           n.kernel_w +
                                       kx]) *
                         x->at(g * icg + ic, iy, ix);
                  }
                }
              o.at(oc, oy, ox) = ref_activate(n.activation, static_cast<float>(s), oc);
            }
        }
        break;
      }
      case OpKind::kChannelAffine:
        for (int c = 0; c < o.c; ++c)
          for (int y = 0; y < o.h; ++y)
            for (int xx = 0; xx < o.w; ++xx)
              o.at(c, y, xx) = ref_activate(n.activation,
                                            x->at(c, y, xx) * ref_per_channel(n.scale, c, 1.0f) +
                                                ref_per_channel(n.shift, c, 0.0f),
                                            c);
        break;
      case OpKind::kMeanVarianceNorm:
        for (int c = 0; c < o.c; ++c) {
          double sum = 0, sq = 0;
          for (int y = 0; y < o.h; ++y)
            for (int xx = 0; xx < o.w; ++xx) sum += x->at(c, y, xx);
          const double mean = sum / (static_cast<double>(o.h) * o.w);
          for (int y = 0; y < o.h; ++y)
            for (int xx = 0; xx < o.w; ++xx)
              sq += (x->at(c, y, xx) - mean) * (x->at(c, y, xx) - mean);
          const double inv = 1.0 / std::sqrt(sq / (static_cast<double>(o.h) * o.w) + n.epsilon);
          const float sc = ref_per_channel(n.scale, c, 1.0f),
                      sh = ref_per_channel(n.shift, c, 0.0f);
          for (int y = 0; y < o.h; ++y)
            for (int xx = 0; xx < o.w; ++xx)
              o.at(c, y, xx) = ref_activate(
                  n.activation, static_cast<float>((x->at(c, y, xx) - mean) * inv) * sc + sh, c);
        }
        break;
      case OpKind::kAdd:
        for (size_t i = 0; i < o.data.size(); ++i)
          o.data[i] = ref_activate(n.activation, x->data[i] + v[n.inputs[1]].data[i],
                                   static_cast<int>(i / (static_cast<size_t>(o.h) * o.w)));
        break;
      case OpKind::kConcat: {
        size_t pos = 0;
        for (int in : n.inputs) {
          std::copy(v[in].data.begin(), v[in].data.end(), o.data.begin() + pos);
          pos += v[in].data.size();
        }
        break;
      }
      case OpKind::kResize:
        for (int c = 0; c < o.c; ++c)
          for (int oy = 0; oy < o.h; ++oy) {
            const float sy = ref_resize_coord(n.coordinates, oy, x->h, o.h);
            for (int ox = 0; ox < o.w; ++ox) {
              const float sx = ref_resize_coord(n.coordinates, ox, x->w, o.w);
              if (!n.bilinear) {
                const int iy = std::min(static_cast<int>(std::floor(sy)), x->h - 1);
                const int ix = std::min(static_cast<int>(std::floor(sx)), x->w - 1);
                o.at(c, oy, ox) = x->at(c, iy, ix);
                continue;
              }
              const int y0 = std::min(static_cast<int>(std::floor(sy)), x->h - 1);
              const int x0 = std::min(static_cast<int>(std::floor(sx)), x->w - 1);
              const int y1 = std::min(y0 + 1, x->h - 1), x1 = std::min(x0 + 1, x->w - 1);
              const float fy = sy - y0, fx = sx - x0;
              const float top = x->at(c, y0, x0) * (1 - fx) + x->at(c, y0, x1) * fx;
              const float bot = x->at(c, y1, x0) * (1 - fx) + x->at(c, y1, x1) * fx;
              o.at(c, oy, ox) = top * (1 - fy) + bot * fy;
            }
          }
        break;
      case OpKind::kMaxPool:
      case OpKind::kAvgPool: {
        int t, l, b, r;
        resolve_padding(n, x->h, x->w, &t, &l, &b, &r);
        for (int c = 0; c < o.c; ++c)
          for (int oy = 0; oy < o.h; ++oy)
            for (int ox = 0; ox < o.w; ++ox) {
              float best = -INFINITY;
              double sum = 0;
              int count = 0;
              for (int ky = 0; ky < n.kernel_h; ++ky)
                for (int kx = 0; kx < n.kernel_w; ++kx) {
                  const int iy = oy * n.stride_h - t + ky, ix = ox * n.stride_w - l + kx;
                  if (iy < 0 || iy >= x->h || ix < 0 || ix >= x->w) continue;
                  best = std::max(best, x->at(c, iy, ix));
                  sum += x->at(c, iy, ix);
                  ++count;
                }
              o.at(c, oy, ox) =
                  n.op == OpKind::kMaxPool ? best : static_cast<float>(sum / std::max(count, 1));
            }
        break;
      }
      case OpKind::kActivation:
        for (size_t i = 0; i < o.data.size(); ++i)
          o.data[i] = ref_activate(n.activation, x->data[i],
                                   static_cast<int>(i / (static_cast<size_t>(o.h) * o.w)));
        break;
      case OpKind::kGlobalAvgPool:
        for (int c = 0; c < o.c; ++c) {
          double sum = 0;
          for (int y = 0; y < x->h; ++y)
            for (int xx = 0; xx < x->w; ++xx) sum += x->at(c, y, xx);
          o.at(c, 0, 0) = static_cast<float>(sum / (static_cast<double>(x->h) * x->w));
        }
        break;
      case OpKind::kPad:
        // o is zero-filled; the input goes inside.
        for (int c = 0; c < x->c; ++c)
          for (int y = 0; y < x->h; ++y)
            for (int xx = 0; xx < x->w; ++xx)
              o.at(c + n.pad_channels_begin, y + n.pad_top, xx + n.pad_left) = x->at(c, y, xx);
        break;
    }
  }
  *output = v[graph.output];
  return true;
}

}  // namespace pose_test
