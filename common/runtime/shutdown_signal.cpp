#include "common/runtime/shutdown_signal.hpp"

#include <pthread.h>
#include <unistd.h>

namespace farsight::runtime {
namespace {
sigset_t shutdownSet() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}
}  // namespace

void ShutdownSignal::block() {
  const sigset_t set = shutdownSet();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

int ShutdownSignal::wait() {
  const sigset_t set = shutdownSet();
  int signal = 0;
  while (sigwait(&set, &signal) != 0) {
  }
  return signal;
}

void ShutdownSignal::request() { kill(getpid(), SIGTERM); }

}  // namespace farsight::runtime
