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

TEST(sim_scenario, OpenFieldsDitchWallsAreLethalGroundAcrossTheStraightLine) {
  // sim-test's lethal_ground_s counts frames on such ground: the robot's
  // bumper does not feel a ditch, and the simulator lets it drive through.
  auto sc = loadBundledScenario("open_field");
  ASSERT_TRUE(sc.ok());
  auto world = World::build(*sc);
  ASSERT_TRUE(world.ok());
  // The ditch runs from (55, -20) to (62, 20), 1.6 m wide, 0.5 m deep: at
  // y = 0 its axis is at x = 58.5, and its walls (x 57.9-58.3 and
  // 58.7-59.1, slopes of 32-45 deg) are lethal; its narrow floor is not.
  for (const double wall_x : {57.9, 58.1, 58.3, 58.7, 58.9, 59.1}) {
    EXPECT_EQ((*world)->groundTruth(wall_x, 0.0).cost, kCostLethal) << "x " << wall_x;
  }
  EXPECT_LT((*world)->groundTruth(57.0, 0.0).cost, kCostLethal);
  EXPECT_LT((*world)->groundTruth(60.0, 0.0).cost, kCostLethal);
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
  EXPECT_EQ(r.error().message.rfind("test.yaml:", 0), 0U) << r.error().message;  // "test.yaml:<line>: ..."
  EXPECT_NE(r.error().message.find(": invalid YAML: "), std::string::npos) << r.error().message;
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
  expectError(replaced("terrain: soil", "terrain: lava"),
              "regions[0].terrain: unknown value 'lava' (one of gravel, soil, grass, sand, mud, tall_grass)");
  expectError(replaced("type: hay_bale", "type: boulder"),
              "objects[0].type: unknown value 'boulder' (one of rock, hay_bale, tree, bush, fence)");
  expectError(replaced("seed: 3", "seed: -4"), "seed: expected a non-negative integer");
  expectError(replaced("{time_s: 10,", "{time_s: 0,"), "lighting[1].time_s: must increase");
  expectError(replaced("goal: {position: [20, 0]}", "goal: {position: [200, 0]}"), "goal.position: outside bounds");
  expectError(replaced("shape: circle", "shape: hexagon"), "regions[0].shape: unknown value 'hexagon' (one of circle, rect, path)");
  expectError(replaced("roughness_m: 0.05", "roughness_m: 0.05, colour: red"), "terrain.colour: unknown key");
  expectError(replaced("goal: {position: [20, 0]}", "goal: {position: [20]}"), "goal.position: expected [x, y]");
  expectError(replaced("radius_m: 2}", "radius_m: 2, radius: 3}"), "regions[0].radius: unknown key");
}

// finish() lists one problem per line, indented by two spaces: a whole line
// must match, so a path missing its prefix does not pass.
void expectLine(const std::string& yaml, const std::string& line) {
  auto r = parseScenario(yaml, "test.yaml");
  ASSERT_FALSE(r.ok()) << "expected the line '" << line << "'";
  EXPECT_NE((r.error().message + "\n").find("\n  " + line + "\n"), std::string::npos) << r.error().message;
  EXPECT_EQ(r.error().message.rfind("test.yaml: invalid configuration\n", 0), 0U) << r.error().message;
}

TEST(sim_scenario, UnknownKeysAreNamedWithTheirPath) {
  expectLine(replaced("radius_m: 0.6}", "radius_m: 0.6, colour: red}"), "objects[0].colour: unknown key");
  // A key of another kind of object is unknown too (a hay bale has no size_m).
  expectLine(replaced("radius_m: 0.6}", "radius_m: 0.6, size_m: [1, 1, 1]}"), "objects[0].size_m: unknown key");
  expectLine(replaced("roughness_m: 0.05}", "roughness_m: 0.05, features: [{type: hill, center: [1, 1], "
                                            "radius_m: 3, height_m: 1, sigma: 2}]}"),
             "terrain.features[0].sigma: unknown key");
  expectLine(replaced("name: t\n", "name: t\nauthor: me\n"), "author: unknown key");
  expectLine(replaced("goal: {position: [20, 0]}", "goal: {position: [20, 0], yaw_deg: 3}"), "goal.yaw_deg: unknown key");
}

TEST(sim_scenario, WrongTypesAreNamed) {
  expectLine(replaced("radius_m: 0.6}", "radius_m: 0.6, standing: sometimes}"),
             "objects[0].standing: expected true or false, got 'sometimes'");
  expectLine(replaced("seed: 3", "seed: 1.5"), "seed: expected a non-negative integer, got '1.5'");
  expectLine(replaced("radius_m: 2}", "radius_m: [2]}"), "regions[0].radius_m: expected a number, got a list");
  expectLine(replaced("radius_m: 2}", "radius_m: .nan}"), "regions[0].radius_m: must be finite");
  expectLine(replaced("{terrain: soil, shape: circle, center: [5, 0], radius_m: 2}",
                      "{terrain: gravel, shape: path, width_m: 2, points: [[0, 0], [1, 1, 1]]}"),
             "regions[0].points[1]: expected [x, y]");
  expectLine(replaced("{time_s: 0,", "{time_s: now,"), "lighting[0].time_s: expected a number, got 'now'");
  expectLine(replaced("position: [8, 0]", "position: [8, east]"),
             "objects[0].position: expected a list, each item a number, got 'east' at [1]");
  expectLine(replaced("lighting:\n  - {time_s: 0", "lighting:\n  - 4\n  - {time_s: 0"),
             "lighting[0]: expected a mapping of keys to values, got '4'");
}

