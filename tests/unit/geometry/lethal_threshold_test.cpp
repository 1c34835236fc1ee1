// LethalThreshold: an under-rated obstacle hit by the bumper becomes lethal,
// cheap cells under many spurious hits cannot push the threshold below its
// floor, only cells under the bumper and recent enough are blamed, and the
// state survives a text round trip.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "services/geometry/core/lethal_threshold.hpp"

namespace farsight::geometry {
namespace {

Eigen::Isometry3d pose(double x, double y, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  return T;
}

// Contact in the middle of the bumper face of a robot at `T`.
BumperContact hitAt(const Eigen::Isometry3d& T, double stamp_s) {
  return {stamp_s, T, T * Eigen::Vector3d(0.45, 0.0, 0.3)};
}

// Cheap ground around (x0, y0) seen at stamp_s.
void observeGround(LethalThreshold& lethal, double x0, double y0, double stamp_s, double cost = 30.0) {
  const grid::CellIndex c = grid::cellOf(x0, y0, 0.2);
  for (int i = -10; i <= 10; ++i)
    for (int j = -10; j <= 10; ++j) lethal.observe(stamp_s, {c.ix + i, c.iy + j}, cost, 0.5);
}

TEST(LethalThreshold, UnderRatedObstacleBecomesLethal) {
  auto lethal = LethalThreshold::create({});  // initial 200, floor 140, margin 5
  ASSERT_TRUE(lethal.ok());
  // A rock 0.6 m ahead of where the robot will stop, classified 180 from afar.
  const grid::CellIndex rock = grid::cellOf(10.6, 2.0, 0.2);
  observeGround(*lethal, 10.0, 2.0, 1.0);
  lethal->observe(1.0, rock, 180.0, 0.8);
  EXPECT_FALSE(lethal->isLethal(180.0));  // so the planner drove into it

  const BlameResult blame = lethal->onBumper(hitAt(pose(10.0, 2.0, 0.0), 4.0));
  ASSERT_TRUE(blame.found);
  EXPECT_EQ(blame.culprit, rock);
  EXPECT_EQ(blame.culprit_cost, 180.0);
  EXPECT_EQ(blame.candidates, 12);  // 3 x 4 cells overlap the 0.4 x 0.8 m footprint
  EXPECT_EQ(blame.threshold_before, 200.0);
  EXPECT_EQ(blame.threshold_after, 175.0);
  // Next approach: the same obstacle (and anything as expensive) is lethal.
  EXPECT_TRUE(lethal->isLethal(180.0));
  EXPECT_TRUE(lethal->isLethal(176.0));
  EXPECT_FALSE(lethal->isLethal(150.0));
  EXPECT_EQ(lethal->state().bumper_events, 1u);
  EXPECT_EQ(lethal->state().adjustments, 1u);
}

TEST(LethalThreshold, FloorHoldsAfterManySpuriousHits) {
  auto lethal = LethalThreshold::create({});
  for (int k = 0; k < 100; ++k) {
    const double t = 10.0 * k;
    const auto T = pose(5.0 * k, 0.0, 0.3 * k);
    observeGround(*lethal, 5.0 * k, 0.0, t, 40.0 + (k % 7));  // only cheap cells anywhere near
    const BlameResult blame = lethal->onBumper(hitAt(T, t + 1.0));
    EXPECT_TRUE(blame.found);
    EXPECT_GE(lethal->threshold(), 140.0);
  }
  EXPECT_EQ(lethal->threshold(), 140.0);
  EXPECT_FALSE(lethal->isLethal(100.0));  // intermediate terrain never becomes lethal
  EXPECT_EQ(lethal->state().bumper_events, 100u);
  EXPECT_EQ(lethal->state().adjustments, 1u);  // down to the floor once, then held
}

TEST(LethalThreshold, BlamesOnlyCellsUnderTheBumperAtThatPose) {
  auto lethal = LethalThreshold::create({});
  // Facing +y at (5, 5): the bumper covers y in [5.3, 5.7], x in [4.6, 5.4].
  const auto T = pose(5.0, 5.0, std::numbers::pi / 2);
  observeGround(*lethal, 5.0, 5.0, 1.0);
  lethal->observe(1.0, grid::cellOf(5.61, 5.0, 0.2), 250.0, 0.9);  // beside the robot, not ahead
  lethal->observe(1.0, grid::cellOf(5.0, 4.3, 0.2), 250.0, 0.9);   // behind
  lethal->observe(1.0, grid::cellOf(5.0, 7.0, 0.2), 250.0, 0.9);   // ahead but out of reach
  const grid::CellIndex bush = grid::cellOf(5.1, 5.61, 0.2);
  lethal->observe(1.0, bush, 170.0, 0.9);
  const BlameResult blame = lethal->onBumper(hitAt(T, 2.0));
  ASSERT_TRUE(blame.found);
  EXPECT_EQ(blame.culprit, bush);
  EXPECT_EQ(lethal->threshold(), 165.0);
}

TEST(LethalThreshold, ForgetsCellsOlderThanTheHistory) {
  auto lethal = LethalThreshold::create({});  // history 10 s
  lethal->observe(1.0, grid::cellOf(0.6, 0.0, 0.2), 180.0, 0.9);
  const BlameResult blame = lethal->onBumper(hitAt(pose(0.0, 0.0, 0.0), 20.0));
  EXPECT_FALSE(blame.found);
  EXPECT_EQ(lethal->threshold(), 200.0);
  EXPECT_EQ(lethal->state().unexplained, 1u);
}

TEST(LethalThreshold, KeepsTheMoreConfidentObservation) {
  auto lethal = LethalThreshold::create({});
  const grid::CellIndex rock = grid::cellOf(0.6, 0.0, 0.2);
  lethal->observe(1.0, rock, 185.0, 0.9);  // seen well at 2 m
  lethal->observe(2.0, rock, 60.0, 0.1);   // a poor look at the edge of the field
  lethal->observe(2.0, rock, NAN, 1.0);    // ignored
  EXPECT_EQ(lethal->onBumper(hitAt(pose(0.0, 0.0, 0.0), 3.0)).culprit_cost, 185.0);
  // After history_s the poor look replaces the stale one.
  lethal->observe(20.0, rock, 60.0, 0.1);
  EXPECT_EQ(lethal->onBumper(hitAt(pose(0.0, 0.0, 0.0), 21.0)).culprit_cost, 60.0);
}

TEST(LethalThreshold, HistoryStaysBounded) {
  LethalThresholdConfig config;
  config.max_history_cells = 1000;
  auto lethal = LethalThreshold::create(config);
  for (int k = 0; k < 50; ++k) observeGround(*lethal, 10.0 * k, 0.0, 0.1 * k);  // 441 cells each
  EXPECT_LE(lethal->historySize(), 1000u);
  EXPECT_GT(lethal->historySize(), 0u);
}

TEST(LethalThresholdState, RoundTripsThroughText) {
  const LethalThresholdState s{163.25, 7, 3, 2};
  auto back = LethalThresholdState::fromYaml(s.toYaml());
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  EXPECT_FALSE(LethalThresholdState::fromYaml("lethal_threshold: lots\n").ok());
  auto bad = LethalThresholdState::fromYaml("lethal_threshold: 300\n");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("lethal_threshold"), std::string::npos);
  EXPECT_FALSE(LethalThresholdState::fromYaml("lethal_treshold: 150\n").ok());  // unknown key
  EXPECT_FALSE(LethalThresholdState::fromYaml("[1, 2]").ok());
}

TEST(LethalThreshold, RestoredStateIsClampedToTheConfig) {
  LethalThresholdState s{150.0, 4, 2, 0};
  auto lethal = LethalThreshold::create({}, s);
  ASSERT_TRUE(lethal.ok());
  EXPECT_EQ(lethal->threshold(), 150.0);
  EXPECT_EQ(lethal->state().bumper_events, 4u);
  s.threshold = 90.0;  // below the floor of 140
  EXPECT_EQ(LethalThreshold::create({}, s)->threshold(), 140.0);
  s.threshold = 250.0;  // above the configured start
  EXPECT_EQ(LethalThreshold::create({}, s)->threshold(), 200.0);
}

TEST(LethalThresholdConfig, ValidateNamesTheField) {
  LethalThresholdConfig c;
  c.floor = 210.0;
  ASSERT_FALSE(c.validate().ok());
  EXPECT_EQ(c.validate().error().message.rfind("floor", 0), 0u);
  c = {};
  c.half_width_m = 0.0;
  EXPECT_EQ(c.validate().error().message.rfind("half_width_m", 0), 0u);
  EXPECT_FALSE(LethalThreshold::create(c).ok());
}

}  // namespace
}  // namespace farsight::geometry
