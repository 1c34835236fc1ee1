#pragma once
// AppearanceFrames rendered from the simulator core, for the N learner's
// offline CNN training, its benchmark and evaluation: one camera head at any
// pose in a scenario's world, per-pixel ray-cast ground truth (H cost of what
// each pixel sees, and its range), "stereo" points and labels inside the near
// range, and the ground plane fitted to the true terrain in front of the
// camera. Also a deterministic drive through the world that steers around
// ground-truth obstacles towards the goal (a stand-in for the planner).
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

namespace farsight::appearance::pyramid::sim_frames {

struct SimFrameConfig {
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
struct SimTruth {
  static constexpr std::uint8_t kSky = 255;
  cv::Mat cost;     // CV_8U
  cv::Mat range_m;  // CV_32F, 0 where nothing
  cv::Mat cls;      // CV_8U: sim::SemanticClass of the hit (terrain type for ground), kSky for none
};

class SimFrameSource {
 public:
  static Result<SimFrameSource> create(const sim::Scenario& scenario, const SimFrameConfig& config);

  // Frame of the head mounted on a robot at planar pose (x, y, yaw) [m, rad]
  // standing on the terrain, at sim time stamp_s (sets the lighting).
  AppearanceFrame render(double x_m, double y_m, double yaw_rad, double stamp_s, SimTruth* truth = nullptr);
  // The same under a given light instead of the scenario's at stamp_s.
  AppearanceFrame render(double x_m, double y_m, double yaw_rad, double stamp_s, const sim::LightingKey& lighting,
                         SimTruth* truth = nullptr);
  // Pose of the camera's optical frame in the map for that robot pose.
  Eigen::Isometry3d cameraPose(double x_m, double y_m, double yaw_rad) const;

  const sim::World& world() const { return *world_; }
  const sim::CameraModel& camera() const { return camera_; }
  // Ground-truth cost of the map point (x, y) (terrain or obstacle there).
  std::uint8_t costAt(double x_m, double y_m) const { return world_->groundTruth(x_m, y_m).cost; }

 private:
  SimFrameSource(std::shared_ptr<const sim::World> world, const SimFrameConfig& config, sim::CameraModel camera,
                 const sim::RenderConfig& render);
  CameraGroundPlane fitGroundPlane(const Eigen::Isometry3d& T_map_camera) const;

  std::shared_ptr<const sim::World> world_;
  SimFrameConfig config_;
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

}  // namespace farsight::appearance::pyramid::sim_frames
