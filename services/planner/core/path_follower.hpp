#pragma once
// PathFollower: a pure-pursuit controller for a unicycle (differential
// drive) robot that turns a path in the plane into (v, omega) commands.
//
// Each update():
//  1. progress: the closest point of the path to the robot, searched forward
//     from the previous one over 2 * lookahead_m of path (so a path that
//     doubles back is followed in order, never short-cut);
//  2. the carrot: the point lookahead_m further along the path (the last
//     point once fewer remain);
//  3. alpha = the carrot's bearing in the robot frame. |alpha| >
//     turn_in_place_rad: rotate in place, omega = clamp(k_turn * alpha).
//     Otherwise pure pursuit: curvature kappa = 2 sin(alpha) / L (L the
//     distance to the carrot), v = max_linear_mps scaled down linearly
//     within slow_down_m of the goal (by the path length left, floored at
//     min_linear_mps), then reduced until |v * kappa| <= max_angular_rps;
//     omega = v * kappa;
//  4. within goal_tolerance_m of the last point: stop (0, 0) and report
//     kReached until a new path is set. The goal's heading is not pursued.
// Deterministic: the same poses give the same commands. Not thread safe.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"

namespace farsight::planner {

struct Pose2D {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;  // heading, counter-clockwise from +x
};

struct VelocityCommand {
  double linear_mps = 0.0;   // forward speed (Twist linear.x)
  double angular_rps = 0.0;  // yaw rate, counter-clockwise positive (Twist angular.z)
};

struct FollowerConfig {
  double lookahead_m = 1.0;
  double max_linear_mps = 1.0;
  double min_linear_mps = 0.1;      // floor of the slow-down near the goal
  double max_angular_rps = 1.5;
  double turn_in_place_rad = 0.9;   // |alpha| above this: rotate on the spot
  double turn_gain = 2.0;           // k_turn [1/s] for rotating in place
  double slow_down_m = 1.5;         // ramp the speed down over this much path before the goal
  double goal_tolerance_m = 0.3;
  // Errors name the field (non-positive lengths or speeds, min > max, angle outside (0, pi]).
  Status validate() const;
};

enum class FollowState {
  kNoPath,         // no path (or an empty one): stopped
  kTurningInPlace,
  kTracking,
  kReached,        // within goal_tolerance_m of the last point: stopped
};
const char* toString(FollowState state);

struct FollowOutput {
  VelocityCommand cmd;
  FollowState state = FollowState::kNoPath;
  double heading_error_rad = 0.0;  // alpha
  double distance_to_goal_m = 0.0; // path length left from the closest point
};

class PathFollower {
 public:
  // `config` must be valid (validate()).
  explicit PathFollower(const FollowerConfig& config) : config_(config) {}

  // A new path to follow, in the frame of the poses given to update() [m].
  // Consecutive duplicates are dropped. An empty path means stop.
  void setPath(std::vector<Eigen::Vector2d> path_m);
  void clear() { setPath({}); }
  const std::vector<Eigen::Vector2d>& path() const { return path_; }

  FollowOutput update(const Pose2D& pose);

 private:
  Eigen::Vector2d pointAt(double s_m) const;  // the point at arc length s along the path

  FollowerConfig config_;
  std::vector<Eigen::Vector2d> path_;
  std::vector<double> arc_m_;  // arc length at each point
  double progress_m_ = 0.0;    // arc length of the last closest point
  bool reached_ = false;
  bool turning_ = false;
};

}  // namespace farsight::planner
