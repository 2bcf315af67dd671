// gst-pose-eval end to end: the real posepaf + poseparse with the default model
// on the shared COCO val2017 images (coco_val2017_mmpose), and the tool's
// error paths. argv[1] is the gst-pose-eval executable (meson passes it).
//
// The AP assertion is a regression guard, not a quality target: it pins what
// the default pipeline measured when this test was written (docs/ACCURACY.md)
// with a small tolerance, so a change in preprocessing or post-processing that
// moves accuracy shows up here and must be explained (and the value updated).
//
// Exits 77 (skipped) when the shared data or the model is absent.
#include <glib.h>
#include <glib/gstdio.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "coco_eval.h"
#include "gst_pose_config.h"
#include "pose_test_paths.h"

namespace {

// What the default pipeline measured on coco_val2017_mmpose (docs/ACCURACY.md,
// "Regression guard"): posepaf model=default (Lightweight OpenPose, INT8 on
// the oneDNN engine where the CPU has VNNI) at -1x368 with its preset's
// parser thresholds. And the same for model=mobilenet-v2-small (`fast`, the
// default before) at -1x368 with poseparse's COCO-18 defaults.
constexpr double kExpectedAp = 0.757;
constexpr double kExpectedMobilenetAp = 0.423;
constexpr double kApTolerance = 0.01;

std::string g_tool;
std::string g_data;  // .../eval/coco_val2017_mmpose
std::string g_tmp;

struct RunResult {
  int status = -1;  // exit code
  std::string out, err;
};

RunResult run_tool(std::vector<std::string> args) {
  std::vector<char *> argv;
  argv.push_back(const_cast<char *>(g_tool.c_str()));
  for (std::string &a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  RunResult r;
  gchar *out = nullptr, *err = nullptr;
  gint wait = 0;
  GError *error = nullptr;
  if (!g_spawn_sync(nullptr, argv.data(), nullptr, G_SPAWN_DEFAULT, nullptr, nullptr, &out, &err,
                    &wait, &error)) {
    ADD_FAILURE() << "cannot run " << g_tool << ": " << error->message;
    g_clear_error(&error);
    return r;
  }
  r.out = out ? out : "";
  r.err = err ? err : "";
  g_free(out);
  g_free(err);
  r.status = WIFEXITED(wait) ? WEXITSTATUS(wait) : -1;
  return r;
}

std::string path_in_tmp(const char *name) { return g_tmp + "/" + name; }

void write_file(const std::string &path, const std::string &text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

double ap_line(const std::string &out) {
  auto pos = out.rfind("\nAP=");
  if (pos == std::string::npos) return -2;
  return std::atof(out.c_str() + pos + 4);
}

bool model_present() { return !pose_test_default_model().empty(); }

}  // namespace

TEST(GstPoseEval, DefaultModelOnCocoVal2017) {
  const std::string results = path_in_tmp("results.json");
  RunResult r = run_tool({"--annotations", g_data + "/annotations.json", "--images",
                          g_data + "/images", "--results", results});
  ASSERT_EQ(r.status, 0) << r.err;
  // Progress on stderr, one line per image.
  EXPECT_NE(r.err.find("[1/4] "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[4/4] "), std::string::npos) << r.err;
  // The ten pycocotools lines, then AP=.
  EXPECT_EQ(r.out.find(" Average Precision  (AP) @[ IoU=0.50:0.95 | area=   all | maxDets= 20 ]"),
            0u)
      << r.out;
  EXPECT_NE(r.out.find(" Average Recall     (AR) @[ IoU=0.50:0.95 | area= large | maxDets= 20 ]"),
            std::string::npos);
  const double ap = ap_line(r.out);
  EXPECT_NEAR(ap, kExpectedAp, kApTolerance) << r.out;

  // The results file is COCO results for the four images, 17 keypoints each,
  // and scoring it again gives the same AP.
  auto dets = pose::eval::load_results(results);
  ASSERT_TRUE(dets.ok()) << dets.error();
  ASSERT_FALSE(dets.value().empty());
  for (const auto &d : dets.value()) {
    EXPECT_EQ(d.keypoints.size(), 51u);
    EXPECT_EQ(d.category_id, 1);
    EXPECT_TRUE(d.image_id == 785 || d.image_id == 40083 || d.image_id == 196141 ||
                d.image_id == 197388)
        << d.image_id;
    EXPECT_GT(d.score, 0);
    for (int k = 0; k < 17; ++k)  // missing keypoints are exactly 0, 0, 0
      if (d.keypoints[3 * k + 2] == 0) {
        EXPECT_EQ(d.keypoints[3 * k], 0);
        EXPECT_EQ(d.keypoints[3 * k + 1], 0);
      }
  }
  RunResult again = run_tool(
      {"--annotations", g_data + "/annotations.json", "--results", results, "--evaluate-only"});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(ap_line(again.out), ap);
}

TEST(GstPoseEval, MobilenetModelOnCocoVal2017) {
  if (pose_test_model_file("mobilenet-v2-small").empty())
    GTEST_SKIP() << "mobilenet-v2-small not installed";
  const std::string results = path_in_tmp("mobilenet.json");
  RunResult r =
      run_tool({"--annotations", g_data + "/annotations.json", "--images", g_data + "/images",
                "--results", results, "--model", "mobilenet-v2-small", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(ap_line(r.out), kExpectedMobilenetAp, kApTolerance) << r.out;
}

TEST(GstPoseEval, EvaluateOnlyOnGroundTruthGivesOne) {
  // Results made from the ground truth itself: AP 1.
  auto ds = pose::eval::load_dataset(g_data + "/annotations.json");
  ASSERT_TRUE(ds.ok()) << ds.error();
  std::vector<pose::eval::Detection> dets;
  for (const auto &a : ds.value().annotations) {
    if (a.iscrowd || a.num_keypoints == 0) continue;
    pose::eval::Detection d;
    d.image_id = a.image_id;
    d.keypoints = a.keypoints;
    d.score = 1;
    dets.push_back(d);
  }
  const std::string results = path_in_tmp("perfect.json");
  ASSERT_FALSE(pose::eval::save_results(results, dets).has_value());
  RunResult r = run_tool(
      {"--annotations", g_data + "/annotations.json", "--results", results, "--evaluate-only"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ap_line(r.out), 1.0) << r.out;
}

TEST(GstPoseEval, MissingImageIsAClearError) {
  const std::string empty_dir = path_in_tmp("no-images");
  g_mkdir_with_parents(empty_dir.c_str(), 0755);
  RunResult r = run_tool({"--annotations", g_data + "/annotations.json", "--images", empty_dir,
                          "--results", path_in_tmp("x.json")});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("image '000000000785.jpg' (id 785) not found"), std::string::npos) << r.err;
}

TEST(GstPoseEval, MalformedAnnotationsAreAClearError) {
  const std::string bad = path_in_tmp("bad.json");
  write_file(bad, "{\"images\": [{\"id\": 1, \"file_name\": \"a.jpg\"}], \"annotations\": [");
  RunResult r = run_tool(
      {"--annotations", bad, "--images", g_data + "/images", "--results", path_in_tmp("x.json")});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cannot read the annotations: " + bad + ": malformed JSON"),
            std::string::npos)
      << r.err;
  write_file(bad, "{\"images\": [], \"categories\": [], \"annotations\": [{\"id\": 1}]}");
  r = run_tool(
      {"--annotations", bad, "--images", g_data + "/images", "--results", path_in_tmp("x.json")});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("annotations[0]: \"image_id\" is missing"), std::string::npos) << r.err;
}

TEST(GstPoseEval, UnknownPropertyIsAClearError) {
  RunResult r =
      run_tool({"--annotations", g_data + "/annotations.json", "--images", g_data + "/images",
                "--results", path_in_tmp("x.json"), "--set", "no-such-property=1"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("neither posepaf nor poseparse has a writable property 'no-such-property'"),
            std::string::npos)
      << r.err;
  r = run_tool({"--annotations", g_data + "/annotations.json", "--images", g_data + "/images",
                "--results", path_in_tmp("x.json"), "--set", "net-height=tall"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("invalid value 'tall' for property 'net-height'"), std::string::npos)
      << r.err;
}

// ---- Hostile input (issue 17) ----------------------------------------------

namespace {

// One image of the val set (785, 640x425) under `dir` as `name`, holding `bytes`
// (the real file when empty), and annotations naming it with the given size.
std::string one_image_set(const std::string &dir, const std::string &bytes, int width = 640,
                          int height = 425, const std::string &extra_images = "") {
  g_mkdir_with_parents(dir.c_str(), 0755);
  std::string real;
  {
    std::ifstream in(g_data + "/images/000000000785.jpg", std::ios::binary);
    real.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  write_file(dir + "/000000000785.jpg", bytes.empty() ? real : bytes);
  const std::string ann = dir + "/annotations.json";
  write_file(ann, "{\"images\": [{\"id\": 785, \"file_name\": \"000000000785.jpg\", \"width\": " +
                      std::to_string(width) + ", \"height\": " + std::to_string(height) + "}" +
                      extra_images + "], \"categories\": [{\"id\": 1, \"name\": \"person\"}], " +
                      "\"annotations\": []}");
  return ann;
}

std::string real_785() {
  std::ifstream in(g_data + "/images/000000000785.jpg", std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

TEST(GstPoseEval, PipelineErrorIsReportedAtOnce) {
  // The pipeline's own error, not "no frame after 300 s".
  const gint64 t0 = g_get_monotonic_time();
  RunResult r =
      run_tool({"--annotations", g_data + "/annotations.json", "--images", g_data + "/images",
                "--results", path_in_tmp("x.json"), "--limit", "1", "--net-width=430"});
  const double seconds = (g_get_monotonic_time() - t0) / 1e6;
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("net-width 430 is not a positive multiple of 8"), std::string::npos)
      << r.err;
  EXPECT_LT(seconds, 60) << "the error took " << seconds << " s to come";
}

TEST(GstPoseEval, ImagesThatDoNotDecodeAreRejected) {
  const std::string dir = path_in_tmp("bad-images");
  // A text file named .jpg (jpegdec dropped it with a warning: a 300 s wait).
  std::string ann = one_image_set(dir, "this is not a picture\n");
  RunResult r =
      run_tool({"--annotations", ann, "--images", dir, "--results", path_in_tmp("x.json")});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("000000000785.jpg' (id 785) cannot be used: not a JPEG file"),
            std::string::npos)
      << r.err;
  // A truncated JPEG (decoded half grey, evaluated without a word).
  const std::string real = real_785();
  ann = one_image_set(dir, real.substr(0, real.size() / 2));
  r = run_tool({"--annotations", ann, "--images", dir, "--results", path_in_tmp("x.json")});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cannot be used: truncated JPEG"), std::string::npos) << r.err;
  // Cut in half with FF D9 appended (issue 26): the markers pass, jpegdec
  // decodes it half grey without a word; libjpeg's own result says corrupt.
  ann = one_image_set(dir, real.substr(0, real.size() / 2) + "\xFF\xD9");
  r = run_tool({"--annotations", ann, "--images", dir, "--results", path_in_tmp("x.json")});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cannot be used: corrupt JPEG: the decoder reports"), std::string::npos)
      << r.err;
  // The whole file still passes the check (and is evaluated).
  ann = one_image_set(dir, real);
  r = run_tool({"--annotations", ann, "--images", dir, "--results", path_in_tmp("x.json")});
  EXPECT_EQ(r.err.find("cannot be used"), std::string::npos) << r.err;
  // A FIFO named like the image: refused by name, never waited on.
  g_unlink((dir + "/000000000785.jpg").c_str());
  ASSERT_EQ(mkfifo((dir + "/000000000785.jpg").c_str(), 0600), 0);
  r = run_tool({"--annotations", ann, "--images", dir, "--results", path_in_tmp("x.json")});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("000000000785.jpg\" is a FIFO (named pipe), not a regular file"),
            std::string::npos)
      << r.err;
  g_unlink((dir + "/000000000785.jpg").c_str());
}

// Integers beyond 64 bits (an image id of 2^63 became -2^63 in the results)
// and numbers that are not JSON ("0x10" read as 16) in the annotation file
// are errors naming the literal (issue 26).
TEST(GstPoseEval, AnnotationNumbersOutsideJsonAreRejected) {
  const std::string ann = path_in_tmp("numbers.json");
  for (const std::string id : {"9223372036854775808", "18446744073709551621", "0x10", "00"}) {
    write_file(ann, "{\"images\": [{\"id\": " + id +
                        ", \"file_name\": \"a.jpg\"}], \"categories\": [], \"annotations\": []}");
    RunResult r =
        run_tool({"--annotations", ann, "--results", path_in_tmp("x.json"), "--evaluate-only"});
    EXPECT_EQ(r.status, 2) << id;
    EXPECT_NE(r.err.find("\"" + id + "\""), std::string::npos) << r.err;
  }
}

TEST(GstPoseEval, InvalidImageIdsAndSizesAreRejected) {
  const std::string dir = path_in_tmp("bad-ann");
  // Two images with one id.
  std::string ann = one_image_set(
      dir, "", 640, 425, ", {\"id\": 785, \"file_name\": \"x.jpg\", \"width\": 1, \"height\": 1}");
  RunResult r =
      run_tool({"--annotations", ann, "--images", dir, "--results", path_in_tmp("x.json")});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("images[1]: image id 785 is used twice"), std::string::npos) << r.err;
  // A size that is no size.
  ann = one_image_set(dir, "", 0, 425);
  r = run_tool({"--annotations", ann, "--images", dir, "--results", path_in_tmp("x.json")});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("images[0]: \"width\" is 0, not an image size"), std::string::npos) << r.err;
  // Ground truth for an image that is not listed.
  write_file(ann,
             "{\"images\": [], \"categories\": [], \"annotations\": [{\"id\": 1, "
             "\"image_id\": 9, \"category_id\": 1, \"area\": 1, \"iscrowd\": 0, "
             "\"num_keypoints\": 0, \"bbox\": [0, 0, 1, 1], \"keypoints\": []}]}");
  r = run_tool({"--annotations", ann, "--images", dir, "--results", path_in_tmp("x.json")});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("annotations[0]: \"image_id\" 9 is not in \"images\""), std::string::npos)
      << r.err;
  // A size that differs from the decoded image (the keypoints would be scored
  // in another frame).
  ann = one_image_set(dir, "", 641, 425);
  r = run_tool({"--annotations", ann, "--images", dir, "--results", path_in_tmp("x.json")});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("the image decodes to 640x425 but the annotations give 641x425"),
            std::string::npos)
      << r.err;
}

TEST(GstPoseEval, DeeplyNestedFilesAreAClearError) {
  // 80,000 levels crashed the tool inside json-glib (annotations and results).
  const std::string deep = path_in_tmp("deep.json");
  write_file(deep, "{\"images\": " + std::string(80000, '[') + std::string(80000, ']') + "}");
  RunResult r =
      run_tool({"--annotations", deep, "--results", path_in_tmp("x.json"), "--evaluate-only"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("malformed JSON: line 1, column 75: nesting deeper than 64 levels"),
            std::string::npos)
      << r.err;
  r = run_tool(
      {"--annotations", g_data + "/annotations.json", "--results", deep, "--evaluate-only"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cannot read the results: " + deep + ": malformed JSON"), std::string::npos)
      << r.err;
}

int main(int argc, char **argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PATH-TO-gst-pose-eval\n", argv[0]);
    return 1;
  }
  g_tool = argv[1];
  const std::string shared = pose_test_shared_data_dir();
  const std::string d = shared + "/eval/coco_val2017_mmpose";
  if (!shared.empty() && g_file_test((d + "/annotations.json").c_str(), G_FILE_TEST_EXISTS))
    g_data = d;
  if (g_data.empty()) {
    std::fprintf(stderr, "SKIP: shared data eval/coco_val2017_mmpose not found (looked in %s)\n",
                 GST_POSE_SHARED_DATA_DIR);
    return 77;
  }
  if (!model_present()) {
    std::fprintf(stderr,
                 "SKIP: default model (posepaf model=default) not found "
                 "(run scripts/fetch-model.sh or set GST_POSE_MODEL_DIR)\n");
    return 77;
  }
  gchar *tmp = g_dir_make_tmp("gst-pose-eval-XXXXXX", nullptr);
  g_tmp = tmp;
  g_free(tmp);
  int rc = RUN_ALL_TESTS();
  // Leave nothing behind.
  for (const char *f : {"results.json", "mobilenet.json", "perfect.json", "bad.json", "x.json"})
    g_remove(path_in_tmp(f).c_str());
  g_rmdir(path_in_tmp("no-images").c_str());
  g_rmdir(g_tmp.c_str());
  return rc;
}
