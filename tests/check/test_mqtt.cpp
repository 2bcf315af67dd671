// posemeta location=mqtt://... against a real mosquitto broker that each test
// starts on a free 127.0.0.1 port with its own config in a temporary
// directory: messages arrive in order with the right content (the same text as
// the bus message), QoS 1 survives a broker restart mid-run, CA-verified TLS
// (certificates made here with openssl), a wrong password is an error (or a
// warning, as auth-failure says), an unreachable broker never blocks the
// pipeline, 10,000 frames at full speed lose nothing. Exits 77 without the
// mosquitto or openssl programs.
#include "pose_test_tempdir.h"
#include <gst/app/gstappsrc.h>
#include <gst/check/gstcheck.h>
#include <gst/pose/pose_json.h>
#include <gst/pose/pose_meta.h>
#include <json-glib/json-glib.h>
#include <mosquitto.h>

#include <arpa/inet.h>
#include <glib/gstdio.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

std::string find_program(const char *name) {
  gchar *p = g_find_program_in_path(name);
  std::string s = p ? p : "";
  g_free(p);
  for (const char *dir : {"/usr/sbin/", "/usr/bin/", "/usr/local/sbin/"}) {
    if (!s.empty()) break;
    const std::string c = std::string(dir) + name;
    if (g_file_test(c.c_str(), G_FILE_TEST_IS_EXECUTABLE)) s = c;
  }
  return s;
}

void write_file(const std::string &path, const std::string &text) {
  fail_unless(g_file_set_contents(path.c_str(), text.c_str(), -1, nullptr), "cannot write %s",
              path.c_str());
}

// A port nothing listens on right now (the kernel's pick for port 0).
int free_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  fail_unless(bind(fd, reinterpret_cast<sockaddr *>(&a), sizeof a) == 0);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr *>(&a), &len);
  close(fd);
  return ntohs(a.sin_port);
}

bool port_open(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<uint16_t>(port));
  const bool ok = connect(fd, reinterpret_cast<sockaddr *>(&a), sizeof a) == 0;
  close(fd);
  return ok;
}

void run_or_fail(const std::vector<std::string> &argv) {
  std::vector<gchar *> args;
  for (const auto &a : argv) args.push_back(const_cast<gchar *>(a.c_str()));
  args.push_back(nullptr);
  gint status = 0;
  gchar *err = nullptr;
  GError *error = nullptr;
  const gboolean ok = g_spawn_sync(nullptr, args.data(), nullptr, G_SPAWN_STDOUT_TO_DEV_NULL,
                                   nullptr, nullptr, nullptr, &err, &status, &error);
  fail_unless(ok && g_spawn_check_wait_status(status, nullptr), "%s failed: %s", argv[0].c_str(),
              error ? error->message : err);
  g_free(err);
}

// Brokers still running: a failed check leaves its test by longjmp (no
// destructors with CK_FORK=no), so main() stops what is left.
std::set<GPid> &running_brokers() {
  static std::set<GPid> pids;
  return pids;
}

// A mosquitto broker on 127.0.0.1:port with the given extra config lines,
// persistence in its directory (so a restart keeps subscriber sessions).
class Broker {
 public:
  explicit Broker(const PoseTestTempDir &dir, const std::string &extra = "", int port = 0)
      : dir_(dir), port_(port ? port : free_port()) {
    conf_ = dir.file("mosquitto.conf");
    // Running as root, mosquitto would switch to user "mosquitto", who cannot
    // read the temporary directory; "user" keeps the current one.
    write_file(conf_, "listener " + std::to_string(port_) + " 127.0.0.1\n" + extra +
                          "persistence true\npersistence_location " + std::string(dir.path) +
                          "/\nmax_queued_messages 100000\nuser " + g_get_user_name() +
                          "\nlog_dest file " + dir.file("broker.log") + "\n");
    start();
  }
  ~Broker() { stop(); }
  int port() const { return port_; }

  void start() {
    gchar *argv[] = {const_cast<gchar *>(mosquitto_path().c_str()), const_cast<gchar *>("-c"),
                     const_cast<gchar *>(conf_.c_str()), nullptr};
    GError *error = nullptr;
    fail_unless(g_spawn_async(nullptr, argv, nullptr,
                              static_cast<GSpawnFlags>(G_SPAWN_DO_NOT_REAP_CHILD |
                                                       G_SPAWN_STDOUT_TO_DEV_NULL |
                                                       G_SPAWN_STDERR_TO_DEV_NULL),
                              nullptr, nullptr, &pid_, &error),
                "cannot start mosquitto: %s", error ? error->message : "");
    running_brokers().insert(pid_);
    for (int i = 0; i < 200 && !port_open(port_); ++i) g_usleep(10000);
    fail_unless(port_open(port_), "mosquitto did not listen on port %d (see %s)", port_,
                dir_.file("broker.log").c_str());
  }
  // SIGTERM: mosquitto saves its sessions and exits.
  void stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    kill(pid_, SIGCONT);  // in case a test stopped it
    int status = 0;
    for (int i = 0; i < 300 && waitpid(pid_, &status, WNOHANG) == 0; ++i) g_usleep(10000);
    if (waitpid(pid_, &status, WNOHANG) == 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &status, 0);
    }
    g_spawn_close_pid(pid_);
    running_brokers().erase(pid_);
    pid_ = 0;
  }
  void signal(int sig) {
    if (pid_ > 0) kill(pid_, sig);
  }
  static const std::string &mosquitto_path() {
    static const std::string p = find_program("mosquitto");
    return p;
  }

 private:
  const PoseTestTempDir &dir_;
  int port_;
  std::string conf_;
  GPid pid_ = 0;
};

