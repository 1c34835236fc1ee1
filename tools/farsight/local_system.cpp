#include "tools/farsight/local_system.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>

namespace farsight::cli {

std::string ddsConfigUri() {
  if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri != nullptr && *uri != '\0') return uri;
  return std::string("file://") + FARSIGHT_SOURCE_DIR + "/deploy/dds/loopback.xml";
}

Result<LocalDomain> chooseDomain(std::optional<int> given) {
  if (given) return LocalDomain{*given, std::nullopt};
  auto lease = bus::DomainLease::claim();
  if (!lease) return lease.error();
  LocalDomain domain;
  domain.id = lease->id();
  domain.lease.emplace(std::move(*lease));
  return domain;
}

LocalSystem::LocalSystem(int domain_id, std::string log_dir, std::string log_level)
    : domain_id_(domain_id), log_dir_(std::move(log_dir)), log_level_(std::move(log_level)) {
  std::filesystem::create_directories(log_dir_);
  // Resolved once per process: a rebuild during a multi-run sim-test
  // replaces the executable, and /proc/self/exe then names a deleted file.
  static const std::string bin_dir = std::filesystem::canonical("/proc/self/exe").parent_path().string();
  bin_dir_ = bin_dir;
  setenv("CYCLONEDDS_URI", ddsConfigUri().c_str(), 1);
}

LocalSystem::~LocalSystem() { stopAll(); }

void LocalSystem::start(const std::string& name, const std::string& binary, std::vector<std::string> args) {
  args.insert(args.begin(), {"--domain", std::to_string(domain_id_), "--instance", name});
  if (!log_level_.empty()) args.insert(args.end(), {"--log-level", log_level_});
  processes_.emplace_back(name, std::make_unique<runtime::ChildProcess>(bin_dir_ + "/" + binary, args,
                                                                       std::vector<std::string>{},
                                                                       log_dir_ + "/" + name + ".log"));
}

std::map<std::string, int> LocalSystem::exited() {
  std::map<std::string, int> out;
  for (auto& [name, process] : processes_) {
    if (!process->running()) out[name] = process->wait(std::chrono::milliseconds(0)).value_or(-1);
  }
  return out;
}

void LocalSystem::stopAll() {
  for (auto& [name, process] : processes_) process->signal(SIGTERM);
  for (auto& [name, process] : processes_) {
    if (!process->wait(std::chrono::seconds(10))) process->signal(SIGKILL);
  }
  processes_.clear();
}

}  // namespace farsight::cli
