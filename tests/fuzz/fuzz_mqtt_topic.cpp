// libFuzzer target: posemeta's MQTT settings as the user gives them, checked
// against libmosquitto itself (issue 26: topics with a control character or a
// non-character passed the check, and the library then refused every
// message). The input is a location ("mqtt://..."), a NUL, then a source name:
// whatever parse_url and check_topic accept, mosquitto_publish must accept
// too, and whatever it accepts, check_topic must too.
#include <mosquitto.h>

#include <cstdint>
#include <cstdlib>
#include <string>

#include "pose/io/mqtt_publisher.h"

namespace {
mosquitto *g_client = nullptr;  // never connected: publish validates, then says NO_CONN
}

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
  mosquitto_lib_init();
  g_client = mosquitto_new(nullptr, true, nullptr);
  return g_client ? 0 : 1;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const std::string input(reinterpret_cast<const char *>(data), size);
  const size_t nul = input.find('\0');
  const std::string location = input.substr(0, nul);
  const std::string source = nul == std::string::npos ? "cam" : input.substr(nul + 1);
  pose::mqtt::Url url;
  std::string error;
  if (!pose::mqtt::parse_url(location, &url, &error)) {
    if (error.empty()) abort();
    return 0;
  }
  if (url.port < 1 || url.port > 65535 || url.host.empty() || url.topic.empty()) abort();
  const std::string topic = pose::mqtt::expand_topic(url.topic, source);
  const bool ours = pose::mqtt::Publisher::check_topic(topic, &error);
  if (!ours && error.empty()) abort();
  // The topic travels as a C string: one with a NUL is not what the library
  // would see, and check_topic refuses it (MQTT forbids U+0000).
  if (topic.find('\0') != std::string::npos) {
    if (ours) abort();
    return 0;
  }
  const int rc = mosquitto_publish(g_client, nullptr, topic.c_str(), 1, "x", 0, false);
  const bool library = rc != MOSQ_ERR_INVAL && rc != MOSQ_ERR_MALFORMED_UTF8;
  if (ours != library) abort();
  return 0;
}
