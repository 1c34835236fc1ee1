#pragma once
// Proprioceptive sensors of the simulated robot, all stamped in sim time:
// wheel odometry (integrated from wheel speeds, so slip shows up as drift),
// an IMU (orientation, body rates, specific force, with noise), a noisy pose
// estimate standing in for GPS + odometry fusion (bounded Gauss-Markov error)
// and the ground-truth pose. Deterministic for a given seed. Not thread safe.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "common/core/result.hpp"
#include "services/sim/core/noise.hpp"
#include "services/sim/core/robot.hpp"

namespace farsight::sim {

// nav_msgs/Odometry subset: pose of base_link in odom, twist in base_link.
struct Odometry {
  double stamp_s = 0.0;
  Eigen::Isometry3d T_odom_base = Eigen::Isometry3d::Identity();
  double linear_mps = 0.0;
  double angular_rps = 0.0;
};

// sensor_msgs/Imu subset, body frame = base_link.
struct ImuSample {
  double stamp_s = 0.0;
  Eigen::Quaterniond q_map_base = Eigen::Quaterniond::Identity();
  Eigen::Vector3d angular_velocity_base_rps = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_acceleration_base_mps2 = Eigen::Vector3d::Zero();  // specific force (+9.81 z at rest)
};

struct PoseStamped {
  double stamp_s = 0.0;
  Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();
  Eigen::Vector3d linear_velocity_map_mps = Eigen::Vector3d::Zero();
};

struct SensorNoiseConfig {
  double odom_scale_error = 0.01;     // systematic wheel-radius error (fraction)
  double odom_linear_sigma = 0.01;    // per-step speed noise [m/s]
  double odom_angular_sigma = 0.01;   // per-step yaw-rate noise [rad/s]
  double imu_gyro_sigma_rps = 0.005;
  double imu_accel_sigma_mps2 = 0.05;
  double imu_attitude_sigma_rad = 0.003;
  double pose_position_sigma_m = 0.3;  // steady-state GPS-fusion error
  double pose_yaw_sigma_rad = 0.02;
  double pose_correlation_s = 20.0;    // Gauss-Markov time constant
  Status validate() const;
};

class SensorSuite {
 public:
  SensorSuite(const SensorNoiseConfig& config, std::uint64_t seed, const RobotState& initial);

  // Call after each robot step with the new state and sim time.
  void update(double dt_s, const RobotState& state, const Eigen::Isometry3d& T_map_base, double stamp_s);

  const Odometry& odometry() const { return odom_; }
  const ImuSample& imu() const { return imu_; }
  const PoseStamped& truePose() const { return truth_; }
  const PoseStamped& estimatedPose() const { return estimate_; }

 private:
  SensorNoiseConfig config_;
  Rng rng_;
  Odometry odom_;
  ImuSample imu_;
  PoseStamped truth_;
  PoseStamped estimate_;
  double odom_x_ = 0.0, odom_y_ = 0.0, odom_yaw_ = 0.0;
  Eigen::Vector3d err_ = Eigen::Vector3d::Zero();  // x, y, yaw error of the estimate
  Eigen::Vector3d prev_velocity_map_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond prev_q_ = Eigen::Quaterniond::Identity();
  bool first_ = true;
};

}  // namespace farsight::sim
