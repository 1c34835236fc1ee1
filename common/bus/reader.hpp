#pragma once
// Reader<T>: receives bus type T on one topic. take() hands each valid
// sample to a handler straight from Cyclone's loan (no copy); the sample is
// valid only during the call. Every sample is first checked
// (validation.hpp) and against the payload limit; a sample that fails, or
// whose handler throws, is rejected: counted in the topic stats and logged,
// rate-limited, with the topic and the reason. Nothing is dropped silently.
//
// take() must not be called concurrently on one reader (the Dispatcher
// calls it from its single thread).

#include <dds/dds.h>

#include <chrono>
#include <exception>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <type_traits>

#include "common/bus/entity.hpp"
#include "common/bus/error.hpp"
#include "common/bus/loan.hpp"
#include "common/bus/messages.hpp"
#include "common/bus/participant.hpp"
#include "common/bus/qos.hpp"
#include "common/bus/topic_name.hpp"
#include "common/bus/validation.hpp"

namespace farsight::bus {

struct ReaderOptions {
  QosOptions qos;
  // Samples whose bulk payload exceeds this are refused [bytes].
  std::size_t max_payload_bytes = std::size_t{64} << 20;
};

template <typename T>
class Reader {
 public:
  static constexpr std::int32_t kBatch = 64;  // samples per loaned take: bulk streams drain in few calls

  Reader(Participant& participant, std::string_view topic, const ReaderOptions& options = {})
      : topic_(topicName(topic)),
        options_(options),
        stats_(participant.stats().forTopic(topic_)),
        log_(&participant.rejectionLog()) {
    const dds_entity_t t = participant.topic(MessageTraits<T>::descriptor(), topic_);
    reader_ = Entity(checkDds(dds_create_reader(participant.handle(), t, makeQos(options.qos).get(), nullptr),
                              "creating reader on " + topic_));
  }
  Reader(Reader&&) noexcept = default;
  Reader& operator=(Reader&&) noexcept = default;

  // Takes everything available and calls handler(const T&) or
  // handler(const T&, const dds_sample_info_t&) for each accepted sample.
  // Returns the number of samples handed to the handler.
  template <typename Handler>
  std::size_t take(Handler&& handler) {
    std::size_t delivered = 0;
    for (;;) {
      void* samples[kBatch] = {nullptr};  // null buffer: Cyclone lends the samples
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = dds_take(reader_.get(), samples, infos, kBatch, kBatch);
      if (n < 0) {
        log_->warn(topic_, std::string("take failed: ") + dds_strretcode(n));
        return delivered;
      }
      if (n == 0) return delivered;
      const Loan loan(reader_.get(), samples, n);
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;  // instance state change, no data
        stats_->samples_in.fetch_add(1, std::memory_order_relaxed);
        const T& sample = *static_cast<const T*>(samples[i]);
        if (deliver(sample, infos[i], handler)) ++delivered;
      }
      if (n < kBatch) return delivered;
    }
  }

  std::uint32_t matchedWriters() const {
    dds_subscription_matched_status_t status{};
    dds_get_subscription_matched_status(reader_.get(), &status);
    return status.current_count;
  }

  bool waitForWriters(std::uint32_t count, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (matchedWriters() < count) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  const std::string& topic() const { return topic_; }
  dds_entity_t handle() const { return reader_.get(); }
  const TopicStats& stats() const { return *stats_; }

 private:
  template <typename Handler>
  bool deliver(const T& sample, const dds_sample_info_t& info, Handler& handler) {
    if (const std::size_t bytes = payloadBytes(sample); bytes > options_.max_payload_bytes) {
      reject("sample of " + std::to_string(bytes) + " bytes exceeds the limit of " +
             std::to_string(options_.max_payload_bytes));
      return false;
    }
    if (Status valid = validateMessage(sample); !valid) {
      reject(valid.error().message);
      return false;
    }
    const auto start = std::chrono::steady_clock::now();
    try {
      if constexpr (std::is_invocable_v<Handler&, const T&, const dds_sample_info_t&>) {
        handler(sample, info);
      } else {
        handler(sample);
      }
    } catch (const std::exception& e) {
      reject(std::string("handler failed: ") + e.what());
      return false;
    }
    const std::chrono::duration<float, std::milli> elapsed = std::chrono::steady_clock::now() - start;
    stats_->latency.record(elapsed.count());
    return true;
  }

  void reject(const std::string& reason) {
    stats_->rejected.fetch_add(1, std::memory_order_relaxed);
    log_->warn(topic_, "rejected sample: " + reason);
  }

  std::string topic_;
  ReaderOptions options_;
  std::shared_ptr<TopicStats> stats_;
  RateLimitedLog* log_;
  Entity reader_;
};

}  // namespace farsight::bus
