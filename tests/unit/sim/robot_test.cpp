// Robot: bumper events on a hay bale, slip on known slopes, limits, drag.
#include <gtest/gtest.h>

#include <cmath>

#include "services/sim/core/simulator.hpp"
#include "tests/unit/sim/test_worlds.hpp"

namespace farsight::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Scenario baleWorld() {
  Scenario s = test::flatWorld(TerrainType::Grass);
  ObjectSpec bale;
  bale.type = ObjectType::HayBale;
  bale.position_map = {5.0, 0.0};
  bale.radius_m = 0.6;
  bale.length_m = 1.2;
  bale.yaw_deg = 90.0;  // lying, axis across the robot's path
  s.objects = {bale};
  return s;
}

TEST(sim_robot, DrivingIntoHayBaleFiresExactlyOneBumperEventOnItsSurface) {
  SimConfig cfg;
  auto sim = Simulator::create(baleWorld(), cfg);
  ASSERT_TRUE(sim.ok()) << sim.error().message;
  std::vector<BumperEvent> events;
  for (int i = 0; i < 200; ++i) {  // 10 s at 1 m/s: keeps pushing long after contact
    sim->step(0.05, {1.0, 0.0});
    for (const auto& e : sim->takeBumperEvents()) events.push_back(e);
  }
  ASSERT_EQ(events.size(), 1U);
  const BumperEvent& e = events.front();
  EXPECT_EQ(e.obstacle, SemanticClass::HayBale);
  EXPECT_EQ(e.object_id, 0);
  // On the bumper face, within the body width.
  EXPECT_NEAR(e.contact_base.x(), cfg.robot.body_front_m, 1e-9);
  EXPECT_LE(std::abs(e.contact_base.y()), cfg.robot.body_half_width_m + 1e-9);
  // On the bale's curved surface: distance to the axis (x = 5, z = 0.6) is the radius.
  const double r = std::hypot(e.contact_map.x() - 5.0, e.contact_map.z() - 0.6);
  EXPECT_NEAR(r, 0.6, 0.01);
  EXPECT_LE(std::abs(e.contact_map.y()), 0.6 + 1e-9);
  EXPECT_LT(e.contact_map.x(), 5.0);
  // The contact point in map agrees with the robot pose at the contact.
  const Eigen::Vector3d p_map = sim->truePose().T_map_base * e.contact_base;
  EXPECT_NEAR((p_map - e.contact_map).norm(), 0.0, 0.01);
  // The robot stopped at the bale.
  EXPECT_NEAR(sim->truePose().T_map_base.translation().x() + cfg.robot.body_front_m, e.contact_map.x(), 0.01);
  EXPECT_NEAR(sim->robotState().linear_mps, 0.0, 1e-12);
  EXPECT_GT(e.stamp_s, 0.0);
  EXPECT_LE(e.stamp_s, sim->simTime());

  // Back off, drive in again: a second collision onset, a second event.
  for (int i = 0; i < 40; ++i) sim->step(0.05, {-0.5, 0.0});
  EXPECT_TRUE(sim->takeBumperEvents().empty());
  for (int i = 0; i < 60; ++i) sim->step(0.05, {0.8, 0.0});
  EXPECT_EQ(sim->takeBumperEvents().size(), 1U);
}

struct SlipCase {
  TerrainType terrain;
  double slope_deg;
  double yaw_deg;  // 0 = uphill, 180 = downhill
};

class sim_slip_on_slope : public ::testing::TestWithParam<SlipCase> {};

