// Limb scoring: the PAF line integral of the paper (Eq. 10-11) approximated by
// sampling, with the PAF bilinearly interpolated at each sample point on the
// network grid. See docs/ALGORITHM.md "Limb scoring".
#include <algorithm>
#include <cmath>

#include "pose/parse/parse.h"
#include "pose/parse/parse_steps.h"

namespace pose {
namespace {

using steps::kClosePeakScore;

inline float bilinear(const float *ch, std::ptrdiff_t rs, std::ptrdiff_t cs, int h, int w, float x,
                      float y) {
  x = std::clamp(x, 0.f, static_cast<float>(w - 1));
  y = std::clamp(y, 0.f, static_cast<float>(h - 1));
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
  const float fx = x - x0, fy = y - y0;
  const float *r0 = ch + y0 * rs, *r1 = ch + y1 * rs;
  const float top = r0[x0 * cs] + fx * (r0[x1 * cs] - r0[x0 * cs]);
  const float bottom = r1[x0 * cs] + fx * (r1[x1 * cs] - r1[x0 * cs]);
  return top + fy * (bottom - top);
}

}  // namespace

LimbScore score_limb(const TensorView &t, int paf_x_channel, int paf_y_channel, const Peak &a,
                     const Peak &b, float stride, const ParseParams &params) {
  LimbScore s;
  const float dx = b.x - a.x, dy = b.y - a.y;
  const float len = std::sqrt(dx * dx + dy * dy);
  if (!(len > 1e-6f)) return s;  // coincident peaks: no direction, no limb
  // OpenPose's sample count, from the length in net-input pixels.
  const float max_px = std::max(std::fabs(dx), std::fabs(dy)) * stride;
  const int n = std::clamp(static_cast<int>(std::sqrt(5.f * max_px) + 0.5f), steps::kMinLimbSamples,
                           steps::kMaxLimbSamples);
  s.samples = n;
  // Samples needed to pass; once more have failed the limb cannot pass, so
  // the loop stops early (most wrong candidates fail within a few samples).
  const int needed = static_cast<int>(std::ceil(params.min_above_fraction * n - 1e-4f));
  const int allowed_failures = n - needed;
  const float ux = dx / len, uy = dy / len;
  const float *cx = t.channel(paf_x_channel), *cy = t.channel(paf_y_channel);
  float sum = 0;
  int failures = 0;
  for (int k = 0; k < n; ++k) {
    // Visit the samples starting at the limb's middle: a wrong pair (two
    // different people) has no field there, so it fails on the first sample.
    // Midpoint rule over [A, B]: symmetric in A and B.
    const int m = (k + n / 2) % n;
    const float f = (m + 0.5f) / n;
    const float px = a.x + f * dx, py = a.y + f * dy;
    const float vx = bilinear(cx, t.row_stride, t.col_stride, t.height, t.width, px, py);
    const float vy = bilinear(cy, t.row_stride, t.col_stride, t.height, t.width, px, py);
    const float dot = vx * ux + vy * uy;
    if (dot > params.paf_threshold) {
      sum += dot;
      ++s.above;
    } else if (++failures > allowed_failures) {
      break;
    }
  }
  if (failures <= allowed_failures && s.above > 0) {
    s.score = sum / s.above;
    s.valid = s.score > 0.f;
  }
  if (!s.valid) {
    if (len * stride < steps::close_peak_distance(t.height, t.width, stride)) {
      s.score = kClosePeakScore;
      s.valid = true;
    }
  }
  return s;
}

namespace steps {

double close_peak_distance(int height, int width, float stride) {
  const double net_w = static_cast<double>(width) * stride;
  const double net_h = static_cast<double>(height) * stride;
  return std::sqrt(net_w * net_h) / kClosePeakDivisor;
}

void apply_limb_priors(const ModelDef &model, const std::vector<std::vector<Peak>> &peaks,
                       const ParseParams &params, int height, int width, float stride,
                       std::vector<Connection> *candidates) {
  if (!(params.distance_prior > 0.f)) return;
  const double close = close_peak_distance(height, width, stride);
  auto rejected = [&](Connection &c) {
    const LimbDef &l = model.limbs[static_cast<size_t>(c.limb)];
    const Peak &a = peaks[static_cast<size_t>(l.part_a)][static_cast<size_t>(c.peak_a)];
    const Peak &b = peaks[static_cast<size_t>(l.part_b)][static_cast<size_t>(c.peak_b)];
    const float len = std::hypot(b.x - a.x, b.y - a.y);  // cells
    // The close-peak rescue has no PAF evidence to judge, and is short.
    if (len * stride < close) return false;
    // Lengths in cells on both sides: the ratio is the same in any unit.
    c.score += std::min(params.distance_prior * static_cast<float>(height) / len - 1.f, 0.f);
    return !(c.score > 0.f);
  };
  candidates->erase(std::remove_if(candidates->begin(), candidates->end(), rejected),
                    candidates->end());
}

std::vector<Connection> score_all_candidates(const ModelDef &model, const TensorView &t,
                                             const std::vector<std::vector<Peak>> &peaks,
                                             const ParseParams &params, float stride) {
  return collect_candidates(
      model, peaks, [&](int limb, const Peak &a, const Peak &b, float *score) {
        const LimbDef &l = model.limbs[static_cast<size_t>(limb)];
        const LimbScore s = score_limb(t, model.layout.paf_offset + l.paf_x,
                                       model.layout.paf_offset + l.paf_y, a, b, stride, params);
        *score = s.score;
        return s.valid;
      });
}

}  // namespace steps
}  // namespace pose
