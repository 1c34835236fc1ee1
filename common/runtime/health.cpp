#include "common/runtime/health.hpp"

#include <vector>

#include "common/bus/sequence.hpp"
#include "common/runtime/clock.hpp"

namespace farsight::runtime {

HealthPublisher::HealthPublisher(bus::Participant& participant, std::string service, std::string instance,
                                 const Lifecycle& lifecycle)
    : participant_(participant),
      service_(std::move(service)),
      instance_(std::move(instance)),
      lifecycle_(lifecycle),
      start_(std::chrono::steady_clock::now()),
      writer_(participant, kHealthTopic, bus::QosOptions{bus::QosProfile::kState}) {}

void HealthPublisher::publish() {
  const auto topics = participant_.stats().snapshot();
  std::vector<msg::TopicHealth> entries;
  entries.reserve(topics.size());
  for (const auto& t : topics) {
    if (t.topic == writer_.topic()) continue;  // reporting on the report itself says nothing
    msg::TopicHealth e{};
    e.topic = bus::borrow(t.topic);
    e.samples_in = t.samples_in;
    e.samples_out = t.samples_out;
    e.rejected = t.rejected;
    e.write_failures = t.write_failures;
    e.last_write_failure = bus::borrow(t.last_write_failure);
    e.latency_samples = t.latency.count;
    e.latency_p50_ms = t.latency.p50_ms;
    e.latency_p90_ms = t.latency.p90_ms;
    e.latency_p99_ms = t.latency.p99_ms;
    e.latency_max_ms = t.latency.max_ms;
    entries.push_back(e);
  }
  const std::string frame;
  const std::string detail = lifecycle_.detail();
  msg::Health health{};
  health.header.stamp = wallTimeNow();
  health.header.frame_id = bus::borrow(frame);
  health.service = bus::borrow(service_);
  health.instance = bus::borrow(instance_);
  health.state = static_cast<std::uint8_t>(lifecycle_.state());
  health.detail = bus::borrow(detail);
  health.uptime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  bus::borrow(health.topics, entries);
  writer_.publish(health);
}

}  // namespace farsight::runtime
