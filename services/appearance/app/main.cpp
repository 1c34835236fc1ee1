#include "services/appearance/dds/appearance_service.hpp"

int main(int argc, char** argv) {
  farsight::appearance::AppearanceService service;
  return farsight::runtime::runService(
      argc, argv, {"farsight-appearance", "Near-to-far appearance learning: traversability cost beyond stereo range"},
      service);
}
