#pragma once
// DomainLease: a DDS domain id that no other test process on this machine
// holds, so tests can run in parallel (ctest -j) without hearing each other.
// Ids are claimed with flock() on /tmp/farsight-test-domains/<id>.lock and
// released when the lease (or the process) ends. Also points CYCLONEDDS_URI
// at the loopback config if the environment did not set one.

#include <dds/dds.h>

namespace farsight::test {

class DomainLease {
 public:
  DomainLease();
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;

  dds_domainid_t id() const { return id_; }

 private:
  dds_domainid_t id_ = 0;
  int fd_ = -1;
};

}  // namespace farsight::test
