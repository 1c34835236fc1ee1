#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "services/planner/core/path_follower.hpp"
#include "tests/unit/planner/planner_test_util.hpp"

namespace farsight::planner {
namespace {

// Distance from p to the polyline.
double distanceToPath(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& path) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d ab = path[i] - path[i - 1];
    const double t = std::clamp((p - path[i - 1]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (path[i - 1] + t * ab - p).norm());
  }
  return best;
}

struct DriveRun {
  std::vector<Pose2D> poses;
  std::vector<FollowOutput> outputs;
  bool reached = false;
};

// A unicycle following `path` from `start` at 20 Hz for at most `max_steps`.
DriveRun drive(const FollowerConfig& config, const std::vector<Eigen::Vector2d>& path, Pose2D start, int max_steps = 2000) {
  PathFollower follower(config);
  follower.setPath(path);
  DriveRun run;
  Pose2D pose = start;
  for (int i = 0; i < max_steps; ++i) {
    const FollowOutput out = follower.update(pose);
    run.poses.push_back(pose);
    run.outputs.push_back(out);
    if (out.state == FollowState::kReached) {
      run.reached = true;
      break;
    }
    pose = test::integrate(pose, out.cmd, 0.05);
  }
  return run;
}

TEST(PathFollower, DrivesAnLShapedPathToTheGoalWithinLimitsAndStops) {
  const FollowerConfig config;
  const std::vector<Eigen::Vector2d> path{{0, 0}, {5, 0}, {5, 5}};
  const DriveRun run = drive(config, path, {0, 0, 0});
  ASSERT_TRUE(run.reached);
  const Pose2D& last = run.poses.back();
  EXPECT_LE(std::hypot(last.x_m - 5, last.y_m - 5), config.goal_tolerance_m);
  double worst = 0;
  for (std::size_t i = 0; i < run.outputs.size(); ++i) {
    const VelocityCommand& cmd = run.outputs[i].cmd;
    EXPECT_GE(cmd.linear_mps, 0.0);
    EXPECT_LE(cmd.linear_mps, config.max_linear_mps + 1e-12);
    EXPECT_LE(std::abs(cmd.angular_rps), config.max_angular_rps + 1e-12);
    worst = std::max(worst, distanceToPath(Eigen::Vector2d(run.poses[i].x_m, run.poses[i].y_m), path));
  }
  // Pure pursuit cuts the corner by less than the lookahead.
  EXPECT_LT(worst, 0.5 * config.lookahead_m);
  // About 9.5 m driven (corner cut, goal tolerance) at <= 1 m/s; with the
  // slow-down and the corner, not more than 16 s.
  const double time_s = 0.05 * static_cast<double>(run.poses.size());
  EXPECT_GT(time_s, 9.0);
  EXPECT_LT(time_s, 16.0);
  // Stopped, and stays stopped.
  EXPECT_EQ(run.outputs.back().cmd.linear_mps, 0.0);
  EXPECT_EQ(run.outputs.back().cmd.angular_rps, 0.0);
}

TEST(PathFollower, TurnsInPlaceWhenTheGoalIsBehind) {
  const FollowerConfig config;
  const DriveRun run = drive(config, {{0, 0}, {-4, 0}}, {0, 0, 0.1});
  ASSERT_TRUE(run.reached);
  // First it rotates on the spot, counter-clockwise: from yaw 0.1 that is
  // the shorter way round to the carrot's bearing pi.
  ASSERT_FALSE(run.outputs.empty());
  EXPECT_EQ(run.outputs.front().state, FollowState::kTurningInPlace);
  EXPECT_EQ(run.outputs.front().cmd.linear_mps, 0.0);
  EXPECT_GT(run.outputs.front().cmd.angular_rps, 0.0);
  EXPECT_NEAR(run.outputs.front().cmd.angular_rps, config.max_angular_rps, 1e-12);
  std::size_t turning = 0;
  while (turning < run.outputs.size() && run.outputs[turning].state == FollowState::kTurningInPlace) ++turning;
  // Rotating ~pi - 0.1 - 0.45 (stops below half the threshold) at <= 1.5 rad/s takes > 1.3 s.
  EXPECT_GT(turning, 26u);
  EXPECT_NEAR(run.poses[turning].x_m, 0.0, 1e-12);  // no translation while turning
  EXPECT_LT(std::abs(run.outputs[turning].heading_error_rad), 0.5 * config.turn_in_place_rad);
}

TEST(PathFollower, SlowsDownNearTheGoal) {
  FollowerConfig config;
  config.slow_down_m = 2.0;
  config.min_linear_mps = 0.1;
  const DriveRun run = drive(config, {{0, 0}, {6, 0}}, {0, 0, 0});
  ASSERT_TRUE(run.reached);
  for (std::size_t i = 0; i < run.outputs.size(); ++i) {
    const FollowOutput& o = run.outputs[i];
    if (o.state != FollowState::kTracking) continue;
    // On a straight line v = max * min(1, left / slow_down), floored.
    const double expected = std::max(0.1, config.max_linear_mps * std::min(1.0, o.distance_to_goal_m / 2.0));
    ASSERT_NEAR(o.cmd.linear_mps, expected, 1e-9) << "step " << i;
    EXPECT_NEAR(o.cmd.angular_rps, 0.0, 1e-9);
  }
  EXPECT_NEAR(run.outputs[10].cmd.linear_mps, 1.0, 1e-9);
}

TEST(PathFollower, RecoversFromAnOffsetStartAndIsDeterministic) {
  const FollowerConfig config;
  const std::vector<Eigen::Vector2d> path{{0, 0}, {3, 0}, {6, 2}, {8, 6}};
  const DriveRun a = drive(config, path, {0.5, 1.2, -0.4});
  const DriveRun b = drive(config, path, {0.5, 1.2, -0.4});
  ASSERT_TRUE(a.reached);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (std::size_t i = 0; i < a.poses.size(); ++i) {
    ASSERT_EQ(a.outputs[i].cmd.linear_mps, b.outputs[i].cmd.linear_mps);
    ASSERT_EQ(a.outputs[i].cmd.angular_rps, b.outputs[i].cmd.angular_rps);
  }
  // Converges onto the path: the last half of the run stays close to it.
  for (std::size_t i = a.poses.size() / 2; i < a.poses.size(); ++i) {
    EXPECT_LT(distanceToPath(Eigen::Vector2d(a.poses[i].x_m, a.poses[i].y_m), path), 0.3);
  }
}

TEST(PathFollower, FollowsADoublingBackPathInOrder) {
  // Out along y = 0 and back along y = 0.6: the closest point must not jump
  // to the return leg at the start.
  const FollowerConfig config;
  const std::vector<Eigen::Vector2d> path{{0, 0}, {4, 0}, {4, 0.6}, {0, 0.6}};
  const DriveRun run = drive(config, path, {0, 0, 0});
  ASSERT_TRUE(run.reached);
  double max_x = 0;
  for (const Pose2D& p : run.poses) max_x = std::max(max_x, p.x_m);
  EXPECT_GT(max_x, 3.3);
}

TEST(PathFollower, NoPathMeansStopAndBadConfigIsNamed) {
  PathFollower follower{FollowerConfig{}};
  const FollowOutput out = follower.update({1, 2, 3});
  EXPECT_EQ(out.state, FollowState::kNoPath);
  EXPECT_EQ(out.cmd.linear_mps, 0.0);
  EXPECT_EQ(out.cmd.angular_rps, 0.0);
  FollowerConfig bad;
  bad.min_linear_mps = 2.0;
  EXPECT_NE(bad.validate().error().message.find("min_linear_mps"), std::string::npos);
  bad = {};
  bad.lookahead_m = 0;
  EXPECT_NE(bad.validate().error().message.find("lookahead_m"), std::string::npos);
  bad = {};
  bad.turn_in_place_rad = 4;
  EXPECT_NE(bad.validate().error().message.find("turn_in_place_rad"), std::string::npos);
}

}  // namespace
}  // namespace farsight::planner
