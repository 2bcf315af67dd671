#include "pose/net/onednn_kernels.h"

#ifdef POSE_HAVE_ONEDNN

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "pose/net/onednn_int8.h"

namespace pose::net::onednn {

namespace {

// Sample positions of a resize along one axis (kAsymmetric / kAlignCorners /
// kHalfPixel), as two source indices and the weight of the second.
void resize_axis(int in, int out, ResizeCoordinates mode, bool bilinear, std::vector<int> *i0,
                 std::vector<int> *i1, std::vector<float> *w1) {
  i0->resize(out);
  i1->resize(out);
  w1->resize(out);
  const float scale = static_cast<float>(out) / in;
  for (int o = 0; o < out; ++o) {
    float x = 0.f;
    switch (mode) {
      case ResizeCoordinates::kAsymmetric:
        x = o / scale;
        break;
      case ResizeCoordinates::kHalfPixel:
        x = std::max((o + 0.5f) / scale - 0.5f, 0.f);
        break;
      case ResizeCoordinates::kAlignCorners:
        x = out > 1 ? static_cast<float>(o) * (in - 1) / (out - 1) : 0.f;
        break;
    }
    if (!bilinear) {
      // Nearest: the cell that holds the sample position (floor).
      const int f = std::min(std::max(static_cast<int>(std::floor(x)), 0), in - 1);
      (*i0)[o] = (*i1)[o] = f;
      (*w1)[o] = 0.f;
      continue;
    }
    const int f = std::min(static_cast<int>(std::floor(x)), in - 1);
    (*i0)[o] = f;
    (*i1)[o] = std::min(f + 1, in - 1);
    (*w1)[o] = x - f;
  }
}

}  // namespace

float apply_activation(const Activation &a, float v, int c) {
  switch (a.kind) {
    case ActivationKind::kNone:
      return v;
    case ActivationKind::kRelu:
      return v > 0.f ? v : 0.f;
    case ActivationKind::kClip:
      return std::min(std::max(v, a.lo), a.hi);
    case ActivationKind::kElu:
      return v > 0.f ? v : a.alpha * (std::exp(v) - 1.f);
    case ActivationKind::kSigmoid:
      return 1.f / (1.f + std::exp(-v));
    case ActivationKind::kTanh:
      return std::tanh(v);
    case ActivationKind::kPrelu:
      return v > 0.f ? v : v * a.slope[a.slope.size() == 1 ? 0 : c];
  }
  return v;
}

// --- QuantizeKernel ----------------------------------------------------------

QuantizeKernel::QuantizeKernel(const QuantRange &range, int c, int h, int w, bool to_u8)
    : top_(static_cast<float>(range.levels - 1)), to_u8_(to_u8) {
  quantisation_factors(range, c, &lo_, &inv_step_, &step_);
  // Few channels (the 3 of the first convolution's input): the per-channel
  // factors repeated over 16 pixels, so that the inner loop runs over 16 x c
  // contiguous values and vectorises (a 3-value inner loop does not; measured
  // with BM_Layers: docs/PERFORMANCE.md, "INT8 Lightweight OpenPose").
  const int group = c < 16 ? 16 : 1;
  run_ = c * group;
  for (auto *v : {&lo_, &inv_step_, &step_}) {
    v->resize(run_);
    for (int k = c; k < run_; ++k) (*v)[k] = (*v)[k - c];
  }
  const std::size_t pixels = static_cast<std::size_t>(h) * w;
  runs_ = pixels / group;
  tail_ = (pixels % group) * c;
}

namespace {

// One run of n values: the clamp, +0.5 and truncation vectorise when every
// pointer and bound is a plain argument (read through `this` or the OpenMP
// region's shared data, they are reloaded after each u8 store, which may
// alias them, and the loop is not vectorised).
void quantize_run_u8(const float *__restrict row, const float *__restrict l,
                     const float *__restrict iv, float top, int n, std::uint8_t *__restrict o) {
#pragma omp simd
  for (int k = 0; k < n; ++k) {
    const float v = std::min(std::max((row[k] - l[k]) * iv[k], 0.f), top);
    o[k] = static_cast<std::uint8_t>(static_cast<int>(v + 0.5f));
  }
}

void quantize_run_f32(const float *__restrict row, const float *__restrict l,
                      const float *__restrict iv, const float *__restrict sp, float top, int n,
                      float *__restrict o) {
#pragma omp simd
  for (int k = 0; k < n; ++k) {
    const float v = std::min(std::max((row[k] - l[k]) * iv[k], 0.f), top);
    o[k] = l[k] + sp[k] * static_cast<float>(static_cast<int>(v + 0.5f));
  }
}

}  // namespace

void QuantizeKernel::run(const float *x, void *out_ptr) const {
  const float *l = lo_.data(), *iv = inv_step_.data(), *sp = step_.data();
  const float top = top_;
  const int run = run_;
  const std::size_t runs = runs_, tail = tail_;
  // Runs of `run` values (c channels x group pixels), then the tail.
  if (to_u8_) {
    std::uint8_t *out = static_cast<std::uint8_t *>(out_ptr);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i <= runs; ++i)
      quantize_run_u8(x + i * run, l, iv, top, i < runs ? run : static_cast<int>(tail),
                      out + i * run);
  } else {
    float *out = static_cast<float *>(out_ptr);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i <= runs; ++i)
      quantize_run_f32(x + i * run, l, iv, sp, top, i < runs ? run : static_cast<int>(tail),
                       out + i * run);
  }
}

