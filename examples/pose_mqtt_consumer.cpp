// pose_mqtt_consumer: subscribes to the gst-pose/1 messages of every camera
// (topic gst-pose/+/poses by default) and prints the people per camera as they
// arrive, with the delay since the camera's posemeta wrote the message; at the
// end a summary per camera.
//
//   pose_mqtt_consumer [-h HOST] [-p PORT] [-t TOPIC] [-c COUNT] [-w SECONDS] [-q]
//
//   -c  exit after COUNT messages (default: run until interrupted)
//   -w  exit after SECONDS without a message (default: never)
//   -q  print only the summary
//
// Uses libmosquitto and json-glib; only the members of docs/gst-pose-1.schema.json
// are read, unknown ones are ignored (the schema's stability promise).
#include <glib-unix.h>
#include <glib.h>
#include <json-glib/json-glib.h>
#include <mosquitto.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <thread>

namespace {

struct Camera {
  guint64 messages = 0;
  guint64 people = 0;
  gint64 last_frame = -1;
  guint64 out_of_order = 0;
};

struct State {
  std::string topic;
  bool quiet = false;
  std::mutex lock;
  std::map<std::string, Camera> cameras;
  std::atomic<guint64> total{0};
  std::atomic<gint64> last_message_us{0};
};

std::atomic<bool> interrupted{false};

void on_connect(mosquitto *mosq, void *obj, int rc) {
  auto *st = static_cast<State *>(obj);
  if (rc != 0) {
    std::fprintf(stderr, "pose_mqtt_consumer: broker refused the connection: %s\n",
                 mosquitto_connack_string(rc));
    interrupted = true;
    return;
  }
  mosquitto_subscribe(mosq, nullptr, st->topic.c_str(), 1);
}

void on_subscribe(mosquitto *, void *obj, int, int, const int *) {
  std::fprintf(stderr, "pose_mqtt_consumer: subscribed to %s\n",
               static_cast<State *>(obj)->topic.c_str());
}

void on_message(mosquitto *, void *obj, const mosquitto_message *msg) {
  auto *st = static_cast<State *>(obj);
  const std::string payload(static_cast<const char *>(msg->payload),
                            static_cast<size_t>(msg->payloadlen));
  JsonParser *parser = json_parser_new();
  JsonNode *root = json_parser_load_from_data(parser, payload.c_str(), -1, nullptr)
                       ? json_parser_get_root(parser)
                       : nullptr;
  JsonObject *o = root && JSON_NODE_HOLDS_OBJECT(root) ? json_node_get_object(root) : nullptr;
  if (!o ||
      g_strcmp0(json_object_get_string_member_with_default(o, "schema", ""), "gst-pose/1") != 0) {
    std::fprintf(stderr, "pose_mqtt_consumer: %s: not a gst-pose/1 message\n", msg->topic);
    g_object_unref(parser);
    return;
  }
  const std::string source = json_object_get_string_member_with_default(o, "source", msg->topic);
  const gint64 frame = json_object_get_int_member_with_default(o, "frame", -1);
  JsonArray *people = json_object_get_array_member(o, "people");
  const guint n = people ? json_array_get_length(people) : 0;
  // Delay from the camera's wall clock to ours (meaningful with synced clocks).
  double delay_ms = -1;
  if (GDateTime *t = g_date_time_new_from_iso8601(
          json_object_get_string_member_with_default(o, "timestamp", ""), nullptr)) {
    const gint64 us = g_date_time_to_unix(t) * G_USEC_PER_SEC + g_date_time_get_microsecond(t);
    delay_ms = (g_get_real_time() - us) / 1000.0;
    g_date_time_unref(t);
  }
  {
    std::lock_guard<std::mutex> g(st->lock);
    Camera &c = st->cameras[source];
    ++c.messages;
    c.people += n;
    if (frame <= c.last_frame) ++c.out_of_order;
    c.last_frame = frame;
  }
  if (!st->quiet) {
    std::string scores;
    for (guint i = 0; i < n; ++i) {
      JsonObject *p = json_array_get_object_element(people, i);
      char buf[32];
      std::snprintf(buf, sizeof buf, " %.2f",
                    json_object_get_double_member_with_default(p, "score", 0));
      scores += buf;
    }
    std::printf("%-20s frame %6" G_GINT64_FORMAT "  %u %s%s%s  (%.0f ms after the camera)\n",
                source.c_str(), frame, n, n == 1 ? "person" : "people", n ? ", scores" : "",
                scores.c_str(), delay_ms);
    std::fflush(stdout);
  }
  g_object_unref(parser);
  st->last_message_us = g_get_monotonic_time();
  ++st->total;
}

void usage() {
  std::fprintf(
      stderr,
      "usage: pose_mqtt_consumer [-h HOST] [-p PORT] [-t TOPIC] [-c COUNT] [-w SECONDS] [-q]\n");
}

}  // namespace

