#include "pose/net/preprocess.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace pose {

InputSpec tf_pose_input_spec() {
  InputSpec s;
  s.scale = 1.0;
  s.offset = 0.0;
  s.mode = ResizeMode::kStretch;
  return s;
}

InputSpec openpose_input_spec() {
  InputSpec s;
  s.scale = 1.0 / 256.0;
  s.offset = -0.5;
  s.pad_pixel = 0.0;
  s.mode = ResizeMode::kLetterboxTopLeft;
  return s;
}

bool resolve_net_size(int net_width, int net_height, int frame_width, int frame_height,
                      int *out_width, int *out_height, std::string *error, int multiple) {
  if (multiple <= 0) multiple = 16;
  const std::string m = std::to_string(multiple);
  if (net_height <= 0 || net_height % multiple != 0) {
    if (error)
      *error = "net-height " + std::to_string(net_height) + " is not a positive multiple of " + m +
               " (the network's stride needs it; try 368)";
    return false;
  }
  if (net_height > kMaxNetSide || net_width > kMaxNetSide) {
    if (error)
      *error = "net-" + std::string(net_height > kMaxNetSide ? "height " : "width ") +
               std::to_string(std::max(net_height, net_width)) + " is over the limit of " +
               std::to_string(kMaxNetSide);
    return false;
  }
  if (net_width == -1) {
    if (frame_width <= 0 || frame_height <= 0) {
      if (error) *error = "net-width -1 needs a frame size";
      return false;
    }
    const double w = static_cast<double>(net_height) * frame_width / frame_height;
    if (std::lround(w / multiple) > kMaxNetSide / multiple) {
      if (error)
        *error = "net-width -1 on a " + std::to_string(frame_width) + "x" +
                 std::to_string(frame_height) + " frame gives a network width of " +
                 std::to_string(std::lround(w / multiple) * multiple) + " at net-height " +
                 std::to_string(net_height) + ", over the limit of " + std::to_string(kMaxNetSide) +
                 "; set net-width (a multiple of " + m + ") or a smaller net-height";
      return false;
    }
    *out_width = std::max(multiple, static_cast<int>(std::lround(w / multiple)) * multiple);
  } else if (net_width <= 0 || net_width % multiple != 0) {
    if (error)
      *error = "net-width " + std::to_string(net_width) + " is not a positive multiple of " + m +
               " or -1 (try 432, or -1 to keep the aspect ratio)";
    return false;
  } else {
    *out_width = net_width;
  }
  *out_height = net_height;
  return true;
}

namespace {

int channels_of(PixelFormat f) {
  switch (f) {
    case PixelFormat::kBgr:
    case PixelFormat::kRgb:
      return 3;
    case PixelFormat::kBgrx:
    case PixelFormat::kRgbx:
    case PixelFormat::kBgra:
    case PixelFormat::kRgba:
      return 4;
    default:
      return 1;
  }
}

// cvtColor code from a packed format to BGR (-1: already BGR).
int to_bgr_code(PixelFormat f) {
  switch (f) {
    case PixelFormat::kBgr:
      return -1;
    case PixelFormat::kRgb:
      return cv::COLOR_RGB2BGR;
    case PixelFormat::kBgrx:
    case PixelFormat::kBgra:
      return cv::COLOR_BGRA2BGR;
    case PixelFormat::kRgbx:
    case PixelFormat::kRgba:
      return cv::COLOR_RGBA2BGR;
    case PixelFormat::kGray8:
      return cv::COLOR_GRAY2BGR;
    default:
      return -1;
  }
}

int interpolation_for(int src_w, int src_h, int dst_w, int dst_h) {
  // Shrinking: area averaging (no aliasing); growing: bicubic, as OpenPose does.
  return (dst_w <= src_w && dst_h <= src_h) ? cv::INTER_AREA : cv::INTER_CUBIC;
}

}  // namespace

