#pragma once
// Writer<T>: publishes bus type T on one topic with a named QoS profile and
// counts what it writes in the participant's topic stats. A write that fails
// is never silent: it is counted (TopicStats::write_failures and the last
// reason, both in the health report) and logged, rate-limited, with the
// topic and the reason, by the writer itself. Callers with nothing to add
// call publish(); write() returns the Status for those that act on it.
//
// Thread safe (dds_write is).

#include <dds/dds.h>

#include <chrono>
#include <memory>
#include <string>
#include <string_view>
#include <thread>

#include "common/bus/entity.hpp"
#include "common/bus/error.hpp"
#include "common/bus/messages.hpp"
#include "common/bus/participant.hpp"
#include "common/bus/qos.hpp"
#include "common/bus/topic_name.hpp"
#include "common/core/result.hpp"

namespace farsight::bus {

template <typename T>
class Writer {
 public:
  // `topic` is a ROS-style name ("map", "farsight/health"); it is published as "rt/<topic>".
  Writer(Participant& participant, std::string_view topic, const QosOptions& qos = {})
      : topic_(topicName(topic)), stats_(participant.stats().forTopic(topic_)), log_(&participant.rejectionLog()) {
    const dds_entity_t t = participant.topic(MessageTraits<T>::descriptor(), topic_);
    writer_ = Entity(checkDds(dds_create_writer(participant.handle(), t, makeQos(qos).get(), nullptr),
                              "creating writer on " + topic_));
    dds_set_status_mask(writer_.get(), DDS_PUBLICATION_MATCHED_STATUS);
  }

  ~Writer() {
    // Give reliable readers a moment to acknowledge what was written last,
    // so a state sample written just before exit still arrives.
    if (writer_) dds_wait_for_acks(writer_.get(), DDS_MSECS(200));
  }
  Writer(Writer&&) noexcept = default;
  Writer& operator=(Writer&&) noexcept = default;

  // Serialises and sends `sample`; sequences may borrow caller memory
  // (sequence.hpp). On failure the writer has already counted and logged it
  // (see above); the error says "writing <topic>: <reason>".
  Status write(const T& sample) {
    const dds_return_t rc = dds_write(writer_.get(), &sample);
    if (rc < 0) {
      const std::string reason = dds_strretcode(rc);
      stats_->recordWriteFailure(reason);
      log_->warn("writing " + topic_, reason);
      return makeError("writing " + topic_ + ": " + reason);
    }
    stats_->samples_out.fetch_add(1, std::memory_order_relaxed);
    return okStatus();
  }

  // write() for a caller with nothing more to do when it fails: the failure
  // is counted and logged all the same, so no Status is dropped at the call site.
  void publish(const T& sample) { static_cast<void>(write(sample)); }

  // Sends what write batching (enableWriteBatching) still holds back.
  void flush() { dds_write_flush(writer_.get()); }

  // Readers currently matched (same topic, type and compatible QoS).
  std::uint32_t matchedReaders() const {
    dds_publication_matched_status_t status{};
    dds_get_publication_matched_status(writer_.get(), &status);
    return status.current_count;
  }

  // Waits until at least `count` readers matched; false on timeout.
  bool waitForReaders(std::uint32_t count, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (matchedReaders() < count) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  // Blocks until every matched reliable reader acknowledged all samples.
  Status waitForAcks(std::chrono::milliseconds timeout) {
    const dds_return_t rc = dds_wait_for_acks(writer_.get(), DDS_MSECS(timeout.count()));
    if (rc < 0) return makeError("waiting for acks on " + topic_ + ": " + dds_strretcode(rc));
    return okStatus();
  }

  const std::string& topic() const { return topic_; }
  dds_entity_t handle() const { return writer_.get(); }

 private:
  std::string topic_;
  std::shared_ptr<TopicStats> stats_;
  RateLimitedLog* log_;
  Entity writer_;
};

}  // namespace farsight::bus
