#include "services/sim/core/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

namespace farsight::sim {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Reads YAML with the key path kept for error messages. The first error wins;
// later reads become no-ops so parse code stays linear.
class Reader {
 public:
  std::optional<std::string> error;

  void fail(const std::string& key, const std::string& what) {
    if (!error) error = key + ": " + what;
  }

  static std::string join(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }

  bool has(const YAML::Node& node, const char* key) const { return node.IsMap() && node[key].IsDefined(); }

  double number(const YAML::Node& node, const std::string& parent, const char* key, std::optional<double> fallback) {
    const std::string path = join(parent, key);
    if (error) return 0.0;
    if (!has(node, key)) {
      if (fallback) return *fallback;
      fail(path, "missing");
      return 0.0;
    }
    try {
      const double v = node[key].as<double>();
      if (!std::isfinite(v)) fail(path, "must be finite");
      return v;
    } catch (const YAML::Exception&) {
      fail(path, "expected a number, got '" + scalarText(node[key]) + "'");
      return 0.0;
    }
  }

  double positive(const YAML::Node& node, const std::string& parent, const char* key, std::optional<double> fallback) {
    const double v = number(node, parent, key, fallback);
    if (!error && !(v > 0.0)) fail(join(parent, key), "must be > 0");
    return v;
  }

  int integer(const YAML::Node& node, const std::string& parent, const char* key, std::optional<int> fallback) {
    const std::string path = join(parent, key);
    if (error) return 0;
    if (!has(node, key)) {
      if (fallback) return *fallback;
      fail(path, "missing");
      return 0;
    }
    try {
      return node[key].as<int>();
    } catch (const YAML::Exception&) {
      fail(path, "expected an integer, got '" + scalarText(node[key]) + "'");
      return 0;
    }
  }

  bool boolean(const YAML::Node& node, const std::string& parent, const char* key, bool fallback) {
    if (error || !has(node, key)) return fallback;
    try {
      return node[key].as<bool>();
    } catch (const YAML::Exception&) {
      fail(join(parent, key), "expected true or false");
      return fallback;
    }
  }

  std::string text(const YAML::Node& node, const std::string& parent, const char* key, std::optional<std::string> fallback) {
    const std::string path = join(parent, key);
    if (error) return {};
    if (!has(node, key)) {
      if (fallback) return *fallback;
      fail(path, "missing");
      return {};
    }
    if (!node[key].IsScalar()) {
      fail(path, "expected a string");
      return {};
    }
    return node[key].as<std::string>();
  }

  Eigen::Vector2d vec2(const YAML::Node& node, const std::string& parent, const char* key,
                       std::optional<Eigen::Vector2d> fallback) {
    const std::string path = join(parent, key);
    if (error) return Eigen::Vector2d::Zero();
    if (!has(node, key)) {
      if (fallback) return *fallback;
      fail(path, "missing");
      return Eigen::Vector2d::Zero();
    }
    return vec2Node(node[key], path);
  }

  Eigen::Vector2d vec2Node(const YAML::Node& n, const std::string& path) {
    if (!n.IsSequence() || n.size() != 2) {
      fail(path, "expected [x, y]");
      return Eigen::Vector2d::Zero();
    }
    try {
      return {n[0].as<double>(), n[1].as<double>()};
    } catch (const YAML::Exception&) {
      fail(path, "expected two numbers");
      return Eigen::Vector2d::Zero();
    }
  }

  Eigen::Vector3d vec3(const YAML::Node& node, const std::string& parent, const char* key, Eigen::Vector3d fallback) {
    const std::string path = join(parent, key);
    if (error || !has(node, key)) return fallback;
    const YAML::Node n = node[key];
    if (!n.IsSequence() || n.size() != 3) {
      fail(path, "expected [x, y, z]");
      return fallback;
    }
    try {
      return {n[0].as<double>(), n[1].as<double>(), n[2].as<double>()};
    } catch (const YAML::Exception&) {
      fail(path, "expected three numbers");
      return fallback;
    }
  }

