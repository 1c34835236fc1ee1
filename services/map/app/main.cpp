#include "services/map/dds/map_service.hpp"

int main(int argc, char** argv) {
  farsight::map::MapService service;
  return farsight::runtime::runService(
      argc, argv, {"farsight-map", "Layered global cost map and OctoMap that planners subscribe to"}, service);
}
