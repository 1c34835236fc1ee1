#pragma once
// Participant: a service's membership of one DDS domain, and the factory of
// its topics. Domain id: explicit, else FARSIGHT_DOMAIN_ID, else
// ROS_DOMAIN_ID (which rmw_cyclonedds maps 1:1 to the DDS domain), else
// Cyclone's default. Network configuration comes from CYCLONEDDS_URI, as for
// any Cyclone program; tests set it to deploy/dds/loopback.xml.
//
// Thread safe.

#include <dds/dds.h>

#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "common/bus/entity.hpp"
#include "common/bus/rate_limited_log.hpp"
#include "common/bus/topic_stats.hpp"

namespace farsight::bus {

struct ParticipantOptions {
  std::optional<dds_domainid_t> domain_id;  // unset: from the environment
  std::string name;                          // entity name shown by DDS tools
};

// FARSIGHT_DOMAIN_ID, then ROS_DOMAIN_ID, else DDS_DOMAIN_DEFAULT. Throws
// std::invalid_argument naming the variable if it is set but not 0..232.
dds_domainid_t domainIdFromEnvironment();

// Process-wide: pack written samples into as few packets as possible until a
// writer's flush() or a full packet, as Cyclone's ddsperf does for
// throughput. Only for bulk streams whose writers flush; off by default.
void enableWriteBatching(bool enabled);

class Participant {
 public:
  explicit Participant(const ParticipantOptions& options = {});
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return participant_.get(); }
  dds_domainid_t domainId() const { return domain_id_; }

  // The topic `dds_name` (already "rt/..."-prefixed) of the descriptor's type,
  // created once and shared; owned by the participant. Throws BusError if the
  // name is already used with another type.
  dds_entity_t topic(const dds_topic_descriptor_t* descriptor, const std::string& dds_name);

  StatsRegistry& stats() { return stats_; }
  // Rate-limited warnings of this participant's readers, writers and timers:
  // rejected samples, failed writes, failed timer callbacks.
  RateLimitedLog& rejectionLog() { return rejection_log_; }

 private:
  Entity participant_;
  dds_domainid_t domain_id_ = DDS_DOMAIN_DEFAULT;
  std::mutex mutex_;
  std::map<std::string, std::pair<const dds_topic_descriptor_t*, dds_entity_t>> topics_;
  StatsRegistry stats_;
  RateLimitedLog rejection_log_;
};

}  // namespace farsight::bus
