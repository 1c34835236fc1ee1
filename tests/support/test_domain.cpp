#include "tests/support/test_domain.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace farsight::test {
namespace {
constexpr int kFirstId = 100;  // below: left to people running services by hand
constexpr int kLastId = 230;

void ensureLoopbackConfig() {
  if (std::getenv("CYCLONEDDS_URI") != nullptr) return;
  const char* source = std::getenv("FARSIGHT_SOURCE_DIR");
  const std::string root = source != nullptr ? source : FARSIGHT_SOURCE_DIR_DEFAULT;
  setenv("CYCLONEDDS_URI", ("file://" + root + "/deploy/dds/loopback.xml").c_str(), 0);
}
}  // namespace

DomainLease::DomainLease() {
  ensureLoopbackConfig();
  const std::string dir = "/tmp/farsight-test-domains";
  mkdir(dir.c_str(), 0777);
  // Start at a pid-dependent id so parallel processes rarely contend for the same lock.
  const int span = kLastId - kFirstId + 1;
  const int start = static_cast<int>(getpid()) % span;
  for (int k = 0; k < span; ++k) {
    const int id = kFirstId + (start + k) % span;
    const std::string path = dir + "/" + std::to_string(id) + ".lock";
    const int fd = open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
      id_ = static_cast<dds_domainid_t>(id);
      fd_ = fd;
      return;
    }
    close(fd);
  }
  throw std::runtime_error("no free test domain id in 100..230");
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) {
    flock(fd_, LOCK_UN);
    close(fd_);
  }
}

}  // namespace farsight::test
