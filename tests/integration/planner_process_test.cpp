// farsight-planner as a real process over loopback DDS. This test plays map
// and robot: it publishes a costmap with a wall, a goal and the robot's pose,
// and checks that the planner publishes a Path around the wall and a cmd_vel
// that heads along it; that it stops, saying why in health, without a map
// and when the pose stops; and, closing the loop with a simulated unicycle
// driven by its cmd_vel, that it brings the robot round the wall to the goal.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <fstream>

#include "common/bus/messages.hpp"
#include "common/bus/reader.hpp"
#include "common/bus/sequence.hpp"
#include "common/bus/topics.hpp"
#include "common/bus/writer.hpp"
#include "common/runtime/clock.hpp"
#include "common/runtime/health.hpp"
#include "services/planner/dds/planner_messages.hpp"
#include "tests/support/binary_path.hpp"
#include "tests/unit/bus/bus_test_util.hpp"

namespace farsight {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

// A world of width x height m at 0.1 m, free except a 0.2 m thick wall at
// x = wall_x from y = 0 up to wall_top.
struct WallWorld {
  double width_m, height_m, wall_x_m, wall_top_m;
  planner::PlanningGrid grid() const {
    auto g = planner::PlanningGrid::filled(static_cast<int>(std::lround(width_m / 0.1)),
                                           static_cast<int>(std::lround(height_m / 0.1)), 0.1,
                                           Eigen::Vector2d::Zero(), 0).value();
    const int x0 = static_cast<int>(std::lround(wall_x_m / 0.1));
    for (int y = 0; y < static_cast<int>(std::lround(wall_top_m / 0.1)); ++y)
      for (int x = x0; x < x0 + 2; ++x) g.setCost({x, y}, grid::kNav2Lethal);
    return g;
  }
  // Distance from p to the wall's box [m].
  double clearance(double x, double y) const {
    const double dx = std::max({wall_x_m - x, 0.0, x - (wall_x_m + 0.2)});
    const double dy = std::max(0.0, y - wall_top_m);
    return std::hypot(dx, dy);
  }
};

msg::PoseStamped poseMsg(double x, double y, double yaw, double stamp_s) {
  static const std::string frame = "map";
  msg::PoseStamped m{};
  m.header.stamp = runtime::toTime(stamp_s);
  m.header.frame_id = bus::borrow(frame);
  m.pose.position.x = x;
  m.pose.position.y = y;
  m.pose.orientation.z = std::sin(0.5 * yaw);
  m.pose.orientation.w = std::cos(0.5 * yaw);
  return m;
}

std::vector<Eigen::Vector2d> pathOf(const msg::Path& m) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : bus::view(m.poses)) out.emplace_back(p.pose.position.x, p.pose.position.y);
  return out;
}

class PlannerProcessTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (HasFailure() && planner_) std::cerr << "farsight-planner log:\n" << planner_->log();
  }
  void start(const std::string& yaml) {
    const std::string path = ::testing::TempDir() + "/planner_" + std::to_string(domain_.id()) + ".yaml";
    std::ofstream(path) << yaml;
    planner_ = std::make_unique<test::ChildProcess>(
        test::binaryPath("farsight-planner"),
        std::vector<std::string>{"--domain", std::to_string(domain_.id()), "--config", path});
  }
  void publishMap(const WallWorld& world, double stamp_s = 1.0) {
    costmap_msg_ = planner::toMsg(world.grid(), "map", runtime::toTime(stamp_s), costmap_storage_);
    ASSERT_TRUE(costmap_.write(costmap_msg_).ok());
  }
  // The latest health detail of farsight-planner (empty if none arrived).
  std::string healthDetail(std::uint8_t* state = nullptr) {
    std::string detail;
    health_.take([&](const msg::Health& h) {
      if (std::string_view(bus::view(h.service)) != "farsight-planner") return;
      detail = std::string(bus::view(h.detail));
      if (state != nullptr) *state = h.state;
    });
    return detail;
  }
  bool waitForHealth(const std::string& fragment, milliseconds timeout, std::string& last) {
    return test::waitUntil([&] {
      const std::string d = healthDetail();
      if (!d.empty()) last = d;
      return last.find(fragment) != std::string::npos;
    }, timeout);
  }

  test::TestDomain domain_;
  bus::Participant participant_{bus::ParticipantOptions{domain_.id(), "planner_process_test"}};
  const bus::QosOptions state_{bus::QosProfile::kState};
  bus::Writer<msg::Costmap> costmap_{participant_, topics::kGlobalCostmap, state_};
  bus::Writer<msg::PoseStamped> goal_{participant_, topics::kGoalPose, state_};
  bus::Writer<msg::PoseStamped> pose_{participant_, topics::kPose, bus::QosOptions{bus::QosProfile::kSensor}};
  bus::Reader<msg::Path> plan_{participant_, topics::kPlan, bus::ReaderOptions{state_}};
  bus::Reader<msg::Twist> cmd_{participant_, topics::kCmdVel,
                               bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kEvent, 64}}};
  bus::Reader<msg::Health> health_{participant_, runtime::kHealthTopic,
                                   bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kState, 16}}};
  planner::CostmapStorage costmap_storage_;
  msg::Costmap costmap_msg_{};
  std::unique_ptr<test::ChildProcess> planner_;
};

