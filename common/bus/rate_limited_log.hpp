#pragma once
// A log line at most once per interval per key, with the count of lines
// suppressed in between: a flood of bad messages must not flood the log, but
// none may go unreported (STYLE.md §4). Thread safe.

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace farsight::bus {

class RateLimitedLog {
 public:
  explicit RateLimitedLog(std::chrono::milliseconds interval = std::chrono::seconds(1))
      : interval_(interval) {}

  // Logs "<key>: <message>" as a warning unless `key` logged within the interval.
  void warn(const std::string& key, const std::string& message);

 private:
  struct Entry {
    std::chrono::steady_clock::time_point last{};
    std::uint64_t suppressed = 0;
  };
  std::chrono::milliseconds interval_;
  std::mutex mutex_;
  std::map<std::string, Entry> entries_;
};

}  // namespace farsight::bus
