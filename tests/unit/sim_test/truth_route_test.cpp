// The truth route (sim-test's and sim-snapshot's truth_route_m): the route a
// robot that knew the world would drive, on the culdesac world.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "common/grid/cost.hpp"
#include "services/planner/core/navigator.hpp"
#include "tests/unit/sim_test/culdesac_world_fixture.hpp"
#include "tools/farsight/truth_route.hpp"

namespace farsight::cli {
namespace {

class TruthRouteTest : public test::CuldesacWorldTest {};

TEST_F(TruthRouteTest, GoesRoundTheCulDeSacWithTheRobotsClearanceFromEveryObstacle) {
  const planner::NavigatorConfig navigation;
  auto route = planTruthRoute(scenario_, *world_, navigation);
  ASSERT_TRUE(route.ok()) << route.error().message;
  ASSERT_GE(route->points_map.size(), 2u);
  EXPECT_LT((route->points_map.front() - scenario_.start_map).norm(), 0.2);
  EXPECT_LT((route->points_map.back() - scenario_.goal_map).norm(), 0.2);

  // The direct line runs into the trap: the route leaves it and is longer,
  // yet well short of any wide detour (culdesac: 51 m straight, 53.6 m round).
  const double straight = (scenario_.goal_map - scenario_.start_map).norm();
  EXPECT_GT(route->length_m, straight + 1.0);
  EXPECT_LT(route->length_m, 1.3 * straight);
  ASSERT_TRUE(scenario_.trap.has_value());
  for (const auto& p : route->points_map) {
    EXPECT_FALSE(scenario_.trap->contains(p)) << "route enters the trap at " << p.transpose();
    // Inflation keeps the robot's centre a radius from every lethal cell's
    // centre; the obstacle itself may reach up to ~0.15 m nearer than that.
    const double clearance_m = navigation.inflation.radius_m - 0.15;
    for (int k = 0; k < 8; ++k) {
      const double a = k * std::numbers::pi / 4.0;
      const Eigen::Vector2d q = p + clearance_m * Eigen::Vector2d(std::cos(a), std::sin(a));
      EXPECT_LT(world_->groundTruth(q.x(), q.y()).cost, grid::kCostLethal) << "route touches an obstacle near " << p.transpose();
    }
  }
  EXPECT_GE(route->cost_m, route->length_m - 1e-6);  // no cell is cheaper than free ground
}

TEST_F(TruthRouteTest, AGoalOutsideTheBoundsIsAnError) {
  sim::Scenario boxed = scenario_;
  boxed.goal_map = scenario_.start_map + Eigen::Vector2d(0.0, 500.0);  // far outside the bounds
  auto route = planTruthRoute(boxed, *world_, planner::NavigatorConfig{});
  ASSERT_FALSE(route.ok());
  EXPECT_NE(route.error().message.find("outside the scenario's bounds"), std::string::npos) << route.error().message;
}

}  // namespace
}  // namespace farsight::cli
