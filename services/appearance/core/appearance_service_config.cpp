#include "services/appearance/core/appearance_service_config.hpp"

namespace farsight::appearance {

void AppearanceServiceConfig::read(const config::ConfigReader& c) {
  c.read("heads", heads);
  c.readInRange("max_pending_frames", max_pending_frames, 1, 1000);
  c.read("record_frames_dir", record_frames_dir);
  pipeline.read(c);
  if (heads.empty()) c.fail("heads", "at least one head is needed");
}

}  // namespace farsight::appearance
