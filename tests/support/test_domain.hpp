#pragma once
// TestDomain: bus::DomainLease (an id no other FarSight process
// on this machine holds, so tests can run in parallel without hearing each
// other), and CYCLONEDDS_URI pointed at the loopback config if the
// environment did not set one.

#include <dds/dds.h>

#include "common/bus/domain_lease.hpp"

namespace farsight::test {

class TestDomain {
 public:
  TestDomain();  // throws when every id is held
  dds_domainid_t id() const { return lease_.id(); }

 private:
  static bus::DomainLease claim();
  bus::DomainLease lease_;
};

}  // namespace farsight::test
