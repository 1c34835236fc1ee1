#include "services/sim/core/sensors.hpp"

#include <cmath>

namespace farsight::sim {

Status SensorNoiseConfig::validate() const {
  if (odom_scale_error < 0.0 || odom_scale_error > 0.5) return makeError("sensors.odom_scale_error: must be within [0, 0.5]");
  if (odom_linear_sigma < 0.0) return makeError("sensors.odom_linear_sigma: must be >= 0");
  if (odom_angular_sigma < 0.0) return makeError("sensors.odom_angular_sigma: must be >= 0");
  if (imu_gyro_sigma_rps < 0.0) return makeError("sensors.imu_gyro_sigma_rps: must be >= 0");
  if (imu_accel_sigma_mps2 < 0.0) return makeError("sensors.imu_accel_sigma_mps2: must be >= 0");
  if (imu_attitude_sigma_rad < 0.0) return makeError("sensors.imu_attitude_sigma_rad: must be >= 0");
  if (pose_position_sigma_m < 0.0) return makeError("sensors.pose_position_sigma_m: must be >= 0");
  if (pose_yaw_sigma_rad < 0.0) return makeError("sensors.pose_yaw_sigma_rad: must be >= 0");
  if (!(pose_correlation_s > 0.0)) return makeError("sensors.pose_correlation_s: must be > 0");
  return okStatus();
}

SensorSuite::SensorSuite(const SensorNoiseConfig& config, std::uint64_t seed, const RobotState& initial)
    : config_(config), rng_(hashCombine(seed, 0x5e4505ULL)) {
  // odom starts at the start pose so odom == map until slip accumulates.
  odom_x_ = initial.x_m;
  odom_y_ = initial.y_m;
  odom_yaw_ = initial.yaw_rad;
}

void SensorSuite::update(double dt_s, const RobotState& s, const Eigen::Isometry3d& T_map_base, double stamp_s) {
  // Wheel odometry integrates what the wheels did, not what the robot did.
  const double scale = 1.0 + config_.odom_scale_error;
  const double v = s.wheel_linear_mps * scale + config_.odom_linear_sigma * rng_.normal();
  const double w = s.wheel_angular_rps + config_.odom_angular_sigma * rng_.normal();
  const double yaw_mid = odom_yaw_ + 0.5 * w * dt_s;
  odom_x_ += v * std::cos(yaw_mid) * dt_s;
  odom_y_ += v * std::sin(yaw_mid) * dt_s;
  odom_yaw_ = std::atan2(std::sin(odom_yaw_ + w * dt_s), std::cos(odom_yaw_ + w * dt_s));
  odom_.stamp_s = stamp_s;
  odom_.T_odom_base = Eigen::Isometry3d::Identity();
  odom_.T_odom_base.linear() = Eigen::AngleAxisd(odom_yaw_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  odom_.T_odom_base.translation() = Eigen::Vector3d(odom_x_, odom_y_, T_map_base.translation().z());
  odom_.linear_mps = v;
  odom_.angular_rps = w;

  // Ground truth.
  const Eigen::Vector3d p = T_map_base.translation();
  const Eigen::Vector3d vel = dt_s > 0.0 && !first_ ? Eigen::Vector3d((p - truth_.T_map_base.translation()) / dt_s)
                                                    : Eigen::Vector3d::Zero();
  truth_.stamp_s = stamp_s;
  truth_.T_map_base = T_map_base;
  truth_.linear_velocity_map_mps = vel;

  // IMU from finite differences of the true motion.
  const Eigen::Quaterniond q(T_map_base.linear());
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_map = Eigen::Vector3d::Zero();
  if (!first_ && dt_s > 0.0) {
    const Eigen::AngleAxisd dq(prev_q_.conjugate() * q);  // rotation in the body frame
    omega = dq.axis() * dq.angle() / dt_s;
    accel_map = (vel - prev_velocity_map_) / dt_s;
  }
  const Eigen::Vector3d gravity_up(0.0, 0.0, 9.80665);
  Eigen::Vector3d noise_att(rng_.normal(), rng_.normal(), rng_.normal());
  noise_att *= config_.imu_attitude_sigma_rad;
  imu_.stamp_s = stamp_s;
  imu_.q_map_base = (q * Eigen::Quaterniond(Eigen::AngleAxisd(noise_att.norm(), noise_att.norm() > 0.0 ? noise_att.normalized() : Eigen::Vector3d::UnitZ()))).normalized();
  imu_.angular_velocity_base_rps =
      omega + config_.imu_gyro_sigma_rps * Eigen::Vector3d(rng_.normal(), rng_.normal(), rng_.normal());
  imu_.linear_acceleration_base_mps2 = T_map_base.linear().transpose() * (accel_map + gravity_up) +
                                       config_.imu_accel_sigma_mps2 * Eigen::Vector3d(rng_.normal(), rng_.normal(), rng_.normal());
  prev_q_ = q;
  prev_velocity_map_ = vel;

  // Pose estimate: truth plus first-order Gauss-Markov error.
  const double a = std::exp(-dt_s / config_.pose_correlation_s);
  const double b = std::sqrt(std::max(0.0, 1.0 - a * a));
  err_.x() = a * err_.x() + b * config_.pose_position_sigma_m * rng_.normal();
  err_.y() = a * err_.y() + b * config_.pose_position_sigma_m * rng_.normal();
  err_.z() = a * err_.z() + b * config_.pose_yaw_sigma_rad * rng_.normal();
  estimate_.stamp_s = stamp_s;
  estimate_.T_map_base = T_map_base;
  estimate_.T_map_base.translation() += Eigen::Vector3d(err_.x(), err_.y(), 0.0);
  estimate_.T_map_base.linear() = Eigen::AngleAxisd(err_.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix() * T_map_base.linear();
  estimate_.linear_velocity_map_mps = vel;
  first_ = false;
}

}  // namespace farsight::sim
