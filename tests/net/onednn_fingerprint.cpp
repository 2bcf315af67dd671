// The oneDNN engine's outputs as fingerprints, for refactors that must not
// change a bit: every shipped model (the pose presets and the TensorFlow.js
// landmark models) on a real frame, in each precision this CPU runs, at
// 432x368 and 656x368 (the landmark models at their own size), on 1 and 2
// threads. One line each: the values' FNV-1a hash, their count and the step
// count. Two builds whose outputs are equal to the last bit print the same
// lines:
//
//   build/tests/net/onednn_fingerprint > before.txt   (on the old tree)
//   build/tests/net/onednn_fingerprint > after.txt
//   diff before.txt after.txt
//
// Models missing (scripts/fetch-model.sh) are reported and skipped; exit 1 if
// an engine cannot be built or run, 77 without oneDNN or the shared data.
#include <cstdint>
#include <cstdio>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "pose/net/import.h"
#include "pose/net/model_presets.h"
#include "pose/net/onednn_engine.h"
#include "pose_test_paths.h"

namespace {

using namespace pose::net;

std::uint64_t fnv1a(const std::vector<float> &v) {
  std::uint64_t h = 1469598103934665603ull;
  const auto *p = reinterpret_cast<const unsigned char *>(v.data());
  for (size_t i = 0; i < v.size() * sizeof(float); ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

// Prints one line; false when the engine failed.
bool fingerprint(const std::string &name, const Graph &g, int w, int h,
                 const std::vector<float> &input, Precision p, int threads) {
  std::string e;
  if (!onednn_supports(p, &e)) return true;
  OneDnnEngine::Options opt;
  opt.precision = p;
  opt.threads = threads;
  auto eng = OneDnnEngine::create(g, w, h, opt, &e);
  std::printf("%s %dx%d %s threads=%d: ", name.c_str(), w, h, precision_name(p), threads);
  if (!eng) {
    std::printf("create failed: %s\n", e.c_str());
    return false;
  }
  std::vector<float> out(static_cast<size_t>(eng->output_channels()) * eng->output_height() *
                         eng->output_width());
  if (!eng->forward(input.data(), out.data(), &e)) {
    std::printf("forward failed: %s\n", e.c_str());
    return false;
  }
  const std::string d = eng->describe();
  const size_t steps_end = d.find(" steps");
  const size_t steps_begin = d.rfind(", ", steps_end) + 2;
  std::printf("%016llx, %zu values, %s steps\n", static_cast<unsigned long long>(fnv1a(out)),
              out.size(), d.substr(steps_begin, steps_end - steps_begin).c_str());
  return true;
}

}  // namespace

int main() {
  if (!onednn_built()) {
    std::printf("SKIP: gst-pose was built without oneDNN\n");
    return 77;
  }
  const std::string data = pose_test_shared_data_dir();
  const cv::Mat img = data.empty() ? cv::Mat() : cv::imread(data + "/images/tfpose-p3.jpg");
  if (img.empty()) {
    std::printf("SKIP: shared data (../shared/data/images/tfpose-p3.jpg) not found\n");
    return 77;
  }
  bool ok = true;
  for (const pose::ModelPreset &preset : pose::model_presets()) {
    if (preset.name == "lightweight-openpose-multiscale") continue;  // the same network
    const std::string path = pose::find_model_file(preset.relative_path);
    ImportOptions io;
    io.tflite_real_input = preset.tflite_real_input;
    io.emulate_quantization = preset.emulate_quantization;
    Graph g;
    std::string e;
    if (path.empty() || !import_graph(path, "", io, &g, &e)) {
      std::printf("%s: skipped (%s)\n", std::string(preset.name).c_str(),
                  path.empty() ? "not installed" : e.c_str());
      continue;
    }
    for (const int w : {432, 656}) {
      // BGR 0..255, stretched: the values the graphs' own preprocessing sees.
      const cv::Mat blob =
          cv::dnn::blobFromImage(img, 1.0, cv::Size(w, 368), cv::Scalar(), false, false);
      const std::vector<float> in(blob.ptr<float>(), blob.ptr<float>() + blob.total());
      for (const int t : {1, 2}) {
        if (!g.emulate_quantization) {
          ok &= fingerprint(std::string(preset.name), g, w, 368, in, Precision::kFp32, t);
          ok &= fingerprint(std::string(preset.name), g, w, 368, in, Precision::kBf16, t);
        }
        if (has_activation_ranges(g))
          ok &= fingerprint(std::string(preset.name), g, w, 368, in, Precision::kInt8, t);
      }
    }
  }
  for (const char *model : {"facemesh", "handlandmark-lite", "handlandmark-full"}) {
    const std::string path =
        pose::find_model_file(std::string("mediapipe-tfjs/") + model + ".json");
    Graph g;
    std::string e;
    if (path.empty() || !import_graph(path, "", {}, &g, &e)) {
      std::printf("%s: skipped (%s)\n", model, path.empty() ? "not installed" : e.c_str());
      continue;
    }
    // RGB in [0, 1] at the model's own size, NCHW.
    const int s = g.native_width;
    cv::Mat rgb;
    cv::resize(img, rgb, cv::Size(s, s));
    cv::cvtColor(rgb, rgb, cv::COLOR_BGR2RGB);
    const size_t plane = static_cast<size_t>(s) * s;
    std::vector<float> in(3 * plane);
    for (size_t p = 0; p < plane; ++p)
      for (int c = 0; c < 3; ++c) in[c * plane + p] = rgb.data[p * 3 + c] / 255.0f;
    for (const int t : {1, 2}) {
      ok &= fingerprint(model, g, s, s, in, Precision::kFp32, t);
      ok &= fingerprint(model, g, s, s, in, Precision::kBf16, t);
    }
  }
  return ok ? 0 : 1;
}
