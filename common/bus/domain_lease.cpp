#include "common/bus/domain_lease.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <string>

namespace farsight::bus {

Result<DomainLease> DomainLease::claim() {
  const std::string dir = "/tmp/farsight-domains";
  mkdir(dir.c_str(), 0777);
  const int span = kLastId - kFirstId + 1;
  const int start = static_cast<int>(getpid()) % span;
  for (int k = 0; k < span; ++k) {
    const int id = kFirstId + (start + k) % span;
    const std::string path = dir + "/" + std::to_string(id) + ".lock";
    const int fd = open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) return DomainLease(static_cast<dds_domainid_t>(id), fd);
    close(fd);
  }
  return makeError("no free DDS domain id in " + std::to_string(kFirstId) + ".." + std::to_string(kLastId) +
                   " (every lock in " + dir + " is held)");
}

DomainLease& DomainLease::operator=(DomainLease&& other) noexcept {
  if (this != &other) {
    release();
    id_ = other.id_;
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

DomainLease::~DomainLease() { release(); }

void DomainLease::release() {
  if (fd_ < 0) return;
  flock(fd_, LOCK_UN);
  close(fd_);
  fd_ = -1;
}

}  // namespace farsight::bus
