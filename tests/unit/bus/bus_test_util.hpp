#pragma once
// Shared pieces of the bus tests: a participant on a leased domain and
// polling helpers with timeouts (no sleeps that merely hope).

#include <chrono>
#include <thread>

#include "common/bus/participant.hpp"
#include "common/bus/reader.hpp"
#include "tests/support/test_domain.hpp"

namespace farsight::test {

template <typename Predicate>
bool waitUntil(Predicate predicate, std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!predicate()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

// Takes from `reader` until `count` samples reached the handler or the timeout passed.
template <typename T, typename Handler>
std::size_t takeAtLeast(bus::Reader<T>& reader, std::size_t count, Handler&& handler,
                        std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
  std::size_t got = 0;
  waitUntil([&] {
    got += reader.take(handler);
    return got >= count;
  }, timeout);
  return got;
}

}  // namespace farsight::test
