#include "common/bus/rate_limited_log.hpp"

#include <spdlog/spdlog.h>

namespace farsight::bus {

void RateLimitedLog::warn(const std::string& key, const std::string& message) {
  std::uint64_t suppressed = 0;
  {
    std::lock_guard lock(mutex_);
    auto& entry = entries_[key];
    const auto now = std::chrono::steady_clock::now();
    if (entry.last != std::chrono::steady_clock::time_point{} && now - entry.last < interval_) {
      ++entry.suppressed;
      return;
    }
    entry.last = now;
    suppressed = std::exchange(entry.suppressed, 0);
  }
  if (suppressed > 0) {
    spdlog::warn("{}: {} ({} similar suppressed)", key, message, suppressed);
  } else {
    spdlog::warn("{}: {}", key, message);
  }
}

}  // namespace farsight::bus