// A libmosquitto subscriber (QoS 1, persistent session, reconnects by itself)
// that keeps every payload.
class Subscriber {
 public:
  Subscriber(int port, const std::string &topic, const std::string &ca_file = "") : topic_(topic) {
    const std::string id = "test-sub-" + std::to_string(getpid());
    mosq_ = mosquitto_new(id.c_str(), false, this);
    mosquitto_int_option(mosq_, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
    if (!ca_file.empty())
      fail_unless(mosquitto_tls_set(mosq_, ca_file.c_str(), nullptr, nullptr, nullptr, nullptr) ==
                  MOSQ_ERR_SUCCESS);
    mosquitto_reconnect_delay_set(mosq_, 1, 1, false);
    mosquitto_connect_callback_set(mosq_, [](mosquitto *m, void *obj, int rc) {
      auto *self = static_cast<Subscriber *>(obj);
      if (rc == 0) mosquitto_subscribe(m, nullptr, self->topic_.c_str(), 1);
    });
    mosquitto_subscribe_callback_set(mosq_, [](mosquitto *, void *obj, int, int, const int *) {
      auto *self = static_cast<Subscriber *>(obj);
      std::lock_guard<std::mutex> g(self->lock_);
      self->subscribed_ = true;
    });
    mosquitto_message_callback_set(mosq_, [](mosquitto *, void *obj, const mosquitto_message *m) {
      auto *self = static_cast<Subscriber *>(obj);
      std::lock_guard<std::mutex> g(self->lock_);
      self->messages_.push_back({m->topic, std::string(static_cast<const char *>(m->payload),
                                                       static_cast<size_t>(m->payloadlen))});
    });
    fail_unless(mosquitto_connect(mosq_, "127.0.0.1", port, 30) == MOSQ_ERR_SUCCESS);
    mosquitto_loop_start(mosq_);
    for (int i = 0; i < 300 && !subscribed(); ++i) g_usleep(10000);
    fail_unless(subscribed(), "subscriber did not subscribe");
  }
  ~Subscriber() {
    mosquitto_disconnect(mosq_);
    mosquitto_loop_stop(mosq_, false);
    mosquitto_destroy(mosq_);
  }
  bool subscribed() {
    std::lock_guard<std::mutex> g(lock_);
    return subscribed_;
  }
  struct Message {
    std::string topic, payload;
  };
  // Waits (bounded) for n messages; returns what arrived.
  std::vector<Message> wait_for(size_t n, double seconds) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < end) {
      {
        std::lock_guard<std::mutex> g(lock_);
        if (messages_.size() >= n) break;
      }
      g_usleep(5000);
    }
    std::lock_guard<std::mutex> g(lock_);
    return messages_;
  }

 private:
  std::string topic_;
  mosquitto *mosq_ = nullptr;
  std::mutex lock_;
  bool subscribed_ = false;
  std::vector<Message> messages_;
};

struct BusLog {
  bool eos = false;
  std::vector<std::string> errors, warnings;
  std::vector<std::string> pose_json;  // "json" of the pose messages
  double seconds = 0;
};

// Runs until EOS, ERROR or the timeout, collecting errors, warnings and pose
// messages. push (optional) feeds an appsrc named "src".
BusLog run_pipeline(const std::string &launch, double timeout_s,
                    const std::function<void(GstElement *)> &on_playing = nullptr) {
  GError *error = nullptr;
  GstElement *pipeline = gst_parse_launch(launch.c_str(), &error);
  fail_unless(pipeline && !error, "cannot parse %s: %s", launch.c_str(),
              error ? error->message : "");
  const auto t0 = Clock::now();
  gst_element_set_state(pipeline, GST_STATE_PLAYING);
  if (on_playing) on_playing(pipeline);
  BusLog log;
  GstBus *bus = gst_element_get_bus(pipeline);
  const auto end = t0 + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < end) {
    GstMessage *m = gst_bus_timed_pop(bus, 20 * GST_MSECOND);
    if (!m) continue;
    bool done = false;
    switch (GST_MESSAGE_TYPE(m)) {
      case GST_MESSAGE_EOS:
        log.eos = done = true;
        break;
      case GST_MESSAGE_ERROR:
      case GST_MESSAGE_WARNING: {
        GError *e = nullptr;
        gchar *dbg = nullptr;
        const bool is_error = GST_MESSAGE_TYPE(m) == GST_MESSAGE_ERROR;
        if (is_error)
          gst_message_parse_error(m, &e, &dbg);
        else
          gst_message_parse_warning(m, &e, &dbg);
        const std::string text = std::string(e->message) + " | " + (dbg ? dbg : "");
        (is_error ? log.errors : log.warnings).push_back(text);
        g_error_free(e);
        g_free(dbg);
        done = is_error;
        break;
      }
      case GST_MESSAGE_ELEMENT: {
        const GstStructure *s = gst_message_get_structure(m);
        if (gst_structure_has_name(s, "pose"))
          log.pose_json.emplace_back(gst_structure_get_string(s, "json"));
        break;
      }
      default:
        break;
    }
    gst_message_unref(m);
    if (done) break;
  }
  log.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  gst_element_set_state(pipeline, GST_STATE_NULL);
  gst_object_unref(bus);
  gst_object_unref(pipeline);
  return log;
}

