// Peak finding over all part heatmaps at once: one work item per cell
// (x, y, part). The candidate test and the sub-cell refinement are the same
// arithmetic, in the same order, as pose::find_peaks (peaks.cpp), so device
// and CPU agree bit for bit on IEEE single precision. Two things stay on the
// host because they are sequential: resolving plateaus (a flood fill; the
// kernel only flags the cells that touch an equal neighbour) and the cap per
// part (a sort). Needs common.cl.

// The CPU refines in double. A device without doubles (some GPUs) refines in
// float: positions then differ by about 1e-7 cells, far below the 1e-3 the
// backends promise.
#ifdef cl_khr_fp64
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
typedef double acc_t;
#else
typedef float acc_t;
#endif

// Output per found cell: its index y*W+x in `cells`, and (x, y, value, flag)
// in `found`, where flag 1 means "on a plateau, the host decides".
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

  // >= all of the 8 neighbours inside the map (outside ones are ignored, so
  // edge cells can be peaks).
  int has_equal = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    const int ny = y + dy;
    if (ny < 0 || ny >= height) continue;
    for (int dx = -1; dx <= 1; ++dx) {
      const int nx = x + dx;
      if ((dx == 0 && dy == 0) || nx < 0 || nx >= width) continue;
      const float n = tensor_at(tensor, base, cs, rs, xs, c, ny, nx);
      if (n > v) return;
      if (n == v) has_equal = 1;
    }
  }

  // Sub-cell position: the value-weighted mean of the positive cells of the
  // (2r+1)^2 window, clipped to the map, accumulated in the CPU's order.
  const int y0 = max(0, y - radius), y1 = min(height - 1, y + radius);
  const int x0 = max(0, x - radius), x1 = min(width - 1, x + radius);
  acc_t sw = 0, sx = 0, sy = 0;
  for (int yy = y0; yy <= y1; ++yy) {
    for (int xx = x0; xx <= x1; ++xx) {
      const float w = tensor_at(tensor, base, cs, rs, xs, c, yy, xx);
      if (w <= 0.f) continue;
      sw += (acc_t)w;
      sx += (acc_t)w * (acc_t)xx;
      sy += (acc_t)w * (acc_t)yy;
    }
  }
  float px = (float)x, py = (float)y;
  if (sw > 0) {
    px = (float)(sx / sw);
    py = (float)(sy / sw);
  }

  // Slots are per part and `capacity` is H*W, so they cannot overflow. Their
  // order is arbitrary (atomics): the host sorts by cell index.
  const int slot = atomic_inc(&counts[part]);
  if (slot >= capacity) return;
  cells[part * capacity + slot] = y * width + x;
  found[part * capacity + slot] = (float4)(px, py, v, (float)has_equal);
}
