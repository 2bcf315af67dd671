/* posemeta's MQTT export: properties and the glue to pose::mqtt::Publisher.
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "posemeta_mqtt.h"

#include <chrono>
#include <string>

#include "pose/io/mqtt_publisher.h"

GST_DEBUG_CATEGORY_EXTERN(gst_pose_meta_export_debug);
#define GST_CAT_DEFAULT gst_pose_meta_export_debug

namespace {

// At EOS, how long the broker gets to acknowledge what is queued.
constexpr guint kDefaultFlushTimeoutMs = 5000;

enum {
  MQTT_PROP_QOS,
  MQTT_PROP_RETAIN,
  MQTT_PROP_CLIENT_ID,
  MQTT_PROP_KEEP_ALIVE,
  MQTT_PROP_TLS_CA_FILE,
  MQTT_PROP_TLS_CERT_FILE,
  MQTT_PROP_TLS_KEY_FILE,
  MQTT_PROP_MAX_QUEUED,
  MQTT_PROP_QUEUE_FULL,
  MQTT_PROP_FLUSH_TIMEOUT,
  MQTT_PROP_AUTH_FAILURE,
  MQTT_PROP_UNDELIVERED,
  MQTT_PROP_COUNT,
};
static_assert(MQTT_PROP_COUNT == kPoseMetaMqttPropertyCount, "the header's count");

void set_string(std::string *out, const GValue *value) {
  const gchar *v = g_value_get_string(value);
  *out = v ? v : "";
}

const gchar *or_null(const std::string &s) { return s.empty() ? nullptr : s.c_str(); }

}  // namespace

PoseMetaMqttSettings::PoseMetaMqttSettings() {
  const pose::mqtt::Config core;
  qos = core.qos;
  retain = core.retain;
  keep_alive = core.keep_alive_s;
  max_queued = static_cast<guint>(core.max_queued);
  queue_full = core.full_policy == pose::mqtt::FullPolicy::Block
                   ? GST_POSE_META_QUEUE_FULL_BLOCK
                   : GST_POSE_META_QUEUE_FULL_DROP_OLDEST;
  flush_timeout_ms = kDefaultFlushTimeoutMs;
  auth_failure = core.auth_failure == pose::mqtt::AuthFailure::Fatal
                     ? GST_POSE_META_AUTH_FAILURE_ERROR
                     : GST_POSE_META_AUTH_FAILURE_WARNING;
  // A batch job must not lose data and report success.
  undelivered = GST_POSE_META_UNDELIVERED_ERROR;
}

void posemeta_mqtt_install_properties(GObjectClass *klass, guint first_id, GParamFlags flags) {
  const PoseMetaMqttSettings d;
  g_object_class_install_property(
      klass, first_id + MQTT_PROP_QOS,
      g_param_spec_int("qos", "QoS",
                       "MQTT quality of service: 0 at most once, 1 at least once, 2 "
                       "exactly once",
                       0, 2, d.qos, flags));
  g_object_class_install_property(
      klass, first_id + MQTT_PROP_RETAIN,
      g_param_spec_boolean(
          "retain", "Retain",
          "MQTT retain flag: the broker keeps the last message for new subscribers", d.retain,
          flags));
  g_object_class_install_property(
      klass, first_id + MQTT_PROP_CLIENT_ID,
      g_param_spec_string("client-id", "Client id",
                          "MQTT client id (unique per broker); none: a random one", nullptr,
                          flags));
  // libmosquitto refuses a keep-alive under 5 s; the protocol's field is 16 bits.
  g_object_class_install_property(
      klass, first_id + MQTT_PROP_KEEP_ALIVE,
      g_param_spec_int("keep-alive", "Keep-alive",
                       "MQTT keep-alive in seconds: a silent connection is pinged, a dead one "
                       "detected and reconnected",
                       5, 65535, d.keep_alive, flags));
  g_object_class_install_property(
      klass, first_id + MQTT_PROP_TLS_CA_FILE,
      g_param_spec_string("tls-ca-file", "TLS CA file",
                          "PEM CA certificate(s) that verify the broker; setting it turns TLS on "
                          "(mqtts:// uses the system's CAs without it)",
                          nullptr, flags));
  g_object_class_install_property(
      klass, first_id + MQTT_PROP_TLS_CERT_FILE,
      g_param_spec_string(
          "tls-cert-file", "TLS certificate file",
          "PEM client certificate, for brokers that require one (with tls-key-file)", nullptr,
          flags));
  g_object_class_install_property(
      klass, first_id + MQTT_PROP_TLS_KEY_FILE,
      g_param_spec_string("tls-key-file", "TLS key file",
                          "PEM private key of tls-cert-file (unencrypted)", nullptr, flags));
  g_object_class_install_property(
      klass, first_id + MQTT_PROP_MAX_QUEUED,
      g_param_spec_uint("max-queued", "Max queued",
                        g_intern_string(("MQTT messages waiting for the broker (not counting up "
                                         "to " +
                                         std::to_string(pose::mqtt::Config().max_in_flight) +
                                         " sent and awaiting acknowledgement); beyond it "
                                         "queue-full applies")
                                            .c_str()),
                        1, G_MAXINT, d.max_queued, flags));
  g_object_class_install_property(
      klass, first_id + MQTT_PROP_QUEUE_FULL,
      g_param_spec_enum("queue-full", "Queue full",
                        "When max-queued messages wait: drop the oldest, or block the pipeline",
                        gst_pose_meta_queue_full_get_type(), d.queue_full, flags));
  g_object_class_install_property(
      klass, first_id + MQTT_PROP_FLUSH_TIMEOUT,
      g_param_spec_uint("flush-timeout", "Flush timeout",
                        "At EOS, how long (ms) to wait for the broker to acknowledge every queued "
                        "message before EOS goes on",
                        0, G_MAXUINT, d.flush_timeout_ms, flags));
  g_object_class_install_property(
      klass, first_id + MQTT_PROP_AUTH_FAILURE,
      g_param_spec_enum("auth-failure", "Auth failure",
                        "When the broker refuses user/password: error stops the pipeline, warning "
                        "keeps it running and retries",
                        gst_pose_meta_auth_failure_get_type(), d.auth_failure, flags));
  g_object_class_install_property(
      klass, first_id + MQTT_PROP_UNDELIVERED,
      g_param_spec_enum("undelivered", "Undelivered",
                        "At EOS, messages the broker has not acknowledged within flush-timeout: "
                        "error fails the run, warning only warns and lets EOS go on",
                        gst_pose_meta_undelivered_get_type(), d.undelivered, flags));
  gst_type_mark_as_plugin_api(gst_pose_meta_undelivered_get_type(),
                              static_cast<GstPluginAPIFlags>(0));
  gst_type_mark_as_plugin_api(gst_pose_meta_queue_full_get_type(),
                              static_cast<GstPluginAPIFlags>(0));
  gst_type_mark_as_plugin_api(gst_pose_meta_auth_failure_get_type(),
                              static_cast<GstPluginAPIFlags>(0));
}

bool posemeta_mqtt_set_property(PoseMetaMqttSettings *s, guint index, const GValue *value) {
  switch (index) {
    case MQTT_PROP_QOS:
      s->qos = g_value_get_int(value);
      break;
    case MQTT_PROP_RETAIN:
      s->retain = g_value_get_boolean(value);
      break;
    case MQTT_PROP_CLIENT_ID:
      set_string(&s->client_id, value);
      break;
    case MQTT_PROP_KEEP_ALIVE:
      s->keep_alive = g_value_get_int(value);
      break;
    case MQTT_PROP_TLS_CA_FILE:
      set_string(&s->tls_ca_file, value);
      break;
    case MQTT_PROP_TLS_CERT_FILE:
      set_string(&s->tls_cert_file, value);
      break;
    case MQTT_PROP_TLS_KEY_FILE:
      set_string(&s->tls_key_file, value);
      break;
    case MQTT_PROP_MAX_QUEUED:
      s->max_queued = g_value_get_uint(value);
      break;
    case MQTT_PROP_QUEUE_FULL:
      s->queue_full = static_cast<GstPoseMetaQueueFull>(g_value_get_enum(value));
      break;
    case MQTT_PROP_FLUSH_TIMEOUT:
      s->flush_timeout_ms = g_value_get_uint(value);
      break;
    case MQTT_PROP_AUTH_FAILURE:
      s->auth_failure = static_cast<GstPoseMetaAuthFailure>(g_value_get_enum(value));
      break;
    case MQTT_PROP_UNDELIVERED:
      s->undelivered = static_cast<GstPoseMetaUndelivered>(g_value_get_enum(value));
      break;
    default:
      return false;
  }
  return true;
}

bool posemeta_mqtt_get_property(const PoseMetaMqttSettings &s, guint index, GValue *value) {
  switch (index) {
    case MQTT_PROP_QOS:
      g_value_set_int(value, s.qos);
      break;
    case MQTT_PROP_RETAIN:
      g_value_set_boolean(value, s.retain);
      break;
    case MQTT_PROP_CLIENT_ID:
      g_value_set_string(value, or_null(s.client_id));
      break;
    case MQTT_PROP_KEEP_ALIVE:
      g_value_set_int(value, s.keep_alive);
      break;
    case MQTT_PROP_TLS_CA_FILE:
      g_value_set_string(value, or_null(s.tls_ca_file));
      break;
    case MQTT_PROP_TLS_CERT_FILE:
      g_value_set_string(value, or_null(s.tls_cert_file));
      break;
    case MQTT_PROP_TLS_KEY_FILE:
      g_value_set_string(value, or_null(s.tls_key_file));
      break;
    case MQTT_PROP_MAX_QUEUED:
      g_value_set_uint(value, s.max_queued);
      break;
    case MQTT_PROP_QUEUE_FULL:
      g_value_set_enum(value, s.queue_full);
      break;
    case MQTT_PROP_FLUSH_TIMEOUT:
      g_value_set_uint(value, s.flush_timeout_ms);
      break;
    case MQTT_PROP_AUTH_FAILURE:
      g_value_set_enum(value, s.auth_failure);
      break;
    case MQTT_PROP_UNDELIVERED:
      g_value_set_enum(value, s.undelivered);
      break;
    default:
      return false;
  }
  return true;
}

bool posemeta_is_mqtt_location(const std::string &location) {
  return g_str_has_prefix(location.c_str(), "mqtt://") ||
         g_str_has_prefix(location.c_str(), "mqtts://");
}

#ifdef GST_POSE_HAVE_MQTT

struct PoseMetaMqtt::Impl {
  explicit Impl(GstElement *e) : element(e) {}
  GstElement *element;
  PoseMetaMqttSettings settings;
  std::unique_ptr<pose::mqtt::Publisher> publisher;
  std::string topic;
  std::string broker;  // host:port, for messages

  void on_event(pose::mqtt::Event event, const std::string &detail) const;
};

// Runs on the publisher's network thread: warnings and errors go to the bus.
void PoseMetaMqtt::Impl::on_event(pose::mqtt::Event event, const std::string &detail) const {
  GstElement *self = element;
  const Impl *p = this;
  const PoseMetaMqttSettings &s = settings;
  switch (event) {
    case pose::mqtt::Event::Connected:
      GST_INFO_OBJECT(self, "connected to the MQTT broker at %s", detail.c_str());
      break;
    case pose::mqtt::Event::ConnectionFailed:
      GST_ELEMENT_WARNING(
          self, RESOURCE, OPEN_WRITE,
          ("MQTT broker at %s unreachable, retrying with backoff", p->broker.c_str()),
          ("%s; meanwhile up to max-queued=%u messages wait (queue-full decides "
           "what happens beyond)",
           detail.c_str(), s.max_queued));
      break;
    case pose::mqtt::Event::AuthFailed:
      if (s.auth_failure == GST_POSE_META_AUTH_FAILURE_ERROR)
        GST_ELEMENT_ERROR(self, RESOURCE, NOT_AUTHORIZED,
                          ("The MQTT broker at %s refused the credentials: %s", p->broker.c_str(),
                           detail.c_str()),
                          ("check user and password in location "
                           "(mqtt://user:password@host:port/topic) against the broker's password "
                           "file; auth-failure=warning keeps the pipeline running"));
      else
        GST_ELEMENT_WARNING(self, RESOURCE, NOT_AUTHORIZED,
                            ("The MQTT broker at %s refused the credentials: %s; retrying",
                             p->broker.c_str(), detail.c_str()),
                            ("check user and password in location "
                             "(mqtt://user:password@host:port/topic)"));
      break;
    case pose::mqtt::Event::Dropped:
      GST_ELEMENT_WARNING(
          self, RESOURCE, WRITE,
          ("MQTT messages dropped: broker at %s too slow or unreachable", p->broker.c_str()),
          ("%s", detail.c_str()));
      break;
  }
}

PoseMetaMqtt::PoseMetaMqtt(GstElement *element) : element_(element), impl_(new Impl(element)) {}
PoseMetaMqtt::~PoseMetaMqtt() = default;

bool PoseMetaMqtt::open(const std::string &location, const std::string &source,
                        const PoseMetaMqttSettings &s) {
  GstElement *self = element_;
  Impl *p = impl_.get();
  p->settings = s;
  pose::mqtt::Config config;
  std::string error;
  if (!pose::mqtt::parse_url(location, &config.url, &error)) {
    GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS, ("Bad MQTT location: %s", error.c_str()),
                      ("expected mqtt://[user[:password]@]host[:port]/topic"));
    return false;
  }
  p->topic = pose::mqtt::expand_topic(config.url.topic, source);
  if (!pose::mqtt::Publisher::check_topic(p->topic, &error)) {
    GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS, ("Bad MQTT topic: %s", error.c_str()), (nullptr));
    return false;
  }
  p->broker = config.url.host + ":" + std::to_string(config.url.port);
  config.client_id = s.client_id;
  config.keep_alive_s = s.keep_alive;
  config.qos = s.qos;
  config.retain = s.retain;
  config.ca_file = s.tls_ca_file;
  config.cert_file = s.tls_cert_file;
  config.key_file = s.tls_key_file;
  config.max_queued = s.max_queued;
  config.full_policy = s.queue_full == GST_POSE_META_QUEUE_FULL_BLOCK
                           ? pose::mqtt::FullPolicy::Block
                           : pose::mqtt::FullPolicy::DropOldest;
  config.auth_failure = s.auth_failure == GST_POSE_META_AUTH_FAILURE_ERROR
                            ? pose::mqtt::AuthFailure::Fatal
                            : pose::mqtt::AuthFailure::Retry;
  p->publisher = std::make_unique<pose::mqtt::Publisher>(
      config, [p](pose::mqtt::Event e, const std::string &d) { p->on_event(e, d); });
  if (!p->publisher->start(&error)) {
    GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS,
                      ("Cannot publish to %s: %s", location.c_str(), error.c_str()), (nullptr));
    p->publisher.reset();
    return false;
  }
  GST_INFO_OBJECT(self, "publishing to %s topic \"%s\" (QoS %d)", p->broker.c_str(),
                  p->topic.c_str(), s.qos);
  return true;
}

bool PoseMetaMqtt::is_open() const { return impl_->publisher != nullptr; }

bool PoseMetaMqtt::publish(const char *payload) {
  Impl *p = impl_.get();
  if (!p->publisher) return true;
  // Off the streaming thread: this only queues (or waits with queue-full=block).
  if (!p->publisher->publish(p->topic, payload)) {
    if (p->publisher->failed()) return false;  // the error is on the bus already
    GST_DEBUG_OBJECT(element_, "publish refused (flushing or stopping)");
  }
  return true;
}

void PoseMetaMqtt::flush() {
  Impl *p = impl_.get();
  if (!p->publisher) return;
  const auto timeout = std::chrono::milliseconds(p->settings.flush_timeout_ms);
  if (p->publisher->flush(timeout) || p->publisher->failed()) return;
  // Data lost at the end of a run fails it by default: a batch job that
  // exits 0 with only a warning would lose the messages unnoticed.
  const size_t pending = p->publisher->pending();
  if (p->settings.undelivered == GST_POSE_META_UNDELIVERED_ERROR)
    GST_ELEMENT_ERROR(element_, RESOURCE, WRITE,
                      ("%zu MQTT messages not delivered to %s within flush-timeout=%u ms", pending,
                       p->broker.c_str(), p->settings.flush_timeout_ms),
                      ("the broker is slow or unreachable; raise flush-timeout to wait longer, or "
                       "set undelivered=warning to let the run succeed without them"));
  else
    GST_ELEMENT_WARNING(element_, RESOURCE, WRITE,
                        ("%zu MQTT messages not delivered to %s within flush-timeout=%u ms",
                         pending, p->broker.c_str(), p->settings.flush_timeout_ms),
                        ("the broker is slow or unreachable; raise flush-timeout to wait longer "
                         "(undelivered=warning: the run goes on without them)"));
}

void PoseMetaMqtt::set_cancelled(bool cancelled) {
  if (impl_->publisher) impl_->publisher->set_cancelled(cancelled);
}

void PoseMetaMqtt::stop() {
  Impl *p = impl_.get();
  if (!p->publisher) return;
  p->publisher->stop();
  const pose::mqtt::Stats st = p->publisher->stats();
  GST_INFO_OBJECT(element_,
                  "MQTT: %" G_GUINT64_FORMAT " queued, %" G_GUINT64_FORMAT
                  " delivered, %" G_GUINT64_FORMAT " dropped, %" G_GUINT64_FORMAT " reconnects",
                  st.queued, st.delivered, st.dropped, st.reconnects);
  p->publisher.reset();
}

#else  // !GST_POSE_HAVE_MQTT

struct PoseMetaMqtt::Impl {};

PoseMetaMqtt::PoseMetaMqtt(GstElement *element) : element_(element), impl_(new Impl) {}
PoseMetaMqtt::~PoseMetaMqtt() = default;

bool PoseMetaMqtt::open(const std::string &location, const std::string & /*source*/,
                        const PoseMetaMqttSettings & /*settings*/) {
  GST_ELEMENT_ERROR(
      element_, RESOURCE, SETTINGS,
      ("Cannot publish to \"%s\": gst-pose was built without MQTT support", location.c_str()),
      ("install libmosquitto-dev and rebuild (meson finds it automatically)"));
  return false;
}
bool PoseMetaMqtt::is_open() const { return false; }
bool PoseMetaMqtt::publish(const char * /*payload*/) { return true; }
void PoseMetaMqtt::flush() {}
void PoseMetaMqtt::set_cancelled(bool /*cancelled*/) {}
void PoseMetaMqtt::stop() {}

#endif
