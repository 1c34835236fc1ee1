// The planner adapter's conversions, without a participant.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/bus/sequence.hpp"
#include "services/planner/dds/planner_messages.hpp"
#include "tests/unit/planner/planner_test_util.hpp"

namespace farsight::planner {
namespace {

TEST(PlannerMessages, CostmapRoundTripKeepsGeometryAndCosts) {
  PlanningGrid grid = test::freeGrid(7, 5, 0.25, Eigen::Vector2d(-1.5, 3.0));
  grid.setCost({6, 4}, grid::kNav2Lethal);
  grid.setCost({2, 1}, grid::kNav2Unknown);
  CostmapStorage storage;
  const msg::Costmap m = toMsg(grid, "map", msg::Time{12, 5}, storage);
  EXPECT_STREQ(m.header.frame_id, "map");
  EXPECT_EQ(m.metadata.size_x, 7u);
  EXPECT_EQ(m.data._length, 35u);
  EXPECT_EQ(m.data._buffer[4 * 7 + 6], grid::kNav2Lethal);  // row-major, x fastest
  auto back = fromMsg(m);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(back->sameGeometry(grid));
  EXPECT_TRUE(std::equal(grid.costs().begin(), grid.costs().end(), back->costs().begin()));
}

TEST(PlannerMessages, BadCostmapsAreRejectedWithTheReason) {
  const PlanningGrid grid = test::freeGrid(4, 4);
  CostmapStorage storage;
  msg::Costmap rotated = toMsg(grid, "map", {}, storage);
  rotated.metadata.origin.orientation.z = std::sin(0.25);
  rotated.metadata.origin.orientation.w = std::cos(0.25);
  EXPECT_NE(fromMsg(rotated).error().message.find("rotated"), std::string::npos);
  msg::Costmap short_data = toMsg(grid, "map", {}, storage);
  short_data.data._length = 15;
  EXPECT_NE(fromMsg(short_data).error().message.find("needs 16 costs, got 15"), std::string::npos);
  msg::Costmap empty = toMsg(grid, "map", {}, storage);
  empty.metadata.size_x = 0;
  EXPECT_NE(fromMsg(empty).error().message.find("empty"), std::string::npos);
}

TEST(PlannerMessages, PlanarPoseTakesYawAboutZ) {
  msg::PoseStamped m{};
  m.pose.position.x = 3.0;
  m.pose.position.y = -2.0;
  m.pose.orientation.z = std::sin(0.5 * 2.0);
  m.pose.orientation.w = std::cos(0.5 * 2.0);
  auto pose = planarPoseFromMsg(m);
  ASSERT_TRUE(pose.ok());
  EXPECT_DOUBLE_EQ(pose->x_m, 3.0);
  EXPECT_DOUBLE_EQ(pose->y_m, -2.0);
  EXPECT_NEAR(pose->yaw_rad, 2.0, 1e-12);
  m.pose.orientation.w = 3.0;
  EXPECT_FALSE(planarPoseFromMsg(m).ok());
}

TEST(PlannerMessages, PathPosesHeadAlongThePath) {
  PathStorage storage;
  const msg::Path m = toPathMsg({{0, 0}, {1, 0}, {1, 1}}, "map", msg::Time{3, 0}, storage);
  const auto poses = bus::view(m.poses);
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_STREQ(m.header.frame_id, "map");
  EXPECT_STREQ(poses[2].header.frame_id, "map");
  EXPECT_DOUBLE_EQ(poses[1].pose.position.x, 1.0);
  EXPECT_NEAR(2 * std::atan2(poses[0].pose.orientation.z, poses[0].pose.orientation.w), 0.0, 1e-12);
  EXPECT_NEAR(2 * std::atan2(poses[1].pose.orientation.z, poses[1].pose.orientation.w), std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(2 * std::atan2(poses[2].pose.orientation.z, poses[2].pose.orientation.w), std::numbers::pi / 2, 1e-12);
  const msg::Twist t = toTwistMsg({0.7, -0.2});
  EXPECT_EQ(t.linear.x, 0.7);
  EXPECT_EQ(t.angular.z, -0.2);
}

}  // namespace
}  // namespace farsight::planner