std::string joined(const std::vector<std::string> &v) {
  std::string s;
  for (const auto &x : v) s += x + "\n";
  return s;
}

// The "frame" member of a payload, -1 if it is not a gst-pose/1 message.
gint64 frame_of(const std::string &payload) {
  JsonParser *parser = json_parser_new();
  gint64 frame = -1;
  if (json_parser_load_from_data(parser, payload.c_str(), -1, nullptr)) {
    JsonObject *o = json_node_get_object(json_parser_get_root(parser));
    if (o &&
        g_strcmp0(json_object_get_string_member_with_default(o, "schema", ""), "gst-pose/1") == 0)
      frame = json_object_get_int_member_with_default(o, "frame", -1);
  }
  g_object_unref(parser);
  return frame;
}

std::string location(int port, const std::string &topic, const std::string &userinfo = "") {
  return "mqtt://" + (userinfo.empty() ? "" : userinfo + "@") +
         "127.0.0.1:" + std::to_string(port) + "/" + topic;
}

bool have_tools() {
  return !Broker::mosquitto_path().empty() && !find_program("openssl").empty() &&
         !find_program("mosquitto_passwd").empty();
}

}  // namespace

// 30 frames pushed with metas (frame i has i % 3 people): every message
// arrives, in order, on the {source}-expanded topic, and is the very text of
// the bus message (the file export writes the same one).
GST_START_TEST(test_in_order_with_content) {
  PoseTestTempDir dir;
  Broker broker(dir, "allow_anonymous true\n");
  Subscriber sub(broker.port(), "gst-pose/+/poses");
  constexpr int kFrames = 30, kW = 64, kH = 48;
  const BusLog log = run_pipeline(
      "appsrc name=src format=time caps=video/x-raw,format=RGBA,width=64,height=48,framerate=30/1 "
      "! "
      "posemeta source=cam1 post-messages=true location=" +
          location(broker.port(), "gst-pose/{source}/poses") + " ! fakesink",
      20, [&](GstElement *pipeline) {
        GstElement *src = gst_bin_get_by_name(GST_BIN(pipeline), "src");
        for (int i = 0; i < kFrames; ++i) {
          GstBuffer *buf = gst_buffer_new_allocate(nullptr, kW * kH * 4, nullptr);
          GST_BUFFER_PTS(buf) = i * GST_SECOND / 30;
          if (i % 3) {
            GstPoseMeta *meta = gst_buffer_add_pose_meta_from_name(buf, "coco-18", kW, kH);
            for (int j = 0; j < i % 3; ++j) {
              const guint p = gst_pose_meta_add_person(meta, j, 0.5f + j);
              GstPoseKeypoint kp{float(i), float(j), 0.75f, TRUE};
              gst_pose_meta_set_keypoint(meta, p, 0, &kp);
              gst_pose_meta_update_person_bbox(meta, p);
            }
          }
          gst_app_src_push_buffer(GST_APP_SRC(src), buf);
        }
        gst_app_src_end_of_stream(GST_APP_SRC(src));
        gst_object_unref(src);
      });
  fail_unless(log.eos && log.errors.empty(), "no EOS or errors:\n%s", joined(log.errors).c_str());
  fail_unless(log.warnings.empty(), "warnings:\n%s", joined(log.warnings).c_str());
  const auto msgs = sub.wait_for(kFrames, 5);
  fail_unless_equals_int(msgs.size(), kFrames);
  fail_unless_equals_int(log.pose_json.size(), kFrames);
  for (int i = 0; i < kFrames; ++i) {
    fail_unless_equals_string(msgs[i].topic.c_str(), "gst-pose/cam1/poses");
    fail_unless_equals_int(frame_of(msgs[i].payload), i);
    fail_unless_equals_string(msgs[i].payload.c_str(), log.pose_json[i].c_str());
    // The message reads back as a meta with the people and keypoints pushed.
    GstBuffer *back = gst_buffer_new();
    GError *err = nullptr;
    GstPoseMeta *meta = gst_buffer_add_pose_meta_from_json(back, msgs[i].payload.c_str(), 0,
                                                           nullptr, nullptr, &err);
    fail_unless(meta, "frame %d: %s", i, err ? err->message : "");
    fail_unless_equals_int(gst_pose_meta_get_n_people(meta), i % 3);
    for (guint j = 0; j < gst_pose_meta_get_n_people(meta); ++j) {
      GstPoseKeypoint kp;
      gst_pose_meta_get_keypoint(meta, j, 0, &kp);
      fail_unless(kp.visible && kp.x == float(i) && kp.y == float(j) && kp.confidence == 0.75f);
    }
    gst_buffer_unref(back);
  }
  fail_unless(g_str_has_prefix(msgs[0].payload.c_str(),
                               "{\"schema\":\"gst-pose/1\",\"source\":\"cam1\",\"timestamp\":\""));
}
GST_END_TEST;

