// gst-pose-run's logic without GStreamer: the configuration checks and the
// errors a user reads, the reconnection backoff, quantiles and the
// Prometheus text (parsed back here as a scraper would).
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <sstream>

#include "pose/run/backoff.h"
#include "pose/run/camera_config.h"
#include "pose/run/metrics.h"

using namespace pose::run;

namespace {

bool exists_except_missing(const std::string &path) {
  return path.find("missing") == std::string::npos;
}
bool usable_dir(const std::string &path) { return path.find("missing") == std::string::npos; }
std::string model_check(const std::string &model) {
  if (model == "default" || model == "fast") return "";
  return "model '" + model + "' is not installed (scripts/fetch-model.sh)";
}

Environment test_env() {
  Environment env;
  env.file_exists = exists_except_missing;
  env.dir_usable = usable_dir;
  env.model_problem = model_check;
  return env;
}

RawGroup group(const std::string &name, std::vector<std::pair<std::string, std::string>> keys,
               int line = 1) {
  RawGroup g;
  g.name = name;
  g.line = line;
  g.keys = std::move(keys);
  return g;
}

std::string build_error(const std::vector<RawGroup> &groups) {
  std::vector<CameraConfig> cams;
  std::string error;
  EXPECT_FALSE(build_cameras("cams.conf", groups, {}, test_env(), &cams, &error));
  return error;
}

}  // namespace

TEST(RunConfig, CameraGroupBecomesCamera) {
  std::vector<CameraConfig> cams;
  std::string error;
  RunDefaults defaults;
  defaults.json_dir = "out";
  defaults.mqtt = true;
  ASSERT_TRUE(build_cameras("cams.conf",
                            {group("door", {{"uri", "rtsp://10.0.0.5:554/stream1"},
                                            {"model", "fast"},
                                            {"inference-interval", "3"},
                                            {"tracking", "false"},
                                            {"record", "rec"},
                                            {"segment-seconds", "30"},
                                            {"stall-timeout", "2.5"}}),
                             group("hall", {{"uri", "file:///videos/hall.mp4"}})},
                            defaults, test_env(), &cams, &error))
      << error;
  ASSERT_EQ(cams.size(), 2u);
  EXPECT_EQ(cams[0].name, "door");
  EXPECT_TRUE(cams[0].live);
  EXPECT_EQ(cams[0].model, "fast");
  EXPECT_EQ(cams[0].inference_interval, 3);
  EXPECT_FALSE(cams[0].tracking);
  EXPECT_EQ(cams[0].record_dir, "rec");
  EXPECT_EQ(cams[0].segment_seconds, 30);
  EXPECT_DOUBLE_EQ(cams[0].stall_timeout_s, 2.5);
  EXPECT_EQ(cams[0].json_file, "out/door.jsonl");
  EXPECT_EQ(cams[0].mqtt_topic, "gst-pose/{camera}/poses");
  EXPECT_FALSE(cams[1].live);
  EXPECT_TRUE(cams[1].tracking);
  EXPECT_EQ(cams[1].model, "default");
}

TEST(RunConfig, ErrorsNameFileGroupAndKey) {
  EXPECT_EQ(build_error({group("door", {{"uri", "rtsp://h/s"}, {"fps", "5"}})})
                .rfind("cams.conf: [door] key 'fps': unknown key (a camera has: uri, ", 0),
            0u);
  const std::string bad_uri = build_error({group("door", {{"uri", "ftp://h/s"}})});
  EXPECT_NE(bad_uri.find("cams.conf: [door] key 'uri': 'ftp://h/s' is not a camera URI"),
            std::string::npos)
      << bad_uri;
  EXPECT_NE(build_error({group("door", {{"uri", "/videos/a.mp4"}})}).find("is not a URI"),
            std::string::npos);
  EXPECT_EQ(build_error({group("door", {{"uri", "file:///videos/missing.mp4"}})}),
            "cams.conf: [door] key 'uri': 'file:///videos/missing.mp4': no such file");
  EXPECT_EQ(
      build_error({group("door", {{"uri", "rtsp://h/s"}, {"model", "huge"}})}),
      "cams.conf: [door] key 'model': model 'huge' is not installed (scripts/fetch-model.sh)");
  EXPECT_EQ(build_error({group("door", {{"model", "fast"}})}),
            "cams.conf: [door] key 'uri': missing (every camera needs a uri)");
  EXPECT_EQ(build_error({group("door", {{"uri", "rtsp://h/s"}, {"inference-interval", "0"}})}),
            "cams.conf: [door] key 'inference-interval': '0' is not a whole number from 1 to 1000");
  EXPECT_EQ(build_error({group("door", {{"uri", "rtsp://h/s"}, {"tracking", "maybe"}})}),
            "cams.conf: [door] key 'tracking': 'maybe' is not true or false");
  EXPECT_EQ(build_error({group("door", {{"uri", "rtsp://h/s"}, {"record", "missing/dir"}})}),
            "cams.conf: [door] key 'record': 'missing/dir' is not a usable folder");
  EXPECT_EQ(build_error({group(
                "door", {{"uri", "rtsp://h/s"}, {"backoff-min", "10"}, {"backoff-max", "2"}})}),
            "cams.conf: [door] key 'backoff-min': is larger than backoff-max");
  EXPECT_EQ(build_error({group("door", {{"uri", "rtsp://h/s"}}, 3),
                         group("door", {{"uri", "rtsp://h/t"}}, 7)}),
            "cams.conf:7: [door]: a second camera with this name (camera names must be unique)");
  EXPECT_NE(build_error({group("a/b", {{"uri", "rtsp://h/s"}})}).find("a camera name is made of"),
            std::string::npos);
}