// --- ResizeKernel ------------------------------------------------------------

ResizeKernel::ResizeKernel(int c, int ih, int iw, int oh, int ow, ResizeCoordinates mode,
                           bool bilinear)
    : c_(c), ih_(ih), iw_(iw), oh_(oh), ow_(ow) {
  resize_axis(ih, oh, mode, bilinear, &y0_, &y1_, &wy_);
  resize_axis(iw, ow, mode, bilinear, &x0_, &x1_, &wx_);
}

void ResizeKernel::run(const float *in_p, float *out_p) const {
  const int ih = ih_, iw = iw_, oh = oh_, ow = ow_;
#pragma omp parallel for schedule(static)
  for (int c = 0; c < c_; ++c) {
    const float *plane = in_p + static_cast<std::size_t>(c) * ih * iw;
    float *o = out_p + static_cast<std::size_t>(c) * oh * ow;
    for (int y = 0; y < oh; ++y) {
      const float *r0 = plane + y0_[y] * iw, *r1 = plane + y1_[y] * iw;
      const float fy = wy_[y];
      for (int x = 0; x < ow; ++x) {
        const float fx = wx_[x];
        const float top = r0[x0_[x]] + fx * (r0[x1_[x]] - r0[x0_[x]]);
        const float bot = r1[x0_[x]] + fx * (r1[x1_[x]] - r1[x0_[x]]);
        o[y * ow + x] = top + fy * (bot - top);
      }
    }
  }
}

// --- PadKernel ---------------------------------------------------------------

PadKernel::PadKernel(int ic, int ih, int iw, int oc, int oh, int ow, int channels_begin, int top,
                     int left)
    : ic_(ic),
      ih_(ih),
      iw_(iw),
      oc_(oc),
      oh_(oh),
      ow_(ow),
      c0_(channels_begin),
      top_(top),
      left_(left) {}

void PadKernel::run(const float *x, float *y) const {
  std::memset(y, 0, sizeof(float) * static_cast<std::size_t>(oc_) * oh_ * ow_);
#pragma omp parallel for schedule(static)
  for (int c = 0; c < ic_; ++c)
    for (int r = 0; r < ih_; ++r)
      std::memcpy(y + (static_cast<std::size_t>(c + c0_) * oh_ + r + top_) * ow_ + left_,
                  x + (static_cast<std::size_t>(c) * ih_ + r) * iw_, sizeof(float) * iw_);
}

// --- MeanVarianceNormKernel --------------------------------------------------

MeanVarianceNormKernel::MeanVarianceNormKernel(int c, int h, int w, bool channels_last,
                                               const Node &node,
                                               std::vector<Activation> activations, int threads)
    : c_(c),
      hw_(static_cast<std::size_t>(h) * w),
      channels_last_(channels_last),
      scale_(c),
      shift_(c),
      acts_(std::move(activations)),
      lo_(-std::numeric_limits<float>::infinity()),
      hi_(std::numeric_limits<float>::infinity()),
      eps_(node.epsilon),
      threads_(threads),
      sums_(static_cast<std::size_t>(threads) * 2 * c),
      ab_(2 * static_cast<std::size_t>(c)) {
  for (int k = 0; k < c; ++k) {
    scale_[k] = node.scale.empty() ? 1.f : node.scale[node.scale.size() == 1 ? 0 : k];
    shift_[k] = node.shift.empty() ? 0.f : node.shift[node.shift.size() == 1 ? 0 : k];
  }
  for (const Activation &a : acts_) {
    if (a.kind == ActivationKind::kRelu) {
      lo_ = std::max(lo_, 0.f);
      hi_ = std::max(hi_, 0.f);
    } else if (a.kind == ActivationKind::kClip) {
      lo_ = std::min(std::max(lo_, a.lo), a.hi);
      hi_ = std::min(std::max(hi_, a.lo), a.hi);
    } else if (a.kind != ActivationKind::kNone) {
      clamps_only_ = false;
    }
  }
}