// 200 frames at 100 fps; the broker is stopped after ~0.6 s and restarted
// 0.4 s later. The subscriber (persistent session) gets every frame number.
GST_START_TEST(test_qos1_survives_broker_restart) {
  PoseTestTempDir dir;
  Broker broker(dir, "allow_anonymous true\n");
  constexpr int kFrames = 200;
  std::thread restarter;
  {
    Subscriber sub(broker.port(), "restart/poses");
    const BusLog log = run_pipeline(
        "videotestsrc is-live=true num-buffers=200 ! "
        "video/x-raw,width=32,height=32,framerate=100/1 ! "
        "posemeta qos=1 flush-timeout=15000 location=" +
            location(broker.port(), "restart/poses") + " ! fakesink",
        30, [&](GstElement *) {
          restarter = std::thread([&] {
            g_usleep(600000);
            broker.stop();
            g_usleep(400000);
            broker.start();
          });
        });
    restarter.join();
    fail_unless(log.eos && log.errors.empty(), "no EOS or errors:\n%s", joined(log.errors).c_str());
    // The outage was noticed (and then repaired).
    bool lost = false;
    for (const auto &w : log.warnings) lost |= w.find("unreachable, retrying") != std::string::npos;
    fail_unless(lost, "no warning about the lost broker:\n%s", joined(log.warnings).c_str());
    const auto msgs = sub.wait_for(kFrames, 10);
    std::set<gint64> frames;
    for (const auto &m : msgs) frames.insert(frame_of(m.payload));
    fail_unless_equals_int(frames.size(), kFrames);
    fail_unless_equals_int(*frames.begin(), 0);
    fail_unless_equals_int(*frames.rbegin(), kFrames - 1);
    GST_INFO("%zu messages for %d frames across the restart", msgs.size(), kFrames);
  }
}
GST_END_TEST;

// The broker is down when the pipeline starts and comes up 0.5 s later: the
// publisher keeps retrying (one warning) and delivers every frame once it is
// up. The subscriber's persistent session was made before, so the broker
// keeps what arrives before the subscriber is back.
GST_START_TEST(test_broker_down_at_start) {
  PoseTestTempDir dir;
  Broker broker(dir, "allow_anonymous true\n");
  constexpr int kFrames = 150;
  Subscriber sub(broker.port(), "late/poses");
  broker.stop();
  std::thread starter;
  const BusLog log = run_pipeline(
      "videotestsrc is-live=true num-buffers=150 ! video/x-raw,width=32,height=32,framerate=100/1 "
      "! "
      "posemeta flush-timeout=15000 location=" +
          location(broker.port(), "late/poses") + " ! fakesink",
      30, [&](GstElement *) {
        starter = std::thread([&] {
          g_usleep(500000);
          broker.start();
        });
      });
  starter.join();
  fail_unless(log.eos && log.errors.empty(), "no EOS or errors:\n%s", joined(log.errors).c_str());
  bool warned = false;
  for (const auto &w : log.warnings)
    warned |= w.find("cannot connect to 127.0.0.1") != std::string::npos;
  fail_unless(warned, "no warning about the absent broker:\n%s", joined(log.warnings).c_str());
  const auto msgs = sub.wait_for(kFrames, 10);
  std::set<gint64> frames;
  for (const auto &m : msgs) frames.insert(frame_of(m.payload));
  fail_unless_equals_int(frames.size(), kFrames);
  fail_unless(*frames.begin() == 0 && *frames.rbegin() == kFrames - 1);
}
GST_END_TEST;

