#include "services/sim/dds/sim_service.hpp"

int main(int argc, char** argv) {
  farsight::sim::SimService service;
  return farsight::runtime::runService(
      argc, argv, {"farsight-sim", "Procedural off-road world with a LAGR-like robot: stereo, odometry, IMU, bumper"},
      service);
}
