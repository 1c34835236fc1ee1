// Scenario files and config validation: every bundled file loads; malformed
// YAML, missing keys and bad values give errors naming the key.
#include <gtest/gtest.h>

#include <string>

#include "services/sim/core/scenario.hpp"
#include "services/sim/core/simulator.hpp"
#include "services/sim/core/world.hpp"

namespace farsight::sim {
namespace {

const char* kValid = R"(
name: t
seed: 3
bounds: {min: [-10, -10], max: [30, 10]}
terrain: {base: grass, roughness_m: 0.05}
regions:
  - {terrain: soil, shape: circle, center: [5, 0], radius_m: 2}
objects:
  - {type: hay_bale, position: [8, 0], radius_m: 0.6}
start: {position: [0, 0], yaw_deg: 0}
goal: {position: [20, 0]}
lighting:
  - {time_s: 0, sun_elevation_deg: 40, sun_azimuth_deg: 100}
  - {time_s: 10, sun_elevation_deg: 30, sun_azimuth_deg: 120, exposure: 1.2}
)";

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

void expectError(const std::string& yaml, const std::string& needle) {
  auto r = parseScenario(yaml, "test.yaml");
  ASSERT_FALSE(r.ok()) << "expected an error containing '" << needle << "'";
  EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
  EXPECT_EQ(r.error().message.rfind("test.yaml: ", 0), 0U) << r.error().message;
}

TEST(sim_scenario, BundledScenariosLoadAndBuild) {
  for (const char* name : {"open_field", "forest_path", "culdesac", "tall_grass", "slopes"}) {
    auto sc = loadBundledScenario(name);
    ASSERT_TRUE(sc.ok()) << name << ": " << sc.error().message;
    EXPECT_EQ(sc->name, name);
    auto world = World::build(*sc);
    ASSERT_TRUE(world.ok()) << name << ": " << world.error().message;
    EXPECT_GT((*world)->primitives().size(), 0U) << name;
    // The start must be free.
    EXPECT_LT(world.value()->groundTruth(sc->start_map.x(), sc->start_map.y()).cost, kCostLethal) << name;
  }
}

TEST(sim_scenario, CulDeSacMatchesHappoldSetup) {
  // H §III.E: robot 25 m from the cul-de-sac, goal 20 m beyond it, direct path leads in.
  auto sc = loadBundledScenario("culdesac");
  ASSERT_TRUE(sc.ok());
  auto world = World::build(*sc);
  ASSERT_TRUE(world.ok());
  const World& w = **world;
  double mouth_x = 1e9, back_x = -1e9;
  int bales = 0;
  for (const ObjectSpec& o : w.objects()) {
    if (o.type != ObjectType::HayBale || o.position_map.x() < 10.0) continue;
    ++bales;
    mouth_x = std::min(mouth_x, o.position_map.x() - 0.6);
    back_x = std::max(back_x, o.position_map.x());
  }
  EXPECT_GE(bales, 10);
  EXPECT_NEAR(mouth_x - sc->start_map.x(), 25.0, 1.0);
  EXPECT_NEAR(sc->goal_map.x() - back_x, 20.0, 1.0);
  // The straight line start -> goal is blocked by the back wall.
  bool blocked = false;
  for (double x = 0.0; x < sc->goal_map.x(); x += 0.1) blocked |= w.groundTruth(x, 0.0).cost == kCostLethal;
  EXPECT_TRUE(blocked);
}

TEST(sim_scenario, ValidParses) {
  auto r = parseScenario(kValid, "test.yaml");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->regions.size(), 1U);
  EXPECT_EQ(r->objects.size(), 1U);
  EXPECT_NEAR(r->lightingAt(5.0).sun_elevation_deg, 35.0, 1e-9);
  EXPECT_NEAR(r->lightingAt(5.0).exposure, 1.1, 1e-9);
}

TEST(sim_scenario, MalformedYamlNamesTheFile) {
  auto r = parseScenario("name: [unclosed\nseed: 1\n", "test.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("test.yaml: YAML syntax error"), std::string::npos) << r.error().message;
}

TEST(sim_scenario, MissingKeysAreNamed) {
  expectError(replaced("seed: 3\n", ""), "seed: missing");
  expectError(replaced("start: {position: [0, 0], yaw_deg: 0}", "start: {yaw_deg: 0}"), "start.position: missing");
  expectError(replaced("goal: {position: [20, 0]}\n", ""), "goal: missing");
  expectError(replaced("bounds: {min: [-10, -10], max: [30, 10]}", "bounds: {min: [-10, -10]}"), "bounds.max: missing");
  expectError(replaced("position: [8, 0], ", ""), "objects[0].position: missing");
  expectError(replaced("{time_s: 0, sun_elevation_deg: 40, ", "{time_s: 0, "), "lighting[0].sun_elevation_deg: missing");
}

TEST(sim_scenario, BadValuesAreNamed) {
  expectError(replaced("radius_m: 0.6", "radius_m: -1"), "objects[0].radius_m: must be > 0");
  expectError(replaced("radius_m: 2", "radius_m: two"), "regions[0].radius_m: expected a number");
  expectError(replaced("terrain: soil", "terrain: lava"), "regions[0].terrain: unknown terrain 'lava'");
  expectError(replaced("type: hay_bale", "type: boulder"), "objects[0].type: unknown object type");
  expectError(replaced("seed: 3", "seed: -4"), "seed: expected a non-negative integer");
  expectError(replaced("{time_s: 10,", "{time_s: 0,"), "lighting[1].time_s: must increase");
  expectError(replaced("goal: {position: [20, 0]}", "goal: {position: [200, 0]}"), "goal.position: outside bounds");
  expectError(replaced("shape: circle", "shape: hexagon"), "regions[0].shape: unknown shape");
  expectError(replaced("roughness_m: 0.05", "roughness_m: 0.05, colour: red"), "terrain.colour: unknown key");
  expectError(replaced("goal: {position: [20, 0]}", "goal: {position: [20]}"), "goal.position: expected [x, y]");
  expectError(replaced("radius_m: 2}", "radius_m: 2, radius: 3}"), "regions[0].radius: unknown key");
}

TEST(sim_scenario, MissingFileIsAnError) {
  auto r = loadScenario("/nonexistent/nowhere.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("/nonexistent/nowhere.yaml"), std::string::npos);
}

TEST(sim_config, ErrorsNameTheField) {
  SimConfig c;
  EXPECT_TRUE(c.validate().ok());
  c.robot.max_linear_mps = -1.0;
  ASSERT_FALSE(c.validate().ok());
  EXPECT_NE(c.validate().error().message.find("robot.max_linear_mps"), std::string::npos);
  c = SimConfig{};
  c.cameras.baseline_m = 0.0;
  EXPECT_NE(c.validate().error().message.find("cameras.baseline_m"), std::string::npos);
  c = SimConfig{};
  c.render.noise_sigma_dn = -1.0;
  EXPECT_NE(c.validate().error().message.find("render.noise_sigma_dn"), std::string::npos);
  c = SimConfig{};
  c.world.grid_resolution_m = 0.0;
  EXPECT_NE(c.validate().error().message.find("world.grid_resolution_m"), std::string::npos);
  c = SimConfig{};
  c.sensors.pose_correlation_s = 0.0;
  EXPECT_NE(c.validate().error().message.find("sensors.pose_correlation_s"), std::string::npos);
}

}  // namespace
}  // namespace farsight::sim
