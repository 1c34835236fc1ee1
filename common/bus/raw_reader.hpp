#pragma once
// RawReader: takes samples of a topic as their serialized CDR bytes, exactly
// as they travel (4-byte encapsulation header first), without decoding them.
// For the recorder, and for tests that check the wire format.
//
// Uses dds_takecdr and the semi-internal ddsi_serdata accessors
// (CYCLONEDDS.md); every serdata is released on every path.

#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>

#include "common/bus/entity.hpp"
#include "common/bus/participant.hpp"
#include "common/bus/qos.hpp"

namespace farsight::bus {

struct RawSample {
  std::span<const std::uint8_t> cdr;  // encapsulation header + payload
  dds_sample_info_t info;
};

class RawReader {
 public:
  // `topic` is ROS-style and gets the "rt/" prefix; the descriptor names the type.
  RawReader(Participant& participant, std::string_view topic, const dds_topic_descriptor_t* descriptor,
            const QosOptions& qos = {});

  // Calls fn for every available sample; returns how many.
  std::size_t take(const std::function<void(const RawSample&)>& fn);

  std::uint32_t matchedWriters() const;
  dds_entity_t handle() const { return reader_.get(); }
  const std::string& topic() const { return topic_; }

 private:
  std::string topic_;
  Entity reader_;
};

}  // namespace farsight::bus
