#pragma once
// Named QoS profiles (DESIGN.md "Bus conventions"). Every profile sets the
// XCDR1 data representation explicitly so ROS 2 (rmw_cyclonedds) peers match.
//
//   sensor : reliable, volatile, keep-last `depth` (default 4): camera frames,
//            clouds, odometry; a late joiner gets only new samples.
//   state  : reliable, transient-local, keep-last 1: map, ground plane,
//            models, thresholds; a late joiner gets the latest at once.
//   event  : reliable, volatile, keep-last `depth` (default 32): bumper hits,
//            commands; deeper so bursts are not lost.

#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <string>

namespace farsight::bus {

enum class QosProfile { kSensor, kState, kEvent };

struct QosOptions {
  QosProfile profile = QosProfile::kSensor;
  std::int32_t depth = 0;  // keep-last depth; 0 = the profile's default
  // Best effort instead of reliable (sensor profile only): for high-rate data
  // where a stale sample is worth less than a fresh one.
  bool best_effort = false;
  // Keep all samples until delivered (bounded by `depth`, default 10000
  // samples) instead of the last `depth`: a writer then blocks rather than
  // overwrite, for bulk streams that must lose nothing (recording, replay).
  bool keep_all = false;
};

struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

// Builds the QoS of a profile. Never null.
QosPtr makeQos(const QosOptions& options);

// The profile's name ("sensor", "state", "event"), and back (false if unknown).
const char* profileName(QosProfile profile);
bool parseProfile(const std::string& name, QosProfile& out);

}  // namespace farsight::bus