int main(int argc, char **argv) {
  std::string host = "127.0.0.1";
  int port = 1883;
  guint64 count = 0;
  double idle_s = 0;
  State st;
  st.topic = "gst-pose/+/poses";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "-h" && has_value)
      host = argv[++i];
    else if (a == "-p" && has_value)
      port = std::atoi(argv[++i]);
    else if (a == "-t" && has_value)
      st.topic = argv[++i];
    else if (a == "-c" && has_value)
      count = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "-w" && has_value)
      idle_s = std::atof(argv[++i]);
    else if (a == "-q")
      st.quiet = true;
    else {
      usage();
      return 2;
    }
  }
  mosquitto_lib_init();
  mosquitto *mosq = mosquitto_new(nullptr, true, &st);
  mosquitto_connect_callback_set(mosq, on_connect);
  mosquitto_message_callback_set(mosq, on_message);
  mosquitto_subscribe_callback_set(mosq, on_subscribe);
  // Retries in the background if the broker is not up yet.
  mosquitto_reconnect_delay_set(mosq, 1, 8, true);
  int rc = mosquitto_connect_async(mosq, host.c_str(), port, 60);
  if (rc == MOSQ_ERR_SUCCESS) rc = mosquitto_loop_start(mosq);
  if (rc != MOSQ_ERR_SUCCESS) {
    std::fprintf(stderr, "pose_mqtt_consumer: cannot connect to %s:%d: %s\n", host.c_str(), port,
                 rc == MOSQ_ERR_ERRNO ? g_strerror(errno) : mosquitto_strerror(rc));
    return 1;
  }
  auto stop = [](gpointer) -> gboolean {
    interrupted = true;
    return G_SOURCE_REMOVE;
  };
  g_unix_signal_add(SIGINT, stop, nullptr);
  g_unix_signal_add(SIGTERM, stop, nullptr);
  st.last_message_us = g_get_monotonic_time();
  while (!interrupted && (count == 0 || st.total < count)) {
    g_main_context_iteration(nullptr, FALSE);  // signals
    if (idle_s > 0 && g_get_monotonic_time() - st.last_message_us > idle_s * G_USEC_PER_SEC) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  mosquitto_disconnect(mosq);
  mosquitto_loop_stop(mosq, false);
  mosquitto_destroy(mosq);
  mosquitto_lib_cleanup();

  std::lock_guard<std::mutex> g(st.lock);
  std::printf("summary: %zu cameras, %" G_GUINT64_FORMAT " messages\n", st.cameras.size(),
              static_cast<guint64>(st.total));
  for (const auto &[name, c] : st.cameras)
    std::printf("%s: %" G_GUINT64_FORMAT
                " messages, %.2f people per frame, last frame %" G_GINT64_FORMAT
                ", %" G_GUINT64_FORMAT " out of order\n",
                name.c_str(), c.messages, c.messages ? double(c.people) / c.messages : 0.0,
                c.last_frame, c.out_of_order);
  return 0;
}
