#pragma once
// PlannerServiceConfig: farsight-planner's whole configuration (the
// navigator's and when it plans), read from its YAML with errors that name
// the key. In the core so that tools plan exactly as the service does
// (`farsight map plan`) without linking the DDS adapter. Stateless.

#include <optional>

#include <Eigen/Core>

#include "common/config/config_reader.hpp"
#include "services/planner/core/navigator.hpp"

namespace farsight::planner {

// timer: replan and command on the service's own clocks; map_update: once
// per costmap, stamped with it (lock-step with `farsight sim-test`).
enum class PlanTrigger { kTimer, kMapUpdate };

struct PlannerServiceConfig {
  NavigatorConfig navigator;
  PlanTrigger plan_on = PlanTrigger::kTimer;
  double replan_rate_hz = 2.0;   // timer mode
  double control_rate_hz = 10.0; // timer mode
  std::optional<Eigen::Vector2d> goal_m;  // in the costmap's frame

  // Keys: algorithm (astar | dstar_lite), plan_on (timer | map_update),
  // replan_rate_hz, control_rate_hz, pose_timeout_s, start_search_radius_m,
  // goal_search_radius_m, unknown_margin_m, keep_path_margin, escape_radius_m, extend_to_goal,
  // goal_margin_m, goal ([x, y]; or goal_x and goal_y), goal_tolerance_m,
  // cost.{weight, unknown_cost, blocked_cost}, inflation.{radius_m, falloff_m},
  // follower.{lookahead_m, max_linear_mps, min_linear_mps, max_angular_rps,
  // turn_in_place_rad, turn_gain, slow_down_m}, back_up.{distance_m,
  // speed_mps, timeout_s} (reverse after a hit on rt/bumper).
  void read(const config::ConfigReader& config);
};

}  // namespace farsight::planner
