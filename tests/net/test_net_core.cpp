// Synthetic tests of posepaf's core: TF graph patch on hand-written graph text,
// net sizes, preprocessing (formats, letterbox exactness), multi-scale merge,
// and loading tiny generated Caffe / ONNX networks (BODY_25 and MPI layouts).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "pose/models.h"
#include "pose/net/multiscale.h"
#include "pose/net/net_runner.h"
#include "pose/net/preprocess.h"
#include "pose/net/tf_graph_patch.h"
#include "tiny_models.h"

namespace {

std::vector<std::string> g_temp_dirs;  // removed at exit

// A fresh directory per call, so a Caffe model's directory holds one prototxt.
std::string temp_dir() {
  char templ[] = "/tmp/gst-pose-test-net-XXXXXX";
  const char *d = mkdtemp(templ);
  if (!d) return "/tmp";
  g_temp_dirs.emplace_back(d);
  return d;
}

std::string node(const std::string &name, const std::string &op,
                 const std::vector<std::string> &inputs, const std::string &attrs = "") {
  std::string s = "node {\n  name: \"" + name + "\"\n  op: \"" + op + "\"\n";
  for (const auto &i : inputs) s += "  input: \"" + i + "\"\n";
  return s + attrs + "}\n";
}

std::string strides_attr(int s) {
  return "  attr {\n    key: \"strides\"\n    value {\n      list {\n        i: 1\n        i: " +
         std::to_string(s) + "\n        i: " + std::to_string(s) +
         "\n        i: 1\n      }\n    }\n  }\n";
}

// image -> conv s2 (a) -> conv s2 (b) -> conv s2 (c); resize(c, shape(a)[1:3])
// needs zoom 4; a second resize of b to a's size needs zoom 2.
std::string sample_graph() {
  return node("image", "Placeholder", {}) + node("w", "Const", {}) +
         node("a", "Conv2D", {"image", "w"}, strides_attr(2)) +
         node("b", "DepthwiseConv2dNative", {"a", "w"}, strides_attr(2)) +
         node("c", "Conv2D", {"b", "w"}, strides_attr(2)) + node("Shape", "Shape", {"a"}) +
         node("s0", "Const", {}) + node("ss", "StridedSlice", {"Shape", "s0", "s0", "s0"}) +
         node("up", "ResizeBilinear", {"c", "ss"}) + node("Shape_1", "Shape", {"a"}) +
         node("ss_1", "StridedSlice", {"Shape_1", "s0", "s0", "s0"}) +
         node("up2", "ResizeBilinear", {"b:0", "ss_1"}) +
         node("out", "ConcatV2", {"a", "up", "up2"}) + "versions {\n  producer: 27\n}\n";
}

TEST(TfGraphPatch, PatchesRunTimeSizedResizesWithStrideRatio) {
  auto r = pose::patch_tf_text_graph(sample_graph());
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.patched, (std::vector<std::string>{"up", "up2"}));
  EXPECT_EQ(r.zoom_factors, (std::vector<int>{4, 2}));
  // Shape/StridedSlice and the original Consts are gone, the zoom consts are in.
  EXPECT_EQ(r.text.find("op: \"Shape\""), std::string::npos);
  EXPECT_EQ(r.text.find("op: \"StridedSlice\""), std::string::npos);
  EXPECT_EQ(r.text.find("name: \"w\""), std::string::npos);
  EXPECT_NE(r.text.find("input: \"up/gst_pose_zoom_h\"\n  input: \"up/gst_pose_zoom_w\""),
            std::string::npos);
  EXPECT_NE(r.text.find("int_val: 4"), std::string::npos);
  EXPECT_NE(r.text.find("versions {\n  producer: 27\n}"), std::string::npos);
  EXPECT_NE(r.text.find("name: \"out\""), std::string::npos);
}

