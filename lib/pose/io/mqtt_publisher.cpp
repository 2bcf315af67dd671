// The publisher's network thread drives libmosquitto itself (connect_async +
// mosquitto_loop) instead of mosquitto_loop_start, so that one thread owns the
// client: it hands queued messages over, reads acknowledgements, and on any
// failure destroys the client and starts a fresh one after a backoff. Messages
// sent but not acknowledged go back to the front of the queue then, so with
// QoS 1/2 nothing is lost while the queue holds (a message the broker got but
// whose PUBACK was lost comes twice: MQTT's "at least once").
#include "pose/io/mqtt_publisher.h"

#include "pose/io/regular_file.h"

#include <mosquitto.h>
#include <openssl/err.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <vector>

namespace pose::mqtt {

namespace {

std::once_flag lib_init_once;

// %XX decoding for the user and password of a URL.
bool percent_decode(const std::string &in, std::string *out) {
  out->clear();
  for (size_t i = 0; i < in.size(); ++i) {
    if (in[i] != '%') {
      out->push_back(in[i]);
      continue;
    }
    if (i + 2 >= in.size() || !std::isxdigit(static_cast<unsigned char>(in[i + 1])) ||
        !std::isxdigit(static_cast<unsigned char>(in[i + 2])))
      return false;
    out->push_back(static_cast<char>(std::stoi(in.substr(i + 1, 2), nullptr, 16)));
    i += 2;
  }
  return true;
}

// OpenSSL's most recent error, as a phrase ("no certificate or crl found").
std::string openssl_reason() {
  const unsigned long e = ERR_peek_last_error();
  const char *reason = e ? ERR_reason_error_string(e) : nullptr;
  std::string out = reason ? reason : "unknown reason";
  ERR_clear_error();
  return out;
}

// An encrypted key would make OpenSSL ask for its passphrase on the terminal
// (and wait there); refusing here makes it a clear error instead.
int no_passphrase(char *, int, int, void *) { return 0; }

// Loads the TLS files with OpenSSL, the library libmosquitto hands them to
// when it connects, exactly as it will (CA file into the verify store, the
// certificate as a chain, the key as PEM, the key against the certificate), so
// what would fail only at the first connection, over and over, fails at start.
// libmosquitto's own mosquitto_tls_set() only checks that the files open.
bool check_tls_material(const Config &c, std::string *error) {
  for (const auto &[property, path] :
       {std::pair<const char *, const std::string &>{"tls-ca-file", c.ca_file},
        {"tls-cert-file", c.cert_file},
        {"tls-key-file", c.key_file}}) {
    std::string why;
    if (!path.empty() && !check_regular_file(path, &why)) {
      *error = std::string(property) + ": " + why;
      return false;
    }
  }
  if (c.ca_file.empty() && c.cert_file.empty()) return true;
  SSL_CTX *ctx = SSL_CTX_new(TLS_client_method());
  if (!ctx) {
    *error = "OpenSSL cannot make a TLS context: " + openssl_reason();
    return false;
  }
  SSL_CTX_set_default_passwd_cb(ctx, &no_passphrase);
  bool ok = true;
  if (!c.ca_file.empty() && SSL_CTX_load_verify_locations(ctx, c.ca_file.c_str(), nullptr) != 1) {
    *error = "tls-ca-file \"" + c.ca_file + "\" holds no CA certificate OpenSSL can load (" +
             openssl_reason() +
             "): give the PEM file of the CA that signed the broker's certificate";
    ok = false;
  }
  if (ok && !c.cert_file.empty() &&
      SSL_CTX_use_certificate_chain_file(ctx, c.cert_file.c_str()) != 1) {
    *error = "tls-cert-file \"" + c.cert_file + "\" holds no certificate OpenSSL can load (" +
             openssl_reason() + "): give the client certificate as PEM";
    ok = false;
  }
  if (ok && !c.key_file.empty() &&
      SSL_CTX_use_PrivateKey_file(ctx, c.key_file.c_str(), SSL_FILETYPE_PEM) != 1) {
    // OpenSSL checks the key against the loaded certificate here already.
    if (ERR_GET_REASON(ERR_peek_last_error()) == X509_R_KEY_VALUES_MISMATCH)
      *error = "tls-key-file \"" + c.key_file + "\" is not the key of tls-cert-file \"" +
               c.cert_file + "\" (" + openssl_reason() + ")";
    else
      *error = "tls-key-file \"" + c.key_file + "\" holds no private key OpenSSL can load (" +
               openssl_reason() + "): give the certificate's key as unencrypted PEM";
    ok = false;
  }
  if (ok && !c.cert_file.empty() && !c.key_file.empty() && SSL_CTX_check_private_key(ctx) != 1) {
    *error = "tls-key-file \"" + c.key_file + "\" is not the key of tls-cert-file \"" +
             c.cert_file + "\" (" + openssl_reason() + ")";
    ok = false;
  }
  SSL_CTX_free(ctx);
  return ok;
}

std::string describe(int rc) {
  if (rc == MOSQ_ERR_ERRNO) return std::strerror(errno);
  return mosquitto_strerror(rc);
}

}  // namespace

bool is_mqtt_location(const std::string &location) {
  return location.rfind("mqtt://", 0) == 0 || location.rfind("mqtts://", 0) == 0;
}

bool parse_url(const std::string &location, Url *url, std::string *error) {
  Url u;
  std::string rest;
  if (location.rfind("mqtt://", 0) == 0) {
    rest = location.substr(7);
  } else if (location.rfind("mqtts://", 0) == 0) {
    rest = location.substr(8);
    u.tls = true;
    u.port = 8883;
  } else {
    *error = "\"" + location + "\" does not start with mqtt:// or mqtts://";
    return false;
  }
  const size_t slash = rest.find('/');
  if (slash == std::string::npos || slash + 1 >= rest.size()) {
    *error = "\"" + location + "\" has no topic: write mqtt://host[:port]/topic";
    return false;
  }
  u.topic = rest.substr(slash + 1);
  std::string authority = rest.substr(0, slash);
  const size_t at = authority.rfind('@');
  if (at != std::string::npos) {
    const std::string userinfo = authority.substr(0, at);
    authority = authority.substr(at + 1);
    const size_t colon = userinfo.find(':');
    const std::string user = userinfo.substr(0, colon);
    if (!percent_decode(user, &u.user) || u.user.empty()) {
      *error = "\"" + location + "\": bad or empty user name before '@'";
      return false;
    }
    if (colon != std::string::npos) {
      u.has_password = true;
      if (!percent_decode(userinfo.substr(colon + 1), &u.password)) {
        *error = "\"" + location + "\": bad %-escape in the password";
        return false;
      }
    }
  }
  // host, host:port, [v6]:port
  std::string host = authority, port;
  if (!authority.empty() && authority[0] == '[') {
    const size_t close = authority.find(']');
    if (close == std::string::npos) {
      *error = "\"" + location + "\": unclosed '[' in the host";
      return false;
    }
    host = authority.substr(1, close - 1);
    if (close + 1 < authority.size()) {
      if (authority[close + 1] != ':') {
        *error = "\"" + location + "\": expected ':port' after ']'";
        return false;
      }
      port = authority.substr(close + 2);
    }
  } else if (const size_t colon = authority.rfind(':'); colon != std::string::npos) {
    host = authority.substr(0, colon);
    port = authority.substr(colon + 1);
  }
  if (host.empty()) {
    *error = "\"" + location + "\" has no host name";
    return false;
  }
  u.host = host;
  if (!port.empty() || authority.back() == ':') {
    // Digits only: strtol alone would take " 1883" or "+1883".
    const bool digits =
        !port.empty() && port.size() <= 5 &&
        std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; });
    const long p = digits ? std::strtol(port.c_str(), nullptr, 10) : 0;
    if (!digits || p < 1 || p > 65535) {
      *error = "\"" + location + "\": port \"" + port + "\" is not a number in 1..65535";
      return false;
    }
    u.port = static_cast<int>(p);
  }
  *url = u;
  return true;
}

