#include <gtest/gtest.h>

#include <algorithm>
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
  NavigatorConfig config;
  config.unknown_margin_m = 0.0;  // the map's own cells only: no way round the closed wall
  Navigator nav = std::move(Navigator::create(config).value());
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

// 20 x 14 m at 0.1 m with a wall at x = 10 m from y = 3 to 11 m: two routes
// of the same length, through the gap below it and the gap above it.
PlanningGrid twoGapWorld() {
  PlanningGrid grid = freeGrid(200, 140);
  fillRect(grid, 100, 30, 101, 109, grid::kNav2Lethal);
  return grid;
}

// Replans twoGapWorld with `toll` (a Nav2 cost) on the 2 m strip across the
// gap the first plan took; says whether the path still takes that gap.
struct TollOutcome {
  bool same_gap = false;
  ReplanSummary summary;
};
TollOutcome replanWithToll(double keep_path_margin, std::uint8_t toll) {
  NavigatorConfig config;
  config.unknown_margin_m = 0.0;  // the map's two gaps only
  config.keep_path_margin = keep_path_margin;
  Navigator nav = std::move(Navigator::create(config).value());
  PlanningGrid grid = twoGapWorld();
  nav.setMap(grid);
  nav.setPose({2.0, 7.0, 0.0}, 0.0);
  nav.setGoal({18.0, 7.0});
  const auto above = [&nav] {
    double max_y = 0.0;
    for (const auto& p : nav.path()) max_y = std::max(max_y, p.y());
    return max_y > 11.0;
  };
  EXPECT_TRUE(nav.replan(0.0).ok());
  const bool first_above = above();
  if (first_above) fillRect(grid, 90, 110, 110, 139, toll);
  else fillRect(grid, 90, 0, 110, 29, toll);
  nav.setMap(grid);
  nav.setPose({2.3, 7.0, 0.0}, 0.1);  // it has driven a little, off the path's cells
  auto second = nav.replan(0.1);
  EXPECT_TRUE(second.ok()) << second.error().message;
  return {above() == first_above, second.ok() ? *second : ReplanSummary{}};
}

TEST(Navigator, KeepsItsRouteUntilAnotherIsCheaperByTheMargin) {
  // A toll of 4 adds about 0.6 m of free travel to a route of about 19 m.
  const TollOutcome kept = replanWithToll(0.1, 4);
  EXPECT_TRUE(kept.same_gap);
  EXPECT_TRUE(kept.summary.kept_path);
  EXPECT_GT(kept.summary.cost, kept.summary.optimum_cost);
  EXPECT_LE(kept.summary.cost, 1.1 * kept.summary.optimum_cost);
  EXPECT_NEAR(kept.summary.length_m, 19.0, 2.0);
  // Without hysteresis the robot turns to the other gap at once.
  const TollOutcome switched = replanWithToll(0.0, 4);
  EXPECT_FALSE(switched.same_gap);
  EXPECT_FALSE(switched.summary.kept_path);
  EXPECT_DOUBLE_EQ(switched.summary.cost, switched.summary.optimum_cost);
  // A toll of 40 (about 6 m more) is beyond the margin: it switches.
  const TollOutcome dear = replanWithToll(0.1, 40);
  EXPECT_FALSE(dear.same_gap);
  EXPECT_FALSE(dear.summary.kept_path);
  // A blocked route is never kept, however small the margin says the detour is.
  const TollOutcome blocked = replanWithToll(10.0, grid::kNav2Lethal);
  EXPECT_FALSE(blocked.same_gap);
  EXPECT_FALSE(blocked.summary.kept_path);
}

// A ring of lethal cells of `radius_m` (0.1 m thick) round (5, 5) m in a free 20 x 10 m map.
PlanningGrid ringWorld(double radius_m) {
  PlanningGrid grid = freeGrid(200, 100);
  for (int iy = 0; iy < 100; ++iy) {
    for (int ix = 0; ix < 200; ++ix) {
      const double r = std::hypot((ix + 0.5) * 0.1 - 5.0, (iy + 0.5) * 0.1 - 5.0);
      if (std::abs(r - radius_m) < 0.05) grid.setCost({ix, iy}, grid::kNav2Lethal);
    }
  }
  return grid;
}

