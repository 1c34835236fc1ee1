#pragma once
// ChildProcess: a real service binary started by a test, with its stderr
// captured to a file for the failure message. The destructor kills what is
// still running, so a failing test leaves no stray process.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace farsight::test {

// Path of a binary built by this project (FARSIGHT_BIN_DIR, set by ctest).
std::string binaryPath(const std::string& name);

class ChildProcess {
 public:
  // Starts `program` with `args` and extra environment `env` ("K=V").
  ChildProcess(const std::string& program, const std::vector<std::string>& args,
               const std::vector<std::string>& env = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  void signal(int sig);
  // Waits for exit; the exit code (128+signal if killed), or nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  // What the child wrote to stderr so far.
  std::string log() const;

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::string log_path_;
};

}  // namespace farsight::test
