// Every gst-launch-1.0 line the project documents must parse and run to EOS
// without an error, so the docs cannot rot: the gtk-doc blocks of gst/*.cpp,
// the code blocks of docs/*.md and examples/*.md, and the comments of
// examples/*.cpp and *.py.
//
// Lines are taken as written (` * ` prefixes stripped, `\` continuations
// joined); lines in docs/ and examples/ must run from the repository root as
// they stand. What the test changes, as docs/ELEMENTS.md documents:
//   - `../shared/data/` is the shared data dir; the shared video is replaced by
//     an 8-frame H.264 MP4 cut from it (same size and codec), so each line
//     takes seconds, not the whole clip;
//   - in gtk-doc blocks only (element docs name files as a user would), a bare
//     file name that is a shared image or video (`location=tfpose-p3.jpg`) is
//     that file;
//   - lines run in a fresh temporary directory (with an `out/` in it), so
//     relative output paths land there; `models/` is the source tree's;
//   - display sinks (autovideosink, xvimagesink, ...) become fakesink;
//     v4l2src becomes videotestsrc num-buffers=8, and videotestsrc gets a
//     num-buffers limit when it has none;
//   - gst-launch options (-e, -v, -q, ...) and leading VAR=value are dropped.
//   - rtsp:// URLs point at a gst-rtsp-server that this test runs on
//     127.0.0.1 (a free port), serving the 8-frame clip (test_rtsp measures
//     the live recipe's latency against a live server);
//   - mqtt:// URLs point at a mosquitto that this test runs on 127.0.0.1 (a
//     free port): undelivered messages fail a run, so a line needs a broker.
// Exit 77 when the model or the shared data are absent.
#include <glib/gstdio.h>
#include <gst/gst.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#include <gst/rtsp-server/rtsp-server.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gst_pose_config.h"
#include "pose_test_paths.h"