bool Preprocessor::run(const FrameView &frame, const InputSpec &spec, NetGeometry &g, cv::Mat *blob,
                       std::string *error) {
  if (frame.width <= 0 || frame.height <= 0 || !frame.planes[0]) {
    if (error)
      *error =
          "empty frame (" + std::to_string(frame.width) + "x" + std::to_string(frame.height) + ")";
    return false;
  }
  if (g.net_width <= 0 || g.net_height <= 0) {
    if (error) *error = "network input size not set";
    return false;
  }
  // The content box does not depend on the grid; a provisional stride-8 grid
  // lets compute_geometry run before the first forward tells the real one.
  if (g.grid_width <= 0 || g.grid_height <= 0) {
    g.grid_width = std::max(1, g.net_width / 8);
    g.grid_height = std::max(1, g.net_height / 8);
  }
  g.frame_width = frame.width;
  g.frame_height = frame.height;
  g.mode = spec.mode;
  compute_geometry(g);
  const int cw = static_cast<int>(g.content_width), ch = static_cast<int>(g.content_height);
  const int cx = static_cast<int>(g.content_x), cy = static_cast<int>(g.content_y);

  // 1. A BGR8 image of the content size.
  if (frame.format == PixelFormat::kI420 || frame.format == PixelFormat::kNv12) {
    if (!frame.planes[1] || (frame.format == PixelFormat::kI420 && !frame.planes[2])) {
      if (error) *error = "missing chroma plane";
      return false;
    }
    const int w = frame.width, h = frame.height;
    const int ew = (w + 1) & ~1, eh = (h + 1) & ~1;  // chroma is subsampled with rounding up
    cv::Mat y(h, w, CV_8UC1, const_cast<unsigned char *>(frame.planes[0]), frame.strides[0]);
    cv::Mat ysrc = y;
    if (ew != w || eh != h) {
      // OpenCV's YUV420 converters need even sizes; replicate the last row/column.
      cv::copyMakeBorder(y, even_y_, 0, eh - h, 0, ew - w, cv::BORDER_REPLICATE);
      ysrc = even_y_;
    }
    // Interleaved chroma at half resolution (NV12 order).
    cv::Mat uv;
    if (frame.format == PixelFormat::kNv12) {
      uv = cv::Mat(eh / 2, ew / 2, CV_8UC2, const_cast<unsigned char *>(frame.planes[1]),
                   frame.strides[1]);
    } else {
      cv::Mat u(eh / 2, ew / 2, CV_8UC1, const_cast<unsigned char *>(frame.planes[1]),
                frame.strides[1]);
      cv::Mat v(eh / 2, ew / 2, CV_8UC1, const_cast<unsigned char *>(frame.planes[2]),
                frame.strides[2]);
      cv::Mat planes[] = {u, v};
      cv::merge(planes, 2, uv_);
      uv = uv_;
    }
    if (cw < w && ch < h) {
      // Shrinking (the usual case): resize the planes first and convert only
      // the content-sized image; this is what keeps posepaf's overhead over
      // the bare forward small on HD input.
      // Luma to exactly the content size (the geometry's rounding); chroma
      // to half of it rounded up; odd sizes padded for the converter.
      const int tw = (cw + 1) & ~1, th = (ch + 1) & ~1;
      cv::resize(y, small_y_, cv::Size(cw, ch), 0, 0, cv::INTER_AREA);
      if (tw != cw || th != ch)
        cv::copyMakeBorder(small_y_, small_y_, 0, th - ch, 0, tw - cw, cv::BORDER_REPLICATE);
      cv::resize(uv, small_uv_, cv::Size(tw / 2, th / 2), 0, 0, cv::INTER_AREA);
      cv::cvtColorTwoPlane(small_y_, small_uv_, bgr_full_, cv::COLOR_YUV2BGR_NV12);
      bgr_full_(cv::Rect(0, 0, cw, ch)).copyTo(bgr_content_);
    } else {
      cv::cvtColorTwoPlane(ysrc, uv, bgr_full_, cv::COLOR_YUV2BGR_NV12);
      cv::Mat full = bgr_full_(cv::Rect(0, 0, w, h));
      if (cw == w && ch == h)
        full.copyTo(bgr_content_);
      else
        cv::resize(full, bgr_content_, cv::Size(cw, ch), 0, 0, interpolation_for(w, h, cw, ch));
    }
  } else {
    const int n = channels_of(frame.format);
    cv::Mat src(frame.height, frame.width, CV_8UC(n), const_cast<unsigned char *>(frame.planes[0]),
                frame.strides[0]);
    // Resize first (fewer pixels to convert when shrinking), then convert.
    cv::Mat resized = src;
    if (cw != frame.width || ch != frame.height) {
      cv::resize(src, resized_, cv::Size(cw, ch), 0, 0,
                 interpolation_for(frame.width, frame.height, cw, ch));
      resized = resized_;
    }
    const int code = to_bgr_code(frame.format);
    if (code < 0)
      resized.copyTo(bgr_content_);
    else
      cv::cvtColor(resized, bgr_content_, code);
  }
  if (spec.swap_rb) cv::cvtColor(bgr_content_, bgr_content_, cv::COLOR_BGR2RGB);

  // 2. Place it on the net-size canvas (letterbox padding elsewhere).
  cv::Mat canvas = bgr_content_;
  if (cw != g.net_width || ch != g.net_height || cx != 0 || cy != 0) {
    canvas_.create(g.net_height, g.net_width, CV_8UC3);
    canvas_.setTo(cv::Scalar::all(spec.pad_pixel));
    bgr_content_.copyTo(canvas_(cv::Rect(cx, cy, cw, ch)));
    canvas = canvas_;
  }

  // 3. Scale values straight into the NCHW planes of the blob.
  const int sizes[] = {1, 3, g.net_height, g.net_width};
  if (blob->dims != 4 || blob->type() != CV_32F || blob->size[2] != g.net_height ||
      blob->size[3] != g.net_width || blob->size[1] != 3)
    blob->create(4, sizes, CV_32F);
  cv::Mat planes8[3];
  cv::split(canvas, planes8);
  const size_t plane = static_cast<size_t>(g.net_height) * g.net_width;
  for (int c = 0; c < 3; ++c) {
    cv::Mat dst(g.net_height, g.net_width, CV_32F, blob->ptr<float>() + c * plane);
    planes8[c].convertTo(dst, CV_32F, spec.scale, spec.offset);
  }
  return true;
}

}  // namespace pose
