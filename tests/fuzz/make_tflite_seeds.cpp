// Writes small TensorFlow Lite models, one per operator family the importer
// handles, as seeds for fuzz_tflite_import: the shared models are megabytes,
// which makes each fuzzing run slow, and these reach the same code paths.
//   make_tflite_seeds OUTDIR
#include <cstdio>
#include <string>
#include <vector>

#include "../tflite/tflite_builder.h"

namespace {
constexpr int kConv2d = 3, kDepthwise = 4, kConcat = 2, kResizeBilinear = 23, kAdd = 0,
              kDequantize = 6, kMaxPool = 17, kMul = 18;

void write(const std::string &path, const std::vector<std::uint8_t> &bytes) {
  FILE *f = std::fopen(path.c_str(), "wb");
  if (!f) return;
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}
}  // namespace

int main(int argc, char **argv) {
  if (argc != 2) return 2;
  const std::string dir = argv[1];
  using pose_test::TfliteBuilder;
  {  // conv -> depthwise -> concat -> resize -> add
    TfliteBuilder b;
    const int in = b.tensor({1, 4, 4, 2}, tflite::TensorType_FLOAT32, "image");
    const int f = b.floats({2, 3, 3, 2}, std::vector<float>(36, 0.5f)), bi = b.floats({2}, {0, 1});
    const int c = b.tensor({1, 4, 4, 2});
    auto oc = tflite::CreateConv2DOptions(b.fbb(), tflite::Padding_SAME, 1, 1,
                                          tflite::ActivationFunctionType_RELU6);
    b.op(kConv2d, {in, f, bi}, {c}, tflite::BuiltinOptions_Conv2DOptions, oc.Union());
    const int df = b.floats({1, 3, 3, 2}, std::vector<float>(18, 0.25f)),
              db = b.floats({2}, {0, 0});
    const int d = b.tensor({1, 2, 2, 2});
    auto od = tflite::CreateDepthwiseConv2DOptions(b.fbb(), tflite::Padding_SAME, 2, 2, 1);
    b.op(kDepthwise, {c, df, db}, {d}, tflite::BuiltinOptions_DepthwiseConv2DOptions, od.Union());
    const int size = b.int32s({2}, {4, 4});
    const int up = b.tensor({1, 4, 4, 2});
    auto orz = tflite::CreateResizeBilinearOptions(b.fbb(), false, true);
    b.op(kResizeBilinear, {d, size}, {up}, tflite::BuiltinOptions_ResizeBilinearOptions,
         orz.Union());
    const int cat = b.tensor({1, 4, 4, 4});
    auto ocat = tflite::CreateConcatenationOptions(b.fbb(), 3);
    b.op(kConcat, {up, c}, {cat}, tflite::BuiltinOptions_ConcatenationOptions, ocat.Union());
    const int pooled = b.tensor({1, 2, 2, 4});
    auto op = tflite::CreatePool2DOptions(b.fbb(), tflite::Padding_VALID, 2, 2, 2, 2);
    b.op(kMaxPool, {cat}, {pooled}, tflite::BuiltinOptions_Pool2DOptions, op.Union());
    const int sum = b.tensor({1, 2, 2, 4}, tflite::TensorType_FLOAT32, "out");
    auto oa = tflite::CreateAddOptions(b.fbb());
    b.op(kAdd, {pooled, pooled}, {sum}, tflite::BuiltinOptions_AddOptions, oa.Union());
    const int prod = b.tensor({1, 2, 2, 4}, tflite::TensorType_FLOAT32, "prod");
    b.op(kMul, {sum, pooled}, {prod});
    write(dir + "/float_ops.tflite", b.finish({in}, {prod}));
  }
  {  // uint8 weights behind DEQUANTIZE (the weight-quantised pose models)
    TfliteBuilder b;
    const int in = b.tensor({1, 3, 3, 1}, tflite::TensorType_FLOAT32, "image");
    pose_test::Quant q{{0.5f}, {128}, 0};
    const int wq = b.uint8s({1, 1, 1, 1}, {130}, q);
    const int w = b.tensor({1, 1, 1, 1});
    b.op(kDequantize, {wq}, {w});
    const int bi = b.floats({1}, {0});
    const int out = b.tensor({1, 3, 3, 1}, tflite::TensorType_FLOAT32, "out");
    auto oc = tflite::CreateConv2DOptions(b.fbb(), tflite::Padding_VALID, 1, 1);
    b.op(kConv2d, {in, w, bi}, {out}, tflite::BuiltinOptions_Conv2DOptions, oc.Union());
    write(dir + "/dequantize.tflite", b.finish({in}, {out}));
  }
  {  // a quantised uint8 input
    TfliteBuilder b;
    pose_test::Quant qi{{1.f / 255}, {0}, 0};
    const int in = b.tensor({1, 2, 2, 1}, tflite::TensorType_UINT8, "image", qi);
    pose_test::Quant qw{{0.1f}, {0}, 0};
    const int f = b.uint8s({1, 1, 1, 1}, {10}, qw);
    pose_test::Quant qb{{0.1f / 255}, {0}, 0};
    const int bi = b.int32s({1}, {0}, qb);
    pose_test::Quant qo{{1.f / 255}, {0}, 0};
    const int out = b.tensor({1, 2, 2, 1}, tflite::TensorType_UINT8, "out", qo);
    auto oc = tflite::CreateConv2DOptions(b.fbb(), tflite::Padding_SAME, 1, 1);
    b.op(kConv2d, {in, f, bi}, {out}, tflite::BuiltinOptions_Conv2DOptions, oc.Union());
    write(dir + "/uint8_io.tflite", b.finish({in}, {out}));
  }
  return 0;
}