namespace {

std::string env_or(const char *name, const std::string &fallback) {
  const char *v = g_getenv(name);
  return v && *v ? v : fallback;
}

struct DocLine {
  std::string file;
  std::string line;
  bool element_doc;  // from a gtk-doc block: bare shared file names allowed
};

// gst-launch lines in the ``` code blocks of a Markdown file.
std::vector<std::string> launch_lines_in_markdown(const std::string &text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string raw, joined;
  bool code = false;
  while (std::getline(in, raw)) {
    const size_t first = raw.find_first_not_of(" \t");
    if (first != std::string::npos && raw.compare(first, 3, "```") == 0) {
      code = !code;
      joined.clear();
      continue;
    }
    if (!code) continue;
    const size_t last = raw.find_last_not_of(" \t");
    raw = last == std::string::npos ? "" : raw.substr(0, last + 1);
    if (!raw.empty() && raw.back() == '\\') {
      joined += raw.substr(0, raw.size() - 1) + " ";
      continue;
    }
    joined += raw;
    // A command line: optional VAR=value words, then gst-launch-1.0.
    static const std::regex cmd(R"(^\s*(?:[A-Z_][A-Z0-9_]*=\S*\s+)*gst-launch-1\.0\s+(.*)$)");
    std::smatch m;
    if (std::regex_match(joined, m, cmd)) out.push_back(m[1].str());
    joined.clear();
  }
  return out;
}

// gst-launch lines in the comments of an example program (one line each).
std::vector<std::string> launch_lines_in_comments(const std::string &text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string raw;
  while (std::getline(in, raw)) {
    const size_t c = raw.find_first_of("/#");
    const size_t at = raw.find("gst-launch-1.0 ");
    if (c == std::string::npos || at == std::string::npos || at < c) continue;
    out.push_back(raw.substr(at + strlen("gst-launch-1.0 ")));
  }
  return out;
}

std::string read_file(const std::string &path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The names in `dir` that end with one of `suffixes`, sorted.
std::vector<std::string> files_in(const std::string &dir,
                                  std::initializer_list<const char *> suffixes) {
  std::vector<std::string> names;
  GDir *d = g_dir_open(dir.c_str(), 0, nullptr);
  if (!d) return names;
  while (const gchar *name = g_dir_read_name(d))
    for (const char *suffix : suffixes)
      if (g_str_has_suffix(name, suffix)) names.push_back(name);
  g_dir_close(d);
  std::sort(names.begin(), names.end());
  return names;
}

// gst-launch lines inside /** ... */ blocks.
std::vector<std::string> launch_lines_in(const std::string &text) {
  std::vector<std::string> out;
  size_t pos = 0;
  while ((pos = text.find("/**", pos)) != std::string::npos) {
    const size_t end = text.find("*/", pos);
    if (end == std::string::npos) break;
    std::istringstream block(text.substr(pos + 3, end - pos - 3));
    pos = end + 2;
    std::string raw, joined;
    std::vector<std::string> lines;
    while (std::getline(block, raw)) {
      // Strip the " * " prefix.
      size_t i = raw.find_first_not_of(" \t");
      if (i != std::string::npos && raw[i] == '*') raw = raw.substr(i + 1);
      if (!raw.empty() && raw[0] == ' ') raw = raw.substr(1);
      const size_t last = raw.find_last_not_of(" \t");
      raw = last == std::string::npos ? "" : raw.substr(0, last + 1);
      if (!raw.empty() && raw.back() == '\\') {
        joined += raw.substr(0, raw.size() - 1) + " ";
        continue;
      }
      joined += raw;
      lines.push_back(joined);
      joined.clear();
    }
    for (const std::string &l : lines) {
      const size_t at = l.find("gst-launch-1.0 ");
      if (at != std::string::npos) out.push_back(l.substr(at + strlen("gst-launch-1.0 ")));
    }
  }
  return out;
}

std::string replace_all(std::string s, const std::string &from, const std::string &to) {
  for (size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += to.size())
    s.replace(p, from.size(), to);
  return s;
}

struct Subst {
  std::string data_dir, out_dir, model_dir, short_video;
  std::string rtsp_url;        // the test's server
  std::string mqtt_authority;  // "127.0.0.1:PORT", the test's broker
};

// A mosquitto on 127.0.0.1 at a free port, for the mqtt:// lines (posemeta
// fails a run whose messages no broker took).
struct MqttBroker {
  GPid pid = 0;
  int port = 0;
  std::string conf;

  bool start(const std::string &dir) {
    gchar *exe = g_find_program_in_path("mosquitto");
    if (!exe && g_file_test("/usr/sbin/mosquitto", G_FILE_TEST_IS_EXECUTABLE))
      exe = g_strdup("/usr/sbin/mosquitto");
    if (!exe) return false;
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    if (fd < 0 || bind(fd, reinterpret_cast<sockaddr *>(&a), sizeof a) != 0 ||
        getsockname(fd, reinterpret_cast<sockaddr *>(&a), &len) != 0) {
      if (fd >= 0) close(fd);
      g_free(exe);
      return false;
    }
    port = ntohs(a.sin_port);
    close(fd);
    conf = dir + "/mosquitto.conf";
    std::ofstream(conf) << "listener " << port << " 127.0.0.1\nallow_anonymous true\n";
    const gchar *argv[] = {exe, "-c", conf.c_str(), nullptr};
    const bool spawned = g_spawn_async(
        nullptr, const_cast<gchar **>(argv), nullptr,
        static_cast<GSpawnFlags>(G_SPAWN_DO_NOT_REAP_CHILD | G_SPAWN_STDOUT_TO_DEV_NULL |
                                 G_SPAWN_STDERR_TO_DEV_NULL),
        nullptr, nullptr, &pid, nullptr);
    g_free(exe);
    if (!spawned) return false;
    // Ready when it accepts a connection (at most 5 s).
    for (int i = 0; i < 100; ++i) {
      const int c = socket(AF_INET, SOCK_STREAM, 0);
      const bool up = connect(c, reinterpret_cast<sockaddr *>(&a), sizeof a) == 0;
      close(c);
      if (up) return true;
      g_usleep(50000);
    }
    return false;
  }
  ~MqttBroker() {
    if (pid > 0) {
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
      g_spawn_close_pid(pid);
    }
  }
};

// An RTSP server on its own main context and thread, serving `video` (an MP4
// with H.264) at every path.
struct RtspServer {
  GMainContext *ctx = nullptr;
  GMainLoop *loop = nullptr;
  GstRTSPServer *server = nullptr;
  guint source = 0;
  std::thread thread;
  int port = 0;

  bool start(const std::string &video) {
    ctx = g_main_context_new();
    loop = g_main_loop_new(ctx, FALSE);
    server = gst_rtsp_server_new();
    gst_rtsp_server_set_address(server, "127.0.0.1");
    gst_rtsp_server_set_service(server, "0");
    GstRTSPMediaFactory *factory = gst_rtsp_media_factory_new();
    const std::string launch =
        "( filesrc location=\"" + video + "\" ! qtdemux ! h264parse ! rtph264pay name=pay0 pt=96 )";
    gst_rtsp_media_factory_set_launch(factory, launch.c_str());
    GstRTSPMountPoints *mounts = gst_rtsp_server_get_mount_points(server);
    gst_rtsp_mount_points_add_factory(mounts, "/stream", factory);
    g_object_unref(mounts);
    source = gst_rtsp_server_attach(server, ctx);
    if (source == 0) return false;
    port = gst_rtsp_server_get_bound_port(server);
    thread = std::thread([this] { g_main_loop_run(loop); });
    return port > 0;
  }
  ~RtspServer() {
    if (thread.joinable()) {
      g_main_loop_quit(loop);
      thread.join();
    }
    if (ctx && source)
      if (GSource *s = g_main_context_find_source_by_id(ctx, source)) g_source_destroy(s);
    if (server) g_object_unref(server);
    if (loop) g_main_loop_unref(loop);
    if (ctx) g_main_context_unref(ctx);
  }
};

std::string adapt(std::string l, const Subst &s, bool element_doc) {
  // Options before the description.
  l = std::regex_replace(l, std::regex(R"(^(\s*-[a-zA-Z-]+\s+)+)"), "");
  l = replace_all(l, "../shared/data/video/video.avi", s.short_video);
  l = std::regex_replace(l, std::regex(R"(rtsp://[^\s"]+)"), s.rtsp_url);
  if (!s.mqtt_authority.empty())
    l = std::regex_replace(l, std::regex(R"(mqtt://[^/\s"]+/)"),
                           "mqtt://" + s.mqtt_authority + "/");
  l = replace_all(l, "../shared/data/", s.data_dir + "/");
  // Bare shared file names (element docs only).
  std::smatch m;
  std::string rest = l, done;
  const std::regex bare(R"(location=("?)([^/\s"]+\.(jpg|jpeg|png|avi|mp4))\1)");
  while (element_doc && std::regex_search(rest, m, bare)) {
    std::string path = m[2].str();
    for (const char *sub : {"/images/", "/video/"}) {
      const std::string cand = s.data_dir + sub + m[2].str();
      if (g_file_test(cand.c_str(), G_FILE_TEST_EXISTS)) path = cand;
    }
    if (path == s.data_dir + "/video/video.avi") path = s.short_video;
    done += m.prefix().str() + "location=" + m[1].str() + path + m[1].str();
    rest = m.suffix().str();
  }
  l = done + rest;
  l = std::regex_replace(l, std::regex(R"((=|\s)models/)"), "$1" + s.model_dir + "/");
  l = std::regex_replace(
      l,
      std::regex(
          R"(\b(autovideosink|xvimagesink|ximagesink|glimagesink|waylandsink|kmssink|fpsdisplaysink|autoaudiosink|alsasink|pulsesink)\b)"),
      "fakesink");
  l = std::regex_replace(l, std::regex(R"(\bv4l2src(\s+[a-z-]+=\S+)*)"),
                         "videotestsrc num-buffers=8");
  if (l.find("num-buffers") == std::string::npos)
    l = std::regex_replace(l, std::regex(R"(\bvideotestsrc\b)"), "videotestsrc num-buffers=8");
  return l;
}

// Runs a description to EOS. Returns an empty string on success.
std::string run(const std::string &desc) {
  GError *error = nullptr;
  GstParseContext *ctx = gst_parse_context_new();
  GstElement *pipeline =
      gst_parse_launch_full(desc.c_str(), ctx, GST_PARSE_FLAG_FATAL_ERRORS, &error);
  std::string why;
  if (!pipeline || error) {
    why = std::string("does not parse: ") + (error ? error->message : "unknown error");
    gchar **missing = gst_parse_context_get_missing_elements(ctx);
    for (gchar **m = missing; m && *m; ++m) why += std::string(" [missing element ") + *m + "]";
    g_strfreev(missing);
    g_clear_error(&error);
    gst_parse_context_free(ctx);
    if (pipeline) gst_object_unref(pipeline);
    return why;
  }
  gst_parse_context_free(ctx);
  if (gst_element_set_state(pipeline, GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE)
    why = "could not start (state change to PLAYING failed)";
  GstBus *bus = gst_element_get_bus(pipeline);
  if (why.empty()) {
    GstMessage *msg = gst_bus_timed_pop_filtered(
        bus, 300 * GST_SECOND, static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
    if (!msg) {
      why = "no EOS within 300 s";
    } else {
      if (GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR) {
        gchar *dbg = nullptr;
        gst_message_parse_error(msg, &error, &dbg);
        why = std::string("error: ") + error->message + " (" + (dbg ? dbg : "") + ")";
        g_clear_error(&error);
        g_free(dbg);
      }
      gst_message_unref(msg);
    }
  }
  // Collect any error posted before the EOS as well.
  while (GstMessage *m = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR)) {
    if (why.empty()) {
      gst_message_parse_error(m, &error, nullptr);
      why = std::string("error: ") + error->message;
      g_clear_error(&error);
    }
    gst_message_unref(m);
  }
  gst_object_unref(bus);
  gst_element_set_state(pipeline, GST_STATE_NULL);
  gst_object_unref(pipeline);
  return why;
}

}  // namespace

int main(int argc, char **argv) {
  gst_init(&argc, &argv);
  const std::string root = env_or("GST_POSE_SOURCE_ROOT", GST_POSE_SOURCE_ROOT);
  const std::string data_dir = g_file_test(GST_POSE_SHARED_DATA_DIR, G_FILE_TEST_IS_DIR)
                                   ? std::string(GST_POSE_SHARED_DATA_DIR)
                                   : root + "/../shared/data";
  // `models/` in a line is the source tree's (the lines run from the repository root).
  const std::string model_dir = GST_POSE_SOURCE_MODEL_DIR;
  const std::string video = data_dir + "/video/video.avi";
  if (!g_file_test(video.c_str(), G_FILE_TEST_EXISTS)) {
    std::printf("SKIP: shared data not found at %s\n", data_dir.c_str());
    return 77;
  }
  // The files set-up requires (scripts/model-catalogue.txt): the default
  // model (Lightweight OpenPose's IR) and the fast one.
  for (const char *required :
       {"omz-human-pose-estimation-0001/FP16-INT8/human-pose-estimation-0001.xml",
        "omz-human-pose-estimation-0001/FP16-INT8/human-pose-estimation-0001.bin",
        "tf-pose-mobilenet-v2-small/graph_opt.pb"}) {
    if (!g_file_test((model_dir + "/" + required).c_str(), G_FILE_TEST_EXISTS)) {
      std::printf("SKIP: model %s not found under %s (run scripts/fetch-model.sh)\n", required,
                  model_dir.c_str());
      return 77;
    }
  }

  // Collect the lines of every element file, then of docs/ and examples/.
  std::vector<DocLine> lines;
  int failures = 0;
  for (const std::string &n : files_in(root + "/gst", {".cpp"})) {
    if (n.rfind("gst_", 0) != 0) continue;
    const auto found = launch_lines_in(read_file(root + "/gst/" + n));
    if (found.empty()) {
      std::printf("FAIL: gst/%s documents no gst-launch-1.0 line in its gtk-doc block\n",
                  n.c_str());
      ++failures;
    }
    for (const auto &l : found) lines.push_back({"gst/" + n, l, true});
  }
  if (lines.empty()) {
    std::printf("FAIL: no documented launch lines found under %s/gst\n", root.c_str());
    return 1;
  }
  size_t element_lines = lines.size();
  for (const char *sub : {"docs", "examples"}) {
    const std::string dir = root + "/" + sub;
    for (const std::string &n : files_in(dir, {".md"}))
      for (const auto &l : launch_lines_in_markdown(read_file(dir + "/" + n)))
        lines.push_back({std::string(sub) + "/" + n, l, false});
    for (const std::string &n : files_in(dir, {".cpp", ".py"}))
      for (const auto &l : launch_lines_in_comments(read_file(dir + "/" + n)))
        lines.push_back({std::string(sub) + "/" + n, l, false});
  }
  if (lines.size() == element_lines) {
    std::printf("FAIL: no launch lines found in docs/ or examples/\n");
    return 1;
  }

  // Temp dir for outputs and the short clip.
  GError *error = nullptr;
  gchar *tmp = g_dir_make_tmp("pose-launch-XXXXXX", &error);
  if (!tmp) {
    std::printf("FAIL: no temp dir: %s\n", error->message);
    return 1;
  }
  Subst s{data_dir, tmp, model_dir, std::string(tmp) + "/video-8-frames.mp4", ""};
  const std::string out_dir = std::string(tmp) + "/out";
  if (g_mkdir_with_parents(out_dir.c_str(), 0755) != 0 || g_chdir(tmp) != 0) {
    std::printf("FAIL: cannot prepare %s\n", out_dir.c_str());
    return 1;
  }
  const std::string cut = "filesrc location=\"" + video +
                          "\" ! qtdemux ! h264parse ! avdec_h264 ! identity eos-after=8 ! "
                          "videoconvert ! x264enc speed-preset=ultrafast ! mp4mux ! filesink "
                          "location=\"" +
                          s.short_video + "\"";
  const std::string cut_err = run(cut);
  if (!cut_err.empty()) {
    std::printf("FAIL: could not cut the short clip: %s\n", cut_err.c_str());
    return 1;
  }

  RtspServer rtsp;
  if (!rtsp.start(s.short_video)) {
    std::printf("FAIL: the RTSP server could not listen on 127.0.0.1\n");
    return 1;
  }
  s.rtsp_url = "rtsp://127.0.0.1:" + std::to_string(rtsp.port) + "/stream";
  MqttBroker broker;
  if (broker.start(tmp))
    s.mqtt_authority = "127.0.0.1:" + std::to_string(broker.port);
  else
    std::printf("note: no mosquitto could start: the mqtt:// lines will fail\n");

  int ran = 0;
  for (const DocLine &d : lines) {
    const std::string desc = adapt(d.line, s, d.element_doc);
    std::printf("%s: %s\n  as: %s\n", d.file.c_str(), d.line.c_str(), desc.c_str());
    std::fflush(stdout);
    const std::string why = run(desc);
    ++ran;
    if (why.empty()) {
      std::printf("  ok\n");
    } else {
      std::printf("  FAIL: %s\n", why.c_str());
      ++failures;
    }
  }
  std::printf("%d documented lines run, %d failures\n", ran, failures);
  // Leave outputs for inspection only on failure.
  if (failures == 0) {
    if (g_chdir("/") != 0) std::printf("note: cannot leave %s\n", tmp);
    gchar *cmd = g_strdup_printf("rm -rf '%s'", tmp);
    if (system(cmd) != 0) std::printf("note: could not remove %s\n", tmp);
    g_free(cmd);
  } else {
    std::printf("outputs kept in %s\n", tmp);
  }
  g_free(tmp);
  return failures == 0 ? 0 : 1;
}