Result<ReplanSummary> planOutOfRing(double radius_m, double escape_radius_m) {
  NavigatorConfig config;
  config.unknown_margin_m = 0.0;
  config.escape_radius_m = escape_radius_m;
  Navigator nav = std::move(Navigator::create(config).value());
  nav.setMap(ringWorld(radius_m));
  nav.setPose({5.0, 5.0, 0.0}, 0.0);
  nav.setGoal({18.0, 5.0});
  return nav.replan(0.0);
}

TEST(Navigator, EscapesFromAPocketThroughItsWallOnlyWhenTheWallIsClose) {
  // Walled in at 1 m (inflated to 1.45 m): out through the wall towards the goal.
  auto close = planOutOfRing(1.0, 1.5);
  ASSERT_TRUE(close.ok()) << close.error().message;
  EXPECT_TRUE(close->escaped);
  EXPECT_NEAR(close->length_m, 13.0, 0.2);  // straight to the goal
  // Without the escape, or with the wall beyond the radius: no path.
  auto none = planOutOfRing(1.0, 0.0);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("no path"), std::string::npos) << none.error().message;
  EXPECT_FALSE(planOutOfRing(2.5, 1.5).ok());
  // An open map needs no escape.
  auto open = planOutOfRing(30.0, 1.5);
  ASSERT_TRUE(open.ok());
  EXPECT_FALSE(open->escaped);
}

TEST(Navigator, EscapesWhenTheRobotStandsInABlockedCellWithNothingPassableNearIt) {
  NavigatorConfig config;
  config.unknown_margin_m = 0.0;
  Navigator nav = std::move(Navigator::create(config).value());
  PlanningGrid grid = freeGrid(200, 100);
  fillRect(grid, 40, 40, 60, 60, grid::kNav2Lethal);  // a 2 m block; the robot in its middle
  nav.setMap(grid);
  nav.setPose({5.0, 5.0, 0.0}, 0.0);
  nav.setGoal({18.0, 5.0});
  auto escaped = nav.replan(0.0);
  ASSERT_TRUE(escaped.ok()) << escaped.error().message;
  EXPECT_TRUE(escaped->escaped);
  EXPECT_FALSE(escaped->start_moved);
  EXPECT_DOUBLE_EQ(nav.path().front().x(), 5.0);
}

// Lock-step driving as in sim-test: a replan and one command every 0.2 s, on
// the map's 0.2 m cells, round a wall; the robot leaves the path's cell
// centres as pure pursuit cuts the corners.
double lockStepTimeToGoal(double keep_path_margin, int& kept) {
  NavigatorConfig config;
  config.keep_path_margin = keep_path_margin;
  Navigator nav = std::move(Navigator::create(config).value());
  // The map's 0.2 m cells, a wall at x = 20 m from y = 0 to 14 m.
  PlanningGrid grid = freeGrid(200, 100, 0.2);
  fillRect(grid, 100, 0, 101, 69, grid::kNav2Lethal);
  nav.setMap(grid);
  nav.setGoal({38.0, 10.0});
  Pose2D pose{2.0, 10.0, 0.0};
  kept = 0;
  for (int step = 0; step < 1000; ++step) {
    const double t = 0.2 * step;
    nav.setPose(pose, t);
    auto summary = nav.replan(t);
    if (summary.ok() && summary->kept_path) ++kept;
    const NavCommand c = nav.control(t);
    if (c.status == NavStatus::kGoalReached) return t;
    pose = test::integrate(pose, c.cmd, 0.2);
  }
  return 1e9;
}

TEST(Navigator, AKeptPathIsFollowedAsFastAsAFreshOne) {
  int kept_fresh = 0, kept = 0;
  const double fresh = lockStepTimeToGoal(0.0, kept_fresh);
  const double with_margin = lockStepTimeToGoal(0.1, kept);
  EXPECT_EQ(kept_fresh, 0);
  EXPECT_GT(kept, 50);  // the path was kept most of the way
  // Joining a kept path at a cell behind the robot made it crawl: 81 s here
  // instead of 40.8 s (and 0.4 m/s on open_field).
  EXPECT_LT(with_margin, 1.05 * fresh) << "fresh " << fresh << " s, kept " << with_margin << " s";
  EXPECT_LT(fresh, 50.0);
}