constexpr const char* kFastConfig =
    "replan_rate_hz: 5\ncontrol_rate_hz: 20\nruntime: {health_period_ms: 200}\n";

TEST_F(PlannerProcessTest, PlansAroundTheWallHeadsAlongThePathAndStopsWithoutPose) {
  start(kFastConfig);
  ASSERT_TRUE(pose_.waitForReaders(1, seconds(30))) << "farsight-planner never subscribed to the pose";
  ASSERT_TRUE(cmd_.waitForWriters(1, seconds(30)));
  const WallWorld world{20.0, 10.0, 10.0, 7.0};
  ASSERT_TRUE(goal_.write(poseMsg(18.0, 5.0, 0.0, 1.0)).ok());

  // No map yet: it stands still and says so.
  std::string detail;
  double t = 1.0;
  EXPECT_TRUE(test::waitUntil([&] {
    (void)pose_.write(poseMsg(2.0, 5.0, 0.0, t += 0.02));
    std::this_thread::sleep_for(milliseconds(20));
    const std::string d = healthDetail();
    if (!d.empty()) detail = d;
    return detail.find("no costmap") != std::string::npos;
  }, seconds(10))) << "last health detail: " << detail;
  cmd_.take([](const msg::Twist& c) {
    EXPECT_EQ(c.linear.x, 0.0);
    EXPECT_EQ(c.angular.z, 0.0);
  });

  // With the map: a path round the top of the wall, and a command along it.
  publishMap(world);
  std::vector<Eigen::Vector2d> path;
  std::optional<msg::Twist> moving;
  ASSERT_TRUE(test::waitUntil([&] {
    (void)pose_.write(poseMsg(2.0, 5.0, 0.0, t += 0.02));
    std::this_thread::sleep_for(milliseconds(20));
    plan_.take([&](const msg::Path& m) {
      EXPECT_STREQ(m.header.frame_id, "map");
      if (m.poses._length > 0) path = pathOf(m);
    });
    cmd_.take([&](const msg::Twist& c) {
      if (!path.empty() && (c.linear.x != 0.0 || c.angular.z != 0.0)) moving = c;
    });
    return !path.empty() && moving.has_value();
  }, seconds(20))) << "no path or no motion command";
  EXPECT_NEAR(path.front().x(), 2.0, 1e-9);
  EXPECT_NEAR(path.front().y(), 5.0, 1e-9);
  EXPECT_NEAR(path.back().x(), 18.0, 1e-9);
  EXPECT_NEAR(path.back().y(), 5.0, 1e-9);
  double max_y = 0.0, min_clearance = 1e9, length = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    max_y = std::max(max_y, path[i].y());
    min_clearance = std::min(min_clearance, world.clearance(path[i].x(), path[i].y()));
    if (i > 0) length += (path[i] - path[i - 1]).norm();
  }
  EXPECT_GT(max_y, 7.4);           // over the wall's end, not through it
  EXPECT_GT(min_clearance, 0.39);  // inflated by 0.45 m around lethal cell centres
  // No longer than the detour via the wall's end with its clearance (~17.4 m) plus grid slack.
  EXPECT_LT(length, 19.0);
  // Heading along the path: forward, turning towards the path 1 m ahead (the follower's lookahead).
  std::size_t i = 1;
  double s = 0.0;
  while (i + 1 < path.size() && s + (path[i] - path[i - 1]).norm() < 1.0) s += (path[i] - path[i - 1]).norm(), ++i;
  const double bearing = std::atan2(path[i].y() - 5.0, path[i].x() - 2.0);  // robot yaw is 0
  EXPECT_GT(moving->linear.x, 0.0);
  if (std::abs(bearing) > 0.05) {
    EXPECT_EQ(moving->angular.z > 0, bearing > 0) << "bearing " << bearing;
  } else {
    EXPECT_LT(std::abs(moving->angular.z), 0.2);
  }
  EXPECT_GT(bearing, -0.1);  // the way round is to the left (up)

  // The pose stops: within the timeout and a control period, zero commands and the reason in health.
  std::optional<msg::Twist> last_cmd;
  EXPECT_TRUE(test::waitUntil([&] {
    cmd_.take([&](const msg::Twist& c) { last_cmd = c; });
    const std::string d = healthDetail();
    if (!d.empty()) detail = d;
    return last_cmd && last_cmd->linear.x == 0.0 && last_cmd->angular.z == 0.0 &&
           detail.find("no pose for") != std::string::npos;
  }, seconds(10))) << "last health detail: " << detail;
  const std::string log = planner_->log();
  EXPECT_NE(log.find("stopped: no pose for"), std::string::npos) << log;
  EXPECT_NE(log.find("stopped: no costmap received"), std::string::npos) << log;

  planner_->signal(SIGTERM);
  EXPECT_EQ(planner_->wait(seconds(10)), 0);
}

