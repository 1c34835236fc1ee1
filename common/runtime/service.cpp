#include "common/runtime/service.hpp"

#include <spdlog/spdlog.h>

#include <csignal>
#include <exception>
#include <memory>
#include <optional>

#include "common/core/version.hpp"
#include "common/runtime/health.hpp"
#include "common/runtime/logging.hpp"
#include "common/runtime/shutdown_signal.hpp"

namespace farsight::runtime {
namespace {

// Keys every service's file may carry beside its own.
struct RuntimeConfig {
  int health_period_ms = 1000;

  void read(const ConfigReader& config) {
    const ConfigReader runtime = config.section("runtime");
    runtime.readInRange("health_period_ms", health_period_ms, 10, 60000);
  }
};

std::string defaultInstance(const std::string& name) {
  return name.starts_with("farsight-") ? name.substr(9) : name;
}

}  // namespace

void ServiceContext::requestShutdown(int exit_code) {
  exit_code_ = exit_code;
  ShutdownSignal::request();
}

std::string versionLine(const std::string& name) {
  return name + " " + kVersion + " (" + kGitDescribe + ")";
}

int runService(int argc, char** argv, const ServiceInfo& info, Service& service) {
  // Before any thread exists, so all of them inherit the mask (shutdown_signal.hpp).
  ShutdownSignal::block();

  CLI::App app(info.description, info.name);
  std::string config_path;
  std::string instance = defaultInstance(info.name);
  std::optional<int> domain;
  LoggingOptions logging{info.name, "", "info", LogFormat::kText};
  std::string log_format = "text";
  app.add_option("-c,--config", config_path, "YAML configuration file (defaults apply to absent keys)")
      ->check(CLI::ExistingFile);
  app.add_option("-i,--instance", instance, "Instance name, unique per service on the bus")->capture_default_str();
  app.add_option("-d,--domain", domain, "DDS domain id (default: FARSIGHT_DOMAIN_ID, ROS_DOMAIN_ID, 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--log-level", logging.level, "trace, debug, info, warn, error, critical, off")
      ->capture_default_str();
  app.add_option("--log-format", log_format, "text or json")->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  app.set_version_flag("-V,--version", versionLine(info.name));
  service.addOptions(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  logging.instance = instance;
  logging.format = log_format == "json" ? LogFormat::kJson : LogFormat::kText;
  if (Status s = initLogging(logging); !s) {
    std::fprintf(stderr, "%s: %s\n", info.name.c_str(), s.error().message.c_str());
    return 2;
  }

  try {
    Lifecycle lifecycle;
    Result<ConfigReader> config = config_path.empty() ? Result<ConfigReader>(ConfigReader())
                                                      : ConfigReader::fromFile(config_path);
    if (!config) {
      spdlog::error("{}", config.error().message);
      return 2;
    }
    RuntimeConfig runtime_config;
    runtime_config.read(*config);
    service.configure(*config);
    if (Status s = config->finish(); !s) {
      spdlog::error("{}", s.error().message);
      return 2;
    }
    spdlog::info("{} starting{}", versionLine(info.name),
                 config_path.empty() ? " with default configuration" : " with " + config_path);

    bus::ParticipantOptions participant_options;
    if (domain) participant_options.domain_id = static_cast<dds_domainid_t>(*domain);
    participant_options.name = info.name + "/" + instance;
    bus::Participant participant(participant_options);
    bus::Dispatcher dispatcher(participant);
    HealthPublisher health(participant, info.name, instance, lifecycle);
    dispatcher.every(std::chrono::milliseconds(runtime_config.health_period_ms), "health", [&] { health.publish(); });

    ServiceContext context(participant, dispatcher, lifecycle, instance);
    if (Status s = service.activate(context); !s) {
      spdlog::error("activation failed: {}", s.error().message);
      return 1;
    }
    lifecycle.transition(LifecycleState::kActive, "domain " + std::to_string(participant.domainId()));
    health.publish();
    dispatcher.start();

    const int signal = ShutdownSignal::wait();
    lifecycle.transition(LifecycleState::kShuttingDown, signal == SIGINT ? "SIGINT" : "SIGTERM");
    dispatcher.stop();
    service.shutdown();
    health.publish();
    spdlog::info("stopped cleanly");
    return context.exitCode();
  } catch (const std::exception& e) {
    spdlog::critical("fatal: {}", e.what());
    return 1;
  }
}

}  // namespace farsight::runtime
