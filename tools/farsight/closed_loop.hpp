#pragma once
// One closed-loop run of the whole system on the simulator, the LAGR-style
// test harness behind `farsight sim-test` and `farsight demo`:
//   farsight-sim --stepped, farsight-stereo per head, farsight-geometry,
//   farsight-appearance (layers = all), farsight-map, farsight-planner,
// each a process on a private DDS domain over loopback (LocalSystem). The
// harness is the simulator's lock-step consumer: after frame k it waits until
// the planner has answered that frame (a plan stamped with the frame's time
// and the cmd_vel published with it), then lets the simulator advance under
// that cmd_vel. So a run is as fast as the machine allows and gives the same
// answer twice. Truth (pose, bumper) comes from the simulator's topics.
// With layers = oracle the harness itself stands in for farsight-appearance:
// each frame it publishes, per head, what a perfect camera-based learner
// would (far_field_oracle.hpp), the upper bound of the far field.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"
#include "services/appearance/core/evaluation.hpp"
#include "tools/farsight/far_field_oracle.hpp"
#include "tools/farsight/layer_score.hpp"

namespace farsight::cli {

// What the services keep in a run's out_dir across restarts, cleared at the
// start of every run (so that a run repeats whatever ran there before).
inline constexpr const char* kMapSnapshotsDir = "map-snapshots";
inline constexpr const char* kGeometryStateFile = "geometry-state.yaml";

// --layers stereo: the geometry-only baseline; all: with farsight-appearance;
// oracle: with the far-field oracle in its place.
enum class LayerSet { kStereo, kAll, kOracle };

struct ClosedLoopConfig {
  std::string scenario = "open_field";
  LayerSet layers = LayerSet::kAll;
  double max_sim_s = 240.0;         // give up after this much sim time
  std::uint64_t run_seed = 0;       // simulator noise seed: runs differ by it
  double camera_rate_hz = 5.0;      // frames per sim second (LAGR ran its perception at ~5 Hz)
  int width = 320, height = 240;
  double goal_tolerance_m = 2.5;   // truth within this of the goal; the planner aims for half of it
  double frame_timeout_s = 20.0;    // wall time to wait for the planner's answer to one frame
  std::string out_dir = "sim-test"; // configs and logs/<name>.log of every service
  int domain = 0;
  std::string model_path;           // geometry model; empty = the service's default
  std::string appearance_learner;   // farsight-appearance's `learner`; empty = its default
  // More config for a service (YAML text), laid over the harness's (config/overlay.hpp).
  std::string geometry_yaml;
  std::string appearance_yaml;
  std::string map_yaml;
  std::string planner_yaml;
  std::string service_log_level;    // every service's --log-level; empty: their default (info)
  double oracle_disparity_noise_px = 0.0;  // layers = oracle: FarFieldOracleConfig::disparity_noise_px
  double oracle_max_range_m = 40.0;        // layers = oracle: FarFieldOracleConfig::max_range_m
  FarFieldOracleConfig::Surfaces oracle_surfaces = FarFieldOracleConfig::Surfaces::kAll;
};

struct ClosedLoopResult {
  bool reached = false;
  std::string outcome;              // "reached the goal", "time limit", ...
  double time_to_goal_s = 0.0;      // sim time at the end
  double path_length_m = 0.0;       // along the true path
  int bumper_hits = 0;
  // Frames whose true position was on lethal ground (H cost 255 in the
  // world's truth: a ditch, a slope too steep). A bumper feels only what
  // stands up; the simulator lets the robot drive through a ditch, so this
  // is the count that says it did.
  int lethal_ground_frames = 0;
  int frames = 0;
  int late_frames = 0;              // frames the planner did not answer in time (the last command was held)
  bool entered_trap = false;        // the scenario's trap region (cul-de-sac), if it has one
  std::optional<double> trap_marked_range_m;  // robot-to-trap distance when its walls were first fully marked
  double wall_s = 0.0;
  std::vector<Eigen::Vector2d> path_map;      // true positions, one per frame
  // The stereo (geometry local costmap) and appearance layers against the
  // world's truth, bands kScoreBandsM from the robot (LayerScore).
  std::vector<LayerScore::Band> stereo_score, appearance_score;
  // The appearance service's cost images against the truth per pixel, bands
  // kScoreBandsM of depth (PixelScore): the learner's error before placement.
  std::vector<appearance::BandStats> appearance_pixel_score;
};

inline const std::vector<double> kScoreBandsM{0.0, 12.0, 25.0, 40.0};
// Every kPixelScoreStride-th pixel of a cost image in u and v is scored.
inline constexpr int kPixelScoreStride = 2;

// Errors: the scenario cannot be loaded or the services do not come up
// (the message points at the logs).
Result<ClosedLoopResult> runClosedLoop(const ClosedLoopConfig& config);

}  // namespace farsight::cli
