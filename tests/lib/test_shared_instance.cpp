// posepaf's `instance` in plain C++: the fair scheduler (one queue per stream,
// round-robin, bounded live queues and deadlines, every drop counted) and the
// registry of shared instances (one object per name, conflicts refused with a
// message naming both settings, freed with its last user).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "pose/net/fair_scheduler.h"
#include "pose/net/run_stats.h"
#include "pose/net/shared_instance.h"

namespace {

using Scheduler = pose::FairScheduler<int>;
using Clock = Scheduler::Clock;

// A stream that floods its queue (a file decoded as fast as it goes) gets one
// turn per round like a slow one: the slow stream's frames are all taken
// while the flooder still has hundreds waiting.
TEST(FairScheduler, AFloodingStreamCannotStarveAnother) {
  Scheduler s;
  const auto file = s.add_stream();
  const auto camera = s.add_stream();
  for (int i = 0; i < 500; ++i) s.push(file, 1000 + i);
  std::map<Scheduler::StreamId, int> taken;
  int camera_frames = 0;
  for (int round = 0; round < 20; ++round) {
    s.push(camera, round);  // one camera frame arrives per round ...
    ++camera_frames;
    for (int w = 0; w < 2; ++w) {  // ... and two frames are taken
      auto next = s.pop(Clock::now(), nullptr);
      ASSERT_TRUE(next);
      ++taken[next->first];
    }
  }
  EXPECT_EQ(taken[camera], camera_frames) << "every camera frame ran";
  EXPECT_EQ(s.waiting(camera), 0u);
  EXPECT_EQ(taken[file], 20);
  EXPECT_EQ(s.waiting(file), 480u);
}

// Round-robin among the streams with a frame waiting, in turn, each stream's
// frames in their order.
TEST(FairScheduler, StreamsTakeTurnsAndKeepTheirOrder) {
  Scheduler s;
  const auto a = s.add_stream(), b = s.add_stream(), c = s.add_stream();
  for (int i = 0; i < 3; ++i) {
    s.push(a, 10 + i);
    s.push(b, 20 + i);
  }
  s.push(c, 30);
  std::vector<int> order;
  while (auto next = s.pop(Clock::now(), nullptr)) order.push_back(next->second);
  EXPECT_EQ(order, (std::vector<int>{10, 20, 30, 11, 21, 12, 22}));
  EXPECT_TRUE(s.empty());
  EXPECT_EQ(s.counters(a).taken, 3u);
  EXPECT_EQ(s.counters(c).taken, 1u);
}

// A frame still waiting at its deadline is dropped when a worker would take
// it, counted, and handed back for the caller to finish; the next frame of the
// same stream (or stream) is taken instead.
TEST(FairScheduler, FramesPastTheirDeadlineAreDroppedAndCounted) {
  Scheduler s;
  const auto live = s.add_stream(), file = s.add_stream();
  const Clock::time_point t0 = Clock::now();
  s.push(live, 1, t0 + std::chrono::milliseconds(10));
  s.push(live, 2, t0 + std::chrono::milliseconds(10));
  s.push(live, 3, t0 + std::chrono::milliseconds(500));
  s.push(file, 100);
  std::vector<int> expired;
  // 100 ms later: frames 1 and 2 missed their deadline, 3 has not.
  auto next = s.pop(t0 + std::chrono::milliseconds(100), &expired);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->second, 3);
  EXPECT_EQ(expired, (std::vector<int>{1, 2}));
  EXPECT_EQ(s.counters(live).dropped_deadline, 2u);
  EXPECT_EQ(s.counters(live).taken, 1u);
  EXPECT_EQ(s.counters(file).dropped_deadline, 0u);
  next = s.pop(t0 + std::chrono::milliseconds(100), &expired);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->second, 100);
  // Only expired frames left: nothing to take, the frame is handed back.
  s.push(live, 4, t0);
  expired.clear();
  EXPECT_FALSE(s.pop(t0 + std::chrono::seconds(1), &expired));
  EXPECT_EQ(expired, (std::vector<int>{4}));
  EXPECT_EQ(s.counters(live).dropped_deadline, 3u);
  EXPECT_TRUE(s.empty());
}

// A live stream with max_waiting=1 keeps only its newest frame: the queue
// never grows, whatever arrives, and each frame pushed out is counted.
TEST(FairScheduler, ABoundedQueueKeepsTheNewestAndCountsTheRest) {
  Scheduler s;
  Scheduler::StreamOptions live;
  live.max_waiting = 1;
  const auto camera = s.add_stream(live);
  std::vector<int> dropped;
  for (int i = 0; i < 100; ++i) {
    std::vector<int> out = s.push(camera, i);
    dropped.insert(dropped.end(), out.begin(), out.end());
    EXPECT_EQ(s.waiting(camera), 1u);
  }
  EXPECT_EQ(dropped.size(), 99u);
  EXPECT_EQ(dropped.front(), 0);
  EXPECT_EQ(dropped.back(), 98);
  EXPECT_EQ(s.counters(camera).dropped_full, 99u);
  EXPECT_EQ(s.counters(camera).queued, 100u);
  auto next = s.pop(Clock::now(), nullptr);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->second, 99);
}

