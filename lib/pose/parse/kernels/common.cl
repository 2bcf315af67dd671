// Shared by all gst-pose kernels; the host passes the sources as one program
// in the order common.cl, peaks.cl, limbs.cl.
//
// Contraction into fused multiply-adds would change the last bits relative to
// the CPU build (which does not contract: x86-64 without -mfma), so the
// kernels compute exactly the same IEEE single-precision operations.
#pragma OPENCL FP_CONTRACT OFF

// The tensor is a C x H x W view with arbitrary element strides (NCHW from
// OpenCV, NHWC from TFLite); `base` is the element offset of (0, 0, 0) inside
// the uploaded span (non-zero only for negative strides).
inline float tensor_at(__global const float *t, long base, long cs, long rs, long xs, int c, int y,
                       int x) {
  return t[base + c * cs + y * rs + x * xs];
}