TEST(RunConfig, UrisAreNamedInOrderAndClassified) {
  std::vector<CameraConfig> cams;
  std::string error;
  ASSERT_TRUE(cameras_from_uris({"rtsp://127.0.0.1:8554/camera", "file:///v.avi",
                                 "v4l2:///dev/video0", "http://cam.lan/mjpg"},
                                0, {}, test_env(), &cams, &error))
      << error;
  ASSERT_EQ(cams.size(), 4u);
  EXPECT_EQ(cams[0].name, "cam0");
  EXPECT_EQ(cams[3].name, "cam3");
  EXPECT_TRUE(cams[0].live);
  EXPECT_FALSE(cams[1].live);
  EXPECT_TRUE(cams[2].live);
  EXPECT_TRUE(cams[3].live);
  EXPECT_TRUE(cams[0].mqtt_topic.empty());
  EXPECT_TRUE(cams[0].json_file.empty());
  cams.clear();
  EXPECT_FALSE(cameras_from_uris({"rtsp:///nohost"}, 0, {}, test_env(), &cams, &error));
  EXPECT_EQ(error, "command line: [cam0] key 'uri': 'rtsp:///nohost' has no host");
}

TEST(RunConfig, RepeatedGroupHeadersAreFound) {
  const auto headers = scan_group_headers("# cams\n[door]\nuri=rtsp://a/b\n\n  [hall]  \n[door]\n");
  ASSERT_EQ(headers.size(), 3u);
  EXPECT_EQ(headers[0], std::make_pair(std::string("door"), 2));
  EXPECT_EQ(headers[1], std::make_pair(std::string("hall"), 5));
  EXPECT_EQ(headers[2], std::make_pair(std::string("door"), 6));
}

TEST(RunBackoff, DoublesUpToTheCapWithJitterBelowIt) {
  Backoff b(1.0, 8.0, 0.5, 42);
  const double ceilings[] = {1, 2, 4, 8, 8, 8};
  for (double ceiling : ceilings) {
    const double d = b.next();
    EXPECT_LE(d, ceiling);
    EXPECT_GE(d, ceiling * 0.5);
  }
  b.reset();
  EXPECT_EQ(b.attempts(), 0);
  EXPECT_LE(b.next(), 1.0);
}

TEST(RunBackoff, JitterSpreadsCamerasThatFailedTogether) {
  std::set<long> delays_ms;
  for (uint32_t seed = 0; seed < 20; ++seed) {
    Backoff b(1.0, 30.0, 0.5, seed);
    b.next();
    delays_ms.insert(static_cast<long>(b.next() * 1000));  // second attempt: 1..2 s
  }
  EXPECT_GE(delays_ms.size(), 15u);
  EXPECT_GE(*delays_ms.begin(), 1000);
  EXPECT_LE(*delays_ms.rbegin(), 2000);
  Backoff none(2.0, 30.0, 0.0, 1);
  EXPECT_DOUBLE_EQ(none.next(), 2.0);
  EXPECT_DOUBLE_EQ(none.next(), 4.0);
}

