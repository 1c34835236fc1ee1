#include <gtest/gtest.h>

#include <cmath>

#include "services/planner/core/navigator.hpp"
#include "tests/unit/planner/planner_test_util.hpp"

namespace farsight::planner {
namespace {

using test::fillRect;
using test::freeGrid;

// 20 x 10 m at 0.1 m with a wall at x = 10 m from y = 0 to 7 m.
PlanningGrid wallWorld() {
  PlanningGrid grid = freeGrid(200, 100);
  fillRect(grid, 100, 0, 101, 69, grid::kNav2Lethal);
  return grid;
}

Navigator makeNavigator(PlannerAlgorithm algorithm = PlannerAlgorithm::kDStarLite) {
  NavigatorConfig config;
  config.planner.algorithm = algorithm;
  return std::move(Navigator::create(config).value());
}

TEST(Navigator, SaysWhyItStopsUntilItHasMapPoseAndGoal) {
  Navigator nav = makeNavigator();
  NavCommand c = nav.control(0.0);
  EXPECT_EQ(c.status, NavStatus::kNoMap);
  EXPECT_FALSE(nav.replan(0.0).ok());
  nav.setMap(wallWorld());
  c = nav.control(0.0);
  EXPECT_EQ(c.status, NavStatus::kNoPose);
  EXPECT_NE(c.detail.find("no pose"), std::string::npos);
  nav.setPose({2.0, 5.0, 0.0}, 1.0);
  EXPECT_EQ(nav.control(1.1).status, NavStatus::kNoGoal);
  nav.setGoal({18.0, 5.0});
  c = nav.control(1.2);
  EXPECT_EQ(c.status, NavStatus::kNoPath);
  EXPECT_NE(c.detail.find("not planned"), std::string::npos) << c.detail;
  EXPECT_EQ(c.cmd.linear_mps, 0.0);
  // A pose older than 0.5 s stops it, with the age.
  auto stale = nav.replan(1.7);
  ASSERT_FALSE(stale.ok());
  EXPECT_NE(stale.error().message.find("no pose for 0.70 s"), std::string::npos) << stale.error().message;
  c = nav.control(1.7);
  EXPECT_EQ(c.status, NavStatus::kPoseStale);
  EXPECT_EQ(c.cmd.linear_mps, 0.0);
  EXPECT_EQ(c.cmd.angular_rps, 0.0);
}

TEST(Navigator, PlansAroundTheWallAndDrivesAUnicycleToTheGoal) {
  for (const PlannerAlgorithm algorithm : {PlannerAlgorithm::kDStarLite, PlannerAlgorithm::kAStar}) {
    Navigator nav = makeNavigator(algorithm);
    nav.setMap(wallWorld());
    Pose2D pose{2.0, 5.0, 0.0};
    nav.setGoal({18.0, 5.0});
    double t = 0.0;
    bool reached = false;
    double min_wall_clearance = 1e9;
    for (int step = 0; step < 2000 && !reached; ++step, t += 0.05) {
      nav.setPose(pose, t);
      if (step % 10 == 0) {
        auto summary = nav.replan(t);
        ASSERT_TRUE(summary.ok()) << toString(algorithm) << ": " << summary.error().message;
        if (step == 0) {
          // Around the top of the wall (y >= 7 m + inflation) and back down.
          double max_y = 0;
          for (const auto& p : nav.path()) max_y = std::max(max_y, p.y());
          EXPECT_GT(max_y, 7.45);
          EXPECT_DOUBLE_EQ(nav.path().front().x(), 2.0);
          EXPECT_DOUBLE_EQ(nav.path().back().x(), 18.0);
        }
      }
      const NavCommand c = nav.control(t);
      if (c.status == NavStatus::kGoalReached) {
        reached = true;
        break;
      }
      ASSERT_EQ(c.status, NavStatus::kDriving) << c.detail;
      pose = test::integrate(pose, c.cmd, 0.05);
      // Clearance from the wall's box [10, 10.2] x [0, 7].
      const double dx = std::max({10.0 - pose.x_m, 0.0, pose.x_m - 10.2});
      const double dy = std::max(0.0, pose.y_m - 7.0);
      min_wall_clearance = std::min(min_wall_clearance, std::hypot(dx, dy));
    }
    EXPECT_TRUE(reached) << toString(algorithm);
    EXPECT_LT(std::hypot(pose.x_m - 18.0, pose.y_m - 5.0), 0.3);
    EXPECT_GT(min_wall_clearance, 0.3) << toString(algorithm);
    EXPECT_EQ(nav.control(t + 0.05).status, NavStatus::kGoalReached);
    EXPECT_FALSE(nav.replan(t + 0.05).ok());  // nothing more to plan
  }
}

TEST(Navigator, MapUpdatesOfTheSameGeometryReachThePlannerAsChangedCells) {
  Navigator nav = makeNavigator();
  const InflationConfig inflation = NavigatorConfig{}.inflation;
  PlanningGrid grid = wallWorld();
  nav.setMap(grid);
  nav.setPose({2.0, 5.0, 0.0}, 0.0);
  nav.setGoal({18.0, 5.0});
  auto first = nav.replan(0.0);
  ASSERT_TRUE(first.ok());
  EXPECT_EQ(first->changed_cells, grid.size());
  // Extend the wall to the top: no way through any more.
  const PlanningGrid before = inflate(grid, inflation);
  fillRect(grid, 100, 70, 101, 99, grid::kNav2Lethal);
  const PlanningGrid closed = inflate(grid, inflation);
  nav.setMap(grid);
  auto blocked = nav.replan(0.1);
  ASSERT_FALSE(blocked.ok());
  EXPECT_NE(blocked.error().message.find("no path"), std::string::npos) << blocked.error().message;
  EXPECT_EQ(nav.control(0.1).status, NavStatus::kNoPath);
  // Open a gap at y = 1.5..2.5 m: the planner gets the inflated cells that
  // changed, counted since the last successful replan.
  fillRect(grid, 100, 15, 101, 25, 0);
  nav.setMap(grid);
  auto reopened = nav.replan(0.2);
  ASSERT_TRUE(reopened.ok()) << reopened.error().message;
  EXPECT_EQ(reopened->changed_cells,
            changedCells(before, closed)->size() + changedCells(closed, inflate(grid, inflation))->size());
  double min_y = 1e9;
  for (const auto& p : nav.path()) min_y = std::min(min_y, p.y());
  EXPECT_LT(min_y, 2.6);
}

TEST(Navigator, EscapesFromInsideTheInflationAndRejectsGoalsOffTheMap) {
  Navigator nav = makeNavigator();
  nav.setMap(wallWorld());
  nav.setPose({9.8, 3.0, 0.0}, 0.0);  // 0.2 m from the wall: an inscribed cell
  nav.setGoal({5.0, 3.0});
  auto summary = nav.replan(0.0);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_TRUE(summary->start_moved);
  EXPECT_DOUBLE_EQ(nav.path().front().x(), 9.8);
  nav.setGoal({25.0, 3.0});
  auto off = nav.replan(0.1);
  ASSERT_FALSE(off.ok());
  EXPECT_NE(off.error().message.find("goal (25.00, 3.00) is outside the costmap [0.00, 20.00] x [0.00, 10.00] m"),
            std::string::npos) << off.error().message;
  nav.setGoal({10.05, 3.0});  // inside the wall
  EXPECT_NE(nav.replan(0.2).error().message.find("is blocked"), std::string::npos);
  NavigatorConfig bad;
  bad.follower.max_angular_rps = 0;
  EXPECT_NE(Navigator::create(bad).error().message.find("follower.max_angular_rps"), std::string::npos);
}

}  // namespace
}  // namespace farsight::planner
