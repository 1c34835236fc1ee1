// Bus layer: typed round trip, QoS matching, transient-local late joiners,
// loans returned on every path, rejection of bad and oversized samples,
// failed writes counted and logged, the dispatcher thread.

#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <thread>
#include <vector>

#include "common/bus/dispatcher.hpp"
#include "common/bus/loan.hpp"
#include "common/bus/messages.hpp"
#include "common/bus/reader.hpp"
#include "common/bus/sequence.hpp"
#include "common/bus/topic_name.hpp"
#include "common/bus/writer.hpp"
#include "tests/unit/bus/bus_test_util.hpp"

namespace farsight::bus {
namespace {

using test::takeAtLeast;
using test::waitUntil;

class BusTest : public ::testing::Test {
 protected:
  test::TestDomain domain_;
  Participant participant_{ParticipantOptions{domain_.id(), "bus_test"}};
};

// An Image over `pixels` (mono8, one row per `width` bytes).
struct TestImage {
  std::string encoding = "mono8";
  std::string frame = "camera";
  std::vector<std::uint8_t> pixels;
  msg::Image image{};

  TestImage(std::uint32_t width, std::uint32_t height, std::uint8_t seed = 0) : pixels(std::size_t{width} * height) {
    for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<std::uint8_t>(i * 31 + seed);
    image.header.stamp.sec = 42;
    image.header.stamp.nanosec = 7;
    image.header.frame_id = borrow(frame);
    image.width = width;
    image.height = height;
    image.encoding = borrow(encoding);
    image.step = width;
    borrow(image.data, pixels);
  }
};

TEST(TopicName, AddsTheRos2Prefix) {
  EXPECT_EQ(topicName("map"), "rt/map");
  EXPECT_EQ(topicName("/map"), "rt/map");
  EXPECT_EQ(topicName("rt/map"), "rt/map");
  EXPECT_EQ(topicName("farsight/health"), "rt/farsight/health");
}

TEST_F(BusTest, TypedRoundTripKeepsEveryFieldAndByte) {
  Writer<msg::Image> writer(participant_, "test/image");
  Reader<msg::Image> reader(participant_, "test/image");
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(5)));

  TestImage sent(1024, 1024, 3);  // 1 MiB
  ASSERT_TRUE(writer.write(sent.image).ok());

  bool received = false;
  takeAtLeast(reader, 1, [&](const msg::Image& image) {
    received = true;
    EXPECT_EQ(image.header.stamp.sec, 42);
    EXPECT_EQ(image.header.stamp.nanosec, 7u);
    EXPECT_STREQ(image.header.frame_id, "camera");
    EXPECT_STREQ(image.encoding, "mono8");
    EXPECT_EQ(image.width, 1024u);
    EXPECT_EQ(image.height, 1024u);
    EXPECT_EQ(image.step, 1024u);
    ASSERT_EQ(image.data._length, sent.pixels.size());
    EXPECT_EQ(std::memcmp(image.data._buffer, sent.pixels.data(), sent.pixels.size()), 0);
  });
  EXPECT_TRUE(received);
  EXPECT_EQ(reader.stats().samples_in.load(), 1u);
  EXPECT_EQ(reader.stats().rejected.load(), 0u);
  EXPECT_EQ(outstandingLoans(), 0);
}

TEST_F(BusTest, ProfilesMatchAsTheirQosRequires) {
  // Reliable sensor writer and reader match.
  Writer<msg::Twist> sensor_writer(participant_, "test/qos_a", QosOptions{QosProfile::kSensor});
  Reader<msg::Twist> sensor_reader(participant_, "test/qos_a", ReaderOptions{QosOptions{QosProfile::kSensor}});
  EXPECT_TRUE(sensor_writer.waitForReaders(1, std::chrono::seconds(5)));

  // A best-effort writer offers less than a reliable reader requests: no match.
  Writer<msg::Twist> best_effort(participant_, "test/qos_b", QosOptions{QosProfile::kSensor, 0, true});
  Reader<msg::Twist> reliable(participant_, "test/qos_b", ReaderOptions{QosOptions{QosProfile::kSensor}});
  // A volatile writer offers less than a transient-local (state) reader requests: no match.
  Writer<msg::Twist> volatile_writer(participant_, "test/qos_c", QosOptions{QosProfile::kSensor});
  Reader<msg::Twist> state_reader(participant_, "test/qos_c", ReaderOptions{QosOptions{QosProfile::kState}});
  // A state writer serves a volatile reader.
  Writer<msg::Twist> state_writer(participant_, "test/qos_d", QosOptions{QosProfile::kState});
  Reader<msg::Twist> volatile_reader(participant_, "test/qos_d", ReaderOptions{QosOptions{QosProfile::kSensor}});
  EXPECT_TRUE(state_writer.waitForReaders(1, std::chrono::seconds(5)));

  // Matching is decided by now for the local pairs above; give remote-style discovery a moment anyway.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(best_effort.matchedReaders(), 0u);
  EXPECT_EQ(reliable.matchedWriters(), 0u);
  EXPECT_EQ(volatile_writer.matchedReaders(), 0u);
  EXPECT_EQ(state_reader.matchedWriters(), 0u);
  EXPECT_EQ(volatile_reader.matchedWriters(), 1u);
}

