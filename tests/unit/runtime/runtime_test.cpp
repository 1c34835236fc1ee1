// Lifecycle rules, latency percentiles, time conversion, and the health
// report as a subscriber receives it.

#include <gtest/gtest.h>

#include "common/bus/reader.hpp"
#include "common/bus/sequence.hpp"
#include "common/bus/topic_stats.hpp"
#include "common/runtime/clock.hpp"
#include "common/runtime/health.hpp"
#include "common/runtime/lifecycle.hpp"
#include "tests/unit/bus/bus_test_util.hpp"

namespace farsight::runtime {
namespace {

TEST(Lifecycle, MovesForwardAndNeverLeavesShuttingDown) {
  Lifecycle lifecycle;
  EXPECT_EQ(lifecycle.state(), LifecycleState::kConfiguring);
  EXPECT_FALSE(lifecycle.transition(LifecycleState::kDegraded));  // not active yet
  EXPECT_TRUE(lifecycle.transition(LifecycleState::kActive));
  EXPECT_TRUE(lifecycle.transition(LifecycleState::kDegraded, "no ground plane"));
  EXPECT_EQ(lifecycle.detail(), "no ground plane");
  EXPECT_TRUE(lifecycle.transition(LifecycleState::kActive));
  EXPECT_FALSE(lifecycle.transition(LifecycleState::kConfiguring));
  EXPECT_TRUE(lifecycle.transition(LifecycleState::kShuttingDown, "SIGTERM"));
  EXPECT_FALSE(lifecycle.transition(LifecycleState::kActive));
  EXPECT_EQ(lifecycle.state(), LifecycleState::kShuttingDown);
}

TEST(LatencyWindow, PercentilesOverTheLastSamples) {
  bus::LatencyWindow window;
  EXPECT_EQ(window.summarize().count, 0u);
  for (int i = 1; i <= 100; ++i) window.record(static_cast<float>(i));
  auto s = window.summarize();
  EXPECT_EQ(s.count, 100u);
  EXPECT_NEAR(s.p50_ms, 50.5F, 0.6F);
  EXPECT_NEAR(s.p90_ms, 90.0F, 1.1F);
  EXPECT_NEAR(s.p99_ms, 99.0F, 1.1F);
  EXPECT_EQ(s.max_ms, 100.0F);
  // The window slides: after kCapacity small samples the large ones are gone.
  for (std::size_t i = 0; i < bus::LatencyWindow::kCapacity; ++i) window.record(1.0F);
  s = window.summarize();
  EXPECT_EQ(s.count, bus::LatencyWindow::kCapacity);
  EXPECT_EQ(s.max_ms, 1.0F);
}

TEST(Clock, SecondsRoundTripThroughRosTime) {
  const msg::Time t = toTime(12.25);
  EXPECT_EQ(t.sec, 12);
  EXPECT_EQ(t.nanosec, 250000000u);
  EXPECT_DOUBLE_EQ(toSeconds(t), 12.25);
  EXPECT_EQ(toTime(-1.0).sec, 0);
}

TEST(HealthPublisher, ReportsStateAndPerTopicCounters) {
  test::TestDomain domain;
  bus::Participant participant(bus::ParticipantOptions{domain.id(), "health_test"});
  Lifecycle lifecycle;
  ASSERT_TRUE(lifecycle.transition(LifecycleState::kActive, "ready"));
  HealthPublisher health(participant, "farsight-test", "a", lifecycle);

  bus::Writer<msg::Twist> writer(participant, "cmd_vel");
  bus::Reader<msg::Twist> reader(participant, "cmd_vel");
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(5)));
  msg::Twist twist{};
  ASSERT_TRUE(writer.write(twist).ok());
  ASSERT_TRUE(writer.write(twist).ok());
  twist.linear.x = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(writer.write(twist).ok());
  test::waitUntil([&] {
    reader.take([](const msg::Twist&) {});
    return reader.stats().samples_in.load() == 3;
  });

  // A monitor that joins after the report was written still gets it (state QoS).
  health.publish();
  bus::Reader<msg::Health> monitor(participant, kHealthTopic, bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kState}});
  bool got = false;
  test::takeAtLeast(monitor, 1, [&](const msg::Health& h) {
    got = true;
    EXPECT_STREQ(h.service, "farsight-test");
    EXPECT_STREQ(h.instance, "a");
    EXPECT_EQ(h.state, farsight_msg_Health_Constants_STATE_ACTIVE);
    EXPECT_STREQ(h.detail, "ready");
    bool found = false;
    for (const auto& t : bus::view(h.topics)) {
      if (std::string_view(t.topic) != "rt/cmd_vel") continue;
      found = true;
      EXPECT_EQ(t.samples_out, 3u);
      EXPECT_EQ(t.samples_in, 3u);
      EXPECT_EQ(t.rejected, 1u);  // the NaN twist
      EXPECT_EQ(t.latency_samples, 2u);
    }
    EXPECT_TRUE(found);
  });
  EXPECT_TRUE(got);
}

// A failed write reaches the health report: its count and last reason per topic.
TEST(HealthPublisher, ReportsFailedWrites) {
  test::TestDomain domain;
  bus::Participant participant(bus::ParticipantOptions{domain.id(), "health_write_failure_test"});
  Lifecycle lifecycle;
  ASSERT_TRUE(lifecycle.transition(LifecycleState::kActive));
  HealthPublisher health(participant, "farsight-test", "w", lifecycle);
  bus::Writer<msg::Twist> writer(participant, "cmd_vel");
  ASSERT_EQ(dds_delete(writer.handle()), DDS_RETCODE_OK);  // every write now fails
  writer.publish(msg::Twist{});
  writer.publish(msg::Twist{});
  writer.publish(msg::Twist{});

  health.publish();
  bus::Reader<msg::Health> monitor(participant, kHealthTopic, bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kState}});
  bool found = false;
  test::takeAtLeast(monitor, 1, [&](const msg::Health& h) {
    for (const auto& t : bus::view(h.topics)) {
      if (std::string_view(t.topic) != "rt/cmd_vel") continue;
      found = true;
      EXPECT_EQ(t.write_failures, 3u);
      EXPECT_EQ(t.samples_out, 0u);
      EXPECT_FALSE(bus::view(t.last_write_failure).empty());
    }
  });
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace farsight::runtime