// TLS with a CA made here: a broker certificate for 127.0.0.1 signed by it is
// verified; with another CA the connection is refused (a warning, nothing sent).
GST_START_TEST(test_tls_ca_verified) {
  PoseTestTempDir dir;
  const std::string ossl = find_program("openssl");
  auto ca = [&](const std::string &name) {
    run_or_fail({ossl, "req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1",
                 "-nodes", "-keyout", dir.file((name + ".key").c_str()), "-out",
                 dir.file((name + ".pem").c_str()), "-days", "2", "-subj", "/CN=" + name});
  };
  ca("ca");
  ca("other-ca");
  write_file(dir.file("ext.cnf"), "subjectAltName=IP:127.0.0.1,DNS:localhost\n");
  run_or_fail({ossl, "req", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes",
               "-keyout", dir.file("server.key"), "-out", dir.file("server.csr"), "-subj",
               "/CN=127.0.0.1"});
  run_or_fail({ossl, "x509", "-req", "-in", dir.file("server.csr"), "-CA", dir.file("ca.pem"),
               "-CAkey", dir.file("ca.key"), "-CAcreateserial", "-out", dir.file("server.pem"),
               "-days", "2", "-extfile", dir.file("ext.cnf")});
  Broker broker(dir, "allow_anonymous true\ncafile " + dir.file("ca.pem") + "\ncertfile " +
                         dir.file("server.pem") + "\nkeyfile " + dir.file("server.key") + "\n");
  Subscriber sub(broker.port(), "tls/poses", dir.file("ca.pem"));
  BusLog log = run_pipeline(
      "videotestsrc num-buffers=5 ! video/x-raw,width=32,height=32 ! "
      "posemeta tls-ca-file=" +
          dir.file("ca.pem") + " location=" + location(broker.port(), "tls/poses") + " ! fakesink",
      20);
  fail_unless(log.eos && log.errors.empty() && log.warnings.empty(), "errors/warnings:\n%s%s",
              joined(log.errors).c_str(), joined(log.warnings).c_str());
  auto msgs = sub.wait_for(5, 5);
  fail_unless_equals_int(msgs.size(), 5);
  for (int i = 0; i < 5; ++i) fail_unless_equals_int(frame_of(msgs[i].payload), i);

  // The wrong CA: the broker's certificate does not verify.
  log = run_pipeline(
      "videotestsrc num-buffers=3 ! video/x-raw,width=32,height=32 ! "
      "posemeta flush-timeout=300 tls-ca-file=" +
          dir.file("other-ca.pem") + " location=" + location(broker.port(), "tls/poses") +
          " ! fakesink",
      20);
  // What was not delivered fails the run (undelivered=error, the default).
  fail_unless(log.errors.size() == 1 &&
                  log.errors[0].find("3 MQTT messages not delivered") != std::string::npos,
              "errors:\n%s", joined(log.errors).c_str());
  bool refused = false;
  for (const auto &w : log.warnings) refused |= w.find("unreachable") != std::string::npos;
  fail_unless(refused, "warnings:\n%s", joined(log.warnings).c_str());

  // The CA loads at start: a key as the CA, or a client key that is not the
  // certificate's, is an error then, not a warning at each connection.
  log = run_pipeline("videotestsrc num-buffers=3 ! posemeta tls-ca-file=" + dir.file("ca.key") +
                         " location=" + location(broker.port(), "tls/poses") + " ! fakesink",
                     20);
  fail_unless(
      log.errors.size() == 1 &&
          log.errors[0].find("holds no CA certificate OpenSSL can load") != std::string::npos,
      "errors:\n%s", joined(log.errors).c_str());
  log =
      run_pipeline("videotestsrc num-buffers=3 ! posemeta tls-cert-file=" + dir.file("server.pem") +
                       " tls-key-file=" + dir.file("ca.key") +
                       " location=" + location(broker.port(), "tls/poses") + " ! fakesink",
                   20);
  fail_unless(log.errors.size() == 1 &&
                  log.errors[0].find("is not the key of tls-cert-file") != std::string::npos,
              "errors:\n%s", joined(log.errors).c_str());
  // An encrypted key: refused at start (OpenSSL is never left asking for
  // its passphrase on a terminal).
  run_or_fail({ossl, "pkey", "-in", dir.file("server.key"), "-aes256", "-passout", "pass:secret",
               "-out", dir.file("encrypted.key")});
  log =
      run_pipeline("videotestsrc num-buffers=3 ! posemeta tls-cert-file=" + dir.file("server.pem") +
                       " tls-key-file=" + dir.file("encrypted.key") +
                       " location=" + location(broker.port(), "tls/poses") + " ! fakesink",
                   20);
  fail_unless(log.errors.size() == 1 &&
                  log.errors[0].find("holds no private key OpenSSL can load") != std::string::npos,
              "errors:\n%s", joined(log.errors).c_str());
  g_usleep(200000);
  fail_unless_equals_int(sub.wait_for(6, 0).size(), 5);

  // A CA file that does not exist is an error at start-up, naming it.
  log = run_pipeline(
      "videotestsrc num-buffers=3 ! posemeta tls-ca-file=/nonexistent/ca.pem location=" +
          location(broker.port(), "tls/poses") + " ! fakesink",
      20);
  fail_unless(
      log.errors.size() == 1 && log.errors[0].find("/nonexistent/ca.pem") != std::string::npos,
      "errors:\n%s", joined(log.errors).c_str());
}
GST_END_TEST;

