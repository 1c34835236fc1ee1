#include "services/stereo/dds/stereo_service.hpp"

int main(int argc, char** argv) {
  farsight::stereo::StereoService service;
  return farsight::runtime::runService(
      argc, argv, {"farsight-stereo", "Disparity, coloured point cloud and ground plane for one stereo head"}, service);
}