  // Rejects keys the schema does not know, so typos do not pass silently.
  void onlyKeys(const YAML::Node& node, const std::string& path, std::initializer_list<const char*> allowed) {
    if (error) return;
    if (!node.IsMap()) {
      fail(path.empty() ? std::string("<root>") : path, "expected a mapping");
      return;
    }
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
        fail(join(path, key), "unknown key");
        return;
      }
    }
  }

  static std::string scalarText(const YAML::Node& n) { return n.IsScalar() ? n.Scalar() : std::string("<non-scalar>"); }
};

std::optional<TerrainType> terrainFromString(const std::string& s) {
  if (s == "gravel") return TerrainType::Gravel;
  if (s == "soil") return TerrainType::Soil;
  if (s == "grass") return TerrainType::Grass;
  if (s == "sand") return TerrainType::Sand;
  if (s == "mud") return TerrainType::Mud;
  if (s == "tall_grass") return TerrainType::TallGrass;
  return std::nullopt;
}

TerrainType readTerrain(Reader& r, const YAML::Node& node, const std::string& parent, const char* key,
                        std::optional<std::string> fallback) {
  const std::string s = r.text(node, parent, key, std::move(fallback));
  if (r.error) return TerrainType::Grass;
  const auto t = terrainFromString(s);
  if (!t) r.fail(Reader::join(parent, key), "unknown terrain '" + s + "' (gravel, soil, grass, sand, mud, tall_grass)");
  return t.value_or(TerrainType::Grass);
}

Shape readShape(Reader& r, const YAML::Node& node, const std::string& path) {
  Shape s;
  if (!node.IsMap()) {
    r.fail(path, "expected a mapping");
    return s;
  }
  const std::string kind = r.text(node, path, "shape", std::nullopt);
  if (r.error) return s;
  if (kind == "circle") {
    s.kind = Shape::Kind::Circle;
    s.center_map = r.vec2(node, path, "center", std::nullopt);
    s.radius_m = r.positive(node, path, "radius_m", std::nullopt);
  } else if (kind == "rect") {
    s.kind = Shape::Kind::Rect;
    s.center_map = r.vec2(node, path, "center", std::nullopt);
    s.size_m = r.vec2(node, path, "size_m", std::nullopt);
    s.yaw_deg = r.number(node, path, "yaw_deg", 0.0);
    if (!r.error && (s.size_m.x() <= 0.0 || s.size_m.y() <= 0.0)) r.fail(Reader::join(path, "size_m"), "must be > 0");
  } else if (kind == "path") {
    s.kind = Shape::Kind::Path;
    s.width_m = r.positive(node, path, "width_m", std::nullopt);
    const std::string pp = Reader::join(path, "points");
    if (!r.has(node, "points")) {
      r.fail(pp, "missing");
      return s;
    }
    const YAML::Node pts = node["points"];
    if (!pts.IsSequence() || pts.size() < 2) {
      r.fail(pp, "expected at least two [x, y] points");
      return s;
    }
    for (std::size_t i = 0; i < pts.size(); ++i) {
      s.points_map.push_back(r.vec2Node(pts[i], pp + "[" + std::to_string(i) + "]"));
    }
  } else {
    r.fail(Reader::join(path, "shape"), "unknown shape '" + kind + "' (circle, rect, path)");
  }
  return s;
}

std::optional<ObjectType> objectFromString(const std::string& s) {
  if (s == "rock") return ObjectType::Rock;
  if (s == "hay_bale") return ObjectType::HayBale;
  if (s == "tree") return ObjectType::Tree;
  if (s == "bush") return ObjectType::Bush;
  if (s == "fence") return ObjectType::Fence;
  return std::nullopt;
}

