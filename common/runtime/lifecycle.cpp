#include "common/runtime/lifecycle.hpp"

#include <spdlog/spdlog.h>

namespace farsight::runtime {

const char* stateName(LifecycleState state) {
  switch (state) {
    case LifecycleState::kConfiguring: return "configuring";
    case LifecycleState::kActive: return "active";
    case LifecycleState::kDegraded: return "degraded";
    case LifecycleState::kShuttingDown: return "shutting-down";
  }
  return "unknown";
}

std::string Lifecycle::detail() const {
  std::lock_guard lock(mutex_);
  return detail_;
}

bool Lifecycle::transition(LifecycleState next, const std::string& detail) {
  std::lock_guard lock(mutex_);
  const LifecycleState current = state_.load();
  const bool allowed =
      current != LifecycleState::kShuttingDown &&
      !(next == LifecycleState::kConfiguring) &&
      !(current == LifecycleState::kConfiguring && next == LifecycleState::kDegraded);
  if (!allowed) return false;
  if (current != next) {
    spdlog::info("lifecycle: {} -> {}{}{}", stateName(current), stateName(next), detail.empty() ? "" : ": ", detail);
  }
  state_ = next;
  detail_ = detail;
  return true;
}

}  // namespace farsight::runtime
