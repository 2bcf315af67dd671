/* posemeta's MQTT export (location mqtt://...): its properties, and the glue
 * between the element and the publisher core (lib/pose/mqtt_publisher), which
 * does the networking. Errors and warnings go to the element's bus. Without
 * libmosquitto at build time the properties still exist and opening an MQTT
 * location is an error that says so.
 */
#pragma once

#include <gst/gst.h>

#include <memory>
#include <string>

#include "pose_enum_types.h"  // the MQTT enums (pose_enums.h)

// The MQTT properties' values (defaults: pose::mqtt::Config's).
struct PoseMetaMqttSettings {
  PoseMetaMqttSettings();
  int qos;
  bool retain;
  std::string client_id, tls_ca_file, tls_cert_file, tls_key_file;  // empty: none
  int keep_alive;
  guint max_queued;
  GstPoseMetaQueueFull queue_full;
  guint flush_timeout_ms;
  GstPoseMetaAuthFailure auth_failure;
  GstPoseMetaUndelivered undelivered;
};

// qos, retain, client-id, keep-alive, tls-ca-file, tls-cert-file,
// tls-key-file, max-queued, queue-full, flush-timeout, auth-failure,
// undelivered: property ids first_id .. first_id + kPoseMetaMqttPropertyCount - 1.
inline constexpr guint kPoseMetaMqttPropertyCount = 12;
void posemeta_mqtt_install_properties(GObjectClass *klass, guint first_id, GParamFlags flags);
// Set or get property first_id + index; false if index is not one of them.
bool posemeta_mqtt_set_property(PoseMetaMqttSettings *s, guint index, const GValue *value);
bool posemeta_mqtt_get_property(const PoseMetaMqttSettings &s, guint index, GValue *value);

// mqtt:// or mqtts://
bool posemeta_is_mqtt_location(const std::string &location);

// One connection to a broker, from open() to stop(). Streaming thread only,
// apart from set_cancelled().
class PoseMetaMqtt {
 public:
  explicit PoseMetaMqtt(GstElement *element);
  ~PoseMetaMqtt();
  PoseMetaMqtt(const PoseMetaMqtt &) = delete;
  PoseMetaMqtt &operator=(const PoseMetaMqtt &) = delete;

  // Parses the location (its topic's {source} becomes `source`) and starts
  // the publisher; false after posting the error.
  bool open(const std::string &location, const std::string &source,
            const PoseMetaMqttSettings &settings);
  bool is_open() const;
  // Queues one message (waits for room with queue-full=block); false when the
  // publisher failed (the error is on the bus already).
  bool publish(const char *payload);
  // Waits up to flush-timeout for the broker to have every queued message;
  // what is left is an error (the run fails) or, with undelivered=warning, a
  // warning.
  void flush();
  // Lets a publish() waiting for room go (flushing seek, going down).
  void set_cancelled(bool cancelled);
  // Disconnects, logs the counters; open() may follow.
  void stop();

 private:
  struct Impl;
  GstElement *element_;
  std::unique_ptr<Impl> impl_;
};
