#pragma once
// ChildProcess: another program (a service binary) started by this one — the
// demo and the tests start whole systems this way — with its stderr captured
// to a file. The destructor kills what is still running, so nothing is left
// behind when the starter stops early.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace farsight::runtime {

class ChildProcess {
 public:
  // Starts `program` with `args` and extra environment `env` ("K=V"); its
  // stderr goes to `log_path` (a temporary file when empty). Throws
  // std::runtime_error if it cannot be started.
  ChildProcess(const std::string& program, const std::vector<std::string>& args,
               const std::vector<std::string>& env = {}, const std::string& log_path = {});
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
  bool remove_log_ = true;
};

}  // namespace farsight::runtime
