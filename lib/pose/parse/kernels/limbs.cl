// PAF line integral (Cao et al., Eq. 10-11, by sampling) of every candidate
// pair of every limb: one work item per (limb, peak a, peak b). The arithmetic
// follows pose::score_limb (limbs.cpp) operation by operation, so device and
// CPU agree bit for bit on IEEE single precision. Needs common.cl and the
// host's -DMIN_LIMB_SAMPLES/-DMAX_LIMB_SAMPLES (pose::steps' constants).

// Bilinear PAF value at a continuous cell position, clamped to the map.
inline float bilinear(__global const float *t, long base, long cs, long rs, long xs, int c,
                      int height, int width, float x, float y) {
  x = clamp(x, 0.f, (float)(width - 1));
  y = clamp(y, 0.f, (float)(height - 1));
  const int x0 = (int)x;  // x >= 0: truncation is floor
  const int y0 = (int)y;
  const int x1 = min(x0 + 1, width - 1);
  const int y1 = min(y0 + 1, height - 1);
  const float fx = x - (float)x0;
  const float fy = y - (float)y0;
  const float a = tensor_at(t, base, cs, rs, xs, c, y0, x0);
  const float b = tensor_at(t, base, cs, rs, xs, c, y0, x1);
  const float d = tensor_at(t, base, cs, rs, xs, c, y1, x0);
  const float e = tensor_at(t, base, cs, rs, xs, c, y1, x1);
  const float top = a + fx * (b - a);
  const float bottom = d + fx * (e - d);
  return top + fy * (bottom - top);
}

// limbs: 7 ints per limb: absolute PAF x channel, PAF y channel, first peak of
// part a in `peaks`, count of part a, first peak of part b, count of part b,
// first output pair of this limb (ascending). peaks: (x, y, score, unused).
// close_length: the CPU's close-peak limit (len * stride < limit, computed
// in double there) rounded up to the next float, which makes the float
// comparison here give the same answer. Output per pair: the score, and
// valid (0/1) in `valid`; invalid pairs are not connection candidates.
__kernel void score_pairs(__global const float *tensor, long base, long cs, long rs, long xs,
                          int height, int width, __global const int *limbs, int num_limbs,
                          __global const float4 *peaks, int total_pairs, float stride,
                          float paf_threshold, float min_above_fraction, float close_length,
                          float close_score, __global float *scores, __global uchar *valid) {
  const int g = get_global_id(0);
  if (g >= total_pairs) return;
  int l = 0;
  while (l + 1 < num_limbs && limbs[(l + 1) * 7 + 6] <= g) ++l;
  __global const int *limb = limbs + l * 7;
  const int local_index = g - limb[6];
  const int nb = limb[5];
  const float4 a = peaks[limb[2] + local_index / nb];
  const float4 b = peaks[limb[4] + local_index % nb];

  scores[g] = 0.f;
  valid[g] = 0;
  const float dx = b.x - a.x;
  const float dy = b.y - a.y;
  const float len = sqrt(dx * dx + dy * dy);
  if (!(len > 1e-6f)) return;  // coincident peaks: no direction, no limb
  // OpenPose's sample count, from the length in net-input pixels.
  const float max_px = fmax(fabs(dx), fabs(dy)) * stride;
  const int n = clamp((int)(sqrt(5.f * max_px) + 0.5f), MIN_LIMB_SAMPLES, MAX_LIMB_SAMPLES);
  // Once more samples have failed than the fraction allows, stop.
  const int needed = (int)ceil(min_above_fraction * (float)n - 1e-4f);
  const int allowed_failures = n - needed;
  const float ux = dx / len;
  const float uy = dy / len;
  float sum = 0.f;
  int above = 0, failures = 0;
  for (int k = 0; k < n; ++k) {
    // Midpoint rule over [A, B], visited from the middle as on the CPU (a
    // wrong pair fails at once; the order also fixes the rounding of sum).
    const int m = (k + n / 2) % n;
    const float f = ((float)m + 0.5f) / (float)n;
    const float px = a.x + f * dx;
    const float py = a.y + f * dy;
    const float vx = bilinear(tensor, base, cs, rs, xs, limb[0], height, width, px, py);
    const float vy = bilinear(tensor, base, cs, rs, xs, limb[1], height, width, px, py);
    const float dot = vx * ux + vy * uy;
    if (dot > paf_threshold) {
      sum += dot;
      ++above;
    } else if (++failures > allowed_failures) {
      break;
    }
  }
  float score = 0.f;
  int ok = 0;
  if (failures <= allowed_failures && above > 0) {
    score = sum / (float)above;
    ok = score > 0.f;
  }
  if (!ok && len * stride < close_length) {
    score = close_score;
    ok = 1;
  }
  scores[g] = score;
  valid[g] = (uchar)ok;
}
