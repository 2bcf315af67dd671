// pose::net::Graph -> cv::dnn::Net: the reference engine every importer can
// run on (OpenCV DNN, as Debian's OpenCV 4.6 builds it).
//
// Every OpKind of graph.h maps to OpenCV layers:
//   kInput          the net's input (setInputsNames: the node's name)
//   kConvolution    Convolution (+ a Padding layer in front when the padding is
//                   not the same on both sides: OpenCV 4.6's convolution takes
//                   symmetric pads only)
//   kChannelAffine  Scale with bias (per channel; a single value is broadcast)
//   kAdd            Eltwise sum
//   kConcat         Concat along channels
//   kResize         Resize with zoom factors (or the fixed size out_h x out_w);
//                   kHalfPixel = half_pixel_centers,
//                   kAlignCorners = align_corners, kAsymmetric = neither
//   kMaxPool        Pooling max (floor rounding, pads as given)
//   kAvgPool        Pooling ave, padded cells not counted
//   kActivation     the activation's layer alone
//   kGlobalAvgPool  Pooling ave with global_pooling
//   kPad            Padding (zeros; channels, rows and columns)
// Fused activations become the layer after the op (ReLU, ReLU6 with the clip
// bounds, ELU with alpha, Sigmoid, TanH, PReLU per channel or ReLU with a
// negative_slope); OpenCV fuses them back where it can.
//
// Padding: kExplicit is taken as it is; kValid is no padding. kSameUpper and
// kSameLower depend on the input size: when the resolved pads do not depend on
// it (stride 1) or the options give the input size, they are resolved here;
// otherwise kSameUpper without dilation uses OpenCV's own "SAME" pad_mode
// (same rule, computed at forward time), and anything else needs the size
// (build_opencv_net then fails naming the node).
//
// Graph::emulate_quantization: each QuantRange becomes clamp to [lo, hi] and
// rounding to `levels` steps (to steps with Power, or Scale for per-channel
// ranges; ReLU6 to [0, levels - 1]; Round; back): output_range after the
// node's activation, input_range in front of the convolution (shared by the
// convolutions that read the same value with the same range, and left out when
// the producer's output_range already is that range). Without it the ranges
// are ignored.
//
// The output node's value is the net's last layer, so net.forward() with no
// name returns it (an Identity is added when the output is not last).
#pragma once

#include <string>

#include <opencv2/dnn.hpp>

#include "pose/net/graph.h"

namespace pose::net {

struct OpenCvNetOptions {
  // The input size the net will run at, when known (0: unknown). Only needed
  // for kSameLower padding, or kSameUpper with dilation, at stride > 1.
  int input_height = 0, input_width = 0;
};

// Builds the net, or returns an empty net and sets *error (naming the node)
// when the graph is invalid or OpenCV rejects a layer.
cv::dnn::Net build_opencv_net(const Graph &graph, std::string *error);
cv::dnn::Net build_opencv_net(const Graph &graph, const OpenCvNetOptions &options,
                              std::string *error);

}  // namespace pose::net