TEST(TfGraphPatch, KeepsShapeWithOtherConsumersAndLeavesPlainGraphs) {
  std::string g = sample_graph() + node("uses_shape", "Identity", {"Shape"});
  auto r = pose::patch_tf_text_graph(g);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_NE(r.text.find("name: \"Shape\""), std::string::npos);
  EXPECT_EQ(r.text.find("name: \"ss\""), std::string::npos);

  std::string plain = node("image", "Placeholder", {}) + node("a", "Relu", {"image"});
  auto p = pose::patch_tf_text_graph(plain);
  ASSERT_TRUE(p.ok);
  EXPECT_TRUE(p.patched.empty());
  EXPECT_EQ(p.text, plain);
}

TEST(TfGraphPatch, RejectsTruncatedAndEmptyText) {
  std::string g = sample_graph();
  auto r = pose::patch_tf_text_graph(g.substr(0, g.size() / 2));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("truncated"), std::string::npos);
  EXPECT_FALSE(pose::patch_tf_text_graph("").ok);
}

TEST(TfGraphPatch, RejectsNonIntegerZoom) {
  // Upsampling a stride-2 map to a stride-3 map's size is not a whole zoom.
  std::string g = node("image", "Placeholder", {}) + node("w", "Const", {}) +
                  node("a", "Conv2D", {"image", "w"}, strides_attr(3)) +
                  node("b", "Conv2D", {"image", "w"}, strides_attr(2)) +
                  node("Shape", "Shape", {"a"}) + node("ss", "StridedSlice", {"Shape"}) +
                  node("up", "ResizeBilinear", {"b", "ss"});
  auto r = pose::patch_tf_text_graph(g);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("up"), std::string::npos);
}

TEST(NetSize, ResolvesMinusOneAndRejectsNonMultiples) {
  int w = 0, h = 0;
  std::string e;
  ASSERT_TRUE(pose::resolve_net_size(-1, 368, 1280, 720, &w, &h, &e));
  EXPECT_EQ(w, 656);  // OpenPose's 16:9 size
  EXPECT_EQ(h, 368);
  ASSERT_TRUE(pose::resolve_net_size(-1, 368, 640, 480, &w, &h, &e));
  EXPECT_EQ(w, 496);
  ASSERT_TRUE(pose::resolve_net_size(432, 368, 640, 480, &w, &h, &e));
  EXPECT_EQ(w, 432);
  EXPECT_FALSE(pose::resolve_net_size(430, 368, 640, 480, &w, &h, &e));
  EXPECT_NE(e.find("430"), std::string::npos);
  EXPECT_FALSE(pose::resolve_net_size(432, 360, 640, 480, &w, &h, &e));
  EXPECT_NE(e.find("multiple of 16"), std::string::npos);
}

TEST(ScaleLevels, OpenPoseRounding) {
  std::string e;
  auto l = pose::scale_levels(432, 368, 3, 0.25, &e);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[1].net_width, 320);  // floor(324 / 16) * 16
  EXPECT_EQ(l[1].net_height, 272);
  EXPECT_EQ(l[2].net_width, 208);                                  // 216
  EXPECT_EQ(l[2].net_height, 176);                                 // 184
  EXPECT_TRUE(pose::scale_levels(432, 368, 5, 0.25, &e).empty());  // scale 0 at i = 4
  EXPECT_FALSE(e.empty());
}

pose::FrameView view_of(const cv::Mat &m, pose::PixelFormat f) {
  pose::FrameView v;
  v.format = f;
  v.width = m.cols;
  v.height = m.rows;
  v.planes[0] = m.data;
  v.strides[0] = m.step[0];
  return v;
}

cv::Mat blob_plane(const cv::Mat &blob, int c) {
  return cv::Mat(blob.size[2], blob.size[3], CV_32F, const_cast<float *>(blob.ptr<float>(0, c)));
}

cv::Mat smooth_image(int w, int h) {
  cv::Mat img(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(40 + x * 150 / w),
                                          static_cast<uchar>(60 + y * 120 / h), 128);
  return img;
}

