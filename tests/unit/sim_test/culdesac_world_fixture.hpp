#pragma once
// The culdesac scenario and its world, built once per test: the truth the
// harness's scores (LayerScore, TrapWatch) are judged against; and the
// simulator's default heads on a robot at the start facing +x, for what
// those cameras see (PixelScore, the far-field oracle).
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "services/sim/core/camera.hpp"
#include "services/sim/core/scenario.hpp"
#include "services/sim/core/world.hpp"

namespace farsight::cli::test {

class CuldesacWorldTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto scenario = sim::loadScenarioByNameOrPath("culdesac");
    ASSERT_TRUE(scenario.ok()) << scenario.error().message;
    scenario_ = *scenario;
    auto world = sim::World::build(scenario_);
    ASSERT_TRUE(world.ok()) << world.error().message;
    world_ = *world;
  }
  sim::Scenario scenario_;
  std::shared_ptr<const sim::World> world_;
};

class CuldesacCamerasTest : public CuldesacWorldTest {
 protected:
  void SetUp() override {
    CuldesacWorldTest::SetUp();
    heads_ = sim::makeHeadModels(sim::CameraRigConfig{});
    T_start_.translation() = Eigen::Vector3d(scenario_.start_map.x(), scenario_.start_map.y(), 0.0);
  }
  std::vector<sim::CameraModel> heads_;
  Eigen::Isometry3d T_start_ = Eigen::Isometry3d::Identity();
};

}  // namespace farsight::cli::test
