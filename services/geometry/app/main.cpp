#include "services/geometry/dds/geometry_service.hpp"

int main(int argc, char** argv) {
  farsight::geometry::GeometryService service;
  return farsight::runtime::runService(
      argc, argv, {"farsight-geometry", "Per-cell geometric features, cost and lethality from stereo points (H, J)"},
      service);
}