std::string expand_topic(const std::string &topic, const std::string &source) {
  std::string safe = source;
  for (char &c : safe)
    if (c == '/' || c == '+' || c == '#') c = '_';
  std::string out;
  const std::string key = "{source}";
  size_t pos = 0;
  for (size_t hit; (hit = topic.find(key, pos)) != std::string::npos; pos = hit + key.size())
    out += topic.substr(pos, hit - pos) + safe;
  return out + topic.substr(pos);
}

Publisher::Publisher(Config config, EventCallback on_event)
    : config_(std::move(config)), on_event_(std::move(on_event)) {}

Publisher::~Publisher() { stop(); }

bool Publisher::start(std::string *error) {
  std::call_once(lib_init_once, [] { mosquitto_lib_init(); });
  if (config_.qos < 0 || config_.qos > 2) {
    *error = "QoS " + std::to_string(config_.qos) + " is not 0, 1 or 2";
    return false;
  }
  if (config_.cert_file.empty() != config_.key_file.empty()) {
    *error = "a TLS client certificate needs both tls-cert-file and tls-key-file";
    return false;
  }
  if (!check_tls_material(config_, error)) return false;
  if (!check_topic(config_.url.topic, error)) return false;
  if (!check_client_id(config_.client_id, error)) return false;
  // A client made once here catches option errors (bad TLS files) at start-up;
  // the network thread makes its own.
  mosquitto *probe = create_client(error);
  if (!probe) return false;
  mosquitto_destroy(probe);
  {
    std::lock_guard<std::mutex> guard(lock_);
    stopping_ = false;
  }
  backoff_ = config_.reconnect_min;
  thread_ = std::thread(&Publisher::run, this);
  return true;
}

