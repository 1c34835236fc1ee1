#pragma once
// Where the project's binaries and the shared test data are.

#include <string>

#include "common/runtime/child_process.hpp"

namespace farsight::test {

using runtime::ChildProcess;

// Path of a binary built by this project (FARSIGHT_BIN_DIR overrides the build's bin/).
std::string binaryPath(const std::string& name);

// shared/data beside the checkout (FARSIGHT_DATA_DIR overrides); tests that
// need it skip when it is absent.
std::string dataDir();

}  // namespace farsight::test
