// farsight-bench-bus: latency and throughput of the bus layer over loopback,
// in the shape of Cyclone's ddsperf so the two can be run side by side
// (tests/bench/bus_vs_ddsperf.sh):
//
//   farsight-bench-bus pong --domain D
//   farsight-bench-bus ping --domain D --size BYTES --duration S   -> rtt_* key=value lines
//   farsight-bench-bus sub  --domain D --duration S                -> rate_* key=value lines
//   farsight-bench-bus pub  --domain D --size BYTES --duration S
//
// Samples are sensor_msgs/Image with `size` bytes of data, written and read
// through Writer/Reader and the Dispatcher (waitset) exactly as services do.
// With --bare the same type, topics and QoS go through the Cyclone C API by
// hand (reader status condition, loaned take, write), the baseline that
// shows what the layer itself costs. (Benchmarks may call dds_*; services
// may not.) Throughput runs use keep-all history and write batching, as
// ddsperf's do.

#include "common/core/cli11.hpp"
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "common/bus/dispatcher.hpp"
#include "common/bus/messages.hpp"
#include "common/bus/reader.hpp"
#include "common/bus/sequence.hpp"
#include "common/bus/writer.hpp"
#include "common/runtime/shutdown_signal.hpp"

namespace farsight::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  int domain = 0;
  std::size_t size = 1024;
  double duration_s = 3.0;
  bool bare = false;
};

bool shutdownPending() {
  sigset_t pending;
  sigpending(&pending);
  return sigismember(&pending, SIGTERM) || sigismember(&pending, SIGINT);
}

bus::Participant makeParticipant(const Options& o, const char* name) {
  return bus::Participant(bus::ParticipantOptions{static_cast<dds_domainid_t>(o.domain), name});
}

// Image carrying `size` payload bytes; the send time rides in the stamp.
struct Payload {
  std::string encoding = "mono8";
  std::string frame;
  std::vector<std::uint8_t> bytes;
  msg::Image image{};
  explicit Payload(std::size_t size) : bytes(size, 0x5a) {
    image.encoding = bus::borrow(encoding);
    image.header.frame_id = bus::borrow(frame);
    image.width = static_cast<std::uint32_t>(size);
    image.height = 1;
    image.step = static_cast<std::uint32_t>(size);
    bus::borrow(image.data, bytes);
  }
  void stampNow() {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
    image.header.stamp.sec = static_cast<std::int32_t>(ns / 1000000000);
    image.header.stamp.nanosec = static_cast<std::uint32_t>(ns % 1000000000);
  }
};

double ageUs(const msg::Time& stamp) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
  return static_cast<double>(ns - (std::int64_t{stamp.sec} * 1000000000 + stamp.nanosec)) / 1000.0;
}

const bus::QosOptions kPingQos{bus::QosProfile::kSensor, 1};   // as ddsperf: ping/pong keep-last 1
const bus::QosOptions kDataQos{bus::QosProfile::kSensor, 0, false, true};  // keep-all, as ddsperf

