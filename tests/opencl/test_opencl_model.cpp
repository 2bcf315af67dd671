// The OpenCL post-processing against the CPU reference on real network output:
// the default model (tf-pose MobileNetV2-small, COCO-18) run with OpenCV DNN on
// the shared images. Exits 77 (skipped) when there is no OpenCL device, no
// model (run scripts/fetch-model.sh) or no ../shared/data.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "gst_pose_config.h"
#include "pose_test_paths.h"
#include "opencl_compare.h"
#include "pose/net/net_runner.h"
#include "pose/parse/opencl_postprocess.h"
#include "pose/parse/parse.h"

namespace pose {
namespace {

std::string g_images;  // the shared images folder, set by main()

struct Output {
  cv::Mat image;
  RunResult run;
};

// Runs the default model at its native 432x368 on one image.
Output run_model(const std::string &name) {
  Output out;
  std::string error;
  static std::unique_ptr<NetRunner> runner = [] {
    std::string e;
    cv::dnn::Net net = load_network(default_model_path(), "", &e);
    if (net.empty()) ADD_FAILURE() << e;
    RunnerConfig config;  // 432x368, CPU target, tf-pose input
    auto r = NetRunner::create(net, config, &e);
    if (!r) ADD_FAILURE() << e;
    return r;
  }();
  if (!runner) return out;
  out.image = cv::imread(g_images + "/" + name, cv::IMREAD_COLOR);
  if (out.image.empty()) {
    ADD_FAILURE() << "cannot read " << name;
    return out;
  }
  FrameView frame;
  frame.format = PixelFormat::kBgr;
  frame.width = out.image.cols, frame.height = out.image.rows;
  frame.planes[0] = out.image.data;
  frame.strides[0] = out.image.step[0];
  EXPECT_TRUE(runner->run(frame, &out.run, &error)) << error;
  return out;
}

TensorView view_of(const RunResult &r) {
  const cv::Mat &t = r.tensor;
  return TensorView::chw(t.ptr<float>(), t.size[0], t.size[1], t.size[2]);
}

OpenClPostprocessor &processor() {
  static std::unique_ptr<OpenClPostprocessor> p = [] {
    std::string error;
    auto created = OpenClPostprocessor::create(&error);
    if (!created) ADD_FAILURE() << error;
    return created;
  }();
  if (!p) std::abort();
  return *p;
}

class OnImage : public ::testing::TestWithParam<const char *> {};

// Same peaks, candidates and people on every shared image; the counts that
// the model is known to give on p3 (3 people) and cat (0) hold for both.
TEST_P(OnImage, OpenClMatchesCpu) {
  const std::string name = GetParam();
  const Output out = run_model(name);
  ASSERT_FALSE(out.run.tensor.empty());
  const TensorView t = view_of(out.run);
  const ModelDef &model = model_def(ModelType::kCoco18);
  ASSERT_EQ(t.channels, model.layout.num_channels);
  const ParseParams params = ParseParams::defaults_for(model.type);

  const auto peaks = steps::find_all_peaks(model, t, params);
  std::vector<std::vector<Peak>> cl_peaks;
  std::string error;
  ASSERT_TRUE(processor().find_peaks(model, t, params, &cl_peaks, &error)) << error;
  EXPECT_TRUE(testing::same_peaks(peaks, cl_peaks));
  size_t total_peaks = 0;
  for (const auto &p : peaks) total_peaks += p.size();

  std::vector<Connection> cl_candidates;
  ASSERT_TRUE(
      processor().score_candidates(model, t, peaks, params, out.run.stride, &cl_candidates, &error))
      << error;
  const auto same_candidates = testing::same_candidates(
      steps::score_all_candidates(model, t, peaks, params, out.run.stride), cl_candidates);
  EXPECT_TRUE(same_candidates);
  std::printf("%s: %s\n", name.c_str(), same_candidates.message());

  const ParseResult cpu = parse(model, t, out.run.transform, params, out.run.stride);
  const ParseResult cl = processor().parse(model, t, out.run.transform, params, out.run.stride);
  const auto same = testing::same_result(cpu, cl);
  EXPECT_TRUE(same);
  std::printf("%s: %zu peaks, %zu candidates, %zu people (%s)\n", name.c_str(), total_peaks,
              cl_candidates.size(), cl.people.size(), same.message());
  if (name == "tfpose-p3.jpg") {
    EXPECT_EQ(cl.people.size(), 3u);
  }
  if (name == "tfpose-cat.jpg") {
    EXPECT_EQ(cl.people.size(), 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(SharedImages, OnImage,
                         ::testing::Values("tfpose-p3.jpg", "tfpose-cat.jpg", "tfpose-apink2.jpg",
                                           "tfpose-p1.jpg", "tfpose-golf.jpg", "tfpose-ski.jpg",
                                           "tfpose-handsup1.jpg"),
                         [](const ::testing::TestParamInfo<const char *> &info) {
                           std::string s = info.param;
                           s = s.substr(7, s.size() - 11);  // "tfpose-" ... ".jpg"
                           for (char &c : s)
                             if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });

std::string find_images() {
  const std::string shared = pose_test_shared_data_dir();
  return shared.empty() ? std::string() : shared + "/images";
}

}  // namespace
}  // namespace pose

int main(int argc, char **argv) {
  if (pose::default_model_path().empty()) {
    std::fprintf(stderr, "SKIP: default model not found (run scripts/fetch-model.sh)\n");
    return 77;
  }
  pose::g_images = pose::find_images();
  if (pose::g_images.empty()) {
    std::fprintf(stderr,
                 "SKIP: shared images not found (../shared/data/images next to the source tree)\n");
    return 77;
  }
  return pose::testing::run_opencl_tests(argc, argv);
}