// A broker with a password file: the right password delivers, a wrong one is
// an error on the bus naming the cause (auth-failure=error), or a warning with
// the pipeline running to EOS (auth-failure=warning).
GST_START_TEST(test_wrong_password) {
  PoseTestTempDir dir;
  run_or_fail(
      {find_program("mosquitto_passwd"), "-b", "-c", dir.file("passwd"), "camera", "s3cret"});
  Broker broker(dir, "allow_anonymous false\npassword_file " + dir.file("passwd") + "\n");
  const std::string src =
      "videotestsrc is-live=true num-buffers=50 ! "
      "video/x-raw,width=32,height=32,framerate=100/1 ! ";
  BusLog log = run_pipeline(
      src + "posemeta location=" + location(broker.port(), "auth/poses", "camera:s3cret") +
          " ! fakesink",
      20);
  fail_unless(log.eos && log.errors.empty() && log.warnings.empty(), "right password:\n%s%s",
              joined(log.errors).c_str(), joined(log.warnings).c_str());

  log = run_pipeline(src + "posemeta location=" +
                         location(broker.port(), "auth/poses", "camera:wrong") + " ! fakesink",
                     20);
  fail_unless(!log.eos && log.errors.size() == 1, "wrong password should stop the pipeline:\n%s",
              joined(log.errors).c_str());
  fail_unless(log.errors[0].find("refused the credentials") != std::string::npos &&
                  log.errors[0].find("password") != std::string::npos,
              "error: %s", log.errors[0].c_str());

  log = run_pipeline(
      src + "posemeta auth-failure=warning undelivered=warning flush-timeout=200 location=" +
          location(broker.port(), "auth/poses", "camera:wrong") + " ! fakesink",
      20);
  fail_unless(log.eos && log.errors.empty(), "auth-failure=warning must reach EOS:\n%s",
              joined(log.errors).c_str());
  bool refused = false;
  for (const auto &w : log.warnings)
    refused |= w.find("refused the credentials") != std::string::npos;
  fail_unless(refused, "warnings:\n%s", joined(log.warnings).c_str());
}
GST_END_TEST;

// Nothing listens on the port: 2000 frames at full speed still pass at once
// (the queue drops the oldest, with one warning), and a live 1 s stream ends on
// time; EOS waits only flush-timeout.
GST_START_TEST(test_unreachable_never_blocks) {
  const int port = free_port();
  BusLog log = run_pipeline(
      "videotestsrc num-buffers=2000 ! video/x-raw,width=16,height=16 ! "
      "posemeta max-queued=50 flush-timeout=200 undelivered=warning location=" +
          location(port, "nowhere/poses") + " ! fakesink",
      20);
  fail_unless(log.eos && log.errors.empty(), "errors:\n%s", joined(log.errors).c_str());
  fail_unless(log.seconds < 3.0, "2000 frames took %.2f s", log.seconds);
  bool unreachable = false, dropped = false;
  for (const auto &w : log.warnings) {
    unreachable |= w.find("unreachable") != std::string::npos;
    dropped |= w.find("dropped") != std::string::npos;
  }
  fail_unless(unreachable && dropped, "warnings:\n%s", joined(log.warnings).c_str());

  log = run_pipeline(
      "videotestsrc is-live=true num-buffers=50 ! "
      "video/x-raw,width=16,height=16,framerate=50/1 ! posemeta flush-timeout=200 "
      "undelivered=warning location=" +
          location(port, "nowhere/poses") + " ! fakesink",
      20);
  fail_unless(log.eos && log.errors.empty());
  fail_unless(log.seconds < 2.5, "a 1 s live stream took %.2f s", log.seconds);
}
GST_END_TEST;

// A broker that stops answering (SIGSTOP: the connection stays open, nothing
// is acknowledged) is a slow broker at its worst: 3000 frames still pass at
// full speed, the queue drops the oldest, EOS waits flush-timeout only.
GST_START_TEST(test_stalled_broker_never_blocks) {
  PoseTestTempDir dir;
  Broker broker(dir, "allow_anonymous true\n");
  broker.signal(SIGSTOP);
  const BusLog log = run_pipeline(
      "videotestsrc num-buffers=3000 ! video/x-raw,width=16,height=16 ! "
      "posemeta max-queued=100 flush-timeout=300 undelivered=warning location=" +
          location(broker.port(), "stalled/poses") + " ! fakesink",
      20);
  broker.signal(SIGCONT);
  fail_unless(log.eos && log.errors.empty(), "errors:\n%s", joined(log.errors).c_str());
  fail_unless(log.seconds < 3.0, "3000 frames took %.2f s", log.seconds);
  bool dropped = false, undelivered = false;
  for (const auto &w : log.warnings) {
    dropped |= w.find("dropped") != std::string::npos;
    undelivered |= w.find("not delivered") != std::string::npos;
  }
  fail_unless(dropped && undelivered, "warnings:\n%s", joined(log.warnings).c_str());
}
GST_END_TEST;