TEST(RunMetrics, NearestRankQuantilesOverTheWindow) {
  Window w(100);
  EXPECT_EQ(w.quantile(0.5), 0.0);
  for (int i = 1; i <= 100; ++i) w.add(i);
  EXPECT_EQ(w.quantile(0.5), 50.0);
  EXPECT_EQ(w.quantile(0.95), 95.0);
  EXPECT_EQ(w.quantile(1.0), 100.0);
  EXPECT_EQ(w.quantile(0.0), 1.0);
  for (int i = 0; i < 100; ++i) w.add(1000);  // the window forgets the old samples
  EXPECT_EQ(w.quantile(0.5), 1000.0);
  EXPECT_EQ(w.count(), 200u);
  EXPECT_DOUBLE_EQ(w.sum(), 5050.0 + 100000.0);
  EXPECT_DOUBLE_EQ(w.mean(), 1000.0);
}

namespace {

// A scraper's reading of the text format: "name{labels} value" -> value, and
// the TYPE of each family.
std::map<std::string, double> parse_samples(const std::string &text,
                                            std::map<std::string, std::string> *types) {
  std::map<std::string, double> samples;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("# TYPE ", 0) == 0) {
      std::istringstream t(line.substr(7));
      std::string name, type;
      t >> name >> type;
      (*types)[name] = type;
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    const size_t space = line.rfind(' ');
    samples[line.substr(0, space)] = std::stod(line.substr(space + 1));
  }
  return samples;
}

}  // namespace

TEST(RunMetrics, PrometheusTextParsesBackPerCamera) {
  std::vector<CameraHealth> cams(2);
  cams[0].name = "door";
  cams[0].state = CameraState::Online;
  cams[0].frames_in = 120;
  cams[0].frames_processed = 100;
  cams[0].frames_dropped = 20;
  cams[0].reconnects = 2;
  cams[0].last_frame_age_s = 0.25;
  for (int i = 1; i <= 20; ++i) cams[0].latency_s.add(i * 0.01);
  cams[0].people_per_frame.add(2);
  cams[0].people_per_frame.add(4);
  cams[1].name = "with \"quote\"";
  cams[1].state = CameraState::Reconnecting;
  std::map<std::string, std::string> types;
  const auto s = parse_samples(render_prometheus(cams), &types);
  EXPECT_EQ(s.at("gst_pose_frames_processed_total{camera=\"door\"}"), 100);
  EXPECT_EQ(s.at("gst_pose_frames_dropped_total{camera=\"door\"}"), 20);
  EXPECT_EQ(s.at("gst_pose_frames_in_total{camera=\"door\"}"), 120);
  EXPECT_EQ(s.at("gst_pose_reconnects_total{camera=\"door\"}"), 2);
  EXPECT_EQ(s.at("gst_pose_camera_online{camera=\"door\"}"), 1);
  EXPECT_EQ(s.at("gst_pose_camera_online{camera=\"with \\\"quote\\\"\"}"), 0);
  EXPECT_DOUBLE_EQ(s.at("gst_pose_latency_seconds{camera=\"door\",quantile=\"0.5\"}"), 0.10);
  EXPECT_DOUBLE_EQ(s.at("gst_pose_latency_seconds{camera=\"door\",quantile=\"0.95\"}"), 0.19);
  EXPECT_EQ(s.at("gst_pose_latency_seconds_count{camera=\"door\"}"), 20);
  EXPECT_DOUBLE_EQ(s.at("gst_pose_people_per_frame{camera=\"door\"}"), 3.0);
  EXPECT_DOUBLE_EQ(s.at("gst_pose_last_frame_age_seconds{camera=\"door\"}"), 0.25);
  EXPECT_EQ(types.at("gst_pose_frames_processed_total"), "counter");
  EXPECT_EQ(types.at("gst_pose_camera_online"), "gauge");
  EXPECT_EQ(types.at("gst_pose_latency_seconds"), "summary");
}

TEST(RunMetrics, TableHasOneLinePerCamera) {
  std::vector<CameraHealth> cams(2);
  cams[0].name = "door";
  cams[0].state = CameraState::Online;
  cams[0].frames_processed = 42;
  cams[1].name = "hall";
  cams[1].state = CameraState::Reconnecting;
  const std::string table = render_table(cams);
  std::istringstream in(table);
  std::string header, door, hall, extra;
  ASSERT_TRUE(std::getline(in, header));
  ASSERT_TRUE(std::getline(in, door));
  ASSERT_TRUE(std::getline(in, hall));
  EXPECT_FALSE(std::getline(in, extra));
  EXPECT_EQ(door.rfind("door", 0), 0u);
  EXPECT_NE(door.find("online"), std::string::npos);
  EXPECT_NE(door.find(" 42 "), std::string::npos);
  EXPECT_NE(hall.find("reconnecting"), std::string::npos);
}