namespace {

// A string for a message: control characters as \xNN, at most 80 bytes.
std::string printable(const std::string &s) {
  std::string out;
  for (size_t i = 0; i < s.size() && i < 80; ++i) {
    const auto u = static_cast<unsigned char>(s[i]);
    if (u < 0x20 || u == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    } else {
      out += s[i];
    }
  }
  if (s.size() > 80) out += "... (" + std::to_string(s.size()) + " bytes)";
  return out;
}

}  // namespace

bool Publisher::check_topic(const std::string &topic, std::string *error) {
  // The checks mosquitto_publish() makes (MQTT 3.1.1 section 4.7 and 1.5.3),
  // with libmosquitto's own functions: a topic they refuse would make every
  // message count as dropped.
  const std::string shown = "\"" + printable(topic) + "\"";
  if (topic.empty()) {
    *error = "the MQTT topic is empty";
    return false;
  }
  if (topic.size() > 65535) {
    *error = "the MQTT topic is " + std::to_string(topic.size()) +
             " bytes long; MQTT allows at most 65535";
    return false;
  }
  if (mosquitto_validate_utf8(topic.c_str(), static_cast<int>(topic.size())) != MOSQ_ERR_SUCCESS) {
    *error = "MQTT topic " + shown +
             " is not valid MQTT UTF-8: it holds a byte sequence that is not UTF-8, a NUL, a "
             "control character (U+0001..U+001F, U+007F..U+009F) or a Unicode non-character "
             "(U+FFFE, U+FFFF, ...), which MQTT forbids";
    return false;
  }
  if (mosquitto_pub_topic_check2(topic.c_str(), topic.size()) != MOSQ_ERR_SUCCESS) {
    *error = "MQTT topic " + shown + " holds '+' or '#', which only subscriptions may use";
    return false;
  }
  return true;
}

