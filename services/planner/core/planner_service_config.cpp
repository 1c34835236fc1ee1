#include "services/planner/core/planner_service_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace farsight::planner {
namespace {

// A Nav2 cost key: an integer 0..255.
void readCost(const config::ConfigReader& c, const std::string& key, std::uint8_t& value) {
  int v = value;
  c.readInRange(key, v, 0, 255);
  value = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
}

}  // namespace

void PlannerServiceConfig::read(const config::ConfigReader& c) {
  NavigatorConfig& n = navigator;
  std::string algorithm = toString(n.planner.algorithm);
  c.read("algorithm", algorithm);
  if (!parseAlgorithm(algorithm, n.planner.algorithm)) c.fail("algorithm", "must be astar or dstar_lite, got '" + algorithm + "'");
  std::string trigger = plan_on == PlanTrigger::kTimer ? "timer" : "map_update";
  c.read("plan_on", trigger);
  if (trigger == "timer") plan_on = PlanTrigger::kTimer;
  else if (trigger == "map_update") plan_on = PlanTrigger::kMapUpdate;
  else c.fail("plan_on", "must be timer or map_update, got '" + trigger + "'");
  c.readInRange("replan_rate_hz", replan_rate_hz, 0.1, 100.0);
  c.readInRange("control_rate_hz", control_rate_hz, 1.0, 200.0);
  c.readInRange("pose_timeout_s", n.pose_timeout_s, 0.01, 60.0);
  c.readInRange("start_search_radius_m", n.start_search_radius_m, 0.0, 10.0);
  c.readInRange("goal_search_radius_m", n.goal_search_radius_m, 0.0, 50.0);
  c.readInRange("unknown_margin_m", n.unknown_margin_m, 0.0, 200.0);
  c.readInRange("keep_path_margin", n.keep_path_margin, 0.0, 10.0);
  c.readInRange("escape_radius_m", n.escape_radius_m, 0.0, 10.0);
  c.readInRange("goal_tolerance_m", n.follower.goal_tolerance_m, 0.01, 100.0);
  c.read("extend_to_goal", n.extend_to_goal);
  c.readInRange("goal_margin_m", n.goal_margin_m, 0.0, 100.0);

  std::vector<double> goal;
  std::optional<double> goal_x, goal_y;
  c.read("goal", goal);
  c.read("goal_x", goal_x);
  c.read("goal_y", goal_y);
  if (!goal.empty()) {
    if (goal.size() != 2 || !std::isfinite(goal[0]) || !std::isfinite(goal[1])) c.fail("goal", "must be [x, y] in metres");
    else goal_m = Eigen::Vector2d(goal[0], goal[1]);
    if (goal_x || goal_y) c.fail("goal", "give either goal or goal_x and goal_y");
  } else if (goal_x.has_value() != goal_y.has_value()) {
    c.fail(goal_x ? "goal_y" : "goal_x", "goal_x and goal_y go together");
  } else if (goal_x) {
    if (!std::isfinite(*goal_x) || !std::isfinite(*goal_y)) c.fail("goal_x", "goal_x and goal_y must be finite");
    else goal_m = Eigen::Vector2d(*goal_x, *goal_y);
  }

  const config::ConfigReader cost = c.section("cost");
  cost.readInRange("weight", n.planner.cost.cost_weight, 0.0, 1000.0);
  readCost(cost, "unknown_cost", n.planner.cost.unknown_cost);
  readCost(cost, "blocked_cost", n.planner.cost.blocked_cost);
  if (n.planner.cost.blocked_cost == 0) cost.fail("blocked_cost", "must be > 0 (0 would block every cell)");

  const config::ConfigReader inflation = c.section("inflation");
  inflation.readInRange("radius_m", n.inflation.radius_m, 0.0, 10.0);
  inflation.readInRange("falloff_m", n.inflation.falloff_m, 0.0, 10.0);

  const config::ConfigReader f = c.section("follower");
  FollowerConfig& fc = n.follower;
  f.readInRange("lookahead_m", fc.lookahead_m, 0.05, 20.0);
  f.readInRange("max_linear_mps", fc.max_linear_mps, 0.01, 10.0);
  f.readInRange("min_linear_mps", fc.min_linear_mps, 0.0, 10.0);
  f.readInRange("max_angular_rps", fc.max_angular_rps, 0.01, 10.0);
  f.readInRange("turn_in_place_rad", fc.turn_in_place_rad, 0.01, 3.14159);
  f.readInRange("turn_gain", fc.turn_gain, 0.01, 100.0);
  f.readInRange("slow_down_m", fc.slow_down_m, 0.0, 100.0);
  if (fc.min_linear_mps > fc.max_linear_mps) f.fail("min_linear_mps", "must not exceed max_linear_mps");

  const config::ConfigReader b = c.section("back_up");
  b.readInRange("distance_m", n.back_up.distance_m, 0.0, 10.0);
  b.readInRange("speed_mps", n.back_up.speed_mps, 0.01, 5.0);
  b.readInRange("timeout_s", n.back_up.timeout_s, 0.01, 60.0);
}

}  // namespace farsight::planner
