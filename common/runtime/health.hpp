#pragma once
// HealthPublisher: publishes farsight/health (rt/farsight/health) once a
// period: the service's name, instance, lifecycle state, uptime, and per topic
// from the participant's topic stats the samples in / out / rejected, the
// failed writes with the last one's reason, and handler-latency percentiles.
// State QoS, so a monitor that starts late sees every service's latest
// report at once.

#include <chrono>
#include <string>

#include "common/bus/messages.hpp"
#include "common/bus/participant.hpp"
#include "common/bus/writer.hpp"
#include "common/runtime/lifecycle.hpp"

namespace farsight::runtime {

inline constexpr const char* kHealthTopic = "farsight/health";

class HealthPublisher {
 public:
  HealthPublisher(bus::Participant& participant, std::string service, std::string instance, const Lifecycle& lifecycle);

  // Writes one report now. Called by the dispatcher's timer, and once more on shutdown.
  void publish();

 private:
  bus::Participant& participant_;
  std::string service_;
  std::string instance_;
  const Lifecycle& lifecycle_;
  std::chrono::steady_clock::time_point start_;
  bus::Writer<msg::Health> writer_;
};

}  // namespace farsight::runtime