// The bare C API path: same type, topic names and QoS as the layer's.
struct BareEndpoint {
  dds_entity_t participant, reader = 0, writer = 0, waitset = 0;
  BareEndpoint(const Options& o, const char* read_topic, const char* write_topic, const bus::QosOptions& qos) {
    participant = dds_create_participant(static_cast<dds_domainid_t>(o.domain), nullptr, nullptr);
    const auto q = bus::makeQos(qos);
    const auto* desc = &sensor_msgs_msg_dds__Image__desc;
    if (read_topic != nullptr) {
      const dds_entity_t t = dds_create_topic(participant, desc, read_topic, nullptr, nullptr);
      reader = dds_create_reader(participant, t, q.get(), nullptr);
      dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS);
      waitset = dds_create_waitset(participant);
      dds_waitset_attach(waitset, reader, 0);
    }
    if (write_topic != nullptr) {
      const dds_entity_t t = dds_create_topic(participant, desc, write_topic, nullptr, nullptr);
      writer = dds_create_writer(participant, t, q.get(), nullptr);
    }
  }
  ~BareEndpoint() { dds_delete(participant); }
  bool waitMatched() const {
    for (int i = 0; i < 4000; ++i) {
      dds_publication_matched_status_t pm{};
      dds_subscription_matched_status_t sm{};
      if (writer) dds_get_publication_matched_status(writer, &pm);
      if (reader) dds_get_subscription_matched_status(reader, &sm);
      if ((!writer || pm.current_count > 0) && (!reader || sm.current_count > 0)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  // Waits for data, takes it on loan and calls fn per sample; false on timeout.
  template <typename Fn>
  bool takeEach(Fn&& fn, dds_duration_t timeout = DDS_MSECS(100)) {
    if (dds_waitset_wait(waitset, nullptr, 0, timeout) <= 0) return false;
    void* samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    const int n = dds_take(reader, samples, infos, 16, 16);
    for (int i = 0; i < n; ++i) {
      if (infos[i].valid_data) fn(*static_cast<const msg::Image*>(samples[i]));
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    return n > 0;
  }
};

int barePong(const Options& o) {
  BareEndpoint e(o, "rt/bench/ping", "rt/bench/pong", kPingQos);
  while (!shutdownPending()) e.takeEach([&](const msg::Image& s) { dds_write(e.writer, &s); });
  return 0;
}

int barePing(const Options& o, std::vector<double>& rtt_us) {
  BareEndpoint e(o, "rt/bench/pong", "rt/bench/ping", kPingQos);
  if (!e.waitMatched()) return 1;
  Payload payload(o.size);
  const auto warmup_end = Clock::now() + std::chrono::milliseconds(500);
  const auto end = warmup_end + std::chrono::duration<double>(o.duration_s);
  payload.stampNow();
  dds_write(e.writer, &payload.image);
  while (Clock::now() < end) {
    const bool got = e.takeEach([&](const msg::Image& s) {
      if (Clock::now() > warmup_end) rtt_us.push_back(ageUs(s.header.stamp));
    });
    payload.stampNow();  // next ping, or a re-send after a lost one
    (void)got;
    dds_write(e.writer, &payload.image);
  }
  return 0;
}

int pong(const Options& o) {
  if (o.bare) return barePong(o);
  auto participant = makeParticipant(o, "bench-pong");
  bus::Reader<msg::Image> ping(participant, "bench/ping", bus::ReaderOptions{kPingQos, std::size_t{1} << 30});
  bus::Writer<msg::Image> reply(participant, "bench/pong", kPingQos);
  bus::Dispatcher dispatcher(participant);
  dispatcher.subscribe(ping, [&](const msg::Image& sample) { (void)reply.write(sample); });
  dispatcher.start();
  runtime::ShutdownSignal::wait();
  dispatcher.stop();
  return 0;
}

int layerPing(const Options& o, std::vector<double>& rtt_us) {
  auto participant = makeParticipant(o, "bench-ping");
  bus::Writer<msg::Image> request(participant, "bench/ping", kPingQos);
  bus::Reader<msg::Image> pong(participant, "bench/pong", bus::ReaderOptions{kPingQos, std::size_t{1} << 30});
  if (!request.waitForReaders(1, std::chrono::seconds(20)) || !pong.waitForWriters(1, std::chrono::seconds(20))) {
    std::fprintf(stderr, "ping: no pong matched within 20 s\n");
    return 1;
  }
  Payload payload(o.size);
  bus::Dispatcher dispatcher(participant);
  std::atomic<bool> done{false};
  const auto warmup_end = Clock::now() + std::chrono::milliseconds(500);
  const auto end = warmup_end + std::chrono::duration<double>(o.duration_s);
  dispatcher.subscribe(pong, [&](const msg::Image& sample) {
    const auto now = Clock::now();
    if (now > warmup_end) rtt_us.push_back(ageUs(sample.header.stamp));
    if (now > end) {
      done = true;
      return;
    }
    payload.stampNow();
    (void)request.write(payload.image);
  });
  // A lost ping (keep-last 1) must not stall the loop: re-send if nothing came back for 100 ms.
  dispatcher.every(std::chrono::milliseconds(100), "resend", [&] {
    if (!done && ageUs(payload.image.header.stamp) > 100000.0) {
      payload.stampNow();
      (void)request.write(payload.image);
    }
  });
  dispatcher.start();
  payload.stampNow();
  (void)request.write(payload.image);
  while (!done) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  dispatcher.stop();
  return 0;
}

int ping(const Options& o) {
  std::vector<double> rtt_us;
  if (const int rc = o.bare ? barePing(o, rtt_us) : layerPing(o, rtt_us); rc != 0) return rc;
  if (rtt_us.empty()) return 1;
  std::sort(rtt_us.begin(), rtt_us.end());
  auto pct = [&](double p) { return rtt_us[static_cast<std::size_t>(p * static_cast<double>(rtt_us.size() - 1))]; };
  double mean = 0;
  for (double v : rtt_us) mean += v;
  mean /= static_cast<double>(rtt_us.size());
  std::printf("size=%zu roundtrips=%zu rtt_mean_us=%.1f rtt_p50_us=%.1f rtt_p90_us=%.1f rtt_p99_us=%.1f\n", o.size,
              rtt_us.size(), mean, pct(0.5), pct(0.9), pct(0.99));
  return 0;
}

int sub(const Options& o) {
  std::atomic<std::uint64_t> samples{0}, bytes{0};
  auto count = [&](const msg::Image& s) {
    samples.fetch_add(1, std::memory_order_relaxed);
    bytes.fetch_add(s.data._length, std::memory_order_relaxed);
  };
  std::unique_ptr<BareEndpoint> bare;
  std::unique_ptr<bus::Participant> participant;
  std::unique_ptr<bus::Reader<msg::Image>> data;
  std::unique_ptr<bus::Dispatcher> dispatcher;
  std::thread bare_thread;
  std::atomic<bool> stop{false};
  if (o.bare) {
    bare = std::make_unique<BareEndpoint>(o, "rt/bench/data", nullptr, kDataQos);
    if (!bare->waitMatched()) return 1;
    bare_thread = std::thread([&] {
      while (!stop) bare->takeEach(count);
    });
  } else {
    participant = std::make_unique<bus::Participant>(
        bus::ParticipantOptions{static_cast<dds_domainid_t>(o.domain), "bench-sub"});
    data = std::make_unique<bus::Reader<msg::Image>>(*participant, "bench/data",
                                                     bus::ReaderOptions{kDataQos, std::size_t{1} << 30});
    if (!data->waitForWriters(1, std::chrono::seconds(20))) {
      std::fprintf(stderr, "sub: no publisher matched within 20 s\n");
      return 1;
    }
    dispatcher = std::make_unique<bus::Dispatcher>(*participant);
    dispatcher->subscribe(*data, count);
    dispatcher->start();
  }
  // Measure over the middle of the publisher's run: skip its start-up.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto s0 = samples.load(), b0 = bytes.load();
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(o.duration_s));
  const auto s1 = samples.load(), b1 = bytes.load();
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  stop = true;
  if (bare_thread.joinable()) bare_thread.join();
  if (dispatcher) dispatcher->stop();
  std::printf("samples=%llu rate_ksps=%.3f rate_mbps=%.1f\n", static_cast<unsigned long long>(s1 - s0),
              static_cast<double>(s1 - s0) / elapsed / 1000.0, static_cast<double>(b1 - b0) * 8.0 / elapsed / 1e6);
  return 0;
}

int pub(const Options& o) {
  bus::enableWriteBatching(true);  // as ddsperf's pub
  Payload payload(o.size);
  const auto end = Clock::now() + std::chrono::duration<double>(o.duration_s + 0.5);
  if (o.bare) {
    BareEndpoint e(o, nullptr, "rt/bench/data", kDataQos);
    if (!e.waitMatched()) return 1;
    while (Clock::now() < end) dds_write(e.writer, &payload.image);
    return 0;
  }
  auto participant = makeParticipant(o, "bench-pub");
  bus::Writer<msg::Image> data(participant, "bench/data", kDataQos);
  if (!data.waitForReaders(1, std::chrono::seconds(20))) {
    std::fprintf(stderr, "pub: no subscriber matched within 20 s\n");
    return 1;
  }
  while (Clock::now() < end) (void)data.write(payload.image);
  return 0;
}

}  // namespace
}  // namespace farsight::bench

int main(int argc, char** argv) {
  farsight::runtime::ShutdownSignal::block();
  CLI::App app("Bus layer latency and throughput over loopback (compare with ddsperf)", "farsight-bench-bus");
  farsight::bench::Options o;
  std::string mode;
  app.add_option("mode", mode, "ping, pong, pub or sub")->required()->check(CLI::IsMember({"ping", "pong", "pub", "sub"}));
  app.add_option("-d,--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("-s,--size", o.size, "Payload bytes per sample")->check(CLI::Range(1, 64 << 20));
  app.add_option("-D,--duration", o.duration_s, "Seconds to measure")->check(CLI::Range(0.1, 600.0));
  app.add_flag("--bare", o.bare, "Bypass the bus layer: the same type and QoS through the Cyclone C API");
  CLI11_PARSE(app, argc, argv);
  if (mode == "pong") return farsight::bench::pong(o);
  if (mode == "ping") return farsight::bench::ping(o);
  if (mode == "sub") return farsight::bench::sub(o);
  return farsight::bench::pub(o);
}
