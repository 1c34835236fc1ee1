// Simulator facade: rig geometry, stamps, sensors, snapshot.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "services/sim/core/simulator.hpp"
#include "services/sim/core/snapshot.hpp"
#include "tests/unit/sim/test_worlds.hpp"

namespace farsight::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

TEST(sim_rig, HeadsMatchTheLagrLayout) {
  const auto heads = makeHeadModels(CameraRigConfig{});
  ASSERT_EQ(heads.size(), 2U);
  for (const CameraModel& c : heads) {
    EXPECT_NEAR(c.horizontalFovDeg(), 63.0, 1.5);
    EXPECT_NEAR(c.P_right(0, 3), -c.fx * 0.11, 1e-9);
    EXPECT_NEAR((c.T_base_right_camera.translation() - c.T_base_camera.translation()).norm(), 0.11, 1e-12);
    // 15° down: optical z has elevation -15°; optical x stays horizontal.
    const Eigen::Vector3d z = c.T_base_camera.linear().col(2);
    EXPECT_NEAR(std::asin(z.z()) / kDeg, -15.0, 1e-9);
    EXPECT_NEAR(c.T_base_camera.linear().col(0).z(), 0.0, 1e-12);
    EXPECT_NEAR(c.T_base_camera.translation().z(), 1.0, 1e-12);
  }
  // Left head (y > 0) looks 20° right, right head looks 20° left: fields cross.
  const double yaw0 = std::atan2(heads[0].T_base_camera.linear()(1, 2), heads[0].T_base_camera.linear()(0, 2)) / kDeg;
  const double yaw1 = std::atan2(heads[1].T_base_camera.linear()(1, 2), heads[1].T_base_camera.linear()(0, 2)) / kDeg;
  EXPECT_GT(heads[0].T_base_camera.translation().y(), 0.0);
  EXPECT_NEAR(yaw0, -20.0, 1e-9);
  EXPECT_NEAR(yaw1, 20.0, 1e-9);
  const double joint = heads[0].horizontalFovDeg() + (yaw1 - yaw0);
  EXPECT_NEAR(joint, 100.0, 5.0);
  // 640x480 keeps the field of view.
  CameraRigConfig big;
  big.width = 640;
  big.height = 480;
  EXPECT_NEAR(makeHeadModels(big)[0].horizontalFovDeg(), heads[0].horizontalFovDeg(), 1e-9);
}

TEST(sim_simulator, StampsSensorsAndGroundTruth) {
  auto sim = Simulator::create(test::flatWorld());
  ASSERT_TRUE(sim.ok());
  for (int i = 0; i < 10; ++i) sim->step(0.1, {0.0, 0.0});
  EXPECT_NEAR(sim->simTime(), 1.0, 1e-12);
  EXPECT_NEAR(sim->odometry().stamp_s, 1.0, 1e-12);
  EXPECT_NEAR(sim->imu().stamp_s, 1.0, 1e-12);
  EXPECT_NEAR(sim->truePose().stamp_s, 1.0, 1e-12);
  EXPECT_NEAR(sim->estimatedPose().stamp_s, 1.0, 1e-12);
  // At rest on level ground the accelerometer reads +g along z.
  EXPECT_NEAR(sim->imu().linear_acceleration_base_mps2.z(), 9.80665, 0.3);
  EXPECT_NEAR(sim->imu().linear_acceleration_base_mps2.head<2>().norm(), 0.0, 0.3);
  // The estimate is near, but not exactly, the truth.
  const double err = (sim->estimatedPose().T_map_base.translation() - sim->truePose().T_map_base.translation()).norm();
  EXPECT_LT(err, 2.0);
  // Turning in place: the gyro sees the yaw rate.
  for (int i = 0; i < 20; ++i) sim->step(0.05, {0.0, 0.5});
  EXPECT_NEAR(sim->imu().angular_velocity_base_rps.z(), 0.5, 0.05);
  const StereoFrame f = sim->renderHead(1);
  EXPECT_NEAR(f.stamp_s, sim->simTime(), 1e-12);
  EXPECT_EQ(f.head_index, 1);
  EXPECT_THROW(sim->renderHead(2), std::out_of_range);
}

TEST(sim_simulator, GroundTruthCostGridAroundTheRobot) {
  auto sc = loadBundledScenario("culdesac");
  ASSERT_TRUE(sc.ok());
  auto sim = Simulator::create(*sc);
  ASSERT_TRUE(sim.ok());
  const CostGrid g = sim->groundTruthCostGrid({28.0, 0.0}, 16.0, 0.2);
  ASSERT_EQ(g.cost.cols, 80);
  int lethal = 0;
  for (int r = 0; r < g.cost.rows; ++r)
    for (int c = 0; c < g.cost.cols; ++c) lethal += g.cost.at<std::uint8_t>(r, c) == kCostLethal;
  // 20 bales of 1.2 m x 1.2 m footprint: roughly 20 * 36 cells.
  EXPECT_GT(lethal, 400);
  EXPECT_LT(lethal, 1400);
}

TEST(sim_snapshot, WritesLeftImageAndGroundTruthMap) {
  auto sc = loadBundledScenario("culdesac");
  ASSERT_TRUE(sc.ok());
  const auto dir = std::filesystem::temp_directory_path() / "farsight_sim_snapshot_test";
  std::filesystem::create_directories(dir);
  const Status st = writeSnapshot(*sc, dir.string());
  ASSERT_TRUE(st.ok()) << st.error().message;
  EXPECT_GT(std::filesystem::file_size(dir / "culdesac_left.png"), 10000U);
  EXPECT_GT(std::filesystem::file_size(dir / "culdesac_ground_truth.png"), 1000U);
  EXPECT_FALSE(writeSnapshot(*sc, "/nonexistent/dir").ok());
}

}  // namespace
}  // namespace farsight::sim
