#include "services/sim/core/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <type_traits>
#include <utility>

#include "common/config/config_reader.hpp"

namespace farsight::sim {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// ---------------------------------------------------------------- reading
// Every record of the schema (scenarios/open_field.yaml) is read with
// config::ConfigReader, so each problem names its full key
// ("objects[2].radius_m: must be > 0") and all of them are reported at once.

using config::ConfigReader;

// Scenario values: numbers must be finite, points are [x, y] or [x, y, z].
template <typename V>
bool readValue(const ConfigReader& c, const char* key, V& value) {
  return c.read(key, value);
}

bool readValue(const ConfigReader& c, const char* key, double& value) {
  if (!c.read(key, value)) return false;
  if (std::isfinite(value)) return true;
  c.fail(key, "must be finite");
  return false;
}

template <int N>
bool readPoint(const ConfigReader& c, const std::string& key, const std::vector<double>& xs,
               Eigen::Matrix<double, N, 1>& value) {
  if (xs.size() != static_cast<std::size_t>(N)) {
    c.fail(key, N == 2 ? "expected [x, y]" : "expected [x, y, z]");
    return false;
  }
  if (!std::all_of(xs.begin(), xs.end(), [](double x) { return std::isfinite(x); })) {
    c.fail(key, "must be finite");
    return false;
  }
  value = Eigen::Map<const Eigen::Matrix<double, N, 1>>(xs.data());
  return true;
}

template <int N>
bool readValue(const ConfigReader& c, const char* key, Eigen::Matrix<double, N, 1>& value) {
  std::vector<double> xs;
  return c.read(key, xs) && readPoint<N>(c, key, xs, value);
}

bool readValue(const ConfigReader& c, const char* key, std::vector<Eigen::Vector2d>& value) {
  std::vector<std::vector<double>> items;
  if (!c.read(key, items)) return false;
  if (items.size() < 2) {
    c.fail(key, "expected at least two [x, y] points");
    return false;
  }
  std::vector<Eigen::Vector2d> points(items.size());
  bool ok = true;
  for (std::size_t i = 0; i < items.size(); ++i) {
    ok = readPoint<2>(c, std::string(key) + "[" + std::to_string(i) + "]", items[i], points[i]) && ok;
  }
  if (ok) value = std::move(points);
  return ok;
}

enum class Check { kAny, kPositive };
constexpr Check kPositive = Check::kPositive;

template <Check kCheck, typename V>
bool checked(const ConfigReader& c, const char* key, const V& value) {
  if constexpr (kCheck == Check::kPositive) {
    bool positive = false;
    if constexpr (std::is_floating_point_v<V>) positive = value > 0.0;
    else positive = (value.array() > 0.0).all();
    if (!positive) {
      c.fail(key, "must be > 0");
      return false;
    }
  }
  return true;
}

// Both return true if the key is present and its value passed the checks.
template <Check kCheck = Check::kAny, typename V>
bool readRequired(const ConfigReader& c, const char* key, V& value) {
  if (!c.has(key)) {
    c.fail(key, "missing");
    return false;
  }
  return readValue(c, key, value) && checked<kCheck>(c, key, value);
}

template <Check kCheck = Check::kAny, typename V>
bool readOptional(const ConfigReader& c, const char* key, V& value) {
  return readValue(c, key, value) && checked<kCheck>(c, key, value);
}

// Calls read(section) for a required section; only "missing" if it is absent.
template <typename Fn>
void readRequiredSection(const ConfigReader& c, const char* key, Fn&& read) {
  if (!c.has(key)) {
    c.fail(key, "missing");
    return;
  }
  read(c.section(key));
}

// One key of a record of type S, as a table entry: required, or set to a
// default first (the defaults differ by kind: a tree is 7 m high, a bush 1 m).
template <typename S>
struct Field {
  const char* key;
  std::function<void(const ConfigReader&, S&)> read;
};

template <Check kCheck = Check::kAny, typename S, typename V>
Field<S> required(const char* key, V S::*member) {
  return {key, [key, member](const ConfigReader& c, S& s) { readRequired<kCheck>(c, key, s.*member); }};
}

template <Check kCheck = Check::kAny, typename S, typename V>
Field<S> defaulted(const char* key, V S::*member, std::type_identity_t<V> fallback) {
  return {key, [key, member, fallback](const ConfigReader& c, S& s) {
            s.*member = fallback;
            readOptional<kCheck>(c, key, s.*member);
          }};
}

// One value of a record's tag key ("type: hill") and the keys that kind has.
template <typename S, typename E>
struct KindSpec {
  std::string name;
  E value;
  std::vector<Field<S>> fields;
};

// The one reader of tagged records (features, shapes, objects): `tag` names
// the kind (required; "unknown value 'x' (one of ...)" otherwise), then that
// kind's fields are read. False if the tag is missing or unknown.
template <typename S, typename E>
bool readKind(const ConfigReader& c, const char* tag, E S::*kind, const std::vector<KindSpec<S, E>>& kinds, S& s) {
  if (!c.has(tag)) {
    c.fail(tag, "missing");
    return false;
  }
  std::vector<std::pair<std::string, std::size_t>> names;
  for (std::size_t i = 0; i < kinds.size(); ++i) names.emplace_back(kinds[i].name, i);
  std::size_t index = 0;
  if (!c.readChoice(tag, index, names)) {
    // The kind is unknown, so its keys cannot be checked: the tag's error is
    // the one to fix, not "unknown key" for each key some known kind has.
    for (const auto& k : kinds) {
      for (const Field<S>& field : k.fields) c.subtree(field.key);
    }
    return false;
  }
  s.*kind = kinds[index].value;
  for (const Field<S>& field : kinds[index].fields) field.read(c, s);
  return true;
}

const std::vector<std::pair<std::string, TerrainType>>& terrainNames() {
  static const std::vector<std::pair<std::string, TerrainType>> names{
      {"gravel", TerrainType::Gravel}, {"soil", TerrainType::Soil}, {"grass", TerrainType::Grass},
      {"sand", TerrainType::Sand},     {"mud", TerrainType::Mud},   {"tall_grass", TerrainType::TallGrass}};
  return names;
}

const std::vector<KindSpec<TerrainFeature, TerrainFeature::Kind>>& featureKinds() {
  using F = TerrainFeature;
  static const std::vector<KindSpec<F, F::Kind>> kinds{
      {"plane",
       F::Kind::Plane,
       {required("slope_deg", &F::slope_deg), defaulted("direction_deg", &F::direction_deg, 0.0),
        defaulted("origin", &F::center_map, Eigen::Vector2d::Zero())}},
      {"hill",
       F::Kind::Hill,
       {required("center", &F::center_map), required<kPositive>("radius_m", &F::radius_m),
        required("height_m", &F::height_m)}},
      {"ditch",
       F::Kind::Ditch,
       {required("from", &F::center_map), required("to", &F::end_map), required<kPositive>("width_m", &F::width_m),
        required<kPositive>("depth_m", &F::depth_m)}},
      {"rough",
       F::Kind::Rough,
       {required("center", &F::center_map), required<kPositive>("radius_m", &F::radius_m),
        required<kPositive>("amplitude_m", &F::amplitude_m)}},
      {"ramp",
       F::Kind::Ramp,
       {required("start", &F::center_map), required("slope_deg", &F::slope_deg),
        defaulted("direction_deg", &F::direction_deg, 0.0), required<kPositive>("length_m", &F::length_m)}},
  };
  return kinds;
}

const std::vector<KindSpec<Shape, Shape::Kind>>& shapeKinds() {
  static const std::vector<KindSpec<Shape, Shape::Kind>> kinds{
      {"circle",
       Shape::Kind::Circle,
       {required("center", &Shape::center_map), required<kPositive>("radius_m", &Shape::radius_m)}},
      {"rect",
       Shape::Kind::Rect,
       {required("center", &Shape::center_map), required<kPositive>("size_m", &Shape::size_m),
        defaulted("yaw_deg", &Shape::yaw_deg, 0.0)}},
      {"path",
       Shape::Kind::Path,
       {required<kPositive>("width_m", &Shape::width_m), required("points", &Shape::points_map)}},
  };
  return kinds;
}

// Common to every object: position (placed objects only) and yaw_deg. A
// placed fence also has `end`; a scattered one (a template, `placed` false)
// runs along its random yaw instead.
std::vector<KindSpec<ObjectSpec, ObjectType>> makeObjectKinds(bool placed) {
  using O = ObjectSpec;
  std::vector<Field<O>> fence{defaulted<kPositive>("height_m", &O::height_m, 1.2)};
  if (placed) {
    fence.push_back({"end", [](const ConfigReader& c, O& o) {  // position is read before the kind's keys
                       if (readRequired(c, "end", o.end_map) && (o.end_map - o.position_map).norm() < 0.1) {
                         c.fail("end", "must be at least 0.1 m from position");
                       }
                     }});
  }
  return {
      {"rock", ObjectType::Rock, {defaulted<kPositive>("size_m", &O::size_m, Eigen::Vector3d(0.6, 0.5, 0.4))}},
      {"hay_bale",
       ObjectType::HayBale,
       {defaulted<kPositive>("radius_m", &O::radius_m, 0.6), defaulted<kPositive>("length_m", &O::length_m, 1.2),
        defaulted("standing", &O::standing, false)}},
      {"tree",
       ObjectType::Tree,
       {defaulted<kPositive>("height_m", &O::height_m, 7.0),
        defaulted<kPositive>("trunk_radius_m", &O::trunk_radius_m, 0.18),
        defaulted<kPositive>("canopy_radius_m", &O::canopy_radius_m, 2.2)}},
      {"bush",
       ObjectType::Bush,
       {defaulted<kPositive>("radius_m", &O::radius_m, 0.7), defaulted<kPositive>("height_m", &O::height_m, 1.0),
        defaulted("variant", &O::variant, 0)}},
      {"fence", ObjectType::Fence, std::move(fence)},
  };
}

const std::vector<KindSpec<ObjectSpec, ObjectType>>& objectKinds(bool placed) {
  static const std::vector<KindSpec<ObjectSpec, ObjectType>> placed_kinds = makeObjectKinds(true);
  static const std::vector<KindSpec<ObjectSpec, ObjectType>> template_kinds = makeObjectKinds(false);
  return placed ? placed_kinds : template_kinds;
}

TerrainFeature readFeature(const ConfigReader& c) {
  TerrainFeature f;
  if (readKind(c, "type", &TerrainFeature::kind, featureKinds(), f) && std::abs(f.slope_deg) >= 60.0) {
    c.fail("slope_deg", "must be within (-60, 60)");
  }
  return f;
}

ObjectSpec readObject(const ConfigReader& c, bool placed) {
  ObjectSpec o;
  if (placed) readRequired(c, "position", o.position_map);
  readOptional(c, "yaw_deg", o.yaw_deg);
  readKind(c, "type", &ObjectSpec::type, objectKinds(placed), o);
  return o;
}

Region readRegion(const ConfigReader& c) {
  Region r;
  if (!c.has("terrain")) c.fail("terrain", "missing");
  c.readChoice("terrain", r.terrain, terrainNames());
  readOptional(c, "variant", r.variant);
  readOptional<kPositive>(c, "grass_height_m", r.grass_height_m);
  if (readOptional(c, "drag", r.drag) && !(r.drag >= 0.0 && r.drag < 1.0)) c.fail("drag", "must be within [0, 1)");
  readKind(c, "shape", &Shape::kind, shapeKinds(), r.shape);  // the shape's keys sit in the region itself
  return r;
}

ScatterSpec readScatter(const ConfigReader& c) {
  ScatterSpec s;
  readRequiredSection(c, "object", [&](const ConfigReader& o) { s.object = readObject(o, false); });
  if (readRequired(c, "count", s.count) && s.count < 0) c.fail("count", "must be >= 0");
  readRequiredSection(c, "area", [&](const ConfigReader& a) { readKind(a, "shape", &Shape::kind, shapeKinds(), s.area); });
  readOptional(c, "min_spacing_m", s.min_spacing_m);
  if (Eigen::Vector2d scale(s.scale_min, s.scale_max); readOptional(c, "scale", scale)) {
    s.scale_min = scale.x();
    s.scale_max = scale.y();
  }
  readOptional(c, "path_clearance_m", s.path_clearance_m);
  readOptional(c, "start_clearance_m", s.start_clearance_m);
  return s;
}

LightingKey readLightingKey(const ConfigReader& c) {
  LightingKey k;
  readRequired(c, "time_s", k.time_s);
  readRequired(c, "sun_elevation_deg", k.sun_elevation_deg);
  readRequired(c, "sun_azimuth_deg", k.sun_azimuth_deg);
  readOptional<kPositive>(c, "exposure", k.exposure);
  return k;
}

void readScenario(const ConfigReader& c, Scenario& sc) {
  readRequired(c, "name", sc.name);
  readRequired(c, "seed", sc.seed);
  c.subtree("description");  // free text for people
  readRequiredSection(c, "bounds", [&](const ConfigReader& b) {
    readRequired(b, "min", sc.bounds_min_map);
    readRequired(b, "max", sc.bounds_max_map);
  });
  readOptional<kPositive>(c, "haze_visibility_m", sc.haze_visibility_m);

  const ConfigReader terrain = c.section("terrain");
  terrain.readChoice("base", sc.base_terrain, terrainNames());
  readOptional(terrain, "variant", sc.base_variant);
  if (readOptional(terrain, "roughness_m", sc.roughness_m) && sc.roughness_m < 0.0) {
    terrain.fail("roughness_m", "must be >= 0");
  }
  for (const ConfigReader& item : terrain.items("features")) sc.features.push_back(readFeature(item));

  for (const ConfigReader& item : c.items("regions")) sc.regions.push_back(readRegion(item));
  for (const ConfigReader& item : c.items("objects")) sc.objects.push_back(readObject(item, true));
  for (const ConfigReader& item : c.items("scatter")) sc.scatter.push_back(readScatter(item));
  readRequiredSection(c, "start", [&](const ConfigReader& s) {
    readRequired(s, "position", sc.start_map);
    readOptional(s, "yaw_deg", sc.start_yaw_deg);
  });
  readRequiredSection(c, "goal", [&](const ConfigReader& g) { readRequired(g, "position", sc.goal_map); });
  if (c.has("trap")) {  // evaluation only: a region the robot should never enter
    const ConfigReader t = c.section("trap");
    Shape trap;
    readKind(t, "shape", &Shape::kind, shapeKinds(), trap);
    sc.trap = trap;
  }
  if (c.has("lighting")) {
    sc.lighting.clear();  // the file's keys replace the default one
    for (const ConfigReader& item : c.items("lighting")) sc.lighting.push_back(readLightingKey(item));
  }
}

}  // namespace

const char* toString(TerrainType type) {
  for (const auto& [name, value] : terrainNames()) {
    if (value == type) return name.c_str();
  }
  return "?";
}

const char* toString(ObjectType type) {
  for (const auto& kind : objectKinds(true)) {
    if (kind.value == type) return kind.name.c_str();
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
  auto reader = ConfigReader::fromString(yaml_text, source_name);
  if (!reader) return reader.error();
  Scenario sc;
  readScenario(*reader, sc);
  if (Status st = reader->finish(); !st.ok()) return st.error();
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
