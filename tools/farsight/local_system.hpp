#pragma once
// LocalSystem: FarSight services started as processes on this machine, each
// logging to <log_dir>/<name>.log, all on one DDS domain, stopped with
// SIGTERM (then SIGKILL) when the LocalSystem ends. The stand-in launcher of
// `farsight demo` until the deployment launcher exists.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/bus/domain_lease.hpp"
#include "common/core/result.hpp"
#include "common/runtime/child_process.hpp"

namespace farsight::cli {

class LocalSystem {
 public:
  // Binaries are looked up next to the running `farsight` executable.
  // log_level: every service's --log-level ("" = their default, info).
  LocalSystem(int domain_id, std::string log_dir, std::string log_level = "");
  ~LocalSystem();

  // Starts `binary` (e.g. "farsight-stereo") as `name` with `args`; throws
  // std::runtime_error if it cannot be started.
  void start(const std::string& name, const std::string& binary, std::vector<std::string> args);
  // Names of services that exited, with their exit codes.
  std::map<std::string, int> exited();
  void stopAll();

  int domainId() const { return domain_id_; }
  const std::string& logDir() const { return log_dir_; }

 private:
  int domain_id_;
  std::string log_dir_;
  std::string log_level_;
  std::string bin_dir_;
  std::vector<std::pair<std::string, std::unique_ptr<runtime::ChildProcess>>> processes_;
};

// CYCLONEDDS_URI if set, else the repository's loopback config: a demo on one
// machine must not reach out to the network.
std::string ddsConfigUri();

// The domain a local system runs on: the one given, or a free one held by a
// lease for as long as this lives (bus::DomainLease: a test or another run
// started beside it never shares it).
struct LocalDomain {
  int id = 0;
  std::optional<bus::DomainLease> lease;
};
Result<LocalDomain> chooseDomain(std::optional<int> given);
inline constexpr const char* kDomainHelp = "DDS domain id (default: a free one in 100..230, held while it runs)";

}  // namespace farsight::cli