// 10,000 frames as fast as videotestsrc makes them, QoS 1, a queue big
// enough: every frame arrives, in order.
GST_START_TEST(test_ten_thousand_frames) {
  PoseTestTempDir dir;
  Broker broker(dir, "allow_anonymous true\n");
  Subscriber sub(broker.port(), "bulk/poses");
  constexpr int kFrames = 10000;
  const BusLog log = run_pipeline(
      "videotestsrc num-buffers=10000 ! video/x-raw,width=16,height=16 ! "
      "posemeta qos=1 max-queued=20000 flush-timeout=30000 location=" +
          location(broker.port(), "bulk/poses") + " ! fakesink",
      60);
  fail_unless(log.eos && log.errors.empty() && log.warnings.empty(), "errors/warnings:\n%s%s",
              joined(log.errors).c_str(), joined(log.warnings).c_str());
  const auto msgs = sub.wait_for(kFrames, 20);
  fail_unless_equals_int(msgs.size(), kFrames);
  for (int i = 0; i < kFrames; ++i)
    fail_unless(frame_of(msgs[i].payload) == i, "message %d is frame %" G_GINT64_FORMAT, i,
                frame_of(msgs[i].payload));
  GST_INFO("10000 frames published and received in %.2f s", log.seconds);
}
GST_END_TEST;

// QoS 2 at full speed against mosquitto's default limits (20 messages in
// flight; mosquitto 2.0 acknowledges but drops incoming QoS 2 beyond them):
// every frame reaches the subscriber.
GST_START_TEST(test_qos2_default_broker) {
  PoseTestTempDir dir;
  Broker broker(dir, "allow_anonymous true\n");
  Subscriber sub(broker.port(), "qos2/poses");
  constexpr int kFrames = 2000;
  const BusLog log = run_pipeline(
      "videotestsrc num-buffers=2000 ! video/x-raw,width=16,height=16 ! "
      "posemeta qos=2 max-queued=5000 flush-timeout=30000 location=" +
          location(broker.port(), "qos2/poses") + " ! fakesink",
      60);
  fail_unless(log.eos && log.errors.empty() && log.warnings.empty(), "errors/warnings:\n%s%s",
              joined(log.errors).c_str(), joined(log.warnings).c_str());
  const auto msgs = sub.wait_for(kFrames, 20);
  fail_unless_equals_int(msgs.size(), kFrames);
  for (int i = 0; i < kFrames; ++i) fail_unless_equals_int(frame_of(msgs[i].payload), i);
}
GST_END_TEST;

// A location that cannot be a broker URL is an error at start-up.
GST_START_TEST(test_bad_location) {
  for (const char *loc : {"mqtt://127.0.0.1:99999/t", "mqtt://127.0.0.1:1883", "mqtt://host/a/+/b",
                          "mqtt://127.0.0.1:%201883/t", "mqtt://127.0.0.1:+1883/t"}) {
    const BusLog log = run_pipeline(
        std::string("videotestsrc num-buffers=1 ! posemeta location=") + loc + " ! fakesink", 10);
    fail_unless(log.errors.size() == 1, "%s: errors:\n%s", loc, joined(log.errors).c_str());
  }
}
GST_END_TEST;

// A run whose messages the broker never acknowledged fails (issue 23 item 5:
// it exited 0 with a warning and the data was lost): an error by default, a
// warning with undelivered=warning. Nothing listens on the port.
GST_START_TEST(test_undelivered_fails_the_run) {
  const int port = free_port();
  const std::string src = "videotestsrc num-buffers=4 ! video/x-raw,width=16,height=16 ! ";
  BusLog log = run_pipeline(
      src + "posemeta flush-timeout=200 location=" + location(port, "lost/poses") + " ! fakesink",
      20);
  fail_unless(log.errors.size() == 1, "errors:\n%s", joined(log.errors).c_str());
  fail_unless(
      log.errors[0].find("4 MQTT messages not delivered to 127.0.0.1:" + std::to_string(port) +
                         " within flush-timeout=200 ms") != std::string::npos,
      "%s", log.errors[0].c_str());
  log = run_pipeline(src + "posemeta flush-timeout=200 undelivered=warning location=" +
                         location(port, "lost/poses") + " ! fakesink",
                     20);
  fail_unless(log.eos && log.errors.empty(), "errors:\n%s", joined(log.errors).c_str());
  bool undelivered = false;
  for (const auto &w : log.warnings)
    undelivered |= w.find("4 MQTT messages not delivered") != std::string::npos;
  fail_unless(undelivered, "warnings:\n%s", joined(log.warnings).c_str());
}
GST_END_TEST;

// Settings libmosquitto refuses are refused at start with a message naming
// them (issue 26): topics with a control character or a non-character, from
// location or from source, a client id over MQTT's length, and TLS files that
// are garbage, empty, a folder or a FIFO. Before, the pipeline ran and every
// message was dropped, or the TLS set-up failed at each connection.
namespace {

// The one error of starting videotestsrc ! posemeta ! fakesink with these
// string properties, set with g_object_set (any byte, no launch-line quoting).
std::string start_error(const std::vector<std::pair<std::string, std::string>> &props) {
  GstElement *pipe =
      gst_parse_launch("videotestsrc num-buffers=1 ! posemeta name=m ! fakesink", nullptr);
  fail_unless(pipe != nullptr);
  GstElement *m = gst_bin_get_by_name(GST_BIN(pipe), "m");
  for (const auto &[name, value] : props) g_object_set(m, name.c_str(), value.c_str(), nullptr);
  gst_object_unref(m);
  // Refused in start(): the state change fails at once, with the error posted.
  fail_unless(gst_element_set_state(pipe, GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE);
  GstBus *bus = gst_element_get_bus(pipe);
  std::string text;
  int errors = 0;
  while (GstMessage *msg = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR)) {
    GError *e = nullptr;
    gchar *dbg = nullptr;
    gst_message_parse_error(msg, &e, &dbg);
    if (errors++ == 0) text = e->message;
    g_error_free(e);
    g_free(dbg);
    gst_message_unref(msg);
  }
  fail_unless_equals_int(errors, 1);
  gst_object_unref(bus);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(pipe);
  return text;
}

}  // namespace

