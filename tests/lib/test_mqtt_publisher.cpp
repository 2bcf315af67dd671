// pose::mqtt without a broker: location parsing (every part, escapes, errors
// that name the problem), {source} expansion into one topic level, and a
// Publisher whose broker does not exist never blocks publish() or stop(), keeps
// at most max_queued messages (dropping the oldest) or, with Block, releases a
// waiting publish() on set_cancelled().
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include <mosquitto.h>

#include <string>

#include "pose/io/mqtt_publisher.h"

namespace {

using pose::mqtt::Url;

Url parse_ok(const std::string &location) {
  Url u;
  std::string error;
  EXPECT_TRUE(pose::mqtt::parse_url(location, &u, &error)) << location << ": " << error;
  return u;
}

std::string parse_error(const std::string &location) {
  Url u;
  std::string error;
  EXPECT_FALSE(pose::mqtt::parse_url(location, &u, &error)) << location;
  return error;
}

TEST(MqttUrl, AllParts) {
  Url u = parse_ok("mqtt://cam:s%40cret%3A1@broker.lan:1884/gst-pose/{source}/poses");
  EXPECT_EQ(u.user, "cam");
  EXPECT_TRUE(u.has_password);
  EXPECT_EQ(u.password, "s@cret:1");
  EXPECT_EQ(u.host, "broker.lan");
  EXPECT_EQ(u.port, 1884);
  EXPECT_EQ(u.topic, "gst-pose/{source}/poses");
  EXPECT_FALSE(u.tls);

  u = parse_ok("mqtt://127.0.0.1/t");
  EXPECT_EQ(u.port, 1883);
  EXPECT_TRUE(u.user.empty());
  u = parse_ok("mqtts://user@[::1]/a/b");
  EXPECT_TRUE(u.tls);
  EXPECT_EQ(u.port, 8883);
  EXPECT_EQ(u.host, "::1");
  EXPECT_EQ(u.user, "user");
  EXPECT_FALSE(u.has_password);
  u = parse_ok("mqtt://[::1]:2000/a");
  EXPECT_EQ(u.port, 2000);
}

TEST(MqttUrl, ErrorsNameTheProblem) {
  EXPECT_NE(parse_error("http://host/t").find("mqtt://"), std::string::npos);
  EXPECT_NE(parse_error("mqtt://host").find("no topic"), std::string::npos);
  EXPECT_NE(parse_error("mqtt://host/").find("no topic"), std::string::npos);
  EXPECT_NE(parse_error("mqtt://host:0/t").find("port"), std::string::npos);
  EXPECT_NE(parse_error("mqtt://host:70000/t").find("port"), std::string::npos);
  EXPECT_NE(parse_error("mqtt://host:12ab/t").find("port \"12ab\""), std::string::npos);
  EXPECT_NE(parse_error("mqtt://host:/t").find("port"), std::string::npos);
  EXPECT_NE(parse_error("mqtt://:1883/t").find("no host"), std::string::npos);
  EXPECT_NE(parse_error("mqtt://u:%zz@host/t").find("password"), std::string::npos);
  EXPECT_NE(parse_error("mqtt://@host/t").find("user"), std::string::npos);
}

TEST(MqttTopic, SourceIsOneLevel) {
  EXPECT_EQ(pose::mqtt::expand_topic("gst-pose/{source}/poses", "cam1"), "gst-pose/cam1/poses");
  EXPECT_EQ(pose::mqtt::expand_topic("gst-pose/{source}/poses", "a/b+c#"), "gst-pose/a_b_c_/poses");
  EXPECT_EQ(pose::mqtt::expand_topic("{source}-{source}", "x"), "x-x");
  EXPECT_EQ(pose::mqtt::expand_topic("fixed/topic", "x"), "fixed/topic");
  std::string error;
  EXPECT_TRUE(pose::mqtt::Publisher::check_topic("gst-pose/cam1/poses", &error));
  EXPECT_FALSE(pose::mqtt::Publisher::check_topic("gst-pose/+/poses", &error));
  EXPECT_FALSE(pose::mqtt::Publisher::check_topic("", &error));
}

// A port on 127.0.0.1 where nothing listens: 1 (tcpmux), never served here.
int closed_port() { return 1; }

pose::mqtt::Config unreachable(size_t max_queued, pose::mqtt::FullPolicy policy) {
  pose::mqtt::Config c;
  c.url.host = "127.0.0.1";
  c.url.port = closed_port();
  c.url.topic = "t";
  c.max_queued = max_queued;
  c.full_policy = policy;
  return c;
}

TEST(MqttPublisher, UnreachableNeverBlocksAndDropsOldest) {
  std::atomic<int> failures{0}, drops{0};
  pose::mqtt::Publisher pub(unreachable(10, pose::mqtt::FullPolicy::DropOldest),
                            [&](pose::mqtt::Event e, const std::string &detail) {
                              if (e == pose::mqtt::Event::ConnectionFailed) {
                                ++failures;
                                EXPECT_NE(detail.find("127.0.0.1:1"), std::string::npos) << detail;
                              }
                              if (e == pose::mqtt::Event::Dropped) ++drops;
                            });
  std::string error;
  ASSERT_TRUE(pub.start(&error)) << error;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 10000; ++i) ASSERT_TRUE(pub.publish("t", "message " + std::to_string(i)));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
  EXPECT_EQ(pub.pending(), 10u);
  EXPECT_FALSE(pub.flush(std::chrono::milliseconds(100)));
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // a few reconnect attempts
  const auto t1 = std::chrono::steady_clock::now();
  pub.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t1, std::chrono::seconds(1));
  const pose::mqtt::Stats st = pub.stats();
  EXPECT_EQ(st.queued, 10000u);
  EXPECT_EQ(st.dropped, 9990u);
  EXPECT_EQ(st.delivered, 0u);
  EXPECT_EQ(failures.load(), 1) << "one warning per outage, not per attempt";
  EXPECT_EQ(drops.load(), 1);
  EXPECT_FALSE(pub.publish("t", "after stop"));
}

