#include "services/replay/dds/replay_service.hpp"

int main(int argc, char** argv) {
  farsight::replay::ReplayService service;
  return farsight::runtime::runService(
      argc, argv, {"farsight-replay", "Publishes a recorded dataset (Middlebury, ORFD) on the simulator's topics"},
      service);
}
