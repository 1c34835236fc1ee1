#pragma once
// Simulator: the facade the DDS service drives. Owns the world, the robot,
// the sensors and one renderer; advances in sim time only when step() is
// called (no wall clock), so runs are reproducible: the same Scenario (seed)
// and SimConfig with the same call sequence give byte-identical images.
// Not thread safe: call from one thread (or guard externally).

#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "common/core/result.hpp"
#include "services/sim/core/camera.hpp"
#include "services/sim/core/renderer.hpp"
#include "services/sim/core/robot.hpp"
#include "services/sim/core/scenario.hpp"
#include "services/sim/core/sensors.hpp"
#include "services/sim/core/world.hpp"

namespace farsight::sim {

struct SimConfig {
  WorldConfig world;
  RobotConfig robot;
  CameraRigConfig cameras;
  RenderConfig render;
  SensorNoiseConfig sensors;
  std::uint64_t noise_seed = 0;  // mixed with the scenario seed for sensor noise
  Status validate() const;
};

// One head's rectified pair at one instant.
struct StereoFrame {
  cv::Mat left;   // CV_8UC3, RGB
  cv::Mat right;  // CV_8UC3, RGB
  CameraModel camera;
  int head_index = 0;
  double stamp_s = 0.0;
};

class Simulator {
 public:
  static Result<Simulator> create(const Scenario& scenario, const SimConfig& config = {});

  // Advances sim time by dt_s (> 0) under cmd (held for the whole step).
  void step(double dt_s, const DriveCommand& cmd);

  int headCount() const { return static_cast<int>(cameras_.size()); }
  const CameraModel& camera(int head_index) const { return cameras_.at(static_cast<std::size_t>(head_index)); }
  // Renders head `head_index` at the current state and time. Throws
  // std::out_of_range for a bad index.
  StereoFrame renderHead(int head_index);
  // As renderHead, into caller-owned images (no allocation after the first).
  void renderHeadInto(int head_index, StereoFrame& frame);

  const Odometry& odometry() const { return sensors_.odometry(); }
  const ImuSample& imu() const { return sensors_.imu(); }
  const PoseStamped& truePose() const { return sensors_.truePose(); }
  const PoseStamped& estimatedPose() const { return sensors_.estimatedPose(); }
  const RobotState& robotState() const { return robot_.state(); }
  // Bumper events since the last call (each collision onset exactly once).
  std::vector<BumperEvent> takeBumperEvents();
  CostGrid groundTruthCostGrid(const Eigen::Vector2d& center_map, double extent_m, double resolution_m) const {
    return world_->groundTruthCostGrid(center_map, extent_m, resolution_m);
  }
  double simTime() const { return time_s_; }
  LightingKey lighting() const { return world_->scenario().lightingAt(time_s_); }
  double distanceToGoal() const;

  const World& world() const { return *world_; }
  std::shared_ptr<const World> worldPtr() const { return world_; }
  const Scenario& scenario() const { return world_->scenario(); }
  const SimConfig& config() const { return config_; }

 private:
  Simulator(std::shared_ptr<const World> world, const SimConfig& config);

  std::shared_ptr<const World> world_;
  SimConfig config_;
  std::vector<CameraModel> cameras_;
  Robot robot_;
  SensorSuite sensors_;
  std::unique_ptr<Renderer> renderer_;
  std::vector<BumperEvent> bumper_events_;
  double time_s_ = 0.0;
  std::uint64_t step_count_ = 0;
  std::uint64_t noise_seed_ = 0;
};

}  // namespace farsight::sim
