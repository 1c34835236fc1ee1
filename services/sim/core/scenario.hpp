#pragma once
// Scenario: the declarative description of one simulated world (layout,
// terrain, objects, start, goal, lighting schedule), loaded from YAML.
// Format: see services/sim/scenarios/open_field.yaml (every key documented).
// Plain data; loading is thread safe.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/core/result.hpp"

namespace farsight::sim {

// Ground surface types; each has its own appearance and slip-vs-slope curve
// (J §5: slip is learned per terrain type as a function of slope).
enum class TerrainType : std::uint8_t { Gravel = 0, Soil, Grass, Sand, Mud, TallGrass };
inline constexpr int kTerrainTypeCount = 6;

enum class ObjectType : std::uint8_t { Rock, HayBale, Tree, Bush, Fence };

const char* toString(TerrainType type);
const char* toString(ObjectType type);

// A 2-D area in the map frame.
struct Shape {
  enum class Kind { Circle, Rect, Path };
  Kind kind = Kind::Circle;
  Eigen::Vector2d center_map = Eigen::Vector2d::Zero();
  double radius_m = 1.0;                                    // circle
  Eigen::Vector2d size_m = Eigen::Vector2d::Ones();         // rect, full side lengths
  double yaw_deg = 0.0;                                     // rect
  std::vector<Eigen::Vector2d> points_map;                  // path polyline
  double width_m = 2.0;                                     // path

  // Signed distance [m] to the boundary: negative inside.
  double signedDistance(const Eigen::Vector2d& p_map) const;
  bool contains(const Eigen::Vector2d& p_map) const { return signedDistance(p_map) <= 0.0; }
};

// Closed-form height-field terms, summed over the base roughness.
struct TerrainFeature {
  enum class Kind { Plane, Hill, Ditch, Rough, Ramp };
  Kind kind = Kind::Hill;
  Eigen::Vector2d center_map = Eigen::Vector2d::Zero();  // hill, rough, plane origin, ramp start
  Eigen::Vector2d end_map = Eigen::Vector2d::Zero();     // ditch end
  double radius_m = 5.0;       // hill (Gaussian sigma = radius/2), rough
  double height_m = 1.0;       // hill (negative = hollow)
  double width_m = 1.0;        // ditch
  double depth_m = 0.3;        // ditch
  double slope_deg = 0.0;      // plane, ramp
  double direction_deg = 0.0;  // plane, ramp: uphill direction in map (0 = +x)
  double length_m = 10.0;      // ramp: rises over this distance then stays level
  double amplitude_m = 0.1;    // rough
};

// An area of one terrain type; later regions are painted over earlier ones.
struct Region {
  TerrainType terrain = TerrainType::Grass;
  int variant = 0;              // appearance variant (e.g. green vs dry grass)
  double grass_height_m = 0.8;  // tall_grass only
  double drag = 0.35;           // tall_grass only: fraction of speed lost
  Shape shape;
};

struct ObjectSpec {
  ObjectType type = ObjectType::Rock;
  Eigen::Vector2d position_map = Eigen::Vector2d::Zero();
  double yaw_deg = 0.0;
  Eigen::Vector3d size_m{0.6, 0.5, 0.4};  // rock: full extents (x, y, z)
  double radius_m = 0.6;                  // hay bale, bush
  double length_m = 1.2;                  // hay bale
  double height_m = 1.0;                  // tree (total), bush, fence
  double trunk_radius_m = 0.18;           // tree
  double canopy_radius_m = 2.0;           // tree
  bool standing = false;                  // hay bale on its flat end
  int variant = 0;                        // bush: 0 green, 1 brown
  Eigen::Vector2d end_map = Eigen::Vector2d::Zero();  // fence end
};

// Seeded random placement of copies of `object` inside `area`.
struct ScatterSpec {
  ObjectSpec object;
  int count = 10;
  Shape area;
  double min_spacing_m = 1.0;
  double scale_min = 0.8;           // uniform size jitter
  double scale_max = 1.2;
  double path_clearance_m = 0.0;    // keep this far from every path region
  double start_clearance_m = 3.0;   // and from the start position
};

struct LightingKey {
  double time_s = 0.0;
  double sun_elevation_deg = 45.0;
  double sun_azimuth_deg = 135.0;  // map frame, 0 = +x, counter-clockwise
  double exposure = 1.0;
};

struct Scenario {
  std::string name;
  std::uint64_t seed = 1;
  Eigen::Vector2d bounds_min_map{-20.0, -20.0};
  Eigen::Vector2d bounds_max_map{60.0, 20.0};
  TerrainType base_terrain = TerrainType::Grass;
  int base_variant = 0;
  double roughness_m = 0.05;
  double haze_visibility_m = 250.0;  // distance at which ~63% of light is haze
  std::vector<TerrainFeature> features;
  std::vector<Region> regions;
  std::vector<ObjectSpec> objects;
  std::vector<ScatterSpec> scatter;
  Eigen::Vector2d start_map = Eigen::Vector2d::Zero();
  double start_yaw_deg = 0.0;
  Eigen::Vector2d goal_map{30.0, 0.0};
  std::vector<LightingKey> lighting{LightingKey{}};
  // Evaluation only (farsight sim-test): a region the robot should never
  // enter, such as the cul-de-sac of H §III.E. YAML `trap: <shape>`.
  std::optional<Shape> trap;

  // Interpolated lighting at sim time t (held constant after the last key).
  LightingKey lightingAt(double time_s) const;
  // Errors name the field ("lighting[1].time_s: must increase").
  Status validate() const;
};

// Parses a scenario (read with config::ConfigReader). All problems of the
// file come in one error, a line each naming the full key:
//   "culdesac.yaml: invalid configuration\n  objects[2].radius_m: must be > 0\n
//    objects[3].type: unknown value 'stone' (one of rock, hay_bale, tree, bush, fence)"
// Keys the schema does not have for that record (a typo, or a key of another
// kind such as size_m on a bush) are errors too. A file that reads cleanly is
// then validated: "culdesac.yaml: lighting[1].time_s: must increase".
Result<Scenario> parseScenario(const std::string& yaml_text, const std::string& source_name);
Result<Scenario> loadScenario(const std::string& path);

// Directory holding the bundled scenario files, and a loader by bare name
// ("culdesac" -> <dir>/culdesac.yaml).
std::string bundledScenarioDir();
Result<Scenario> loadBundledScenario(const std::string& name);

// What a user types for a scenario: a path (contains '/' or ends in .yaml)
// is loaded as a file, anything else as a bundled name.
Result<Scenario> loadScenarioByNameOrPath(const std::string& name_or_path);

}  // namespace farsight::sim
