#include "tests/support/test_domain.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace farsight::test {
namespace {

void ensureLoopbackConfig() {
  if (std::getenv("CYCLONEDDS_URI") != nullptr) return;
  const char* source = std::getenv("FARSIGHT_SOURCE_DIR");
  const std::string root = source != nullptr ? source : FARSIGHT_SOURCE_DIR_DEFAULT;
  setenv("CYCLONEDDS_URI", ("file://" + root + "/deploy/dds/loopback.xml").c_str(), 0);
}

}  // namespace

bus::DomainLease TestDomain::claim() {
  ensureLoopbackConfig();
  auto lease = bus::DomainLease::claim();
  if (!lease) throw std::runtime_error(lease.error().message);
  return std::move(*lease);
}

TestDomain::TestDomain() : lease_(claim()) {}

}  // namespace farsight::test