// A flush (cancel) or a stream leaving (remove_stream) hands back only that
// stream's frames; the others keep theirs and their turns.
TEST(FairScheduler, CancelAndRemoveTouchOnlyTheirStream) {
  Scheduler s;
  const auto a = s.add_stream(), b = s.add_stream();
  for (int i = 0; i < 4; ++i) {
    s.push(a, i);
    s.push(b, 10 + i);
  }
  EXPECT_EQ(s.cancel(a), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(s.counters(a).cancelled, 4u);
  EXPECT_EQ(s.waiting(), 4u);
  s.push(a, 5);
  EXPECT_EQ(s.remove_stream(a), (std::vector<int>{5}));
  EXPECT_EQ(s.streams(), 1u);
  // Pushing to a stream that is gone gives the frame back as dropped.
  EXPECT_EQ(s.push(a, 6), (std::vector<int>{6}));
  std::vector<int> order;
  while (auto next = s.pop(Clock::now(), nullptr)) order.push_back(next->second);
  EXPECT_EQ(order, (std::vector<int>{10, 11, 12, 13}));
}

struct Network {
  explicit Network(std::atomic<int> *alive) : alive(alive) { ++*alive; }
  ~Network() { --*alive; }
  std::atomic<int> *alive;
};

pose::InstanceSettings settings(const std::string &model, const std::string &height) {
  return {{"model-file", model}, {"engine", "auto"}, {"net-height", height}};
}

// Users of one name with the same settings share one object, made once; the
// last one out frees it; the next user makes a new one.
TEST(InstanceRegistry, OneObjectPerNameFreedWithItsLastUser) {
  pose::InstanceRegistry<Network> registry;
  std::atomic<int> alive{0};
  int made = 0;
  auto make = [&](std::string *) {
    ++made;
    return std::make_shared<Network>(&alive);
  };
  std::string error;
  auto first = registry.acquire("cams", "posepaf0", settings("a.xml", "368"), make, &error);
  auto second = registry.acquire("cams", "posepaf1", settings("a.xml", "368"), make, &error);
  ASSERT_TRUE(first.object);
  ASSERT_TRUE(second.object);
  EXPECT_TRUE(first.created);
  EXPECT_FALSE(second.created);
  EXPECT_EQ(second.creator, "posepaf0");
  EXPECT_EQ(first.object, second.object);
  EXPECT_EQ(made, 1);
  EXPECT_EQ(alive, 1);
  // Another name is another object.
  auto other = registry.acquire("lobby", "posepaf2", settings("b.xml", "256"), make, &error);
  EXPECT_NE(other.object, first.object);
  EXPECT_EQ(registry.made(), 2u);
  other = {};
  first = {};
  EXPECT_EQ(alive, 1) << "freed while an element still uses it";
  second = {};
  EXPECT_EQ(alive, 0) << "not freed with its last user";
  EXPECT_EQ(registry.alive(), 0u);
  auto again = registry.acquire("cams", "posepaf3", settings("c.xml", "256"), make, &error);
  EXPECT_TRUE(again.created) << "a freed name takes new settings";
  EXPECT_EQ(made, 3);
}

// A later user whose settings differ is refused, and the message names the
// instance, both users and both values of each setting that differs.
TEST(InstanceRegistry, ConflictingSettingsAreRefusedNamingBoth) {
  pose::InstanceRegistry<Network> registry;
  std::atomic<int> alive{0};
  auto make = [&](std::string *) { return std::make_shared<Network>(&alive); };
  std::string error;
  auto first = registry.acquire("cams", "posepaf0", settings("a.xml", "368"), make, &error);
  ASSERT_TRUE(first.object);
  auto refused = registry.acquire("cams", "posepaf1", settings("b.pb", "256"), make, &error);
  EXPECT_FALSE(refused.object);
  EXPECT_EQ(alive, 1) << "a refused user made a network";
  EXPECT_EQ(error,
            "instance 'cams' was created by posepaf0 with model-file=a.xml, net-height=368; "
            "posepaf1 asks for model-file=b.pb, net-height=256");
  // A setting only one side has counts as different.
  error.clear();
  pose::InstanceSettings more = settings("a.xml", "368");
  more.push_back({"precision", "int8"});
  EXPECT_FALSE(registry.acquire("cams", "posepaf2", more, make, &error).object);
  EXPECT_NE(error.find("precision=(unset)"), std::string::npos) << error;
  EXPECT_NE(error.find("precision=int8"), std::string::npos) << error;
}

// A failed make leaves no object behind, and the error is the factory's.
TEST(InstanceRegistry, AFailedMakeIsNotKept) {
  pose::InstanceRegistry<Network> registry;
  std::atomic<int> alive{0};
  std::string error;
  auto lease = registry.acquire(
      "cams", "posepaf0", settings("a.xml", "368"),
      [](std::string *e) {
        *e = "no such file";
        return std::shared_ptr<Network>();
      },
      &error);
  EXPECT_FALSE(lease.object);
  EXPECT_EQ(error, "no such file");
  auto next = registry.acquire(
      "cams", "posepaf1", settings("b.xml", "256"),
      [&](std::string *) { return std::make_shared<Network>(&alive); }, &error);
  EXPECT_TRUE(next.created) << "the failed settings were kept";
}

// Users starting at once (elements going to PAUSED in their own threads)
// still make one object.
TEST(InstanceRegistry, ConcurrentUsersMakeOneObject) {
  pose::InstanceRegistry<Network> registry;
  std::atomic<int> alive{0}, made{0};
  std::vector<std::shared_ptr<Network>> got(8);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < got.size(); ++i)
    threads.emplace_back([&, i] {
      std::string error;
      got[i] = registry
                   .acquire(
                       "cams", "posepaf" + std::to_string(i), settings("a.xml", "368"),
                       [&](std::string *) {
                         ++made;
                         std::this_thread::sleep_for(std::chrono::milliseconds(20));
                         return std::make_shared<Network>(&alive);
                       },
                       &error)
                   .object;
    });
  for (auto &t : threads) t.join();
  EXPECT_EQ(made, 1);
  for (auto &g : got) EXPECT_EQ(g, got.front());
}