TEST(Preprocess, AllFormatsGiveTheSameBlob) {
  const cv::Mat bgr = smooth_image(322, 242);  // even, stride-padded below
  pose::Preprocessor pre;
  pose::InputSpec spec = pose::tf_pose_input_spec();
  auto run = [&](const pose::FrameView &v) {
    pose::NetGeometry g;
    g.net_width = 160;
    g.net_height = 128;
    cv::Mat blob;
    std::string e;
    EXPECT_TRUE(pre.run(v, spec, g, &blob, &e)) << e;
    return blob;
  };
  cv::Mat ref = run(view_of(bgr, pose::PixelFormat::kBgr));
  ASSERT_EQ(ref.size[1], 3);
  // Row padding: a wider buffer, viewed through its ROI.
  cv::Mat padded(bgr.rows, bgr.cols + 10, CV_8UC3, cv::Scalar::all(0));
  bgr.copyTo(padded(cv::Rect(0, 0, bgr.cols, bgr.rows)));
  cv::Mat roi = padded(cv::Rect(0, 0, bgr.cols, bgr.rows));
  EXPECT_EQ(cv::norm(run(view_of(roi, pose::PixelFormat::kBgr)), ref, cv::NORM_INF), 0.0);

  cv::Mat rgb, rgba, bgra;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::cvtColor(bgr, rgba, cv::COLOR_BGR2RGBA);
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  EXPECT_LE(cv::norm(run(view_of(rgb, pose::PixelFormat::kRgb)), ref, cv::NORM_INF), 1.0);
  EXPECT_LE(cv::norm(run(view_of(rgba, pose::PixelFormat::kRgbx)), ref, cv::NORM_INF), 1.0);
  EXPECT_LE(cv::norm(run(view_of(bgra, pose::PixelFormat::kBgra)), ref, cv::NORM_INF), 1.0);

  // I420 and NV12: chroma subsampling and YUV rounding, so a tolerance.
  cv::Mat i420;
  cv::cvtColor(bgr, i420, cv::COLOR_BGR2YUV_I420);  // (h * 3 / 2) x w, planes contiguous
  const int w = bgr.cols, h = bgr.rows;
  pose::FrameView yuv;
  yuv.format = pose::PixelFormat::kI420;
  yuv.width = w;
  yuv.height = h;
  yuv.planes[0] = i420.data;
  yuv.strides[0] = w;
  yuv.planes[1] = i420.data + w * h;
  yuv.strides[1] = w / 2;
  yuv.planes[2] = i420.data + w * h + (w / 2) * (h / 2);
  yuv.strides[2] = w / 2;
  cv::Mat b420 = run(yuv);
  EXPECT_LE(cv::norm(b420, ref, cv::NORM_L1) / ref.total(), 2.0);
  // NV12 from the same planes.
  cv::Mat nv12(h * 3 / 2, w, CV_8UC1);
  std::memcpy(nv12.data, i420.data, w * h);
  for (int i = 0; i < (w / 2) * (h / 2); ++i) {
    nv12.data[w * h + 2 * i] = yuv.planes[1][i];
    nv12.data[w * h + 2 * i + 1] = yuv.planes[2][i];
  }
  pose::FrameView nv = yuv;
  nv.format = pose::PixelFormat::kNv12;
  nv.planes[0] = nv12.data;
  nv.planes[1] = nv12.data + w * h;
  nv.strides[1] = w;
  EXPECT_LE(cv::norm(run(nv), b420, cv::NORM_INF), 1.0);
}

