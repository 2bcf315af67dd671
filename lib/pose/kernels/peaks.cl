// Peak finding over all part heatmaps at once: one work item per cell
// (x, y, part). The candidate test and the sub-cell refinement are the same
// arithmetic, in the same order, as pose::find_peaks (peaks.cpp), so the CPU
// and the device agree to the last bit on IEEE single precision; the host
// then sorts each part's peaks into raster order and applies the cap.
//
// Contraction into fused multiply-adds would change the last bits of the
// refined positions relative to the CPU build, so it is switched off.
#pragma OPENCL FP_CONTRACT OFF

// The tensor is a C x H x W view with arbitrary element strides (NCHW from
// OpenCV, NHWC from TFLite); `base` is the element offset of (0, 0, 0) inside
// the uploaded span (non-zero only for negative strides).
inline float tensor_at(__global const float *t, long base, long cs, long rs, long xs, int c, int y,
                       int x) {
  return t[base + c * cs + y * rs + x * xs];
}

__kernel void find_peaks(__global const float *tensor, long base, long cs, long rs, long xs,
                         int heatmap_offset, int height, int width, float threshold, int radius,
                         int capacity, __global int *counts, __global int *cells,
                         __global float4 *found) {
  const int x = get_global_id(0);
  const int y = get_global_id(1);
  const int part = get_global_id(2);
  if (x >= width || y >= height) return;
  const int c = heatmap_offset + part;
  const float v = tensor_at(tensor, base, cs, rs, xs, c, y, x);
  if (!(v > threshold)) return;

  // A maximum of its 8-neighbourhood (cells outside the map do not count).
  // Ties with neighbours that come earlier in raster order reject the cell,
  // so a plateau yields exactly its first cell.
  for (int dy = -1; dy <= 1; ++dy) {
    const int ny = y + dy;
    if (ny < 0 || ny >= height) continue;
    for (int dx = -1; dx <= 1; ++dx) {
      const int nx = x + dx;
      if ((dx == 0 && dy == 0) || nx < 0 || nx >= width) continue;
      const float n = tensor_at(tensor, base, cs, rs, xs, c, ny, nx);
      const bool earlier = dy < 0 || (dy == 0 && dx < 0);
      if (n > v || (earlier && n == v)) return;
    }
  }

  // Sub-cell position: the value-weighted mean of the positive cells of the
  // (2r+1)^2 window, clipped to the map.
  float sum = 0.f, sum_x = 0.f, sum_y = 0.f;
  for (int dy = -radius; dy <= radius; ++dy) {
    const int ny = y + dy;
    if (ny < 0 || ny >= height) continue;
    for (int dx = -radius; dx <= radius; ++dx) {
      const int nx = x + dx;
      if (nx < 0 || nx >= width) continue;
      const float w = tensor_at(tensor, base, cs, rs, xs, c, ny, nx);
      if (!(w > 0.f)) continue;
      sum += w;
      sum_x += w * (float)nx;
      sum_y += w * (float)ny;
    }
  }
  const float px = sum > 0.f ? sum_x / sum : (float)x;
  const float py = sum > 0.f ? sum_y / sum : (float)y;

  // Slots are per part; `capacity` is H*W, so the counter can never overflow
  // them. Their order is arbitrary: the host sorts by cell index.
  const int slot = atomic_inc(&counts[part]);
  if (slot >= capacity) return;
  cells[part * capacity + slot] = y * width + x;
  found[part * capacity + slot] = (float4)(px, py, v, 0.f);
}
