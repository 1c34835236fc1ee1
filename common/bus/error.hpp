#pragma once
// Errors of the bus layer. Creating entities (participant, topic, reader,
// writer) throws BusError: without them a service cannot run, and main()
// reports it. Per-sample operations return Status instead.

#include <dds/dds.h>

#include <stdexcept>
#include <string>

namespace farsight::bus {

class BusError : public std::runtime_error {
 public:
  BusError(const std::string& what, dds_return_t code)
      : std::runtime_error(what + ": " + dds_strretcode(code)), code_(code) {}
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// Throws BusError naming `what` when a dds_* call returned an error (< 0).
inline dds_return_t checkDds(dds_return_t rc, const std::string& what) {
  if (rc < 0) throw BusError(what, rc);
  return rc;
}

}  // namespace farsight::bus
