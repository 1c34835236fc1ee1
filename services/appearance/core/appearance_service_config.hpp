#pragma once
// farsight-appearance's whole YAML: the DDS adapter's own keys beside the
// pipeline's (AppearancePipelineConfig, appearance_pipeline.hpp), in the core
// so that `farsight predict/eval appearance` read a service's file exactly
// as the service does, without linking the adapter. Every key optional:
//   heads: [left, right]          the stereo heads to learn from and predict for
//   max_pending_frames: 8         incomplete stamps kept waiting; the oldest is dropped beyond
//   record_frames_dir: ""         when set, every head frame's input is also saved there as
//                                 <head>_<stamp_ms>.yml.gz (frame_assembly.hpp), which
//                                 `farsight predict appearance --frame` runs again
//   ... and the pipeline's keys (learner, near_range_m, placement, fusion, ...).

#include <string>
#include <vector>

#include "common/config/config_reader.hpp"
#include "services/appearance/core/appearance_pipeline.hpp"

namespace farsight::appearance {

struct AppearanceServiceConfig {
  std::vector<std::string> heads{"left", "right"};
  int max_pending_frames = 8;
  std::string record_frames_dir;  // empty: frames are not saved
  AppearancePipelineConfig pipeline;

  // Errors (an empty head list, out-of-range values) are recorded in the reader, named by key.
  void read(const config::ConfigReader& reader);
};

}  // namespace farsight::appearance
