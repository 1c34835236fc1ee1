#pragma once
// Frames for offline training and benchmarks of the appearance learners
// (farsight-train-pyramid, farsight-bench-pyramid, farsight-bench-histogram):
// AppearanceFrames rendered from the simulator core for one camera head at
// any pose in a scenario's world, with per-pixel ray-cast ground truth (H
// cost of what each pixel sees, and its range), near-range points and
// labels taken from that truth (no stereo: fast and exact), and the ground
// plane fitted to the true terrain in front of the camera. Also a
// deterministic drive through the world that steers around ground-truth
// obstacles towards the goal (a stand-in for the planner), and random poses.
// For frames as the running system sees them (the stereo core's points and
// the near-range labeler's labels) use tools/farsight/appearance_sim_frames.hpp.
// Not thread safe (one renderer).
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "common/core/result.hpp"
#include "services/appearance/core/appearance_learner.hpp"
#include "services/sim/core/camera.hpp"
#include "services/sim/core/renderer.hpp"
#include "services/sim/core/scenario.hpp"
#include "services/sim/core/world.hpp"

namespace farsight::train {

using appearance::AppearanceFrame;
using appearance::CameraGroundPlane;

struct TrainingFrameConfig {
  double near_range_m = 12.0;  // points and labels only this close (the stereo range)
  int head = 0;                // camera head of the rig (0 = left)
  int width = 320;
  int height = 240;
  double max_truth_range_m = 120.0;
  std::uint64_t noise_seed = 1;
};

// Per pixel: the H cost of the map point the pixel sees (0 = sky /
// nothing; a canopy pixel gets the cost of the ground under it), the
// horizontal range [m] to it and the class of the surface hit.
struct TrainingFrameTruth {
  static constexpr std::uint8_t kSky = 255;
  cv::Mat cost;     // CV_8U
  cv::Mat range_m;  // CV_32F, 0 where nothing
  cv::Mat cls;      // CV_8U: sim::SemanticClass of the hit (terrain type for ground), kSky for none
};

// One head's frames and their truth at any pose; see the file comment.
class TrainingFrameRenderer {
 public:
  static Result<TrainingFrameRenderer> create(const sim::Scenario& scenario, const TrainingFrameConfig& config);
  // A bundled scenario's name or a scenario YAML, frames width x 3/4 width
  // with labels to near_range_m (the benchmarks' form). Errors name the scenario.
  static Result<TrainingFrameRenderer> create(const std::string& scenario_name_or_path, double near_range_m, int width);

  // Frame of the head mounted on a robot at planar pose (x, y, yaw) [m, rad]
  // standing on the terrain, at sim time stamp_s (sets the lighting).
  AppearanceFrame render(double x_m, double y_m, double yaw_rad, double stamp_s, TrainingFrameTruth* truth = nullptr);
  // The same under a given light instead of the scenario's at stamp_s.
  AppearanceFrame render(double x_m, double y_m, double yaw_rad, double stamp_s, const sim::LightingKey& lighting,
                         TrainingFrameTruth* truth = nullptr);
  // Pose of the camera's optical frame in the map for that robot pose.
  Eigen::Isometry3d cameraPose(double x_m, double y_m, double yaw_rad) const;

  const sim::World& world() const { return *world_; }
  const sim::CameraModel& camera() const { return camera_; }
  // Ground-truth cost of the map point (x, y) (terrain or obstacle there).
  std::uint8_t costAt(double x_m, double y_m) const { return world_->groundTruth(x_m, y_m).cost; }

 private:
  TrainingFrameRenderer(std::shared_ptr<const sim::World> world, const TrainingFrameConfig& config, sim::CameraModel camera,
                 const sim::RenderConfig& render);
  CameraGroundPlane fitGroundPlane(const Eigen::Isometry3d& T_map_camera) const;

  std::shared_ptr<const sim::World> world_;
  TrainingFrameConfig config_;
  sim::CameraModel camera_;
  std::unique_ptr<sim::Renderer> renderer_;
  std::uint64_t frame_ = 0;
};

struct DrivePose {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0, stamp_s = 0.0;
};

// A drive from the scenario's start towards its goal at speed_mps, one pose
// per 1/rate_hz: each step takes the heading (within +-max_turn_deg of the
// goal direction, in 5 deg steps) whose next lookahead_m of ground truth is
// traversable, preferring the goal direction; stops at the goal or after
// max_poses. Deterministic.
std::vector<DrivePose> planDrive(const sim::World& world, double speed_mps, double rate_hz, int max_poses,
                                 double lookahead_m = 6.0, double max_turn_deg = 70.0);

// Seeded random robot poses inside the scenario bounds on traversable ground.
std::vector<DrivePose> randomPoses(const sim::World& world, int count, std::uint32_t seed);

}  // namespace farsight::train