TEST(Navigator, RejectsABadKeepPathMarginOrEscapeRadius) {
  NavigatorConfig config;
  config.keep_path_margin = -0.1;
  auto nav = Navigator::create(config);
  ASSERT_FALSE(nav.ok());
  EXPECT_NE(nav.error().message.find("keep_path_margin"), std::string::npos) << nav.error().message;
  config = {};
  config.escape_radius_m = std::nan("");
  EXPECT_NE(Navigator::create(config).error().message.find("escape_radius_m"), std::string::npos);
}

// A bumper hit: reverse straight back back_up.distance_m, then follow the
// path again; something behind (the robot does not move) ends it at the
// timeout; distance 0 turns it off.
TEST(Navigator, BacksUpAfterABumperHitThenDrivesOn) {
  const auto run = [](double distance_m, bool stuck, double& backed_m, double& backing_s) {
    NavigatorConfig config;
    config.back_up.distance_m = distance_m;
    Navigator nav = std::move(Navigator::create(config).value());
    nav.setMap(wallWorld());
    nav.setGoal({8.0, 2.0});
    Pose2D pose{2.0, 2.0, 0.0};
    nav.setPose(pose, 0.0);
    EXPECT_TRUE(nav.replan(0.0).ok());
    EXPECT_EQ(nav.control(0.0).status, NavStatus::kDriving);
    nav.onBumperHit(0.0);
    const Pose2D hit = pose;
    backing_s = -1.0;
    for (int step = 0; step < 200; ++step) {
      const double t = 0.05 * step;
      nav.setPose(pose, t);
      const NavCommand c = nav.control(t);
      if (c.status != NavStatus::kBackingUp) {
        EXPECT_EQ(c.status, NavStatus::kDriving) << c.detail;
        EXPECT_GT(c.cmd.linear_mps, 0.0);
        backing_s = t;
        break;
      }
      EXPECT_EQ(c.cmd.linear_mps, -config.back_up.speed_mps);
      EXPECT_EQ(c.cmd.angular_rps, 0.0);
      EXPECT_NE(c.detail.find("bumper"), std::string::npos);
      if (!stuck) pose = test::integrate(pose, c.cmd, 0.05);
    }
    backed_m = hit.x_m - pose.x_m;
  };
  double backed_m = 0.0, backing_s = 0.0;
  run(0.5, false, backed_m, backing_s);
  EXPECT_NEAR(backed_m, 0.5, 0.02);  // 0.3 m/s x 0.05 s steps
  EXPECT_NEAR(backing_s, 0.5 / 0.3, 0.1);
  run(0.5, true, backed_m, backing_s);
  EXPECT_EQ(backed_m, 0.0);
  EXPECT_NEAR(backing_s, 4.0, 0.06) << "the timeout";
  run(0.0, false, backed_m, backing_s);
  EXPECT_EQ(backing_s, 0.0) << "never backs up";

  NavigatorConfig bad;
  bad.back_up.speed_mps = 0.0;
  EXPECT_NE(Navigator::create(bad).error().message.find("back_up.speed_mps"), std::string::npos);
}

TEST(Navigator, EscapesFromInsideTheInflationAndRejectsABlockedGoal) {
  NavigatorConfig strict;
  strict.goal_search_radius_m = 0.0;  // a blocked goal is an error
  Navigator nav = std::move(Navigator::create(strict).value());
  nav.setMap(wallWorld());
  nav.setPose({9.8, 3.0, 0.0}, 0.0);  // 0.2 m from the wall: an inscribed cell
  nav.setGoal({5.0, 3.0});
  auto summary = nav.replan(0.0);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_TRUE(summary->start_moved);
  EXPECT_FALSE(summary->goal_moved);
  EXPECT_DOUBLE_EQ(nav.path().front().x(), 9.8);
  nav.setGoal({10.05, 3.0});  // inside the wall
  EXPECT_NE(nav.replan(0.2).error().message.find("is blocked"), std::string::npos);
  NavigatorConfig bad;
  bad.follower.max_angular_rps = 0;
  EXPECT_NE(Navigator::create(bad).error().message.find("follower.max_angular_rps"), std::string::npos);
}