TEST(RecentDurations, QuantilesOfTheLastValues) {
  pose::RecentDurations d(10);
  EXPECT_EQ(d.quantile(0.5), 0.0);
  for (int i = 1; i <= 100; ++i) d.add(i);  // keeps 91..100
  EXPECT_EQ(d.size(), 10u);
  EXPECT_EQ(d.quantile(0.5), 96.0);
  EXPECT_EQ(d.quantile(0.95), 100.0);
  EXPECT_EQ(d.quantile(0.0), 91.0);
}

}  // namespace

namespace {

// posepaf's latency announcements (issue: one LATENCY message every 4 frames).
TEST(LatencyHysteresis, ASteadyScatteredRunAnnouncesOnce) {
  pose::LatencyHysteresis h;
  int announced = 0;
  // 1000 frames of about 50 ms with +-30 % scatter and one frame in 20 three
  // times as slow (a shared machine), estimated as posepaf does: the median
  // of the last 15.
  uint32_t seed = 12345;
  std::vector<double> recent;
  for (int i = 0; i < 1000; ++i) {
    seed = seed * 1664525u + 1013904223u;
    const double u = static_cast<double>(seed >> 8) / (1u << 24);
    const double frame = i % 20 == 7 ? 150.0 : 50.0 * (1.0 + (u - 0.5) * 0.6);
    if (recent.size() == 15) recent.erase(recent.begin());
    recent.push_back(frame);
    std::vector<double> sorted = recent;
    std::nth_element(sorted.begin(), sorted.begin() + (sorted.size() - 1) / 2, sorted.end());
    if (h.update(sorted[(sorted.size() - 1) / 2])) ++announced;
  }
  // The first estimate rests on one frame; the median of 15 may correct it once.
  EXPECT_GE(announced, 1);
  EXPECT_LE(announced, 2);
}

TEST(LatencyHysteresis, ALastingChangeIsAnnouncedOnceAfterItsSustain) {
  pose::LatencyHysteresis h;
  EXPECT_FALSE(h.update(0.0)) << "nothing measured yet";
  EXPECT_TRUE(h.update(50.0));
  int announced = 0, at = -1;
  for (int i = 0; i < 100; ++i)
    if (h.update(i < 40 ? 50.0 : 100.0)) {
      ++announced;
      at = i;
    }
  EXPECT_EQ(announced, 1);
  EXPECT_EQ(at, 40 + pose::LatencyHysteresis::kSustain - 1);
  EXPECT_DOUBLE_EQ(h.reported(), 100.0);
  // A fall to 40 % is announced too; one to 70 % is not.
  announced = 0;
  for (int i = 0; i < 100; ++i) announced += h.update(70.0);
  EXPECT_EQ(announced, 0);
  for (int i = 0; i < 100; ++i) announced += h.update(40.0);
  EXPECT_EQ(announced, 1);
}

TEST(LatencyHysteresis, AnOscillationIsRateLimited) {
  pose::LatencyHysteresis h;
  int announced = 0;
  // 20 ms and 200 ms alternating in stretches of 6: every stretch leaves the
  // band, but announcements stay kMinSpacing estimates apart.
  for (int i = 0; i < 600; ++i) announced += h.update((i / 6) % 2 ? 200.0 : 20.0);
  EXPECT_LE(announced, 1 + 600 / pose::LatencyHysteresis::kMinSpacing);
  EXPECT_GE(announced, 2);
}

TEST(LatencyHysteresis, SmallAbsoluteChangesAreIgnored) {
  pose::LatencyHysteresis h;
  EXPECT_TRUE(h.update(2.0));
  int announced = 0;
  for (int i = 0; i < 100; ++i) announced += h.update(3.5);  // +75 % but 1.5 ms
  EXPECT_EQ(announced, 0);
}

}  // namespace
