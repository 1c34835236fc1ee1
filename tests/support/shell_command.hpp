#pragma once
// Runs a shell command line as a user would type it and keeps what it
// printed: for tests of the `farsight` CLI's key=value output.
#include <string>

namespace farsight::test {

struct CommandResult {
  int exit_code = -1;   // -1 when it could not be started or did not exit normally
  std::string output;   // stdout and stderr, interleaved
};

// `command` goes to /bin/sh with stderr joined to stdout.
CommandResult runShellCommand(const std::string& command);

}  // namespace farsight::test