// A blocked goal (a far false alarm, say) is approached through the nearest
// passable cell within goal_search_radius_m; the robot waits there, never
// "reaches" it, and goes on once a later map frees the goal.
TEST(Navigator, ApproachesABlockedGoalAndGoesOnWhenItIsFreed) {
  Navigator nav = makeNavigator();  // goal_search_radius_m = 5
  nav.setMap(wallWorld());
  Pose2D pose{6.0, 3.0, 0.0};
  nav.setGoal({10.05, 3.0});  // inside the wall
  nav.setPose(pose, 0.0);
  auto summary = nav.replan(0.0);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_TRUE(summary->goal_moved);
  // The stand-in: the nearest cell outside the wall's lethal and inscribed cells (0.45 m radius), on this side.
  const Eigen::Vector2d end = nav.path().back();
  EXPECT_LT(end.x(), 10.0 - 0.45 + 0.1);
  EXPECT_GT(end.x(), 10.0 - 0.45 - 0.2);
  EXPECT_NEAR(end.y(), 3.0, 0.1);
  double t = 0.0;
  NavCommand c;
  for (int i = 0; i < 400; ++i, t += 0.05) {
    nav.setPose(pose, t);
    c = nav.control(t);
    if (c.status != NavStatus::kDriving) break;
    pose = test::integrate(pose, c.cmd, 0.05);
  }
  EXPECT_EQ(c.status, NavStatus::kNoPath) << c.detail;
  EXPECT_NE(c.detail.find("the goal's cell is blocked"), std::string::npos) << c.detail;
  EXPECT_FALSE(nav.goalReached());
  EXPECT_LT((Eigen::Vector2d(pose.x_m, pose.y_m) - end).norm(), 0.5);
  // The wall was a false alarm: the next map frees the goal and the robot drives on to it.
  nav.setMap(freeGrid(200, 100));
  summary = nav.replan(t);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_FALSE(summary->goal_moved);
  EXPECT_DOUBLE_EQ(nav.path().back().x(), 10.05);
  NavigatorConfig bad;
  bad.goal_search_radius_m = -1.0;
  EXPECT_NE(Navigator::create(bad).error().message.find("goal_search_radius_m"), std::string::npos);
}

// A goal beyond the map: the planning grid grows on the map's lattice with
// unknown cells, and the path runs through them at the unknown cost.
TEST(Navigator, ReachesAGoalBeyondTheMapThroughUnknownCells) {
  NavigatorConfig config;
  config.inflation = {};
  config.planner.cost.cost_weight = 3.0;
  config.planner.cost.unknown_cost = 84;  // m = 1 + 3 * 84 / 252 = 2
  config.unknown_margin_m = 0.0;          // only the growth towards the goal
  Navigator nav = std::move(Navigator::create(config).value());
  nav.setMap(freeGrid(100, 50, 0.1, Eigen::Vector2d(-2.0, -1.0)));  // x in [-2, 8), y in [-1, 4)
  nav.setPose({0.05, 1.05, 0.0}, 0.0);
  nav.setGoal({12.05, 1.05});
  auto summary = nav.replan(0.0);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  // Straight along y = 1.05: 79 free steps to x = 7.95, one half in the
  // unknown and 40 in it: 0.1 (79 + 1.5 + 2 * 40).
  EXPECT_NEAR(summary->cost, 0.1 * (79 + 1.5 + 80), 1e-5);
  EXPECT_DOUBLE_EQ(nav.path().back().x(), 12.05);
  // Grown on the map's lattice to the goal plus the 2 m margin.
  const PlanningGrid& grid = nav.plannedGrid();
  EXPECT_EQ(grid.origin(), Eigen::Vector2d(-2.0, -1.0));
  EXPECT_EQ(grid.width(), 161);  // cells -20 .. 140 from x = -2
  EXPECT_EQ(grid.height(), 50);
  EXPECT_EQ(grid.cost(*grid.cellOf({9.0, 1.0})), grid::kNav2Unknown);
  EXPECT_EQ(grid.cost(*grid.cellOf({7.0, 1.0})), 0);

  // Too far, or not allowed: the robot stops and says why.
  nav.setGoal({5000.0, 5000.0});
  EXPECT_NE(nav.replan(0.1).error().message.find("too far beyond the costmap"), std::string::npos);
  config.extend_to_goal = false;
  Navigator strict = std::move(Navigator::create(config).value());
  strict.setMap(freeGrid(100, 50, 0.1, Eigen::Vector2d(-2.0, -1.0)));
  strict.setPose({0.05, 1.05, 0.0}, 0.0);
  strict.setGoal({12.05, 1.05});
  auto off = strict.replan(0.0);
  ASSERT_FALSE(off.ok());
  EXPECT_NE(off.error().message.find("goal (12.05, 1.05) is outside the costmap [-2.00, 8.00] x [-1.00, 4.00] m"),
            std::string::npos) << off.error().message;
}