TEST_F(BusTest, TransientLocalLateJoinerGetsOnlyTheLastSample) {
  Writer<msg::Twist> writer(participant_, "test/state", QosOptions{QosProfile::kState});
  for (int i = 1; i <= 3; ++i) {
    msg::Twist twist{};
    twist.linear.x = i;
    ASSERT_TRUE(writer.write(twist).ok());
  }
  // Created after the writes.
  Reader<msg::Twist> late(participant_, "test/state", ReaderOptions{QosOptions{QosProfile::kState}});
  std::vector<double> seen;
  takeAtLeast(late, 1, [&](const msg::Twist& t) { seen.push_back(t.linear.x); });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  late.take([&](const msg::Twist& t) { seen.push_back(t.linear.x); });
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0], 3.0);
}

TEST_F(BusTest, LoanIsReturnedOnEveryPath) {
  // Deep enough that a burst spans several takes of kBatch samples.
  const QosOptions deep{QosProfile::kSensor, 4 * Reader<msg::Image>::kBatch};
  Writer<msg::Image> writer(participant_, "test/loans", deep);
  ReaderOptions options{deep};
  options.max_payload_bytes = 5000;
  Reader<msg::Image> reader(participant_, "test/loans", options);
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(5)));

  // 1. handled normally: the loan is out during the handler and back after.
  TestImage good(16, 16);
  ASSERT_TRUE(writer.write(good.image).ok());
  std::int64_t during = -1;
  EXPECT_EQ(takeAtLeast(reader, 1, [&](const msg::Image&) { during = outstandingLoans(); }), 1u);
  EXPECT_EQ(during, 1);
  EXPECT_EQ(outstandingLoans(), 0);

  // 2. the handler throws: the sample is rejected, the loan still returned.
  ASSERT_TRUE(writer.write(good.image).ok());
  ASSERT_TRUE(waitUntil([&] {
    reader.take([](const msg::Image&) { throw std::runtime_error("handler bug"); });
    return reader.stats().rejected.load() == 1;
  }));
  EXPECT_EQ(outstandingLoans(), 0);

  // 3. validation refuses the sample before any handler: loan returned.
  TestImage bad(16, 16);
  bad.image.step = 17;  // data no longer step*height
  ASSERT_TRUE(writer.write(bad.image).ok());
  ASSERT_TRUE(waitUntil([&] {
    reader.take([](const msg::Image&) { ADD_FAILURE() << "an invalid sample reached the handler"; });
    return reader.stats().rejected.load() == 2;
  }));
  EXPECT_EQ(outstandingLoans(), 0);

  // 4. a batch larger than one take: every loan returned.
  for (int i = 0; i < 3 * Reader<msg::Image>::kBatch; ++i) ASSERT_TRUE(writer.write(good.image).ok());
  ASSERT_TRUE(writer.waitForAcks(std::chrono::seconds(5)).ok());
  std::int64_t most_out = 0;
  EXPECT_EQ(reader.take([&](const msg::Image&) { most_out = std::max(most_out, outstandingLoans()); }),
            std::size_t{3 * Reader<msg::Image>::kBatch});
  EXPECT_EQ(most_out, 1);  // one batch at a time
  EXPECT_EQ(outstandingLoans(), 0);
}

