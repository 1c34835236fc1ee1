#pragma once
// Where the project's binaries are, for tests that start them.

#include <string>

#include "common/runtime/child_process.hpp"

namespace farsight::test {

using runtime::ChildProcess;

// Path of a binary built by this project (FARSIGHT_BIN_DIR, set by ctest).
std::string binaryPath(const std::string& name);

}  // namespace farsight::test