TEST(Preprocess, OddSizedYuvFrames) {
  // 5x3 I420: chroma 3x2, rounded up.
  std::vector<unsigned char> y(5 * 3, 100), u(3 * 2, 128), v(3 * 2, 128);
  pose::FrameView f;
  f.format = pose::PixelFormat::kI420;
  f.width = 5;
  f.height = 3;
  f.planes[0] = y.data();
  f.strides[0] = 5;
  f.planes[1] = u.data();
  f.strides[1] = 3;
  f.planes[2] = v.data();
  f.strides[2] = 3;
  pose::Preprocessor pre;
  pose::NetGeometry g;
  g.net_width = 32;
  g.net_height = 16;
  cv::Mat blob;
  std::string e;
  ASSERT_TRUE(pre.run(f, pose::tf_pose_input_spec(), g, &blob, &e)) << e;
  // Y=100 grey (BT.601 limited range): about 1.164 * (100 - 16) = 98.
  EXPECT_NEAR(blob_plane(blob, 1).at<float>(8, 16), 98.0, 2.0);
  pose::FrameView empty;
  EXPECT_FALSE(pre.run(empty, pose::tf_pose_input_spec(), g, &blob, &e));
  EXPECT_NE(e.find("empty"), std::string::npos);
}

TEST(Preprocess, LetterboxMapsBackExactly) {
  // A 600x300 frame with one white pixel block; letterboxed into 432x368 the
  // content is 432x216 at the top-left, padding is -0.5 with OpenPose scaling.
  cv::Mat img(300, 600, CV_8UC3, cv::Scalar::all(0));
  cv::rectangle(img, cv::Rect(400, 100, 50, 50), cv::Scalar::all(255), cv::FILLED);
  pose::Preprocessor pre;
  pose::NetGeometry g;
  g.net_width = 432;
  g.net_height = 368;
  g.grid_width = 54;
  g.grid_height = 46;
  cv::Mat blob;
  std::string e;
  ASSERT_TRUE(
      pre.run(view_of(img, pose::PixelFormat::kBgr), pose::openpose_input_spec(), g, &blob, &e));
  EXPECT_EQ(g.content_width, 432);
  EXPECT_EQ(g.content_height, 216);
  EXPECT_EQ(g.content_x, 0);
  cv::Mat p0 = blob_plane(blob, 0);
  EXPECT_NEAR(p0.at<float>(300, 100), -0.5f, 1e-6);  // padding
  EXPECT_NEAR(p0.at<float>(10, 10), -0.5f, 1e-6);    // black content
  // Block centre (424.5, 124.5) in the frame -> net (305.64, 89.64).
  EXPECT_NEAR(p0.at<float>(90, 306), 255.f / 256 - 0.5f, 1e-6);
  // The cell transform of compute_geometry agrees with the resize: the net
  // pixel x_n maps to (x_n + 0.5) * 600 / 432 - 0.5.
  const pose::CellTransform t = pose::compute_geometry(g);
  const double cell = 38;  // centre at net x = 38 * 8 + 3.5 = 307.5
  EXPECT_NEAR(t.to_frame_x(cell), (307.5 + 0.5) * 600.0 / 432.0 - 0.5, 1e-9);
  EXPECT_NEAR(t.to_frame_y(11), (11 * 8 + 3.5 + 0.5) * 300.0 / 216.0 - 0.5, 1e-9);
}

