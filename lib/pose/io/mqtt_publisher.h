// MQTT publishing over libmosquitto, off the caller's thread: a bounded queue
// filled by publish() and emptied by one network thread that connects,
// reconnects with backoff and resends what the broker has not acknowledged.
// Plain C++ (no GStreamer, no GLib); gst/gst_posemeta.cpp is its user.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>

struct mosquitto;

namespace pose::mqtt {

// mqtt://[user[:password]@]host[:port]/topic (mqtts:// for TLS, port 8883).
// User and password may be percent-encoded (%40 for '@', %3A for ':').
struct Url {
  bool tls = false;
  std::string user, password;  // empty user: no authentication
  bool has_password = false;
  std::string host;
  int port = 1883;
  std::string topic;
};

// True for locations that name a broker ("mqtt://", "mqtts://").
bool is_mqtt_location(const std::string &location);

// Parses a location; on failure returns false and sets *error to a sentence
// naming what is wrong.
bool parse_url(const std::string &location, Url *url, std::string *error);

// A topic with every "{source}" replaced by source, made safe for a topic level
// ('/', '+', '#' in source become '_'), so "gst-pose/{source}/poses" stays
// three levels and matches "gst-pose/+/poses".
std::string expand_topic(const std::string &topic, const std::string &source);

enum class FullPolicy { DropOldest, Block };
enum class AuthFailure { Fatal, Retry };

struct Config {
  Url url;
  std::string client_id;  // empty: libmosquitto makes a random one
  int keep_alive_s = 60;
  int qos = 1;
  bool retain = false;
  std::string ca_file, cert_file, key_file;  // TLS: CA to verify the broker, client cert/key
  size_t max_queued = 1000;                  // messages waiting to be handed to the library
  FullPolicy full_policy = FullPolicy::DropOldest;
  AuthFailure auth_failure = AuthFailure::Fatal;
  // Reconnect backoff: doubles from min to max after each failed attempt.
  std::chrono::milliseconds reconnect_min{250}, reconnect_max{8000};
  // QoS 1/2 messages sent and awaiting the broker's acknowledgement at once.
  // 20 is mosquitto's max_inflight_messages default; mosquitto 2.0 acknowledges
  // but drops incoming QoS 2 messages beyond it with a larger window
  // (docs/PERFORMANCE.md, "MQTT publishing").
  size_t max_in_flight = 20;
  // Last will: what the broker publishes (at qos, retained when will_retain)
  // when this client goes away without a DISCONNECT (a crash, a lost
  // network); stop() disconnects cleanly, so it is not sent then. Empty
  // will_topic: no will.
  std::string will_topic, will_payload;
  bool will_retain = true;
};

// What the network thread reports (from that thread).
enum class Event {
  Connected,         // CONNACK accepted (also after a reconnect)
  ConnectionFailed,  // attempt failed or connection lost (first of an outage); retrying
  AuthFailed,        // broker refused the credentials (Fatal: no more attempts)
  Dropped,  // the queue was full and the oldest message was dropped (first time per outage)
};
using EventCallback = std::function<void(Event, const std::string &detail)>;

struct Stats {
  uint64_t queued = 0;      // accepted by publish()
  uint64_t delivered = 0;   // acknowledged (QoS 1/2) or written (QoS 0)
  uint64_t dropped = 0;     // dropped because the queue was full
  uint64_t reconnects = 0;  // successful connections after the first
};

class Publisher {
 public:
  Publisher(Config config, EventCallback on_event);
  ~Publisher();  // stop()
  Publisher(const Publisher &) = delete;
  Publisher &operator=(const Publisher &) = delete;

  // Checks the configuration (topic, client id, and the TLS files loaded
  // with OpenSSL as libmosquitto will load them), creates the client and
  // starts the network thread. Never waits for the broker. False with *error
  // on a configuration error.
  bool start(std::string *error);

  // Queues one message. Returns immediately with DropOldest; with Block waits
  // for room. False when stopped, cancelled (set_cancelled) or after a fatal
  // authentication failure.
  bool publish(const std::string &topic, std::string payload);

  // Waits until every queued message is delivered, or timeout. True when all
  // were delivered.
  bool flush(std::chrono::milliseconds timeout);

  // Releases (and, while set, refuses) a publish() waiting for room; for
  // flushing seeks and state changes.
  void set_cancelled(bool cancelled);

  // Stops the network thread (a connected client sends DISCONNECT first).
  // Messages still queued are discarded; call flush() before to deliver them.
  void stop();

  // False with *error when libmosquitto would refuse to publish to topic:
  // empty, over 65535 bytes, not MQTT UTF-8 (mosquitto_validate_utf8: no
  // control characters, no non-characters) or holding '+' or '#'
  // (mosquitto_pub_topic_check2).
  static bool check_topic(const std::string &topic, std::string *error);
  // False with *error for a client id MQTT refuses (over 65535 bytes, not MQTT
  // UTF-8); empty is fine (a random one).
  static bool check_client_id(const std::string &client_id, std::string *error);

  bool failed() const;  // fatal authentication failure
  Stats stats() const;
  size_t pending() const;  // queued + in flight

 private:
  struct Message {
    uint64_t seq;
    std::string topic;
    std::string payload;
  };

  void run();
  mosquitto *create_client(std::string *error);
  void hand_over(mosquitto *mosq);
  void requeue_in_flight();
  void report(Event e, const std::string &detail);
  bool wait_backoff(std::chrono::milliseconds delay);

  static void on_connect_cb(mosquitto *, void *self, int rc);
  static void on_publish_cb(mosquitto *, void *self, int mid);

  Config config_;
  EventCallback on_event_;

  mutable std::mutex lock_;
  std::condition_variable changed_;   // queue, in-flight, connection or stop changed
  std::deque<Message> queue_;         // not yet handed to libmosquitto
  std::map<int, Message> in_flight_;  // by message id, awaiting PUBACK/PUBCOMP
  uint64_t next_seq_ = 0;
  bool connected_ = false;
  bool ever_connected_ = false;
  bool stopping_ = false;
  bool cancelled_ = false;
  bool fatal_ = false;
  bool drop_reported_ = false;
  bool outage_reported_ = false;  // one ConnectionFailed per outage
  bool auth_reported_ = false;
  Stats stats_;
  // Network thread only (it runs the callbacks too).
  std::chrono::milliseconds backoff_{0};
  std::string refusal_;  // CONNACK refusal other than credentials
  std::thread thread_;
};

}  // namespace pose::mqtt