// A wall across the whole map (open_field's ditch): the only way round leaves
// the map, through the unknown margin around it.
TEST(Navigator, GoesRoundAnObstacleThatSpansTheMapThroughTheUnknownMargin) {
  PlanningGrid grid = freeGrid(200, 100);  // 20 x 10 m
  fillRect(grid, 100, 0, 101, 99, grid::kNav2Lethal);
  NavigatorConfig config;
  config.unknown_margin_m = 0.0;
  Navigator enclosed = std::move(Navigator::create(config).value());
  enclosed.setMap(grid);
  enclosed.setPose({2.0, 5.0, 0.0}, 0.0);
  enclosed.setGoal({18.0, 5.0});
  EXPECT_FALSE(enclosed.replan(0.0).ok());
  config.unknown_margin_m = 3.0;
  Navigator nav = std::move(Navigator::create(config).value());
  nav.setMap(grid);
  nav.setPose({2.0, 5.0, 0.0}, 0.0);
  nav.setGoal({18.0, 5.0});
  auto summary = nav.replan(0.0);
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  double y_min = 5.0, y_max = 5.0;
  for (const auto& p : nav.path()) {
    y_min = std::min(y_min, p.y());
    y_max = std::max(y_max, p.y());
  }
  EXPECT_TRUE(y_min < 0.0 || y_max > 10.0) << "the path stays on the map: " << y_min << " .. " << y_max;
  EXPECT_EQ(nav.plannedGrid().width(), 260);  // 3 m = 30 cells each side
  EXPECT_EQ(nav.plannedGrid().height(), 160);
  config.unknown_margin_m = -1.0;
  EXPECT_NE(Navigator::create(config).error().message.find("unknown_margin_m"), std::string::npos);
}

TEST(ExtendToCover, GrowsOnTheSameLatticeWithUnknownCells) {
  PlanningGrid grid = freeGrid(4, 3, 0.5, Eigen::Vector2d(1.0, 1.0));
  grid.setCost({3, 2}, 77);
  auto same = extendToCover(grid, {2.0, 2.0}, 0.0, 1000);
  ASSERT_TRUE(same.ok());
  EXPECT_TRUE(same->sameGeometry(grid));
  auto grown = extendToCover(grid, {-0.2, 3.9}, 0.5, 1000);  // left of and above the grid
  ASSERT_TRUE(grown.ok());
  // x: floor((-0.2 - 1) / 0.5 - 1) = -4 .. 3; y: 0 .. floor((3.9 - 1) / 0.5 + 1) = 6.
  EXPECT_EQ(grown->width(), 8);
  EXPECT_EQ(grown->height(), 7);
  EXPECT_EQ(grown->origin(), Eigen::Vector2d(-1.0, 1.0));
  EXPECT_EQ(grown->cost({7, 2}), 77);
  EXPECT_EQ(grown->cost({4, 0}), 0);
  EXPECT_EQ(grown->cost({0, 0}), grid::kNav2Unknown);
  EXPECT_EQ(grown->cost({5, 6}), grid::kNav2Unknown);
  EXPECT_TRUE(grown->cellOf({-0.2, 3.9}).has_value());
  EXPECT_FALSE(extendToCover(grid, {1e9, 0.0}, 0.0, 1000).ok());
  EXPECT_FALSE(extendToCover(grid, {std::nan(""), 0.0}, 0.0, 1000).ok());
}

}  // namespace
}  // namespace farsight::planner
