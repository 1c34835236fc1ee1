#pragma once
// The culdesac scenario and its world, built once per test: the truth the
// harness's scores (LayerScore, TrapWatch) are judged against.
#include <memory>

#include <gtest/gtest.h>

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

}  // namespace farsight::cli::test