TEST(MqttPublisher, BlockWaitsUntilCancelled) {
  pose::mqtt::Publisher pub(unreachable(2, pose::mqtt::FullPolicy::Block), nullptr);
  std::string error;
  ASSERT_TRUE(pub.start(&error)) << error;
  ASSERT_TRUE(pub.publish("t", "1"));
  ASSERT_TRUE(pub.publish("t", "2"));
  std::atomic<bool> returned{false}, result{true};
  std::thread producer([&] {
    result = pub.publish("t", "3");  // the queue is full: waits
    returned = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_FALSE(returned.load());
  pub.set_cancelled(true);
  producer.join();
  EXPECT_FALSE(result.load());
  EXPECT_EQ(pub.pending(), 2u);
  EXPECT_FALSE(pub.publish("t", "4"));  // refused while cancelled
  pub.set_cancelled(false);
  pub.stop();
}

TEST(MqttPublisher, ConfigurationErrorsAtStart) {
  std::string error;
  auto c = unreachable(10, pose::mqtt::FullPolicy::DropOldest);
  c.ca_file = "/nonexistent/ca.pem";
  EXPECT_FALSE(pose::mqtt::Publisher(c, nullptr).start(&error));
  EXPECT_NE(error.find("/nonexistent/ca.pem"), std::string::npos) << error;
  c = unreachable(10, pose::mqtt::FullPolicy::DropOldest);
  c.cert_file = "/etc/hostname";  // readable, but no key
  EXPECT_FALSE(pose::mqtt::Publisher(c, nullptr).start(&error));
  EXPECT_NE(error.find("tls-key-file"), std::string::npos) << error;
  c = unreachable(10, pose::mqtt::FullPolicy::DropOldest);
  c.qos = 3;
  EXPECT_FALSE(pose::mqtt::Publisher(c, nullptr).start(&error));
  EXPECT_NE(error.find("QoS 3"), std::string::npos) << error;
}

// The UTF-8 bytes of a code point (surrogates encoded too: they must be refused).
std::string utf8(unsigned cp) {
  std::string s;
  if (cp < 0x80) {
    s += static_cast<char>(cp);
  } else if (cp < 0x800) {
    s += static_cast<char>(0xC0 | (cp >> 6));
    s += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    s += static_cast<char>(0xE0 | (cp >> 12));
    s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    s += static_cast<char>(0xF0 | (cp >> 18));
    s += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (cp & 0x3F));
  }
  return s;
}

// check_topic agrees with libmosquitto's own mosquitto_publish() on every
// code point (issue 26: control characters and non-characters passed the old
// check, and the library then refused every message). mosquitto_publish on a
// client that never connected validates the topic first, then answers
// MOSQ_ERR_NO_CONN for a topic it would send.
TEST(MqttTopic, CheckAgreesWithLibmosquittoOnEveryCodePoint) {
  mosquitto_lib_init();
  mosquitto *mosq = mosquitto_new(nullptr, true, nullptr);
  ASSERT_NE(mosq, nullptr);
  auto library_accepts = [&](const std::string &topic) {
    const int rc = mosquitto_publish(mosq, nullptr, topic.c_str(), 1, "x", 0, false);
    return rc != MOSQ_ERR_INVAL && rc != MOSQ_ERR_MALFORMED_UTF8;
  };
  int refused = 0;
  for (unsigned cp = 1; cp <= 0x10FFFF; ++cp) {
    const std::string topic = "a/" + utf8(cp) + "/b";
    std::string error;
    const bool ours = pose::mqtt::Publisher::check_topic(topic, &error);
    ASSERT_EQ(ours, library_accepts(topic)) << "U+" << std::hex << cp << ": " << error;
    refused += !ours;
  }
  // C0 controls, DEL..C1, '#', '+', the surrogates and the non-characters.
  EXPECT_GT(refused, 2048 + 32 + 66);
  // Bytes that are not UTF-8 at all, a lone continuation, an overlong '/'.
  for (const std::string bad :
       {"a/\xff", "a/\x80", "a/\xc0\xaf", "a/\xe0\x80\x80", "a\xf5\x80\x80\x80"}) {
    std::string error;
    EXPECT_FALSE(pose::mqtt::Publisher::check_topic(bad, &error));
    EXPECT_FALSE(library_accepts(bad)) << bad;
  }
  mosquitto_destroy(mosq);
  mosquitto_lib_cleanup();
}

TEST(MqttUrl, PortIsDigitsOnly) {
  pose::mqtt::Url url;
  std::string error;
  for (const char *loc : {"mqtt://h: 1883/t", "mqtt://h:+1883/t", "mqtt://h:1883 /t",
                          "mqtt://h:0x50/t", "mqtt://h:000001883/t"}) {
    EXPECT_FALSE(pose::mqtt::parse_url(loc, &url, &error)) << loc;
    EXPECT_NE(error.find("is not a number in 1..65535"), std::string::npos) << error;
  }
  ASSERT_TRUE(pose::mqtt::parse_url("mqtt://h:1883/t", &url, &error)) << error;
  EXPECT_EQ(url.port, 1883);
}

TEST(MqttClientId, LengthAndUtf8AsMqtt) {
  std::string error;
  EXPECT_TRUE(pose::mqtt::Publisher::check_client_id("", &error));
  EXPECT_TRUE(pose::mqtt::Publisher::check_client_id(std::string(65535, 'c'), &error));
  EXPECT_FALSE(pose::mqtt::Publisher::check_client_id(std::string(70000, 'c'), &error));
  EXPECT_NE(error.find("client-id is 70000 bytes long"), std::string::npos) << error;
  EXPECT_FALSE(pose::mqtt::Publisher::check_client_id("cam\x01", &error));
  EXPECT_NE(error.find("not valid MQTT UTF-8"), std::string::npos) << error;
}

}  // namespace
