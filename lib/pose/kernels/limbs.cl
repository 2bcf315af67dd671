// PAF line integral (Cao et al., Eq. 10-11, by sampling) of every candidate
// pair of every limb: one work item per (limb, peak a, peak b). The arithmetic
// follows pose::score_limb (limbs.cpp) step by step so the scores match the
// CPU to the last bit on IEEE single precision.
#pragma OPENCL FP_CONTRACT OFF

inline float tensor_at(__global const float *t, long base, long cs, long rs, long xs, int c, int y,
                       int x) {
  return t[base + c * cs + y * rs + x * xs];
}

// Bilinear PAF value at a continuous cell position, clamped to the map.
inline float bilinear(__global const float *t, long base, long cs, long rs, long xs, int c,
                      int height, int width, float x, float y) {
  x = clamp(x, 0.f, (float)(width - 1));
  y = clamp(y, 0.f, (float)(height - 1));
  const int x0 = (int)floor(x);
  const int y0 = (int)floor(y);
  const int x1 = min(x0 + 1, width - 1);
  const int y1 = min(y0 + 1, height - 1);
  const float fx = x - (float)x0;
  const float fy = y - (float)y0;
  const float top = tensor_at(t, base, cs, rs, xs, c, y0, x0) * (1.f - fx) +
                    tensor_at(t, base, cs, rs, xs, c, y0, x1) * fx;
  const float bottom = tensor_at(t, base, cs, rs, xs, c, y1, x0) * (1.f - fx) +
                       tensor_at(t, base, cs, rs, xs, c, y1, x1) * fx;
  return top * (1.f - fy) + bottom * fy;
}

// limbs: 7 ints per limb: absolute PAF x channel, PAF y channel, first peak of
// part a in `peaks`, count of part a, first peak of part b, count of part b,
// first output pair of this limb. Output per pair: score, and (samples, above,
// valid, 0).
__kernel void score_pairs(__global const float *tensor, long base, long cs, long rs, long xs,
                          int height, int width, __global const int *limbs, int num_limbs,
                          __global const float4 *peaks, int total_pairs, float stride,
                          float paf_threshold, float min_above_fraction, __global float *scores,
                          __global int4 *info) {
  const int g = get_global_id(0);
  if (g >= total_pairs) return;
  int l = 0;
  while (l + 1 < num_limbs && limbs[(l + 1) * 7 + 6] <= g) ++l;
  __global const int *limb = limbs + l * 7;
  const int local_index = g - limb[6];
  const int nb = limb[5];
  const float4 a = peaks[limb[2] + local_index / nb];
  const float4 b = peaks[limb[4] + local_index % nb];

  const float dx = b.x - a.x;
  const float dy = b.y - a.y;
  const float norm = sqrt(dx * dx + dy * dy);
  if (!(norm > 1e-6f)) {
    scores[g] = 0.f;
    info[g] = (int4)(0, 0, 0, 0);
    return;
  }
  const float ux = dx / norm;
  const float uy = dy / norm;
  // OpenPose's sample count, from the limb length in net-input pixels.
  const float len_px = fmax(fabs(dx), fabs(dy)) * stride;
  const int samples = clamp((int)(sqrt(5.f * len_px) + 0.5f), 5, 25);
  int above = 0;
  float sum = 0.f;
  for (int m = 0; m < samples; ++m) {
    const float t = (float)m / (float)samples;
    const float sx = a.x + dx * t;
    const float sy = a.y + dy * t;
    const float px = bilinear(tensor, base, cs, rs, xs, limb[0], height, width, sx, sy);
    const float py = bilinear(tensor, base, cs, rs, xs, limb[1], height, width, sx, sy);
    const float dot = ux * px + uy * py;
    if (dot > paf_threshold) {
      ++above;
      sum += dot;
    }
  }
  const float score = above > 0 ? sum / (float)above : 0.f;
  const int valid = (float)above / (float)samples >= min_above_fraction && score > 0.f;
  scores[g] = score;
  info[g] = (int4)(samples, above, valid, 0);
}
