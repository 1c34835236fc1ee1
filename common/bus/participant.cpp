#include "common/bus/participant.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "common/bus/error.hpp"
#include "common/bus/qos.hpp"

namespace farsight::bus {
namespace {

std::optional<dds_domainid_t> domainFromVariable(const char* variable) {
  const char* value = std::getenv(variable);
  if (value == nullptr || *value == '\0') return std::nullopt;
  char* end = nullptr;
  const long id = std::strtol(value, &end, 10);
  // Cyclone's port mapping (7400 + 250 * id) leaves room for ids 0..232.
  if (*end != '\0' || id < 0 || id > 232) {
    throw std::invalid_argument(std::string(variable) + "='" + value + "' is not a domain id in 0..232");
  }
  return static_cast<dds_domainid_t>(id);
}

}  // namespace

void enableWriteBatching(bool enabled) { dds_write_set_batch(enabled); }

dds_domainid_t domainIdFromEnvironment() {
  if (auto id = domainFromVariable("FARSIGHT_DOMAIN_ID")) return *id;
  if (auto id = domainFromVariable("ROS_DOMAIN_ID")) return *id;
  return DDS_DOMAIN_DEFAULT;
}

Participant::Participant(const ParticipantOptions& options)
    : domain_id_(options.domain_id.value_or(domainIdFromEnvironment())) {
  QosPtr qos(dds_create_qos());
  if (!options.name.empty()) dds_qset_entity_name(qos.get(), options.name.c_str());
  participant_ = Entity(checkDds(dds_create_participant(domain_id_, qos.get(), nullptr),
                                 "creating DDS participant on domain " + std::to_string(domain_id_)));
}

dds_entity_t Participant::topic(const dds_topic_descriptor_t* descriptor, const std::string& dds_name) {
  std::lock_guard lock(mutex_);
  if (auto it = topics_.find(dds_name); it != topics_.end()) {
    if (it->second.first != descriptor) {
      throw BusError("topic " + dds_name + " already exists with type " + it->second.first->m_typename +
                         ", not " + descriptor->m_typename,
                     DDS_RETCODE_PRECONDITION_NOT_MET);
    }
    return it->second.second;
  }
  const dds_entity_t topic = checkDds(dds_create_topic(participant_.get(), descriptor, dds_name.c_str(), nullptr, nullptr),
                                      "creating topic " + dds_name);
  topics_.emplace(dds_name, std::make_pair(descriptor, topic));
  return topic;
}

}  // namespace farsight::bus
