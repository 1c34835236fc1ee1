#pragma once
// A service's lifecycle: configuring -> active (<-> degraded) -> shutting
// down. Transitions are logged; the state is published in health. Thread safe.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

namespace farsight::runtime {

enum class LifecycleState : std::uint8_t {
  kConfiguring = 0,  // values match farsight::msg Health_Constants
  kActive = 1,
  kDegraded = 2,
  kShuttingDown = 3,
};

const char* stateName(LifecycleState state);

class Lifecycle {
 public:
  LifecycleState state() const { return state_.load(); }
  std::string detail() const;

  // Moves to `next` with a reason for the log and health. Returns false (and
  // changes nothing) for a move the lifecycle forbids, such as leaving
  // shutting-down.
  bool transition(LifecycleState next, const std::string& detail = {});

 private:
  std::atomic<LifecycleState> state_{LifecycleState::kConfiguring};
  mutable std::mutex mutex_;
  std::string detail_;
};

}  // namespace farsight::runtime
