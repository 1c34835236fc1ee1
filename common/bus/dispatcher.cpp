#include "common/bus/dispatcher.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "common/bus/error.hpp"

namespace farsight::bus {

Dispatcher::Dispatcher(Participant& participant) : participant_(participant) {
  waitset_ = Entity(checkDds(dds_create_waitset(participant.handle()), "creating waitset"));
}

Dispatcher::~Dispatcher() { stop(); }

void Dispatcher::addSource(dds_entity_t reader, std::function<void()> drain) {
  // A read condition on any sample state: the reader triggers it while it holds data.
  Entity condition(checkDds(dds_create_readcondition(reader, DDS_ANY_STATE), "creating read condition"));
  const auto index = static_cast<dds_attach_t>(drains_.size());
  checkDds(dds_waitset_attach(waitset_.get(), condition.get(), index), "attaching read condition");
  conditions_.push_back(std::move(condition));
  drains_.push_back(std::move(drain));
}

void Dispatcher::every(std::chrono::milliseconds period, std::string name, std::function<void()> fn) {
  timers_.push_back(Timer{period, {}, std::move(name), std::move(fn)});
}

void Dispatcher::start() {
  if (running_.exchange(true)) return;
  stop_requested_ = false;
  dds_waitset_set_trigger(waitset_.get(), false);
  thread_ = std::thread([this] { loop(); });
}

void Dispatcher::run() {
  if (running_.exchange(true)) return;
  stop_requested_ = false;
  dds_waitset_set_trigger(waitset_.get(), false);
  loop();
}

void Dispatcher::stop() {
  stop_requested_ = true;
  if (waitset_) dds_waitset_set_trigger(waitset_.get(), true);
  if (thread_.joinable()) thread_.join();
}

std::chrono::steady_clock::time_point Dispatcher::runDueTimers() {
  const auto now = std::chrono::steady_clock::now();
  auto next = now + std::chrono::seconds(1);
  for (auto& timer : timers_) {
    if (now >= timer.next) {
      try {
        timer.fn();
      } catch (const std::exception& e) {
        participant_.rejectionLog().warn("timer " + timer.name, std::string("failed: ") + e.what());
      }
      // Keep the schedule (no drift), but skip missed periods instead of bursting.
      timer.next += timer.period;
      if (timer.next <= now) timer.next = now + timer.period;
    }
    next = std::min(next, timer.next);
  }
  return next;
}

void Dispatcher::loop() {
  const auto start = std::chrono::steady_clock::now();
  for (auto& timer : timers_) timer.next = start + timer.period;
  std::vector<dds_attach_t> triggered(std::max<std::size_t>(drains_.size(), 1));
  while (!stop_requested_) {
    const auto next_timer = runDueTimers();
    const auto wait = std::max(std::chrono::steady_clock::duration::zero(), next_timer - std::chrono::steady_clock::now());
    const dds_return_t n = dds_waitset_wait(waitset_.get(), triggered.data(), triggered.size(),
                                            std::chrono::duration_cast<std::chrono::nanoseconds>(wait).count());
    if (n < 0) {
      spdlog::error("dispatcher: waitset wait failed: {}", dds_strretcode(n));
      break;
    }
    if (stop_requested_) break;
    for (dds_return_t i = 0; i < n; ++i) {
      const auto index = static_cast<std::size_t>(triggered[static_cast<std::size_t>(i)]);
      if (index < drains_.size()) drains_[index]();
    }
  }
  running_ = false;
}

}  // namespace farsight::bus
