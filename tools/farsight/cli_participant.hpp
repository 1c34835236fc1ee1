#pragma once
// The participant of a `farsight` subcommand that joins the bus: named for
// the subcommand, on --domain when given (else FARSIGHT_DOMAIN_ID,
// ROS_DOMAIN_ID, 0, as every service).
#include <optional>
#include <string>

#include "common/bus/participant.hpp"

namespace farsight::cli {

inline bus::ParticipantOptions cliParticipantOptions(const std::string& name, std::optional<int> domain) {
  bus::ParticipantOptions options;
  if (domain) options.domain_id = static_cast<dds_domainid_t>(*domain);
  options.name = name;
  return options;
}

}  // namespace farsight::cli
