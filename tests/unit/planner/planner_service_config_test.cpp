// PlannerServiceConfig, the planner's configuration in its core: every key
// read, bad values named with their key.
#include <gtest/gtest.h>

#include <string>

#include "common/config/config_reader.hpp"
#include "services/planner/core/planner_service_config.hpp"

namespace farsight::planner {
namespace {

TEST(PlannerServiceConfig, ReadsEveryKeyAndNamesBadOnes) {
  auto reader = config::ConfigReader::fromString(
      "algorithm: astar\nplan_on: map_update\nreplan_rate_hz: 4\ncontrol_rate_hz: 20\npose_timeout_s: 0.3\n"
      "goal_x: 18\ngoal_y: 5\ngoal_tolerance_m: 2\n"
      "cost: {weight: 2, unknown_cost: 253, blocked_cost: 254}\ninflation: {radius_m: 0.3, falloff_m: 0}\n"
      "follower: {lookahead_m: 0.8, max_linear_mps: 1.2}\n");
  ASSERT_TRUE(reader.ok());
  PlannerServiceConfig config;
  config.read(*reader);
  ASSERT_TRUE(reader->finish().ok()) << reader->finish().error().message;
  EXPECT_EQ(config.navigator.planner.algorithm, PlannerAlgorithm::kAStar);
  EXPECT_EQ(config.plan_on, PlanTrigger::kMapUpdate);
  EXPECT_EQ(config.replan_rate_hz, 4.0);
  EXPECT_EQ(config.navigator.pose_timeout_s, 0.3);
  ASSERT_TRUE(config.goal_m.has_value());
  EXPECT_EQ(config.goal_m->x(), 18.0);
  EXPECT_EQ(config.goal_m->y(), 5.0);
  EXPECT_EQ(config.navigator.follower.goal_tolerance_m, 2.0);
  EXPECT_EQ(config.navigator.planner.cost.unknown_cost, 253);
  EXPECT_EQ(config.navigator.planner.cost.blocked_cost, 254);
  EXPECT_EQ(config.navigator.inflation.radius_m, 0.3);
  EXPECT_EQ(config.navigator.follower.lookahead_m, 0.8);
  EXPECT_EQ(config.navigator.follower.max_angular_rps, FollowerConfig{}.max_angular_rps);  // default kept

  // What `farsight sim-test` writes.
  auto harness = config::ConfigReader::fromString("goal: [40.5, -3]\ngoal_tolerance_m: 2\nplan_on: map_update\n");
  ASSERT_TRUE(harness.ok());
  PlannerServiceConfig h;
  h.read(*harness);
  ASSERT_TRUE(harness->finish().ok()) << harness->finish().error().message;
  EXPECT_EQ(*h.goal_m, Eigen::Vector2d(40.5, -3.0));

  auto bad = config::ConfigReader::fromString("algorithm: dijkstra\nplan_on: sometimes\ngoal_x: 3\n"
                                              "cost: {unknown_cost: 300}\nfollower: {min_linear_mps: 2}\n");
  ASSERT_TRUE(bad.ok());
  PlannerServiceConfig c2;
  c2.read(*bad);
  const Status s = bad->finish();
  ASSERT_FALSE(s.ok());
  const std::string& why = s.error().message;
  EXPECT_NE(why.find("algorithm: must be astar or dstar_lite, got 'dijkstra'"), std::string::npos) << why;
  EXPECT_NE(why.find("plan_on: must be timer or map_update"), std::string::npos) << why;
  EXPECT_NE(why.find("goal_y"), std::string::npos) << why;
  EXPECT_NE(why.find("cost.unknown_cost"), std::string::npos) << why;
  EXPECT_NE(why.find("follower.min_linear_mps"), std::string::npos) << why;
  auto three = config::ConfigReader::fromString("goal: [1, 2, 3]\n");
  PlannerServiceConfig c3;
  c3.read(*three);
  EXPECT_NE(three->finish().error().message.find("goal: must be [x, y]"), std::string::npos);
}

}  // namespace
}  // namespace farsight::planner
