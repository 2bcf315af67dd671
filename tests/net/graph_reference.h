// A plain-loop forward of a pose::net::Graph (double accumulation, no
// libraries): the independent oracle the engines are tested against. Slow on
// purpose-simple code; meant for small generated graphs.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "pose/net/graph.h"

namespace pose_test {

using pose::net::ActivationKind;
using pose::net::Graph;
using pose::net::Node;
using pose::net::OpKind;
using pose::net::ResizeCoordinates;

struct RefTensor {
  int c = 0, h = 0, w = 0;
  std::vector<float> v;  // CHW
  float &at(int ci, int y, int x) { return v[(static_cast<size_t>(ci) * h + y) * w + x]; }
  float at(int ci, int y, int x) const { return v[(static_cast<size_t>(ci) * h + y) * w + x]; }
};

inline float ref_activate(const pose::net::Activation &a, double x) {
  switch (a.kind) {
    case ActivationKind::kNone: return static_cast<float>(x);
    case ActivationKind::kRelu: return static_cast<float>(std::max(x, 0.0));
    case ActivationKind::kClip: return static_cast<float>(std::min(std::max(x, double(a.lo)), double(a.hi)));
    case ActivationKind::kElu: return static_cast<float>(x > 0 ? x : a.alpha * (std::exp(x) - 1));
    case ActivationKind::kSigmoid: return static_cast<float>(1 / (1 + std::exp(-x)));
    case ActivationKind::kTanh: return static_cast<float>(std::tanh(x));
  }
  return 0.f;
}

// Source coordinate of output cell o (graph.h's ResizeCoordinates).
inline double ref_resize_coord(int o, int in, int out, ResizeCoordinates mode) {
  const double scale = static_cast<double>(out) / in;
  switch (mode) {
    case ResizeCoordinates::kAsymmetric: return o / scale;
    case ResizeCoordinates::kHalfPixel: return std::max((o + 0.5) / scale - 0.5, 0.0);
    case ResizeCoordinates::kAlignCorners: return out > 1 ? double(o) * (in - 1) / (out - 1) : 0.0;
  }
  return 0.0;
}

// Returns the output of graph.output for a CHW input (graph validated).
inline RefTensor reference_forward(const Graph &g, const RefTensor &input) {
  std::vector<RefTensor> vals(g.nodes.size());
  for (size_t id = 0; id < g.nodes.size(); ++id) {
    const Node &n = g.nodes[id];
    RefTensor out;
    auto in = [&](size_t k) -> const RefTensor & { return vals[n.inputs[k]]; };
    switch (n.op) {
      case OpKind::kInput: out = input; break;
      case OpKind::kConvolution: {
        const RefTensor &x = in(0);
        int t, l, b, r;
        pose::net::resolve_padding(n, x.h, x.w, &t, &l, &b, &r);
        const int kh_eff = (n.kernel_h - 1) * n.dilation_h + 1;
        const int kw_eff = (n.kernel_w - 1) * n.dilation_w + 1;
        out.c = n.channels;
        out.h = (x.h + t + b - kh_eff) / n.stride_h + 1;
        out.w = (x.w + l + r - kw_eff) / n.stride_w + 1;
        out.v.assign(static_cast<size_t>(out.c) * out.h * out.w, 0.f);
        const int icg = x.c / n.groups, ocg = n.channels / n.groups;
        for (int oc = 0; oc < out.c; ++oc) {
          const int grp = oc / ocg;
          for (int oy = 0; oy < out.h; ++oy)
            for (int ox = 0; ox < out.w; ++ox) {
              double s = n.bias.empty() ? 0.0 : n.bias[oc];
              for (int ic = 0; ic < icg; ++ic)
                for (int ky = 0; ky < n.kernel_h; ++ky)
                  for (int kx = 0; kx < n.kernel_w; ++kx) {
                    const int iy = oy * n.stride_h - t + ky * n.dilation_h;
                    const int ix = ox * n.stride_w - l + kx * n.dilation_w;
                    if (iy < 0 || ix < 0 || iy >= x.h || ix >= x.w) continue;
                    const size_t wi =
                        ((static_cast<size_t>(oc) * icg + ic) * n.kernel_h + ky) * n.kernel_w + kx;
                    s += double(n.weights[wi]) * x.at(grp * icg + ic, iy, ix);
                  }
              out.at(oc, oy, ox) = ref_activate(n.activation, s);
            }
        }
        break;
      }
      case OpKind::kChannelAffine: {
        out = in(0);
        for (int c = 0; c < out.c; ++c) {
          const double sc = n.scale.empty() ? 1.0 : n.scale[n.scale.size() == 1 ? 0 : c];
          const double sh = n.shift.empty() ? 0.0 : n.shift[n.shift.size() == 1 ? 0 : c];
          for (int y = 0; y < out.h; ++y)
            for (int x = 0; x < out.w; ++x)
              out.at(c, y, x) = ref_activate(n.activation, out.at(c, y, x) * sc + sh);
        }
        break;
      }
      case OpKind::kMeanVarianceNorm: {
        out = in(0);
        const size_t hw = static_cast<size_t>(out.h) * out.w;
        for (int c = 0; c < out.c; ++c) {
          double mean = 0, var = 0;
          for (size_t i = 0; i < hw; ++i) mean += out.v[c * hw + i];
          mean /= hw;
          for (size_t i = 0; i < hw; ++i) var += (out.v[c * hw + i] - mean) * (out.v[c * hw + i] - mean);
          var /= hw;
          const double sc = n.scale.empty() ? 1.0 : n.scale[n.scale.size() == 1 ? 0 : c];
          const double sh = n.shift.empty() ? 0.0 : n.shift[n.shift.size() == 1 ? 0 : c];
          for (size_t i = 0; i < hw; ++i)
            out.v[c * hw + i] = ref_activate(
                n.activation, (out.v[c * hw + i] - mean) / std::sqrt(var + n.epsilon) * sc + sh);
        }
        break;
      }
      case OpKind::kAdd: {
        out = in(0);
        for (size_t i = 0; i < out.v.size(); ++i)
          out.v[i] = ref_activate(n.activation, double(out.v[i]) + in(1).v[i]);
        break;
      }
      case OpKind::kActivation: {
        out = in(0);
        for (float &v : out.v) v = ref_activate(n.activation, v);
        break;
      }
      case OpKind::kConcat: {
        out.h = in(0).h;
        out.w = in(0).w;
        for (size_t k = 0; k < n.inputs.size(); ++k) {
          out.c += in(k).c;
          out.v.insert(out.v.end(), in(k).v.begin(), in(k).v.end());
        }
        break;
      }
      case OpKind::kResize: {
        const RefTensor &x = in(0);
        out.c = x.c;
        out.h = x.h * n.zoom_h;
        out.w = x.w * n.zoom_w;
        out.v.resize(static_cast<size_t>(out.c) * out.h * out.w);
        for (int c = 0; c < out.c; ++c)
          for (int oy = 0; oy < out.h; ++oy)
            for (int ox = 0; ox < out.w; ++ox) {
              if (!n.bilinear) {
                // Integer zooms: every coordinate mode picks floor(o / zoom).
                out.at(c, oy, ox) = x.at(c, oy / n.zoom_h, ox / n.zoom_w);
                continue;
              }
              const double fy = ref_resize_coord(oy, x.h, out.h, n.coordinates);
              const double fx = ref_resize_coord(ox, x.w, out.w, n.coordinates);
              const int y0 = std::min(static_cast<int>(std::floor(fy)), x.h - 1);
              const int x0 = std::min(static_cast<int>(std::floor(fx)), x.w - 1);
              const int y1 = std::min(y0 + 1, x.h - 1), x1 = std::min(x0 + 1, x.w - 1);
              const double wy = fy - y0, wx = fx - x0;
              out.at(c, oy, ox) = static_cast<float>(
                  (1 - wy) * ((1 - wx) * x.at(c, y0, x0) + wx * x.at(c, y0, x1)) +
                  wy * ((1 - wx) * x.at(c, y1, x0) + wx * x.at(c, y1, x1)));
            }
        break;
      }
      case OpKind::kMaxPool:
      case OpKind::kAvgPool: {
        const RefTensor &x = in(0);
        int t, l, b, r;
        pose::net::resolve_padding(n, x.h, x.w, &t, &l, &b, &r);
        out.c = x.c;
        out.h = (x.h + t + b - n.kernel_h) / n.stride_h + 1;
        out.w = (x.w + l + r - n.kernel_w) / n.stride_w + 1;
        out.v.resize(static_cast<size_t>(out.c) * out.h * out.w);
        for (int c = 0; c < out.c; ++c)
          for (int oy = 0; oy < out.h; ++oy)
            for (int ox = 0; ox < out.w; ++ox) {
              double best = -std::numeric_limits<double>::infinity(), sum = 0;
              int count = 0;
              for (int ky = 0; ky < n.kernel_h; ++ky)
                for (int kx = 0; kx < n.kernel_w; ++kx) {
                  const int iy = oy * n.stride_h - t + ky, ix = ox * n.stride_w - l + kx;
                  if (iy < 0 || ix < 0 || iy >= x.h || ix >= x.w) continue;
                  best = std::max(best, double(x.at(c, iy, ix)));
                  sum += x.at(c, iy, ix);
                  ++count;
                }
              out.at(c, oy, ox) =
                  static_cast<float>(n.op == OpKind::kMaxPool ? best : sum / std::max(count, 1));
            }
        break;
      }
    }
    vals[id] = std::move(out);
  }
  return vals[g.output];
}

}  // namespace pose_test