// Objects: `position` is required unless `needs_position` is false (scatter templates).
ObjectSpec readObject(Reader& r, const YAML::Node& node, const std::string& path, bool needs_position) {
  ObjectSpec o;
  r.onlyKeys(node, path,
             {"type", "position", "yaw_deg", "size_m", "radius_m", "length_m", "height_m", "trunk_radius_m",
              "canopy_radius_m", "standing", "variant", "end"});
  const std::string type = r.text(node, path, "type", std::nullopt);
  if (r.error) return o;
  const auto t = objectFromString(type);
  if (!t) {
    r.fail(Reader::join(path, "type"), "unknown object type '" + type + "' (rock, hay_bale, tree, bush, fence)");
    return o;
  }
  o.type = *t;
  if (needs_position) {
    o.position_map = r.vec2(node, path, "position", std::nullopt);
  }
  o.yaw_deg = r.number(node, path, "yaw_deg", 0.0);
  switch (o.type) {
    case ObjectType::Rock:
      o.size_m = r.vec3(node, path, "size_m", o.size_m);
      if (!r.error && (o.size_m.array() <= 0.0).any()) r.fail(Reader::join(path, "size_m"), "must be > 0");
      break;
    case ObjectType::HayBale:
      o.radius_m = r.positive(node, path, "radius_m", 0.6);
      o.length_m = r.positive(node, path, "length_m", 1.2);
      o.standing = r.boolean(node, path, "standing", false);
      break;
    case ObjectType::Tree:
      o.height_m = r.positive(node, path, "height_m", 7.0);
      o.trunk_radius_m = r.positive(node, path, "trunk_radius_m", 0.18);
      o.canopy_radius_m = r.positive(node, path, "canopy_radius_m", 2.2);
      break;
    case ObjectType::Bush:
      o.radius_m = r.positive(node, path, "radius_m", 0.7);
      o.height_m = r.positive(node, path, "height_m", 1.0);
      o.variant = r.integer(node, path, "variant", 0);
      break;
    case ObjectType::Fence:
      if (needs_position) o.end_map = r.vec2(node, path, "end", std::nullopt);
      o.height_m = r.positive(node, path, "height_m", 1.2);
      if (!r.error && needs_position && (o.end_map - o.position_map).norm() < 0.1) {
        r.fail(Reader::join(path, "end"), "must be at least 0.1 m from position");
      }
      break;
  }
  return o;
}

TerrainFeature readFeature(Reader& r, const YAML::Node& node, const std::string& path) {
  TerrainFeature f;
  const std::string type = r.text(node, path, "type", std::nullopt);
  if (r.error) return f;
  if (type == "plane") {
    f.kind = TerrainFeature::Kind::Plane;
    f.center_map = r.vec2(node, path, "origin", Eigen::Vector2d::Zero());
    f.slope_deg = r.number(node, path, "slope_deg", std::nullopt);
    f.direction_deg = r.number(node, path, "direction_deg", 0.0);
  } else if (type == "hill") {
    f.kind = TerrainFeature::Kind::Hill;
    f.center_map = r.vec2(node, path, "center", std::nullopt);
    f.radius_m = r.positive(node, path, "radius_m", std::nullopt);
    f.height_m = r.number(node, path, "height_m", std::nullopt);
  } else if (type == "ditch") {
    f.kind = TerrainFeature::Kind::Ditch;
    f.center_map = r.vec2(node, path, "from", std::nullopt);
    f.end_map = r.vec2(node, path, "to", std::nullopt);
    f.width_m = r.positive(node, path, "width_m", std::nullopt);
    f.depth_m = r.positive(node, path, "depth_m", std::nullopt);
  } else if (type == "rough") {
    f.kind = TerrainFeature::Kind::Rough;
    f.center_map = r.vec2(node, path, "center", std::nullopt);
    f.radius_m = r.positive(node, path, "radius_m", std::nullopt);
    f.amplitude_m = r.positive(node, path, "amplitude_m", std::nullopt);
  } else if (type == "ramp") {
    f.kind = TerrainFeature::Kind::Ramp;
    f.center_map = r.vec2(node, path, "start", std::nullopt);
    f.slope_deg = r.number(node, path, "slope_deg", std::nullopt);
    f.direction_deg = r.number(node, path, "direction_deg", 0.0);
    f.length_m = r.positive(node, path, "length_m", std::nullopt);
  } else {
    r.fail(Reader::join(path, "type"), "unknown feature '" + type + "' (plane, hill, ditch, rough, ramp)");
  }
  if (!r.error && std::abs(f.slope_deg) >= 60.0) r.fail(Reader::join(path, "slope_deg"), "must be within (-60, 60)");
  return f;
}