// Settings libmosquitto refuses are refused at start with a message naming
// them (issue 26): topics with a control character or a non-character, from
// location or from source, a client id over MQTT's length, and TLS files that
// are garbage, empty, a folder or a FIFO. Before, the pipeline ran and every
// message was dropped, or the TLS set-up failed at each connection.
GST_START_TEST(test_refused_settings_at_start) {
  PoseTestTempDir dir;
  const std::string to = "mqtt://127.0.0.1:" + std::to_string(free_port()) + "/";
  // Control characters (C0, DEL, C1), non-characters (U+FFFE, U+10FFFF), a
  // surrogate and bytes that are not UTF-8.
  for (const char *level :
       {"\x01", "\x1f", "\x7f", "\xc2\x80", "\xc2\x9f", "\xef\xbf\xbe", "\xef\xb7\x90",
        "\xf4\x8f\xbf\xbf", "\xed\xa0\x80", "\xff", "\xc0\xaf"}) {
    const std::string e = start_error({{"location", to + "a/" + level + "/b"}});
    fail_unless(e.find("is not valid MQTT UTF-8") != std::string::npos, "%s", e.c_str());
  }
  const std::string from_source =
      start_error({{"source", "cam\x01"}, {"location", to + "x/{source}/poses"}});
  fail_unless(from_source.find("x/cam\\x01/poses") != std::string::npos, "%s", from_source.c_str());
  const std::string long_id =
      start_error({{"client-id", std::string(70000, 'c')}, {"location", to + "t"}});
  fail_unless(long_id.find("client-id is 70000 bytes long") != std::string::npos, "%s",
              long_id.c_str());
  write_file(dir.file("garbage.pem"), "not a certificate\n");
  write_file(dir.file("empty.pem"), "");
  const std::string fifo = dir.file("fifo.pem");
  fail_unless(mkfifo(fifo.c_str(), 0600) == 0);
  for (const std::string &ca : {dir.file("garbage.pem"), dir.file("empty.pem")}) {
    const std::string e = start_error({{"tls-ca-file", ca}, {"location", to + "t"}});
    fail_unless(e.find("holds no CA certificate OpenSSL can load") != std::string::npos, "%s",
                e.c_str());
  }
  std::string e = start_error({{"tls-ca-file", dir.file("")}, {"location", to + "t"}});
  fail_unless(e.find("is a directory, not a regular file") != std::string::npos, "%s", e.c_str());
  e = start_error({{"tls-ca-file", fifo}, {"location", to + "t"}});
  fail_unless(e.find("is a FIFO (named pipe)") != std::string::npos, "%s", e.c_str());
  e = start_error({{"tls-cert-file", dir.file("garbage.pem")},
                   {"tls-key-file", dir.file("garbage.pem")},
                   {"location", to + "t"}});
  fail_unless(e.find("tls-cert-file") != std::string::npos &&
                  e.find("holds no certificate OpenSSL can load") != std::string::npos,
              "%s", e.c_str());
}
GST_END_TEST;

static Suite *mqtt_suite(void) {
  Suite *s = suite_create("posemeta-mqtt");
  TCase *tc = tcase_create("broker");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, test_bad_location);
  tcase_add_test(tc, test_undelivered_fails_the_run);
  tcase_add_test(tc, test_refused_settings_at_start);
  tcase_add_test(tc, test_in_order_with_content);
  tcase_add_test(tc, test_unreachable_never_blocks);
  tcase_add_test(tc, test_stalled_broker_never_blocks);
  tcase_add_test(tc, test_wrong_password);
  tcase_add_test(tc, test_tls_ca_verified);
  tcase_add_test(tc, test_qos1_survives_broker_restart);
  tcase_add_test(tc, test_broker_down_at_start);
  tcase_add_test(tc, test_ten_thousand_frames);
  tcase_add_test(tc, test_qos2_default_broker);
  suite_add_tcase(s, tc);
  return s;
}

int main(int argc, char **argv) {
  if (!have_tools()) {
    g_print("skipping: mosquitto, mosquitto_passwd or openssl not installed\n");
    return 77;
  }
  gst_check_init(&argc, &argv);
  mosquitto_lib_init();
  Suite *s = mqtt_suite();
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  const int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  for (GPid pid : running_brokers()) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  mosquitto_lib_cleanup();
  return failed == 0 ? 0 : 1;
}