TEST_F(PlannerProcessTest, DrivesASimulatedRobotRoundTheWallToTheGoal) {
  start(std::string(kFastConfig) + "goal: [10.5, 2.0]\nfollower: {max_linear_mps: 2.0}\n");
  ASSERT_TRUE(pose_.waitForReaders(1, seconds(30)));
  ASSERT_TRUE(cmd_.waitForWriters(1, seconds(30)));
  const WallWorld world{12.0, 6.0, 6.0, 4.0};
  publishMap(world);

  // A unicycle obeying the latest command, integrated on the wall clock.
  double x = 1.5, y = 2.0, yaw = 0.0, stamp = 1.0, min_clearance = 1e9;
  msg::Twist cmd{};
  bool moved = false;
  auto last = std::chrono::steady_clock::now();
  const bool reached = test::waitUntil([&] {
    std::this_thread::sleep_for(milliseconds(10));
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    cmd_.take([&](const msg::Twist& c) { cmd = c; });
    moved |= cmd.linear.x > 0.0;
    yaw += cmd.angular.z * dt;
    x += cmd.linear.x * dt * std::cos(yaw);
    y += cmd.linear.x * dt * std::sin(yaw);
    min_clearance = std::min(min_clearance, world.clearance(x, y));
    (void)pose_.write(poseMsg(x, y, yaw, stamp += dt));
    return moved && std::hypot(x - 10.5, y - 2.0) < 0.35 && cmd.linear.x == 0.0 && cmd.angular.z == 0.0;
  }, seconds(45));
  EXPECT_TRUE(reached) << "robot at (" << x << ", " << y << ")";
  EXPECT_GT(min_clearance, 0.3);
  std::string detail;
  EXPECT_TRUE(waitForHealth("reached", seconds(5), detail)) << "last health detail: " << detail;
  planner_->signal(SIGTERM);
  EXPECT_EQ(planner_->wait(seconds(10)), 0);
}

