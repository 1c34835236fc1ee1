#include "common/bus/raw_reader.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <vector>

#include "common/bus/error.hpp"
#include "common/bus/topic_name.hpp"

namespace farsight::bus {
namespace {

// Releases the serdata that dds_takecdr handed out.
struct SerdataBatch {
  ddsi_serdata* items[16] = {nullptr};
  std::int32_t count = 0;
  ~SerdataBatch() {
    for (std::int32_t i = 0; i < count; ++i) ddsi_serdata_unref(items[i]);
  }
};

}  // namespace

RawReader::RawReader(Participant& participant, std::string_view topic, const dds_topic_descriptor_t* descriptor,
                     const QosOptions& qos)
    : topic_(topicName(topic)) {
  const dds_entity_t t = participant.topic(descriptor, topic_);
  reader_ = Entity(checkDds(dds_create_reader(participant.handle(), t, makeQos(qos).get(), nullptr),
                            "creating raw reader on " + topic_));
}

std::size_t RawReader::take(const std::function<void(const RawSample&)>& fn) {
  std::size_t taken = 0;
  std::vector<std::uint8_t> bytes;
  for (;;) {
    SerdataBatch batch;
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_takecdr(reader_.get(), batch.items, 16, infos, DDS_ANY_STATE);
    if (n <= 0) return taken;
    batch.count = n;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const std::uint32_t size = ddsi_serdata_size(batch.items[i]);
      bytes.resize(size);
      ddsi_serdata_to_ser(batch.items[i], 0, size, bytes.data());
      fn(RawSample{std::span<const std::uint8_t>(bytes.data(), size), infos[i]});
      ++taken;
    }
    if (n < 16) return taken;
  }
}

std::uint32_t RawReader::matchedWriters() const {
  dds_subscription_matched_status_t status{};
  dds_get_subscription_matched_status(reader_.get(), &status);
  return status.current_count;
}

}  // namespace farsight::bus
