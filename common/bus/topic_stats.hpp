#pragma once
// Per-topic counters that every reader and writer keeps, read by the health
// publisher. Thread safe: counters are atomics, the latency window a mutex.

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace farsight::bus {

// Handler latencies of the last kCapacity samples [ms].
class LatencyWindow {
 public:
  static constexpr std::size_t kCapacity = 1024;

  struct Summary {
    std::uint32_t count = 0;
    float p50_ms = 0, p90_ms = 0, p99_ms = 0, max_ms = 0;
  };

  void record(float latency_ms);
  Summary summarize() const;

 private:
  mutable std::mutex mutex_;
  std::array<float, kCapacity> samples_{};
  std::size_t next_ = 0;
  std::size_t size_ = 0;
};

struct TopicStats {
  std::atomic<std::uint64_t> samples_in{0};      // valid samples taken
  std::atomic<std::uint64_t> samples_out{0};     // samples written
  std::atomic<std::uint64_t> rejected{0};        // taken but refused (invalid, oversized, handler error)
  std::atomic<std::uint64_t> write_failures{0};  // write() calls that sent nothing
  LatencyWindow latency;

  // Counts one failed write and keeps its reason as the last one.
  void recordWriteFailure(const std::string& reason);
  std::string lastWriteFailure() const;  // "" when none failed

 private:
  mutable std::mutex failure_mutex_;
  std::string last_write_failure_;
};

struct TopicStatsSnapshot {
  std::string topic;
  std::uint64_t samples_in = 0, samples_out = 0, rejected = 0, write_failures = 0;
  std::string last_write_failure;  // reason of the last failed write, "" when none
  LatencyWindow::Summary latency;
};

// One TopicStats per topic name, shared by that topic's readers and writers
// in one participant.
class StatsRegistry {
 public:
  std::shared_ptr<TopicStats> forTopic(const std::string& topic);
  std::vector<TopicStatsSnapshot> snapshot() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<TopicStats>> stats_;
};

}  // namespace farsight::bus
