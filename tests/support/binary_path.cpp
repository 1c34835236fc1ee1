#include "tests/support/binary_path.hpp"

#include <cstdlib>

namespace farsight::test {

std::string binaryPath(const std::string& name) {
  const char* dir = std::getenv("FARSIGHT_BIN_DIR");
  return std::string(dir != nullptr ? dir : FARSIGHT_BIN_DIR_DEFAULT) + "/" + name;
}

}  // namespace farsight::test
