#pragma once
// farsight-echo: republishes what it receives, unchanged, under another
// prefix — sensor_msgs/Image on <in>/image -> <out>/image and
// sensor_msgs/PointCloud2 on <in>/points -> <out>/points. A diagnostic relay
// (like ROS topic_tools relay): it proves a bus path end to end, across
// processes or machines, byte for byte, and it is the first service built on
// the runtime.

#include <memory>
#include <optional>
#include <string>

#include "common/bus/reader.hpp"
#include "common/bus/writer.hpp"
#include "common/runtime/service.hpp"

namespace farsight::echo {

struct EchoConfig {
  std::string in_prefix = "echo/in";
  std::string out_prefix = "echo/out";
  bool relay_image = true;
  bool relay_points = true;
  int depth = 8;  // keep-last depth of readers and writers

  void read(const runtime::ConfigReader& config);
};

class EchoService : public runtime::Service {
 public:
  void configure(const runtime::ConfigReader& config) override;
  Status activate(runtime::ServiceContext& context) override;

 private:
  template <typename T>
  struct Relay {
    std::unique_ptr<bus::Reader<T>> reader;
    std::unique_ptr<bus::Writer<T>> writer;
  };
  template <typename T>
  void startRelay(runtime::ServiceContext& context, const std::string& leaf, Relay<T>& relay);

  EchoConfig config_;
  Relay<msg::Image> image_;
  Relay<msg::PointCloud2> points_;
};

}  // namespace farsight::echo
