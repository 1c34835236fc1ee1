#pragma once
// LAGR-like robot: differential drive (two front drive wheels, rear caster),
// base_link at the midpoint of the drive wheels (REP-103: x forward, y left,
// z up). Planar kinematics on the height field; z, roll and pitch follow the
// ground under the wheels. Terrain slip (J §5) makes the actual forward speed
// differ from the wheel speed: v_actual = v_wheel·(1 − slip(θ))·(1 − drag),
// θ the slope along the direction of travel (uphill positive). Collisions
// with solid primitives stop the robot at the contact pose and raise exactly
// one BumperEvent per collision onset. Not thread safe.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "common/core/result.hpp"
#include "services/sim/core/world.hpp"

namespace farsight::sim {

// geometry_msgs/Twist subset the robot obeys: forward speed and yaw rate.
struct DriveCommand {
  double linear_mps = 0.0;
  double angular_rps = 0.0;
};

struct BumperEvent {
  double stamp_s = 0.0;
  Eigen::Vector3d contact_base = Eigen::Vector3d::Zero();  // contact point in base_link [m]
  Eigen::Vector3d contact_map = Eigen::Vector3d::Zero();
  SemanticClass obstacle = SemanticClass::Rock;
  int object_id = -1;
};

struct RobotConfig {
  double max_linear_mps = 1.3;    // LAGR top speed
  double max_angular_rps = 2.0;
  double max_linear_accel_mps2 = 2.0;
  double max_angular_accel_rps2 = 6.0;
  double track_width_m = 0.66;     // drive wheel separation
  double body_front_m = 0.45;      // bumper face ahead of base_link
  double body_rear_m = 0.75;       // rear of the body behind base_link
  double body_half_width_m = 0.38;
  double body_bottom_m = 0.10;     // ground clearance
  double body_top_m = 1.0;
  double caster_x_m = -0.65;       // rear caster position (for pitch)
  double max_substep_s = 0.01;     // integration step
  double release_margin_m = 0.03;  // contact ends when free by this much (debounce)
  Status validate() const;
};

struct RobotState {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;  // planar pose in map
  double z_m = 0.0, roll_rad = 0.0, pitch_rad = 0.0;
  double wheel_linear_mps = 0.0;   // what the wheels do (odometry sees this)
  double wheel_angular_rps = 0.0;
  double linear_mps = 0.0;         // true motion over ground
  double angular_rps = 0.0;
  double slip = 0.0;               // current longitudinal slip (cmd-relative)
  double slope_deg = 0.0;          // slope along the heading, uphill positive
  bool in_contact = false;
};

class Robot {
 public:
  Robot(std::shared_ptr<const World> world, const RobotConfig& config, double x_m, double y_m, double yaw_rad);

  // Advances by dt_s under `cmd` (clamped to the limits); new bumper events
  // are appended to `events` stamped at sim time stamp_s + dt_s.
  void step(double dt_s, const DriveCommand& cmd, double stamp_s, std::vector<BumperEvent>& events);

  const RobotState& state() const { return state_; }
  Eigen::Isometry3d T_map_base() const;
  const RobotConfig& config() const { return config_; }
  // Collision sample points on the body surface, base_link frame.
  const std::vector<Eigen::Vector3d>& bodySamples() const { return samples_base_; }

 private:
  Eigen::Isometry3d poseAt(double x, double y, double yaw) const;
  void settle(RobotState& s) const;
  // Index of the first penetrating sample at the pose, or -1; fills primitive.
  int firstContact(double x, double y, double yaw, double inflate_m, int& primitive) const;

  std::shared_ptr<const World> world_;
  RobotConfig config_;
  RobotState state_;
  std::vector<Eigen::Vector3d> samples_base_;
  mutable std::vector<int> near_;  // scratch
};

}  // namespace farsight::sim
