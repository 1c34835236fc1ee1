#include "common/bus/qos.hpp"

namespace farsight::bus {

QosPtr makeQos(const QosOptions& options) {
  QosPtr qos(dds_create_qos());
  std::int32_t depth = options.depth;
  switch (options.profile) {
    case QosProfile::kSensor:
      if (depth <= 0) depth = 4;
      dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
      break;
    case QosProfile::kState:
      // Nav2's /map: reliable + transient-local + keep-last 1.
      if (depth <= 0) depth = 1;
      dds_qset_durability(qos.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
    case QosProfile::kEvent:
      if (depth <= 0) depth = 32;
      dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
      break;
  }
  const bool best_effort = options.best_effort && options.profile == QosProfile::kSensor;
  dds_qset_reliability(qos.get(), best_effort ? DDS_RELIABILITY_BEST_EFFORT : DDS_RELIABILITY_RELIABLE,
                       DDS_SECS(1));
  if (options.keep_all) {
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, 0);
    dds_qset_resource_limits(qos.get(), options.depth > 0 ? options.depth : 10000, DDS_LENGTH_UNLIMITED,
                             DDS_LENGTH_UNLIMITED);
  } else {
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, depth);
  }
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos.get(), 1, &xcdr1);
  return qos;
}

const char* profileName(QosProfile profile) {
  switch (profile) {
    case QosProfile::kSensor: return "sensor";
    case QosProfile::kState: return "state";
    case QosProfile::kEvent: return "event";
  }
  return "unknown";
}

bool parseProfile(const std::string& name, QosProfile& out) {
  if (name == "sensor") out = QosProfile::kSensor;
  else if (name == "state") out = QosProfile::kState;
  else if (name == "event") out = QosProfile::kEvent;
  else return false;
  return true;
}

}  // namespace farsight::bus