// Thread t of k: its share of the sums of x and x^2 per channel.
void MeanVarianceNormKernel::accumulate(const float *x, double *sx, double *sq, int t,
                                        int k) const {
  const int oc = c_;
  const std::size_t hw = hw_;
  std::fill(sx, sx + 2 * oc, 0.0);
  if (channels_last_) {
    const std::size_t p0 = hw * t / k, p1 = hw * (t + 1) / k;
    for (std::size_t i = p0; i < p1; ++i) {
      const float *row = x + i * oc;
#pragma omp simd
      for (int c = 0; c < oc; ++c) {
        const double v = row[c];
        sx[c] += v;
        sq[c] += v * v;
      }
    }
    return;
  }
  for (int c = t; c < oc; c += k) {
    const float *plane = x + c * hw;
    double s1 = 0, s2 = 0;
#pragma omp simd reduction(+ : s1, s2)
    for (std::size_t i = 0; i < hw; ++i) {
      const double v = plane[i];
      s1 += v;
      s2 += v * v;
    }
    sx[c] = s1;
    sq[c] = s2;
  }
}

// Thread t of k: its share of y = act(a_c x + b_c).
void MeanVarianceNormKernel::normalise(const float *x, float *y, const float *a, const float *b,
                                       int t, int k) const {
  const int oc = c_;
  const std::size_t hw = hw_;
  const float lo = lo_, hi = hi_;
  if (channels_last_) {
    const std::size_t p0 = hw * t / k, p1 = hw * (t + 1) / k;
    for (std::size_t i = p0; i < p1; ++i) {
      const float *row = x + i * oc;
      float *out = y + i * oc;
      if (clamps_only_) {
#pragma omp simd
        for (int c = 0; c < oc; ++c) out[c] = std::min(std::max(row[c] * a[c] + b[c], lo), hi);
      } else {
        for (int c = 0; c < oc; ++c) {
          float v = row[c] * a[c] + b[c];
          for (const Activation &act : acts_) v = apply_activation(act, v, c);
          out[c] = v;
        }
      }
    }
    return;
  }
  for (int c = t; c < oc; c += k) {
    const float *plane = x + c * hw;
    float *out = y + c * hw;
    const float ac = a[c], bc = b[c];
    for (std::size_t i = 0; i < hw; ++i) {
      float v = plane[i] * ac + bc;
      if (clamps_only_)
        v = std::min(std::max(v, lo), hi);
      else
        for (const Activation &act : acts_) v = apply_activation(act, v, c);
      out[i] = v;
    }
  }
}

void MeanVarianceNormKernel::run(const float *x, float *y) {
  const int oc = c_;
  const std::size_t hw = hw_;
  double *part = sums_.data();
  float *a = ab_.data(), *b = a + oc;
#pragma omp parallel num_threads(threads_)
  {
    const int t = omp_get_thread_num(), k = omp_get_num_threads();
    double *sx = part + static_cast<std::size_t>(t) * 2 * oc, *sq = sx + oc;
    accumulate(x, sx, sq, t, k);
#pragma omp barrier
#pragma omp for schedule(static)
    for (int c = 0; c < oc; ++c) {
      double s1 = 0, s2 = 0;
      for (int j = 0; j < k; ++j) {
        s1 += part[static_cast<std::size_t>(j) * 2 * oc + c];
        s2 += part[static_cast<std::size_t>(j) * 2 * oc + oc + c];
      }
      const double mean = s1 / hw;
      const double var = std::max(s2 / hw - mean * mean, 0.0);
      const double inv = 1.0 / std::sqrt(var + eps_);
      a[c] = static_cast<float>(inv * scale_[c]);
      b[c] = static_cast<float>(shift_[c] - mean * inv * scale_[c]);
    }
    // (the implicit barrier of omp for)
    normalise(x, y, a, b, t, k);
  }
}

}  // namespace pose::net::onednn

#endif  // POSE_HAVE_ONEDNN