template <typename Fn>
void forEachItem(Reader& r, const YAML::Node& root, const char* key, Fn&& fn) {
  if (r.error || !root[key].IsDefined()) return;
  const YAML::Node seq = root[key];
  if (!seq.IsSequence()) {
    r.fail(key, "expected a list");
    return;
  }
  for (std::size_t i = 0; i < seq.size() && !r.error; ++i) {
    fn(seq[i], std::string(key) + "[" + std::to_string(i) + "]");
  }
}

}  // namespace

const char* toString(TerrainType type) {
  switch (type) {
    case TerrainType::Gravel: return "gravel";
    case TerrainType::Soil: return "soil";
    case TerrainType::Grass: return "grass";
    case TerrainType::Sand: return "sand";
    case TerrainType::Mud: return "mud";
    case TerrainType::TallGrass: return "tall_grass";
  }
  return "?";
}

const char* toString(ObjectType type) {
  switch (type) {
    case ObjectType::Rock: return "rock";
    case ObjectType::HayBale: return "hay_bale";
    case ObjectType::Tree: return "tree";
    case ObjectType::Bush: return "bush";
    case ObjectType::Fence: return "fence";
  }
  return "?";
}

double Shape::signedDistance(const Eigen::Vector2d& p_map) const {
  switch (kind) {
    case Kind::Circle:
      return (p_map - center_map).norm() - radius_m;
    case Kind::Rect: {
      const double c = std::cos(yaw_deg * kDegToRad);
      const double s = std::sin(yaw_deg * kDegToRad);
      const Eigen::Vector2d d = p_map - center_map;
      const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
      const Eigen::Vector2d q = local.cwiseAbs() - 0.5 * size_m;
      return q.cwiseMax(0.0).norm() + std::min(std::max(q.x(), q.y()), 0.0);
    }
    case Kind::Path: {
      double best = 1e300;
      for (std::size_t i = 0; i + 1 < points_map.size(); ++i) {
        best = std::min(best, segmentDistance(p_map, points_map[i], points_map[i + 1]));
      }
      return best - 0.5 * width_m;
    }
  }
  return 1e300;
}

LightingKey Scenario::lightingAt(double time_s) const {
  if (lighting.empty()) return LightingKey{};
  if (time_s <= lighting.front().time_s) return lighting.front();
  for (std::size_t i = 0; i + 1 < lighting.size(); ++i) {
    const LightingKey& a = lighting[i];
    const LightingKey& b = lighting[i + 1];
    if (time_s <= b.time_s) {
      const double w = (time_s - a.time_s) / (b.time_s - a.time_s);
      LightingKey k;
      k.time_s = time_s;
      k.sun_elevation_deg = a.sun_elevation_deg + w * (b.sun_elevation_deg - a.sun_elevation_deg);
      k.sun_azimuth_deg = a.sun_azimuth_deg + w * (b.sun_azimuth_deg - a.sun_azimuth_deg);
      k.exposure = a.exposure + w * (b.exposure - a.exposure);
      return k;
    }
  }
  return lighting.back();
}

