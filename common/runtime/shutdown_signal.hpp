#pragma once
// Clean exit on SIGINT/SIGTERM. block() must run first thing in main(),
// before any thread (Cyclone's included) exists, so every thread inherits
// the blocked mask and the signals wait for wait() — no async handler, no
// work in signal context.

#include <csignal>

namespace farsight::runtime {

class ShutdownSignal {
 public:
  // Blocks SIGINT and SIGTERM for this thread and all threads created after.
  static void block();
  // Waits for SIGINT or SIGTERM; returns the signal number.
  static int wait();
  // Asks the process to shut down as if signalled (from any thread).
  static void request();
};

}  // namespace farsight::runtime