TEST(ScaleMerger, OneScaleIsIdentityAndAlignsByContent) {
  // A tensor that is a linear function of the *frame* position, sampled on two
  // different grids; merged on the base grid it must be the same function.
  auto make = [](int c, int h, int w, const pose::CellTransform &t) {
    const int sizes[] = {c, h, w};
    cv::Mat m(3, sizes, CV_32F);
    for (int k = 0; k < c; ++k)
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          m.at<float>(k, y, x) =
              static_cast<float>(0.01 * t.to_frame_x(x) - 0.02 * t.to_frame_y(y) + k);
    return m;
  };
  pose::NetGeometry g0, g1;
  g0.frame_width = g1.frame_width = 640;
  g0.frame_height = g1.frame_height = 480;
  g0.mode = g1.mode = pose::ResizeMode::kLetterboxTopLeft;
  g0.net_width = 432, g0.net_height = 368, g0.grid_width = 54, g0.grid_height = 46;
  g1.net_width = 320, g1.net_height = 272, g1.grid_width = 40, g1.grid_height = 34;
  const auto t0 = pose::compute_geometry(g0), t1 = pose::compute_geometry(g1);
  cv::Mat a = make(3, 46, 54, t0), b = make(3, 34, 40, t1);
  pose::ScaleMerger m;
  m.reset(a, t0);
  EXPECT_EQ(cv::norm(m.result(), a, cv::NORM_INF), 0.0);
  std::string e;
  ASSERT_TRUE(m.add(b, t1, &e)) << e;
  cv::Mat r = m.result();
  // Inside scale 1's content area the average equals the function itself.
  double worst = 0;
  for (int y = 2; y < 36; ++y)
    for (int x = 2; x < 40; ++x)
      worst = std::max(worst, double(std::fabs(r.at<float>(1, y, x) - a.at<float>(1, y, x))));
  EXPECT_LT(worst, 1e-4);
  const int bad[] = {4, 34, 40};
  EXPECT_FALSE(m.add(cv::Mat(3, bad, CV_32F, cv::Scalar(0)), t1, &e));
}

struct TinyCase {
  const char *name;
  int channels;
  pose::ModelType type;
};

class TinyNet : public ::testing::TestWithParam<TinyCase> {};

TEST_P(TinyNet, LoadsDetectsLayoutAndUsesOpenPoseInput) {
  const TinyCase tc = GetParam();
  std::string model;
  const std::string dir = temp_dir();
  if (std::string(tc.name) == "caffe") {
    ASSERT_TRUE(tiny::write_caffe(dir, "tiny78", tc.channels));
    model = dir + "/tiny78.caffemodel";  // prototxt found next to it
  } else {
    model = dir + "/tiny44.onnx";
    ASSERT_TRUE(tiny::write_onnx(model, tc.channels));
  }
  std::string e;
  cv::dnn::Net net = pose::load_network(model, "", &e);
  ASSERT_FALSE(net.empty()) << e;
  pose::RunnerConfig cfg;
  cfg.input = pose::default_input_spec(pose::model_format_from_path(model, ""));
  EXPECT_EQ(cfg.input.mode, pose::ResizeMode::kLetterboxTopLeft);
  auto runner = pose::NetRunner::create(std::move(net), cfg, &e);
  ASSERT_TRUE(runner) << e;
  auto ch = runner->probe(640, 480, &e);
  ASSERT_TRUE(ch) << e;
  EXPECT_EQ(*ch, tc.channels);
  EXPECT_EQ(pose::model_type_from_channels(*ch), tc.type);

  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(200, 100, 50));
  pose::RunResult r;
  ASSERT_TRUE(runner->run(view_of(img, pose::PixelFormat::kBgr), &r, &e)) << e;
  ASSERT_EQ(r.tensor.size[0], tc.channels);
  ASSERT_EQ(r.tensor.size[1], 46);
  ASSERT_EQ(r.tensor.size[2], 54);
  const float content[3] = {200 / 256.f - .5f, 100 / 256.f - .5f, 50 / 256.f - .5f};
  const float pad[3] = {-0.5f, -0.5f, -0.5f};
  for (int c : {0, 5, tc.channels - 1}) {
    EXPECT_NEAR(r.tensor.at<float>(c, 10, 10), tiny::tiny_expected(c, content), 1e-5);
    // 640x480 in 432x368: content 432x324, so rows >= 41 are padding.
    EXPECT_NEAR(r.tensor.at<float>(c, 44, 10), tiny::tiny_expected(c, pad), 1e-5);
  }
  EXPECT_FLOAT_EQ(r.stride, 8.0f);
  // Cell centres map into the frame: cell 0 -> net 3.5 -> frame (4 * 640/432) - 0.5.
  EXPECT_NEAR(r.transform.to_frame_x(0), 4.0 * 640 / 432 - 0.5, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Formats, TinyNet,
                         ::testing::Values(TinyCase{"caffe", 78, pose::ModelType::kBody25},
                                           TinyCase{"onnx", 44, pose::ModelType::kMpi15}),
                         [](const auto &info) { return std::string(info.param.name); });