Status Scenario::validate() const {
  if (name.empty()) return makeError("name: must not be empty");
  if (!(bounds_max_map.array() > bounds_min_map.array() + 1.0).all()) {
    return makeError("bounds: max must exceed min by at least 1 m on both axes");
  }
  auto inside = [&](const Eigen::Vector2d& p) {
    return (p.array() >= bounds_min_map.array()).all() && (p.array() <= bounds_max_map.array()).all();
  };
  if (!inside(start_map)) return makeError("start.position: outside bounds");
  if (!inside(goal_map)) return makeError("goal.position: outside bounds");
  if (roughness_m < 0.0) return makeError("terrain.roughness_m: must be >= 0");
  if (!(haze_visibility_m > 0.0)) return makeError("haze_visibility_m: must be > 0");
  if (lighting.empty()) return makeError("lighting: needs at least one key");
  for (std::size_t i = 0; i < lighting.size(); ++i) {
    const std::string key = "lighting[" + std::to_string(i) + "]";
    if (i > 0 && !(lighting[i].time_s > lighting[i - 1].time_s)) return makeError(key + ".time_s: must increase");
    if (lighting[i].sun_elevation_deg < -10.0 || lighting[i].sun_elevation_deg > 90.0) {
      return makeError(key + ".sun_elevation_deg: must be within [-10, 90]");
    }
    if (!(lighting[i].exposure > 0.0)) return makeError(key + ".exposure: must be > 0");
  }
  for (std::size_t i = 0; i < scatter.size(); ++i) {
    const std::string key = "scatter[" + std::to_string(i) + "]";
    if (scatter[i].count < 0 || scatter[i].count > 20000) return makeError(key + ".count: must be within [0, 20000]");
    if (!(scatter[i].scale_min > 0.0) || scatter[i].scale_max < scatter[i].scale_min) {
      return makeError(key + ".scale: need 0 < min <= max");
    }
  }
  return okStatus();
}