TEST_F(BusTest, BadAndOversizedSamplesAreRejectedAndCounted) {
  Writer<msg::Image> writer(participant_, "test/reject");
  ReaderOptions options;
  options.max_payload_bytes = 1000;
  Reader<msg::Image> reader(participant_, "test/reject", options);
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(5)));

  TestImage inconsistent(10, 10);
  inconsistent.image.height = 11;  // claims 110 bytes, carries 100
  TestImage oversized(40, 40);     // 1600 bytes > 1000
  TestImage fine(20, 20);
  ASSERT_TRUE(writer.write(inconsistent.image).ok());
  ASSERT_TRUE(writer.write(oversized.image).ok());
  ASSERT_TRUE(writer.write(fine.image).ok());

  std::vector<std::uint32_t> widths;
  takeAtLeast(reader, 1, [&](const msg::Image& image) { widths.push_back(image.width); });
  ASSERT_TRUE(waitUntil([&] { return reader.stats().samples_in.load() == 3; }));
  EXPECT_EQ(widths, std::vector<std::uint32_t>{20});
  EXPECT_EQ(reader.stats().rejected.load(), 2u);
  // The rejections are in the participant's stats, which health publishes.
  bool found = false;
  for (const auto& s : participant_.stats().snapshot()) {
    if (s.topic == "rt/test/reject") {
      found = true;
      EXPECT_EQ(s.rejected, 2u);
      EXPECT_EQ(s.samples_in, 3u);
      EXPECT_EQ(s.samples_out, 3u);
    }
  }
  EXPECT_TRUE(found);
}

// A write that sends nothing is counted in the topic stats with its reason
// and logged with the topic, once per interval (STYLE.md §4), whether the
// caller takes the Status (write) or not (publish). The failure here is
// real: the writer's DDS entity is gone.
TEST_F(BusTest, FailedWriteIsCountedAndLoggedRateLimited) {
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(16);
  const auto previous = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("bus_test", sink));
  Writer<msg::Twist> writer(participant_, "test/write_failure");
  ASSERT_EQ(dds_delete(writer.handle()), DDS_RETCODE_OK);
  const msg::Twist twist{};
  const Status failed = writer.write(twist);
  writer.publish(twist);
  spdlog::set_default_logger(previous);

  ASSERT_FALSE(failed);
  const std::string prefix = "writing rt/test/write_failure: ";
  ASSERT_EQ(failed.error().message.rfind(prefix, 0), 0u) << failed.error().message;
  const std::string reason = failed.error().message.substr(prefix.size());
  EXPECT_FALSE(reason.empty());
  bool found = false;
  for (const auto& s : participant_.stats().snapshot()) {
    if (s.topic != "rt/test/write_failure") continue;
    found = true;
    EXPECT_EQ(s.write_failures, 2u);
    EXPECT_EQ(s.samples_out, 0u);
    EXPECT_EQ(s.last_write_failure, reason);
  }
  EXPECT_TRUE(found);
  // One line within the interval: the second failure is counted, its line suppressed.
  const auto lines = sink->last_formatted();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find(prefix + reason), std::string::npos) << lines[0];
}

TEST_F(BusTest, OneTopicNameCannotCarryTwoTypes) {
  Writer<msg::Twist> twist(participant_, "test/typed");
  EXPECT_THROW(Writer<msg::Image>(participant_, "test/typed"), BusError);
}

TEST_F(BusTest, DispatcherRunsHandlersAndTimersOnItsOwnThread) {
  Writer<msg::Twist> writer(participant_, "test/dispatch", QosOptions{QosProfile::kEvent});
  Reader<msg::Twist> reader(participant_, "test/dispatch", ReaderOptions{QosOptions{QosProfile::kEvent}});
  Dispatcher dispatcher(participant_);
  std::atomic<int> received{0};
  std::atomic<int> ticks{0};
  std::thread::id handler_thread, timer_thread;
  dispatcher.subscribe(reader, [&](const msg::Twist& t) {
    handler_thread = std::this_thread::get_id();
    received += static_cast<int>(t.linear.x);
  });
  dispatcher.every(std::chrono::milliseconds(20), "tick", [&] {
    timer_thread = std::this_thread::get_id();
    ++ticks;
  });
  dispatcher.start();
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(5)));
  for (int i = 0; i < 10; ++i) {
    msg::Twist t{};
    t.linear.x = 1;
    ASSERT_TRUE(writer.write(t).ok());
  }
  EXPECT_TRUE(waitUntil([&] { return received.load() == 10 && ticks.load() >= 3; }));
  dispatcher.stop();
  EXPECT_FALSE(dispatcher.running());
  EXPECT_NE(handler_thread, std::this_thread::get_id());
  EXPECT_EQ(handler_thread, timer_thread);
  const int ticks_at_stop = ticks.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  EXPECT_EQ(ticks.load(), ticks_at_stop);
}

}  // namespace
}  // namespace farsight::bus
