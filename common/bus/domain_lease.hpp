#pragma once
// DomainLease: a DDS domain id that no other FarSight process on this
// machine holds while the lease lives, so that test processes (ctest -j) and
// closed-loop runs (farsight sim-test, farsight demo) started side by side
// never hear one another. Ids are claimed with flock() on
// /tmp/farsight-domains/<id>.lock, released when the lease (or the process)
// ends. Ids below 100 are left to people running services by hand.
// Not copyable; movable.

#include <dds/dds.h>

#include "common/core/result.hpp"

namespace farsight::bus {

class DomainLease {
 public:
  static constexpr int kFirstId = 100;
  static constexpr int kLastId = 230;

  // The first free id from a pid-dependent start (parallel processes rarely
  // contend for one lock). Error: every id in kFirstId..kLastId is held.
  static Result<DomainLease> claim();

  DomainLease(DomainLease&& other) noexcept : id_(other.id_), fd_(other.fd_) { other.fd_ = -1; }
  DomainLease& operator=(DomainLease&& other) noexcept;
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  ~DomainLease();

  dds_domainid_t id() const { return id_; }

 private:
  DomainLease(dds_domainid_t id, int fd) : id_(id), fd_(fd) {}
  void release();

  dds_domainid_t id_ = 0;
  int fd_ = -1;
};

}  // namespace farsight::bus