Result<Scenario> parseScenario(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return makeError(source_name + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  Reader r;
  Scenario sc;
  r.onlyKeys(root, "",
             {"name", "seed", "bounds", "terrain", "regions", "objects", "scatter", "start", "goal", "lighting",
              "haze_visibility_m", "description"});
  sc.name = r.text(root, "", "name", std::nullopt);
  if (!r.error) {
    if (!root["seed"].IsDefined()) {
      r.fail("seed", "missing");
    } else {
      try {
        sc.seed = root["seed"].as<std::uint64_t>();
      } catch (const YAML::Exception&) {
        r.fail("seed", "expected a non-negative integer");
      }
    }
  }
  if (!r.error) {
    const YAML::Node b = root["bounds"];
    if (!b.IsDefined()) {
      r.fail("bounds", "missing");
    } else {
      r.onlyKeys(b, "bounds", {"min", "max"});
      sc.bounds_min_map = r.vec2(b, "bounds", "min", std::nullopt);
      sc.bounds_max_map = r.vec2(b, "bounds", "max", std::nullopt);
    }
  }
  sc.haze_visibility_m = r.positive(root, "", "haze_visibility_m", 250.0);
  if (!r.error && root["terrain"].IsDefined()) {
    const YAML::Node t = root["terrain"];
    r.onlyKeys(t, "terrain", {"base", "variant", "roughness_m", "features"});
    sc.base_terrain = readTerrain(r, t, "terrain", "base", std::string("grass"));
    sc.base_variant = r.integer(t, "terrain", "variant", 0);
    sc.roughness_m = r.number(t, "terrain", "roughness_m", 0.05);
    if (!r.error && sc.roughness_m < 0.0) r.fail("terrain.roughness_m", "must be >= 0");
    if (!r.error && t["features"].IsDefined()) {
      const YAML::Node fs = t["features"];
      if (!fs.IsSequence()) r.fail("terrain.features", "expected a list");
      for (std::size_t i = 0; !r.error && i < fs.size(); ++i) {
        sc.features.push_back(readFeature(r, fs[i], "terrain.features[" + std::to_string(i) + "]"));
      }
    }
  }
  forEachItem(r, root, "regions", [&](const YAML::Node& n, const std::string& path) {
    r.onlyKeys(n, path,
               {"terrain", "variant", "grass_height_m", "drag", "shape", "center", "radius_m", "size_m", "yaw_deg",
                "points", "width_m"});
    Region reg;
    reg.terrain = readTerrain(r, n, path, "terrain", std::nullopt);
    reg.variant = r.integer(n, path, "variant", 0);
    reg.grass_height_m = r.positive(n, path, "grass_height_m", 0.8);
    reg.drag = r.number(n, path, "drag", 0.35);
    if (!r.error && (reg.drag < 0.0 || reg.drag >= 1.0)) r.fail(Reader::join(path, "drag"), "must be within [0, 1)");
    reg.shape = readShape(r, n, path);
    sc.regions.push_back(reg);
  });
  forEachItem(r, root, "objects", [&](const YAML::Node& n, const std::string& path) {
    sc.objects.push_back(readObject(r, n, path, true));
  });
  forEachItem(r, root, "scatter", [&](const YAML::Node& n, const std::string& path) {
    ScatterSpec s;
    r.onlyKeys(n, path, {"object", "count", "area", "min_spacing_m", "scale", "path_clearance_m", "start_clearance_m"});
    if (!r.error && !n["object"].IsDefined()) r.fail(Reader::join(path, "object"), "missing");
    if (!r.error) s.object = readObject(r, n["object"], Reader::join(path, "object"), false);
    s.count = r.integer(n, path, "count", std::nullopt);
    if (!r.error && s.count < 0) r.fail(Reader::join(path, "count"), "must be >= 0");
    if (!r.error && !n["area"].IsDefined()) r.fail(Reader::join(path, "area"), "missing");
    if (!r.error) s.area = readShape(r, n["area"], Reader::join(path, "area"));
    s.min_spacing_m = r.number(n, path, "min_spacing_m", 1.0);
    const Eigen::Vector2d scale = r.vec2(n, path, "scale", Eigen::Vector2d(0.8, 1.2));
    s.scale_min = scale.x();
    s.scale_max = scale.y();
    s.path_clearance_m = r.number(n, path, "path_clearance_m", 0.0);
    s.start_clearance_m = r.number(n, path, "start_clearance_m", 3.0);
    sc.scatter.push_back(s);
  });
  if (!r.error) {
    const YAML::Node s = root["start"];
    if (!s.IsDefined()) {
      r.fail("start", "missing");
    } else {
      r.onlyKeys(s, "start", {"position", "yaw_deg"});
      sc.start_map = r.vec2(s, "start", "position", std::nullopt);
      sc.start_yaw_deg = r.number(s, "start", "yaw_deg", 0.0);
    }
  }
  if (!r.error) {
    const YAML::Node g = root["goal"];
    if (!g.IsDefined()) {
      r.fail("goal", "missing");
    } else {
      r.onlyKeys(g, "goal", {"position"});
      sc.goal_map = r.vec2(g, "goal", "position", std::nullopt);
    }
  }
  if (!r.error && root["lighting"].IsDefined()) {
    sc.lighting.clear();
    forEachItem(r, root, "lighting", [&](const YAML::Node& n, const std::string& path) {
      LightingKey k;
      r.onlyKeys(n, path, {"time_s", "sun_elevation_deg", "sun_azimuth_deg", "exposure"});
      k.time_s = r.number(n, path, "time_s", std::nullopt);
      k.sun_elevation_deg = r.number(n, path, "sun_elevation_deg", std::nullopt);
      k.sun_azimuth_deg = r.number(n, path, "sun_azimuth_deg", std::nullopt);
      k.exposure = r.positive(n, path, "exposure", 1.0);
      sc.lighting.push_back(k);
    });
  }
  if (r.error) return makeError(source_name + ": " + *r.error);
  if (Status st = sc.validate(); !st.ok()) return makeError(source_name + ": " + st.error().message);
  return sc;
}

Result<Scenario> loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) return makeError(path + ": cannot open scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::size_t slash = path.find_last_of('/');
  return parseScenario(ss.str(), slash == std::string::npos ? path : path.substr(slash + 1));
}

std::string bundledScenarioDir() { return FARSIGHT_SIM_SCENARIO_DIR; }

Result<Scenario> loadBundledScenario(const std::string& name) {
  return loadScenario(bundledScenarioDir() + "/" + name + ".yaml");
}

Result<Scenario> loadScenarioByNameOrPath(const std::string& name_or_path) {
  const bool is_path = name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".yaml");
  return is_path ? loadScenario(name_or_path) : loadBundledScenario(name_or_path);
}

}  // namespace farsight::sim