TEST_P(sim_slip_on_slope, MeasuredSlipFollowsTheTerrainCurve) {
  const SlipCase c = GetParam();
  Scenario s = test::flatWorld(c.terrain, c.slope_deg, 0.0);
  s.start_yaw_deg = c.yaw_deg;
  s.start_map = c.yaw_deg == 0.0 ? Eigen::Vector2d(-20.0, 0.0) : Eigen::Vector2d(40.0, 0.0);
  auto sim = Simulator::create(s);
  ASSERT_TRUE(sim.ok()) << sim.error().message;
  const double cmd = 1.0;
  for (int i = 0; i < 40; ++i) sim->step(0.05, {cmd, 0.0});  // reach steady state
  const Eigen::Vector3d p0 = sim->truePose().T_map_base.translation();
  const double t0 = sim->simTime();
  for (int i = 0; i < 100; ++i) sim->step(0.05, {cmd, 0.0});
  const Eigen::Vector3d p1 = sim->truePose().T_map_base.translation();
  const double actual = (p1 - p0).norm() / (sim->simTime() - t0);  // along the surface
  const double slip = (cmd - actual) / cmd;
  const double along = c.yaw_deg == 0.0 ? c.slope_deg : -c.slope_deg;
  EXPECT_NEAR(slip, slipCurveFor(c.terrain).slip(along), 0.005)
      << toString(c.terrain) << " slope " << c.slope_deg << " yaw " << c.yaw_deg;
  EXPECT_NEAR(sim->robotState().slope_deg, along, 1e-3);
  // Wheel odometry does not see slip: it over-reports the speed uphill.
  if (along > 0.0) {
    EXPECT_GT(sim->odometry().linear_mps, actual);
  }
  // Body pitch follows the slope (REP-103: nose up uphill = negative pitch).
  const Eigen::Vector3d x_axis = sim->truePose().T_map_base.linear().col(0);
  EXPECT_NEAR(std::asin(x_axis.z()) / kDeg, along, 0.2);
}

INSTANTIATE_TEST_SUITE_P(Terrains, sim_slip_on_slope,
                         ::testing::Values(SlipCase{TerrainType::Soil, 0.0, 0.0}, SlipCase{TerrainType::Soil, 10.0, 0.0},
                                           SlipCase{TerrainType::Sand, 8.0, 0.0}, SlipCase{TerrainType::Sand, 15.0, 0.0},
                                           SlipCase{TerrainType::Gravel, 12.0, 0.0},
                                           SlipCase{TerrainType::Mud, 5.0, 0.0},
                                           SlipCase{TerrainType::Grass, 10.0, 180.0}));

TEST(sim_robot, SpeedAndTurnRateAreLimited) {
  auto sim = Simulator::create(test::flatWorld(TerrainType::Gravel));
  ASSERT_TRUE(sim.ok());
  for (int i = 0; i < 60; ++i) sim->step(0.05, {5.0, 9.0});
  EXPECT_NEAR(sim->robotState().wheel_linear_mps, 1.3, 1e-9);
  EXPECT_NEAR(sim->robotState().wheel_angular_rps, 2.0, 1e-9);
}

TEST(sim_robot, TallGrassSlowsButDoesNotStop) {
  Scenario s = test::flatWorld(TerrainType::Grass);
  Region g;
  g.terrain = TerrainType::TallGrass;
  g.grass_height_m = 1.0;
  g.drag = 0.4;
  g.shape.kind = Shape::Kind::Rect;
  g.shape.center_map = {15.0, 0.0};
  g.shape.size_m = {20.0, 20.0};
  s.regions = {g};
  s.start_map = {8.0, 0.0};
  auto sim = Simulator::create(s);
  ASSERT_TRUE(sim.ok());
  std::size_t events = 0;
  for (int i = 0; i < 100; ++i) {
    sim->step(0.05, {1.0, 0.0});
    events += sim->takeBumperEvents().size();
  }
  EXPECT_EQ(events, 0U);
  const double expected = 1.0 * (1.0 - slipCurveFor(TerrainType::TallGrass).slip(0.0)) * (1.0 - 0.4);
  EXPECT_NEAR(sim->robotState().linear_mps, expected, 1e-6);
}

}  // namespace
}  // namespace farsight::sim
