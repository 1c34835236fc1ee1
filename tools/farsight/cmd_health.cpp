// farsight health: listens to rt/farsight/health and prints each service's
// latest report, then key=value totals for scripts.

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "common/bus/reader.hpp"
#include "common/bus/sequence.hpp"
#include "common/runtime/health.hpp"
#include "common/runtime/lifecycle.hpp"
#include "tools/farsight/cli_participant.hpp"
#include "tools/farsight/commands.hpp"

namespace farsight::cli {
namespace {

struct TopicLine {
  std::string topic;
  std::uint64_t in = 0, out = 0, rejected = 0, write_failures = 0;
  std::string last_write_failure;
  float p50 = 0, p99 = 0;
};
struct Report {
  std::string service, instance, detail;
  std::uint8_t state = 0;
  double uptime_s = 0;
  std::vector<TopicLine> topics;
};

int runHealth(double duration_s, std::optional<int> domain) {
  bus::Participant participant(cliParticipantOptions("farsight/health", domain));
  bus::Reader<msg::Health> reader(participant, runtime::kHealthTopic,
                                  bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kState, 64}});
  std::map<std::string, Report> reports;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
  while (std::chrono::steady_clock::now() < deadline) {
    reader.take([&](const msg::Health& h) {
      Report r;
      r.service = std::string(bus::view(h.service));
      r.instance = std::string(bus::view(h.instance));
      r.detail = std::string(bus::view(h.detail));
      r.state = h.state;
      r.uptime_s = h.uptime_s;
      for (const auto& t : bus::view(h.topics)) {
        r.topics.push_back({std::string(bus::view(t.topic)), t.samples_in, t.samples_out, t.rejected,
                            t.write_failures, std::string(bus::view(t.last_write_failure)), t.latency_p50_ms,
                            t.latency_p99_ms});
      }
      reports[r.service + "/" + r.instance] = std::move(r);
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::uint64_t rejected = 0, write_failures = 0;
  for (const auto& [key, r] : reports) {
    std::printf("%-32s %-13s up %8.1f s  %s\n", key.c_str(),
                runtime::stateName(static_cast<runtime::LifecycleState>(r.state)), r.uptime_s, r.detail.c_str());
    for (const auto& t : r.topics) {
      std::printf("    %-40s in %10llu  out %10llu  rejected %6llu  p50 %7.2f ms  p99 %7.2f ms\n", t.topic.c_str(),
                  static_cast<unsigned long long>(t.in), static_cast<unsigned long long>(t.out),
                  static_cast<unsigned long long>(t.rejected), static_cast<double>(t.p50), static_cast<double>(t.p99));
      if (t.write_failures > 0) {
        std::printf("    %-40s write failures %llu, last: %s\n", "", static_cast<unsigned long long>(t.write_failures),
                    t.last_write_failure.c_str());
      }
      rejected += t.rejected;
      write_failures += t.write_failures;
    }
  }
  std::printf("services=%zu\nrejected_total=%llu\nwrite_failures_total=%llu\n", reports.size(),
              static_cast<unsigned long long>(rejected), static_cast<unsigned long long>(write_failures));
  return 0;
}

}  // namespace

void addHealthCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("health", "Print the health reports of the services on the bus");
  auto duration = std::make_shared<double>(2.0);
  auto domain = std::make_shared<std::optional<int>>();
  cmd->add_option("--duration", *duration, "Seconds to listen")->capture_default_str()->check(CLI::Range(0.1, 3600.0));
  cmd->add_option("-d,--domain", *domain, "DDS domain id (default: FARSIGHT_DOMAIN_ID, ROS_DOMAIN_ID, 0)")
      ->check(CLI::Range(0, 232));
  cmd->callback([=] { throw CLI::RuntimeError(runHealth(*duration, *domain)); });
}

}  // namespace farsight::cli
