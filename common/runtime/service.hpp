#pragma once
// The frame every FarSight service binary runs in: command line (--help,
// --version, --config, --instance, --domain, --log-level, --log-format),
// logging, YAML configuration validated before anything starts, the DDS
// participant and dispatcher thread, health once a second, and a clean exit
// on SIGINT/SIGTERM. A service implements Service; its main() is
//
//   int main(int argc, char** argv) {
//     MyService service;
//     return farsight::runtime::runService(argc, argv, {"farsight-my", "What it does"}, service);
//   }
//
// Exit codes: 0 clean shutdown, 1 runtime failure, 2 bad command line or configuration.

#include "common/core/cli11.hpp"

#include <atomic>
#include <string>

#include "common/bus/dispatcher.hpp"
#include "common/bus/participant.hpp"
#include "common/core/result.hpp"
#include "common/config/config_reader.hpp"
#include "common/runtime/lifecycle.hpp"

namespace farsight::runtime {

struct ServiceInfo {
  std::string name;         // binary name, e.g. "farsight-stereo"
  std::string description;  // one line for --help
};

// What a service gets to wire itself up in activate().
class ServiceContext {
 public:
  ServiceContext(bus::Participant& participant, bus::Dispatcher& dispatcher, Lifecycle& lifecycle,
                 std::string instance)
      : participant_(participant), dispatcher_(dispatcher), lifecycle_(lifecycle), instance_(std::move(instance)) {}

  bus::Participant& participant() { return participant_; }
  bus::Dispatcher& dispatcher() { return dispatcher_; }
  Lifecycle& lifecycle() { return lifecycle_; }
  const std::string& instance() const { return instance_; }

  // Ends the service as SIGTERM would, with this exit code (e.g. a replay
  // that reached the end of its data). Thread safe.
  void requestShutdown(int exit_code = 0);
  int exitCode() const { return exit_code_.load(); }

 private:
  bus::Participant& participant_;
  bus::Dispatcher& dispatcher_;
  Lifecycle& lifecycle_;
  std::string instance_;
  std::atomic<int> exit_code_{0};
};

class Service {
 public:
  virtual ~Service() = default;
  // Adds service-specific command-line options.
  virtual void addOptions(CLI::App& /*app*/) {}
  // Reads the service's keys (whole file) into its Config and validates it;
  // problems go to config.fail(key, why). Must not touch the bus.
  virtual void configure(const ConfigReader& config) = 0;
  // Creates readers and writers, subscribes handlers and timers. Runs once,
  // before the dispatcher starts. An error ends the service with exit code 1.
  virtual Status activate(ServiceContext& context) = 0;
  // After the dispatcher stopped: flush, persist. No handler runs any more.
  virtual void shutdown() {}
};

int runService(int argc, char** argv, const ServiceInfo& info, Service& service);

// "<name> <version> (<git describe>)", as printed by --version.
std::string versionLine(const std::string& name);

}  // namespace farsight::runtime
