// A non-owning view of a float network output tensor (C x H x W with arbitrary
// element strides, so NCHW from OpenCV DNN and NHWC from TFLite both fit).
#pragma once

#include <cstddef>

namespace pose {

struct TensorView {
  const float *data = nullptr;
  int channels = 0, height = 0, width = 0;
  // Strides in elements (not bytes).
  std::ptrdiff_t channel_stride = 0, row_stride = 0, col_stride = 1;

  float at(int c, int y, int x) const {
    return data[c * channel_stride + y * row_stride + x * col_stride];
  }
  const float *channel(int c) const { return data + c * channel_stride; }

  static TensorView chw(const float *d, int c, int h, int w) {
    return TensorView{d, c, h, w, static_cast<std::ptrdiff_t>(h) * w, w, 1};
  }
  static TensorView hwc(const float *d, int c, int h, int w) {
    return TensorView{d, c, h, w, 1, static_cast<std::ptrdiff_t>(w) * c, c};
  }
};

}  // namespace pose
