#include "services/echo/dds/echo_service.hpp"

#include <spdlog/spdlog.h>

namespace farsight::echo {

void EchoConfig::read(const runtime::ConfigReader& config) {
  config.read("in_prefix", in_prefix);
  config.read("out_prefix", out_prefix);
  config.read("image", relay_image);
  config.read("points", relay_points);
  config.readInRange("depth", depth, 1, 1000);
  if (in_prefix.empty()) config.fail("in_prefix", "must not be empty");
  if (out_prefix == in_prefix) config.fail("out_prefix", "must differ from in_prefix, or the echo would feed itself");
}

void EchoService::configure(const runtime::ConfigReader& config) { config_.read(config); }

template <typename T>
void EchoService::startRelay(runtime::ServiceContext& context, const std::string& leaf, Relay<T>& relay) {
  const bus::QosOptions qos{bus::QosProfile::kSensor, config_.depth};
  relay.reader = std::make_unique<bus::Reader<T>>(context.participant(), config_.in_prefix + "/" + leaf,
                                                  bus::ReaderOptions{qos});
  relay.writer = std::make_unique<bus::Writer<T>>(context.participant(), config_.out_prefix + "/" + leaf, qos);
  bus::Writer<T>& writer = *relay.writer;
  context.dispatcher().subscribe(*relay.reader, [&writer](const T& sample) {
    // The loaned sample is serialised again as it came; nothing is copied.
    if (Status s = writer.write(sample); !s) throw std::runtime_error(s.error().message);
  });
  spdlog::info("relaying {} -> {}", relay.reader->topic(), writer.topic());
}

Status EchoService::activate(runtime::ServiceContext& context) {
  if (config_.relay_image) startRelay(context, "image", image_);
  if (config_.relay_points) startRelay(context, "points", points_);
  if (!config_.relay_image && !config_.relay_points) return makeError("nothing to relay: image and points are both off");
  return okStatus();
}

}  // namespace farsight::echo