bool Publisher::check_client_id(const std::string &client_id, std::string *error) {
  if (client_id.empty()) return true;  // libmosquitto makes a random one
  if (client_id.size() > 65535) {
    *error = "client-id is " + std::to_string(client_id.size()) +
             " bytes long; MQTT allows at most 65535 (brokers often only 23)";
    return false;
  }
  if (mosquitto_validate_utf8(client_id.c_str(), static_cast<int>(client_id.size())) !=
      MOSQ_ERR_SUCCESS) {
    *error = "client-id \"" + printable(client_id) +
             "\" is not valid MQTT UTF-8 (no control characters or non-characters)";
    return false;
  }
  return true;
}

mosquitto *Publisher::create_client(std::string *error) {
  mosquitto *mosq =
      mosquitto_new(config_.client_id.empty() ? nullptr : config_.client_id.c_str(), true, this);
  if (!mosq) {
    *error = std::string("cannot create an MQTT client: ") + std::strerror(errno);
    return nullptr;
  }
  mosquitto_int_option(mosq, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
  int rc = MOSQ_ERR_SUCCESS;
  const Url &u = config_.url;
  if (!u.user.empty())
    rc = mosquitto_username_pw_set(mosq, u.user.c_str(),
                                   u.has_password ? u.password.c_str() : nullptr);
  if (rc == MOSQ_ERR_SUCCESS && !config_.will_topic.empty())
    rc = mosquitto_will_set(mosq, config_.will_topic.c_str(),
                            static_cast<int>(config_.will_payload.size()),
                            config_.will_payload.data(), config_.qos, config_.will_retain);
  const bool tls = u.tls || !config_.ca_file.empty() || !config_.cert_file.empty();
  if (rc == MOSQ_ERR_SUCCESS && tls) {
    // No CA file: the system's certificates verify the broker.
    rc = mosquitto_tls_set(mosq, config_.ca_file.empty() ? nullptr : config_.ca_file.c_str(),
                           config_.ca_file.empty() ? "/etc/ssl/certs" : nullptr,
                           config_.cert_file.empty() ? nullptr : config_.cert_file.c_str(),
                           config_.key_file.empty() ? nullptr : config_.key_file.c_str(), nullptr);
    if (rc != MOSQ_ERR_SUCCESS) {
      *error = "TLS set-up failed (" + describe(rc) +
               "): check tls-ca-file, tls-cert-file and tls-key-file (PEM files, key matching the "
               "certificate)";
      mosquitto_destroy(mosq);
      return nullptr;
    }
  }
  if (rc == MOSQ_ERR_SUCCESS)
    rc = mosquitto_max_inflight_messages_set(mosq, static_cast<unsigned>(config_.max_in_flight));
  if (rc != MOSQ_ERR_SUCCESS) {
    *error = "MQTT client set-up failed: " + describe(rc);
    mosquitto_destroy(mosq);
    return nullptr;
  }
  mosquitto_connect_callback_set(mosq, &Publisher::on_connect_cb);
  mosquitto_publish_callback_set(mosq, &Publisher::on_publish_cb);
  return mosq;
}

void Publisher::report(Event e, const std::string &detail) {
  if (on_event_) on_event_(e, detail);
}

bool Publisher::wait_backoff(std::chrono::milliseconds delay) {
  std::unique_lock<std::mutex> lk(lock_);
  changed_.wait_for(lk, delay, [this] { return stopping_ || fatal_; });
  return !(stopping_ || fatal_);
}

void Publisher::on_connect_cb(mosquitto *, void *obj, int rc) {
  auto *self = static_cast<Publisher *>(obj);
  if (rc == 0) {
    {
      std::lock_guard<std::mutex> guard(self->lock_);
      self->connected_ = true;
      if (self->ever_connected_) ++self->stats_.reconnects;
      self->ever_connected_ = true;
      self->outage_reported_ = false;
      self->drop_reported_ = false;
    }
    self->backoff_ = self->config_.reconnect_min;
    self->changed_.notify_all();
    self->report(Event::Connected,
                 self->config_.url.host + ":" + std::to_string(self->config_.url.port));
    return;
  }
  // MQTT 3.1.1 CONNACK codes 4 (bad user name or password) and 5 (not
  // authorised) are credentials; the others are treated as connection failures.
  const std::string why = mosquitto_connack_string(rc);
  if (rc == 4 || rc == 5) {
    bool first;
    {
      std::lock_guard<std::mutex> guard(self->lock_);
      first = !self->auth_reported_;
      self->auth_reported_ = true;
      self->outage_reported_ = true;  // no second warning for the same outage
    }
    // Reported before failed() turns true, so the caller's own error (a flow
    // error once publish() refuses) comes after this one.
    if (first) self->report(Event::AuthFailed, why);
    if (self->config_.auth_failure == AuthFailure::Fatal) {
      std::lock_guard<std::mutex> guard(self->lock_);
      self->fatal_ = true;
    }
    self->changed_.notify_all();
  } else {
    self->refusal_ = why;
  }
}

void Publisher::on_publish_cb(mosquitto *, void *obj, int mid) {
  auto *self = static_cast<Publisher *>(obj);
  {
    std::lock_guard<std::mutex> guard(self->lock_);
    auto it = self->in_flight_.find(mid);
    if (it == self->in_flight_.end()) return;  // QoS 0: counted when handed over
    self->in_flight_.erase(it);
    ++self->stats_.delivered;
  }
  self->changed_.notify_all();
}

void Publisher::hand_over(mosquitto *mosq) {
  std::unique_lock<std::mutex> lk(lock_);
  while (connected_ && !queue_.empty() &&
         (config_.qos == 0 || in_flight_.size() < config_.max_in_flight)) {
    Message m = std::move(queue_.front());
    queue_.pop_front();
    changed_.notify_all();  // room for a publish() waiting with FullPolicy::Block
    // Unlocked: with QoS 0 libmosquitto may call on_publish from inside.
    lk.unlock();
    int mid = 0;
    const int rc =
        mosquitto_publish(mosq, &mid, m.topic.c_str(), static_cast<int>(m.payload.size()),
                          m.payload.data(), config_.qos, config_.retain);
    lk.lock();
    if (rc == MOSQ_ERR_SUCCESS) {
      if (config_.qos == 0)
        ++stats_.delivered;
      else
        in_flight_.emplace(mid, std::move(m));
    } else if (rc == MOSQ_ERR_PAYLOAD_SIZE || rc == MOSQ_ERR_INVAL ||
               rc == MOSQ_ERR_MALFORMED_UTF8) {
      ++stats_.dropped;  // can never be sent
    } else {
      queue_.push_front(std::move(m));  // connection trouble: mosquitto_loop() reports it
      break;
    }
  }
}

void Publisher::requeue_in_flight() {
  std::lock_guard<std::mutex> guard(lock_);
  connected_ = false;
  std::vector<Message> back;
  for (auto &kv : in_flight_) back.push_back(std::move(kv.second));
  in_flight_.clear();
  std::sort(back.begin(), back.end(),
            [](const Message &a, const Message &b) { return a.seq < b.seq; });
  for (auto it = back.rbegin(); it != back.rend(); ++it) queue_.push_front(std::move(*it));
}

void Publisher::run() {
  const Url &u = config_.url;
  for (;;) {
    {
      std::lock_guard<std::mutex> guard(lock_);
      if (stopping_ || fatal_) break;
    }
    std::string error;
    mosquitto *mosq = create_client(&error);
    int rc = MOSQ_ERR_SUCCESS;
    refusal_.clear();
    if (mosq) {
      // Asynchronous: the TCP (and TLS) connection completes inside
      // mosquitto_loop(), so a host that never answers costs no blocking call
      // and stop() is always prompt.
      rc = mosquitto_connect_async(mosq, u.host.c_str(), u.port, config_.keep_alive_s);
      bool stop = false;
      while (rc == MOSQ_ERR_SUCCESS) {
        {
          std::lock_guard<std::mutex> guard(lock_);
          stop = stopping_ || fatal_;
        }
        if (stop) break;
        hand_over(mosq);
        // 10 ms: the longest a newly queued message waits while nothing else
        // (an acknowledgement) wakes the loop.
        rc = mosquitto_loop(mosq, 10, 1);
      }
      if (stop) {
        bool connected;
        {
          std::lock_guard<std::mutex> guard(lock_);
          connected = connected_;
        }
        if (connected && mosquitto_disconnect(mosq) == MOSQ_ERR_SUCCESS)
          for (int i = 0; i < 20 && mosquitto_loop(mosq, 10, 1) == MOSQ_ERR_SUCCESS; ++i) {
          }
        mosquitto_destroy(mosq);
        break;
      }
      error = !refusal_.empty() ? "broker refused the connection: " + refusal_ : describe(rc);
      if (rc == MOSQ_ERR_TLS)
        error +=
            " (check that tls-ca-file signed the broker's certificate and that the "
            "certificate names the host in location)";
      else if (rc == MOSQ_ERR_EAI)
        error += " (the host name does not resolve)";
      mosquitto_destroy(mosq);
    }
    bool was_connected, first, fatal;
    {
      std::lock_guard<std::mutex> guard(lock_);
      was_connected = connected_;
      first = !outage_reported_;
      outage_reported_ = true;
      fatal = fatal_;
    }
    requeue_in_flight();
    changed_.notify_all();
    if (fatal) break;
    if (first)
      report(Event::ConnectionFailed,
             (was_connected ? "lost the connection to " : "cannot connect to ") + u.host + ":" +
                 std::to_string(u.port) + ": " + error);
    if (!wait_backoff(backoff_)) break;
    backoff_ = std::min(backoff_ * 2, config_.reconnect_max);
  }
  std::lock_guard<std::mutex> guard(lock_);
  connected_ = false;
  changed_.notify_all();
}

bool Publisher::publish(const std::string &topic, std::string payload) {
  bool report_drop = false;
  {
    std::unique_lock<std::mutex> lk(lock_);
    auto refused = [this] { return stopping_ || fatal_ || cancelled_; };
    if (refused()) return false;
    if (queue_.size() >= config_.max_queued) {
      if (config_.full_policy == FullPolicy::Block) {
        changed_.wait(lk, [&] { return refused() || queue_.size() < config_.max_queued; });
        if (refused()) return false;
      } else {
        while (queue_.size() >= config_.max_queued && !queue_.empty()) {
          queue_.pop_front();
          ++stats_.dropped;
        }
        report_drop = !drop_reported_;
        drop_reported_ = true;
      }
    }
    queue_.push_back(Message{next_seq_++, topic, std::move(payload)});
    ++stats_.queued;
  }
  if (report_drop)
    report(Event::Dropped, "the queue of " + std::to_string(config_.max_queued) +
                               " messages is full: dropping the oldest (raise max-queued, or use "
                               "queue-full=block to wait)");
  return true;
}

bool Publisher::flush(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lk(lock_);
  changed_.wait_for(lk, timeout, [this] {
    return (queue_.empty() && in_flight_.empty()) || fatal_ || !thread_.joinable();
  });
  return queue_.empty() && in_flight_.empty();
}

void Publisher::set_cancelled(bool cancelled) {
  {
    std::lock_guard<std::mutex> guard(lock_);
    cancelled_ = cancelled;
  }
  changed_.notify_all();
}

void Publisher::stop() {
  {
    std::lock_guard<std::mutex> guard(lock_);
    stopping_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool Publisher::failed() const {
  std::lock_guard<std::mutex> guard(lock_);
  return fatal_;
}

Stats Publisher::stats() const {
  std::lock_guard<std::mutex> guard(lock_);
  return stats_;
}

size_t Publisher::pending() const {
  std::lock_guard<std::mutex> guard(lock_);
  return queue_.size() + in_flight_.size();
}

}  // namespace pose::mqtt