TEST(sim_scenario, UnknownChoicesListTheChoices) {
  expectLine(replaced("terrain: {base: grass", "terrain: {base: snow"),
             "terrain.base: unknown value 'snow' (one of gravel, soil, grass, sand, mud, tall_grass)");
  expectLine(replaced("roughness_m: 0.05}", "roughness_m: 0.05, features: [{type: crater}]}"),
             "terrain.features[0].type: unknown value 'crater' (one of plane, hill, ditch, rough, ramp)");
  expectLine(replaced("objects:", "scatter:\n  - {object: {type: stone}, count: 3, area: {shape: circle, "
                                  "center: [0, 0], radius_m: 5}}\nobjects:"),
             "scatter[0].object.type: unknown value 'stone' (one of rock, hay_bale, tree, bush, fence)");
}

TEST(sim_scenario, AnUnknownKindIsOneError) {
  // radius_m belongs to known kinds: not reported again; a key no kind has still is.
  auto r = parseScenario(replaced("type: hay_bale, position: [8, 0], radius_m: 0.6",
                                  "type: boulder, position: [8, 0], radius_m: 0.6, radiuss: 1"),
                         "test.yaml");
  ASSERT_FALSE(r.ok());
  const std::string& m = r.error().message;
  EXPECT_NE(m.find("\n  objects[0].type: unknown value 'boulder'"), std::string::npos) << m;
  EXPECT_NE(m.find("\n  objects[0].radiuss: unknown key"), std::string::npos) << m;
  EXPECT_EQ(m.find("objects[0].radius_m"), std::string::npos) << m;
  EXPECT_EQ(m.find("objects[0].position"), std::string::npos) << m;
}

TEST(sim_scenario, PlacedFencesNeedAnEndTemplatesHaveNone) {
  expectLine(replaced("type: hay_bale, position: [8, 0], radius_m: 0.6", "type: fence, position: [8, 0]"),
             "objects[0].end: missing");
  expectLine(replaced("type: hay_bale, position: [8, 0], radius_m: 0.6", "type: fence, position: [8, 0], end: [8, 0.05]"),
             "objects[0].end: must be at least 0.1 m from position");
  expectLine(replaced("objects:", "scatter:\n  - {object: {type: fence, end: [1, 1]}, count: 2, "
                                  "area: {shape: circle, center: [0, 0], radius_m: 5}}\nobjects:"),
             "scatter[0].object.end: unknown key");
  auto fence = parseScenario(replaced("type: hay_bale, position: [8, 0], radius_m: 0.6",
                                      "type: fence, position: [8, 0], end: [8, 4]"),
                             "test.yaml");
  ASSERT_TRUE(fence.ok()) << fence.error().message;
  EXPECT_TRUE(fence->objects[0].end_map.isApprox(Eigen::Vector2d(8, 4)));
  EXPECT_DOUBLE_EQ(fence->objects[0].height_m, 1.2);  // the fence's own default
}

TEST(sim_scenario, KindsGetTheirOwnDefaults) {
  auto r = parseScenario(replaced("type: hay_bale, position: [8, 0], radius_m: 0.6",
                                  "type: tree, position: [8, 0]}\n  - {type: bush, position: [9, 0], variant: 1"),
                         "test.yaml");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->objects.size(), 2U);
  EXPECT_EQ(r->objects[0].type, ObjectType::Tree);
  EXPECT_DOUBLE_EQ(r->objects[0].height_m, 7.0);
  EXPECT_DOUBLE_EQ(r->objects[0].canopy_radius_m, 2.2);
  EXPECT_EQ(r->objects[1].type, ObjectType::Bush);
  EXPECT_DOUBLE_EQ(r->objects[1].radius_m, 0.7);
  EXPECT_DOUBLE_EQ(r->objects[1].height_m, 1.0);
  EXPECT_EQ(r->objects[1].variant, 1);
  EXPECT_STREQ(toString(ObjectType::HayBale), "hay_bale");
  EXPECT_STREQ(toString(TerrainType::TallGrass), "tall_grass");
}

TEST(sim_scenario, NestedRecordsNameTheWholePath) {
  const std::string scatter =
      "scatter:\n"
      "  - object: {type: bush, radius_m: -1}\n"
      "    count: 3\n"
      "    area: {shape: rect, center: [0, 0], size_m: [4, 0]}\n"
      "  - object: {type: rock}\n"
      "    count: 2\n"
      "    area: {shape: circle, center: [0, 0]}\n"
      "objects:";
  const std::string yaml = replaced("objects:", scatter);
  expectLine(yaml, "scatter[0].object.radius_m: must be > 0");
  expectLine(yaml, "scatter[0].area.size_m: must be > 0");
  expectLine(yaml, "scatter[1].area.radius_m: missing");
  expectLine(replaced("objects:", "scatter:\n  - {count: 2, area: {shape: circle, center: [0, 0], radius_m: 1}}\nobjects:"),
             "scatter[0].object: missing");
}

TEST(sim_scenario, EveryProblemIsReportedAtOnce) {
  std::string yaml = replaced("seed: 3\n", "");
  yaml.replace(yaml.find("radius_m: 2}"), 12, "radius_m: 2, radiu: 3}");
  yaml.replace(yaml.find("position: [8, 0]"), 16, "position: [8]");
  expectLine(yaml, "seed: missing");
  expectLine(yaml, "objects[0].position: expected [x, y]");
  expectLine(yaml, "regions[0].radiu: unknown key");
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
