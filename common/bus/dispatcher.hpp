#pragma once
// Dispatcher: the one thread a service's handlers run on. It waits on a
// DDS waitset for any of its readers to have data, drains that reader through
// its handler, and runs periodic timers between. Handlers and timers never
// run concurrently, so service state needs no locks.
//
// Register readers and timers before start(); stop() (or the destructor)
// wakes the thread and joins it. start/stop are not thread safe with each
// other; stop() may be called from a signal-watching thread.

#include <dds/dds.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "common/bus/entity.hpp"
#include "common/bus/participant.hpp"
#include "common/bus/reader.hpp"

namespace farsight::bus {

class Dispatcher {
 public:
  explicit Dispatcher(Participant& participant);
  ~Dispatcher();
  Dispatcher(const Dispatcher&) = delete;
  Dispatcher& operator=(const Dispatcher&) = delete;

  // Calls handler for every sample `reader` receives. The reader must outlive the dispatcher's run.
  template <typename T, typename Handler>
  void subscribe(Reader<T>& reader, Handler handler) {
    addSource(reader.handle(), [&reader, handler = std::move(handler)]() mutable { reader.take(handler); });
  }

  // Runs fn every `period`, first one period after start(). A timer that
  // throws is logged and keeps its schedule.
  void every(std::chrono::milliseconds period, std::string name, std::function<void()> fn);

  void start();              // runs the loop on the dispatcher's own thread
  void run();                // runs the loop on the calling thread until stop()
  void stop();               // wakes the loop and, if started, joins its thread
  bool running() const { return running_.load(); }

 private:
  struct Timer {
    std::chrono::milliseconds period;
    std::chrono::steady_clock::time_point next;
    std::string name;
    std::function<void()> fn;
  };

  void addSource(dds_entity_t reader, std::function<void()> drain);
  void loop();
  std::chrono::steady_clock::time_point runDueTimers();

  Participant& participant_;
  Entity waitset_;
  std::vector<Entity> conditions_;
  std::vector<std::function<void()>> drains_;
  std::vector<Timer> timers_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_requested_{false};
};

}  // namespace farsight::bus
