#include "services/echo/dds/echo_service.hpp"

int main(int argc, char** argv) {
  farsight::echo::EchoService service;
  return farsight::runtime::runService(
      argc, argv, {"farsight-echo", "Relays Image and PointCloud2 samples unchanged from one topic prefix to another"},
      service);
}
