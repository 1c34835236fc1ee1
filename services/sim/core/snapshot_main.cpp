// farsight-sim-snapshot SCENARIO.yaml|NAME OUT_DIR
// Developer tool: writes <name>_left.png and <name>_ground_truth.png.
#include <cstdio>
#include <string>

#include "services/sim/core/scenario.hpp"
#include "services/sim/core/snapshot.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml|NAME OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::string arg = argv[1];
  auto scenario = arg.find(".yaml") != std::string::npos ? farsight::sim::loadScenario(arg)
                                                         : farsight::sim::loadBundledScenario(arg);
  if (!scenario.ok()) {
    std::fprintf(stderr, "error: %s\n", scenario.error().message.c_str());
    return 1;
  }
  const farsight::Status st = farsight::sim::writeSnapshot(*scenario, argv[2]);
  if (!st.ok()) {
    std::fprintf(stderr, "error: %s\n", st.error().message.c_str());
    return 1;
  }
  std::printf("wrote %s/%s_left.png and %s/%s_ground_truth.png\n", argv[2], scenario->name.c_str(), argv[2],
              scenario->name.c_str());
  return 0;
}
