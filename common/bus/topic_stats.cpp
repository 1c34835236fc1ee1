#include "common/bus/topic_stats.hpp"

#include <algorithm>

namespace farsight::bus {

void LatencyWindow::record(float latency_ms) {
  std::lock_guard lock(mutex_);
  samples_[next_] = latency_ms;
  next_ = (next_ + 1) % kCapacity;
  size_ = std::min(size_ + 1, kCapacity);
}

LatencyWindow::Summary LatencyWindow::summarize() const {
  std::vector<float> sorted;
  {
    std::lock_guard lock(mutex_);
    sorted.assign(samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(size_));
  }
  Summary summary;
  if (sorted.empty()) return summary;
  std::sort(sorted.begin(), sorted.end());
  // Nearest-rank percentiles.
  auto rank = [&](double p) {
    const auto index = static_cast<std::size_t>(p * static_cast<double>(sorted.size() - 1) + 0.5);
    return sorted[std::min(index, sorted.size() - 1)];
  };
  summary.count = static_cast<std::uint32_t>(sorted.size());
  summary.p50_ms = rank(0.50);
  summary.p90_ms = rank(0.90);
  summary.p99_ms = rank(0.99);
  summary.max_ms = sorted.back();
  return summary;
}

void TopicStats::recordWriteFailure(const std::string& reason) {
  write_failures.fetch_add(1, std::memory_order_relaxed);
  std::lock_guard lock(failure_mutex_);
  last_write_failure_ = reason;
}

std::string TopicStats::lastWriteFailure() const {
  std::lock_guard lock(failure_mutex_);
  return last_write_failure_;
}

std::shared_ptr<TopicStats> StatsRegistry::forTopic(const std::string& topic) {
  std::lock_guard lock(mutex_);
  auto& entry = stats_[topic];
  if (!entry) entry = std::make_shared<TopicStats>();
  return entry;
}

std::vector<TopicStatsSnapshot> StatsRegistry::snapshot() const {
  std::lock_guard lock(mutex_);
  std::vector<TopicStatsSnapshot> out;
  out.reserve(stats_.size());
  for (const auto& [topic, stats] : stats_) {
    TopicStatsSnapshot s;
    s.topic = topic;
    s.samples_in = stats->samples_in.load();
    s.samples_out = stats->samples_out.load();
    s.rejected = stats->rejected.load();
    s.write_failures = stats->write_failures.load();
    s.last_write_failure = stats->lastWriteFailure();
    s.latency = stats->latency.summarize();
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace farsight::bus