// The lock-step mode `farsight sim-test` uses: each costmap is answered at
// once with a plan stamped with the costmap's time and one cmd_vel; the pose
// ages by its stamp (sim time), not by the wall clock.
TEST_F(PlannerProcessTest, AnswersEveryCostmapWithAPlanStampedWithItsTime) {
  start("plan_on: map_update\ngoal: [18, 5]\nruntime: {health_period_ms: 200}\n");
  ASSERT_TRUE(costmap_.waitForReaders(1, seconds(30)));
  ASSERT_TRUE(pose_.waitForReaders(1, seconds(30)));
  ASSERT_TRUE(plan_.waitForWriters(1, seconds(30)));
  ASSERT_TRUE(cmd_.waitForWriters(1, seconds(30)));
  const WallWorld world{20.0, 10.0, 10.0, 7.0};
  auto frame = [&](double t_s, double pose_t_s, std::size_t* plan_poses, msg::Twist* cmd_out) {
    ASSERT_TRUE(pose_.write(poseMsg(2.0, 5.0, 0.0, pose_t_s)).ok());
    ASSERT_TRUE(pose_.waitForAcks(seconds(5)).ok());
    publishMap(world, t_s);
    bool got_plan = false, got_cmd = false;
    ASSERT_TRUE(test::waitUntil([&] {
      plan_.take([&](const msg::Path& m) {
        if (std::abs(runtime::toSeconds(m.header.stamp) - t_s) > 1e-6) return;
        got_plan = true;
        *plan_poses = m.poses._length;
      });
      cmd_.take([&](const msg::Twist& c) {
        got_cmd = true;
        *cmd_out = c;
      });
      return got_plan && got_cmd;
    }, seconds(10))) << "no answer to the costmap at t = " << t_s;
  };
  // Long after any wall-clock timeout: the pose of the same sim time is fresh.
  std::this_thread::sleep_for(milliseconds(700));
  std::size_t plan_poses = 0;
  msg::Twist cmd{};
  frame(3.0, 3.0, &plan_poses, &cmd);
  EXPECT_GT(plan_poses, 10u);
  EXPECT_GT(cmd.linear.x, 0.0);
  frame(3.2, 3.2, &plan_poses, &cmd);
  EXPECT_GT(plan_poses, 10u);
  // A pose 0.7 s of sim time older than the map: stop, with an empty plan.
  frame(3.9, 3.2, &plan_poses, &cmd);
  EXPECT_EQ(plan_poses, 0u);
  EXPECT_EQ(cmd.linear.x, 0.0);
  EXPECT_EQ(cmd.angular.z, 0.0);
  std::string detail;
  EXPECT_TRUE(waitForHealth("no pose for 0.70 s", seconds(5), detail)) << "last health detail: " << detail;
  planner_->signal(SIGTERM);
  EXPECT_EQ(planner_->wait(seconds(10)), 0);
}

// A hit on rt/bumper: the next commands reverse until the robot is
// back_up.distance_m back, then it drives on along a path.
TEST_F(PlannerProcessTest, BacksUpAfterABumperHit) {
  start("plan_on: map_update\ngoal: [18, 5]\nruntime: {health_period_ms: 200}\n");
  bus::Writer<msg::BumperEvent> bumper(participant_, topics::kBumper, bus::QosOptions{bus::QosProfile::kEvent});
  ASSERT_TRUE(costmap_.waitForReaders(1, seconds(30)));
  ASSERT_TRUE(pose_.waitForReaders(1, seconds(30)));
  ASSERT_TRUE(bumper.waitForReaders(1, seconds(30)));
  ASSERT_TRUE(cmd_.waitForWriters(1, seconds(30)));
  const WallWorld world{20.0, 10.0, 10.0, 7.0};
  const auto command = [&](double t_s, double x_m) {
    EXPECT_TRUE(pose_.write(poseMsg(x_m, 5.0, 0.0, t_s)).ok());
    EXPECT_TRUE(pose_.waitForAcks(seconds(5)).ok());
    publishMap(world, t_s);
    msg::Twist out{};
    bool got = false;
    EXPECT_TRUE(test::waitUntil([&] {
      cmd_.take([&](const msg::Twist& c) {
        out = c;
        got = true;
      });
      return got;
    }, seconds(10))) << "no cmd_vel for t = " << t_s;
    return out;
  };
  EXPECT_GT(command(3.0, 2.0).linear.x, 0.0);
  msg::BumperEvent hit{};
  static const std::string base = "base_link";
  hit.header.stamp = runtime::toTime(3.1);
  hit.header.frame_id = bus::borrow(base);
  hit.pressed = true;
  hit.contact_point.x = 0.45;
  ASSERT_TRUE(bumper.write(hit).ok());
  ASSERT_TRUE(bumper.waitForAcks(seconds(5)).ok());
  const msg::Twist back = command(3.2, 2.0);
  EXPECT_DOUBLE_EQ(back.linear.x, -0.3);
  EXPECT_EQ(back.angular.z, 0.0);
  std::string detail;
  EXPECT_TRUE(waitForHealth("backing up after a bumper hit", seconds(5), detail)) << "last health detail: " << detail;
  EXPECT_DOUBLE_EQ(command(3.4, 1.8).linear.x, -0.3) << "0.2 m back of 0.5";
  EXPECT_GT(command(3.6, 1.45).linear.x, 0.0) << "0.55 m back: driving on";
  EXPECT_NE(planner_->log().find("bumper hit: backing up 0.50 m"), std::string::npos) << planner_->log();
}

}  // namespace
}  // namespace farsight