TEST(LoadNetwork, ClearErrorsForBadFiles) {
  std::string e;
  const std::string dir = temp_dir();
  EXPECT_TRUE(pose::load_network("/nonexistent/model.pb", "", &e).empty());
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;

  EXPECT_TRUE(pose::load_network(dir + "/x.weights", "", &e).empty());
  EXPECT_NE(e.find("unknown extension"), std::string::npos) << e;

  const std::string garbage = dir + "/garbage.pb";
  ASSERT_TRUE(tiny::write_file(garbage, std::string(1000, '\x07') + "not a graph"));
  EXPECT_TRUE(pose::load_network(garbage, "", &e).empty());
  EXPECT_NE(e.find("garbage.pb"), std::string::npos) << e;

  const std::string onnx = dir + "/garbage.onnx";
  ASSERT_TRUE(tiny::write_file(onnx, "\xff\xff\xff\xff garbage"));
  EXPECT_TRUE(pose::load_network(onnx, "", &e).empty());
  EXPECT_NE(e.find("garbage.onnx"), std::string::npos) << e;

  // A Caffe model without any prototxt next to it.
  const std::string lonely_dir = temp_dir();
  ASSERT_TRUE(tiny::write_caffe(lonely_dir, "m", 78));
  std::remove((lonely_dir + "/m.prototxt").c_str());
  EXPECT_TRUE(pose::load_network(lonely_dir + "/m.caffemodel", "", &e).empty());
  EXPECT_NE(e.find("model-config"), std::string::npos) << e;

  // Weights that do not match the prototxt: fail at load or at the probe.
  ASSERT_TRUE(tiny::write_caffe(dir, "mismatch", 78, 44));
  cv::dnn::Net net =
      pose::load_network(dir + "/mismatch.caffemodel", dir + "/mismatch.prototxt", &e);
  bool failed = net.empty();
  if (!failed) {
    auto r = pose::NetRunner::create(std::move(net), pose::RunnerConfig(), &e);
    failed = !r || !r->probe(640, 480, &e);
  }
  EXPECT_TRUE(failed);
  EXPECT_FALSE(e.empty());
}

TEST(LoadNetwork, TfliteDispatch) {
  const std::string path = temp_dir() + "/bad.tflite";
  ASSERT_TRUE(tiny::write_file(path, "not a flatbuffer"));
  std::string e;
  EXPECT_TRUE(pose::load_network(path, "", &e).empty());
  EXPECT_NE(e.find("bad.tflite"), std::string::npos) << e;
}

TEST(NetRunner, RejectsBadSettings) {
  const std::string dir = temp_dir();
  ASSERT_TRUE(tiny::write_caffe(dir, "tiny78b", 78));
  std::string e;
  auto load = [&] { return pose::load_network(dir + "/tiny78b.caffemodel", "", &e); };
  pose::RunnerConfig cfg;
  cfg.net_width = 100;
  EXPECT_FALSE(pose::NetRunner::create(load(), cfg, &e));
  EXPECT_NE(e.find("multiple of 16"), std::string::npos);
  cfg = pose::RunnerConfig();
  cfg.scale_number = 6;
  EXPECT_FALSE(pose::NetRunner::create(load(), cfg, &e));
  EXPECT_FALSE(pose::NetRunner::create(cv::dnn::Net(), pose::RunnerConfig(), &e));
}

}  // namespace

int main(int argc, char **argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  std::error_code ec;
  for (const auto &d : g_temp_dirs) std::filesystem::remove_all(d, ec);
  return rc;
}
