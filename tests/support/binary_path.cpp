#include "tests/support/binary_path.hpp"

#include <cstdlib>

namespace farsight::test {

std::string binaryPath(const std::string& name) {
  const char* dir = std::getenv("FARSIGHT_BIN_DIR");
  return std::string(dir != nullptr ? dir : FARSIGHT_BIN_DIR_DEFAULT) + "/" + name;
}

std::string dataDir() {
  const char* dir = std::getenv("FARSIGHT_DATA_DIR");
  return dir != nullptr ? dir : FARSIGHT_SOURCE_DIR_DEFAULT "/../shared/data";
}

}  // namespace farsight::test
