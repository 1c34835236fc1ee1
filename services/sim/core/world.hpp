#pragma once
// World: the simulated terrain and obstacles built from a Scenario, with
// closed-form ground truth (class, H cost, slip curve, height) for any map
// point, ray casting for the renderer and solid-point tests for collisions.
//
// Geometry: the ground is a height field sampled from the scenario's closed-form
// terms on a regular grid (WorldConfig::grid_resolution_m) and bilinearly
// interpolated; that interpolant *is* the ground truth, so the robot, the
// renderer and the evaluation see the same surface. Obstacles are analytic
// primitives (ellipsoids, cylinders, boxes) in a uniform 2-D hash grid.
// All queries are const and thread safe once built.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "common/core/result.hpp"
#include "common/grid/cost.hpp"
#include "services/sim/core/noise.hpp"
#include "services/sim/core/scenario.hpp"

namespace farsight::sim {

// Cost scale of H §II (25 low, 100 intermediate, 150 high, 255 lethal).
using grid::kCostLow;
using grid::kCostIntermediate;
using grid::kCostHigh;
using grid::kCostLethal;

// What occupies a map point. The first six mirror TerrainType.
enum class SemanticClass : std::uint8_t {
  Gravel = 0, Soil, Grass, Sand, Mud, TallGrass,
  Rock, HayBale, TreeTrunk, Canopy, Bush, Fence, Sky
};
const char* toString(SemanticClass cls);

// Longitudinal slip versus slope along the direction of travel (J §5):
//   slip(θ) = base + (max − base)·(1 − exp(−(θ/scale)²))  for θ ≥ 0 (uphill)
//   slip(θ) = base·(1 + θ/scale)                            for θ < 0, floored at -0.1 (downhill)
// with θ in degrees; slip = (commanded − actual) / commanded.
struct SlipCurve {
  double base = 0.05;
  double max = 0.8;
  double scale_deg = 15.0;
  double slip(double slope_deg) const;
};
SlipCurve slipCurveFor(TerrainType type);

struct GroundTruth {
  SemanticClass cls = SemanticClass::Grass;
  TerrainType terrain = TerrainType::Grass;  // the ground under any obstacle
  int variant = 0;
  std::uint8_t cost = kCostLow;              // H scale
  // What shape alone says, the truth a geometry classifier is trained on:
  // solids lethal, slope classes, tall grass intermediate (it yields); terrain
  // types that only look or slip different (sand, mud) stay low here.
  std::uint8_t geometric_cost = kCostLow;
  double height_m = 0.0;                     // ground height (under grass and objects)
  double slope_deg = 0.0;                    // ground slope magnitude
  SlipCurve slip;
  double drag = 0.0;                         // tall grass speed loss fraction
};

// An analytic solid in the map frame. Local frame: cylinders run along local z.
struct Primitive {
  enum class Shape : std::uint8_t { Ellipsoid, Cylinder, Box };
  Shape shape = Shape::Ellipsoid;
  SemanticClass cls = SemanticClass::Rock;
  bool solid = true;  // collides with the robot (canopies do not)
  int object_id = 0;  // index of the object it belongs to
  int variant = 0;
  Eigen::Vector3d center_map = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_map_local = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_m = Eigen::Vector3d::Ones();  // radii / (r, r, half length) / half extents
  Eigen::Vector2d aabb_min_map = Eigen::Vector2d::Zero();
  Eigen::Vector2d aabb_max_map = Eigen::Vector2d::Zero();
  double z_max_m = 0.0;
  double bound_radius_m = 0.0;  // bounding sphere about center_map (cheap rejection)

  // Nearest intersection with t in (t_min, t_max) of the ray o + t d (d unit);
  // sets t and the outward unit normal in the map frame. Requires
  // updateBounds() after the geometry fields were set.
  bool intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max, double& t,
                 Eigen::Vector3d& normal_map) const;
  bool contains(const Eigen::Vector3d& p_map) const;
  void updateBounds();
};

struct RayHit {
  enum class Kind : std::uint8_t { Sky, Terrain, Object };
  Kind kind = Kind::Sky;
  double t = 0.0;  // range along the unit ray [m]
  Eigen::Vector3d point_map = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_map = Eigen::Vector3d::UnitZ();
  int primitive = -1;
};

// A rasterised ground-truth cost map (row r, column c covers the cell with
// lower-left corner origin_map + (c, r) * resolution_m; row 0 is min y).
struct CostGrid {
  Eigen::Vector2d origin_map = Eigen::Vector2d::Zero();
  double resolution_m = 0.2;
  cv::Mat cost;  // CV_8UC1, H scale
  cv::Mat cls;   // CV_8UC1, SemanticClass
};

struct WorldConfig {
  double grid_resolution_m = 0.1;  // height / class raster spacing
  double hash_cell_m = 2.0;        // obstacle hash grid cell size
  double max_range_m = 400.0;      // ray cast limit
  double slope_intermediate_deg = 12.0;  // ground-truth slope costs
  double slope_high_deg = 20.0;
  double slope_lethal_deg = 30.0;
  double obstacle_clearance_m = 0.08;  // solids lower than this above ground are driven over
  double robot_height_m = 1.5;         // solids above this are not obstacles (canopies)
  Status validate() const;
};

class World {
 public:
  static Result<std::shared_ptr<const World>> build(const Scenario& scenario, const WorldConfig& config = {});

  const Scenario& scenario() const { return scenario_; }
  const WorldConfig& config() const { return config_; }

  // Ground height [m] (bilinear in the raster; outside bounds the edge value).
  double groundHeight(double x, double y) const { return bilinear(ground_, x, y); }
  // Visible top surface: ground plus tall-grass canopy.
  double surfaceHeight(double x, double y) const { return bilinear(surface_, x, y); }
  // d(ground)/dx, d(ground)/dy.
  Eigen::Vector2d groundGradient(double x, double y) const;
  Eigen::Vector2d surfaceGradient(double x, double y) const;
  // Region painted at the nearest raster node (-1 = base terrain). Inline:
  // the tall-grass blade walk asks it per blade cell.
  int regionAt(double x, double y) const {
    // Nearest node; coordinates below the bounds clamp to node 0.
    const int i = std::clamp(static_cast<int>((x - min_x_) * inv_res_ + 0.5), 0, nx_ - 1);
    const int j = std::clamp(static_cast<int>((y - min_y_) * inv_res_ + 0.5), 0, ny_ - 1);
    return region_[static_cast<std::size_t>(j) * nx_ + i];
  }
  TerrainType terrainAt(double x, double y) const {
    const int r = regionAt(x, y);
    return r < 0 ? scenario_.base_terrain : scenario_.regions[static_cast<std::size_t>(r)].terrain;
  }
  int variantAt(double x, double y) const {
    const int r = regionAt(x, y);
    return r < 0 ? scenario_.base_variant : scenario_.regions[static_cast<std::size_t>(r)].variant;
  }

  // Full ground truth at a map point, including obstacles standing on it.
  GroundTruth groundTruth(double x, double y) const;
  // Cost grid centred on center_map, extent_m wide (square), cells of
  // resolution_m; each cell takes the max over 3x3 sub-samples so thin
  // trunks and fence posts are not missed.
  CostGrid groundTruthCostGrid(const Eigen::Vector2d& center_map, double extent_m, double resolution_m) const;

  // First hit of the ray o + t d (d unit) with terrain or any primitive.
  RayHit castRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const;
  // True if any primitive blocks o + t d for t in (t_min, t_max) (shadows).
  bool occluded(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max) const;
  // Index of a solid primitive containing p, or -1.
  int solidAt(const Eigen::Vector3d& p_map) const;
  // Solid primitives whose footprint comes within radius_m of c (appended).
  void solidsNear(const Eigen::Vector2d& c_map, double radius_m, std::vector<int>& out) const;

  const std::vector<Primitive>& primitives() const { return primitives_; }
  const std::vector<ObjectSpec>& objects() const { return objects_; }  // scenario + scattered
  const NoiseTable& noise(int i) const { return noise_[static_cast<std::size_t>(i)]; }
  double maxSurfaceHeight() const { return max_surface_m_; }
  double maxObjectTop() const { return max_object_top_m_; }

 private:
  World(const Scenario& scenario, const WorldConfig& config);
  // World::build's steps, in order (world_build.cpp).
  void buildRasters();
  void allocateRasters();  // sizes the rasters to the bounds
  void rasterGround();     // ground_ from the closed-form terms
  // Paints region_ and returns the signed distance [m] (<= 0) into the
  // painted region at each node, which tapers the tall-grass canopy.
  std::vector<float> paintRegions();
  void rasterSurface(const std::vector<float>& region_sd);  // surface_ = ground_ + canopy
  void buildMaxLevels();                                    // levels_ over surface_
  double meanBorderGround() const;                          // far_height_m_
  void placeScatter();
  void buildPrimitives();
  void buildHash();
  double closedFormGround(double x, double y) const;
  double bilinear(const std::vector<float>& grid, double x, double y) const {
    const double fx = std::clamp((x - min_x_) * inv_res_, 0.0, max_fx_);
    const double fy = std::clamp((y - min_y_) * inv_res_, 0.0, max_fy_);
    const int i = std::min(static_cast<int>(fx), nx_ - 2);
    const int j = std::min(static_cast<int>(fy), ny_ - 2);
    const double tx = fx - i;
    const double ty = fy - j;
    const float* r0 = &grid[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i)];
    const float* r1 = r0 + nx_;
    const double a = r0[0] + (r0[1] - r0[0]) * tx;
    const double b = r1[0] + (r1[1] - r1[0]) * tx;
    return a + (b - a) * ty;
  }
  bool marchTerrain(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, double& t_hit) const;
  // The terrain hit of the ray: the march against the visible surface, and
  // through tall grass, whose canopy is a field of blades the ray may pass
  // between (H: vegetation stereo partly sees through). n_map: the normal.
  bool terrainHit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, double& t_hit,
                  Eigen::Vector3d& n_map) const;
  // Top of the blade in blade cell (i, j) of a tall-grass region, or nullopt
  // where that cell holds none.
  std::optional<double> bladeTop(std::int64_t i, std::int64_t j) const;
  bool inCanopy(const Eigen::Vector3d& p_map) const;
  template <typename Fn>
  void traverseHash(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, Fn&& visit) const;
  // The one candidate culling of castRay and occluded: calls visit(item) for
  // each primitive in hash cell c that the ray o + t d, crossing the cell for
  // t in [t_enter, t_exit], may hit with t in [t_lo, t_hi] (z band, then
  // bounding sphere). t_hi is read anew per item (castRay passes its nearest
  // hit so far). Returns true as soon as visit does.
  template <typename Fn>
  bool forEachCandidate(std::size_t c, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_enter,
                        double t_exit, double t_lo, const double& t_hi, Fn&& visit) const;
  std::uint8_t slopeCost(double slope_deg) const;

  Scenario scenario_;
  WorldConfig config_;
  std::vector<NoiseTable> noise_;
  int nx_ = 0, ny_ = 0;  // raster nodes
  double min_x_ = 0.0, min_y_ = 0.0, inv_res_ = 1.0, max_fx_ = 0.0, max_fy_ = 0.0;
  // Max-height pyramid over surface_: level k has cells of
  // kCoarseNodes * 8^k raster cells (borders included). A ray above a cell's
  // max skips the cell in one jump; the largest such cell is used.
  static constexpr int kCoarseNodes = 16;
  struct MaxLevel {
    int cell_nodes = 0;
    int nx = 0, ny = 0;
    double cell_m = 0.0;
    double inv_cell_m = 0.0;
    std::vector<float> max;
  };
  std::vector<MaxLevel> levels_;
  // Max surface height of the level-lv cell the ray o + t d is in just after
  // t; t_cell: where the ray leaves that cell (at most t_out). inv_dx, inv_dy:
  // 1 / d.x(), 1 / d.y(), or 0 where the ray runs along the other axis.
  double pyramidCellMax(const MaxLevel& lv, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t, double t_out,
                        double inv_dx, double inv_dy, double& t_cell) const;
  double far_height_m_ = 0.0;  // ground plane assumed beyond the bounds
  std::vector<float> ground_;
  std::vector<float> surface_;
  std::vector<std::int16_t> region_;
  double max_surface_m_ = 0.0;
  double min_surface_m_ = 0.0;
  double max_object_top_m_ = 0.0;
  std::vector<ObjectSpec> objects_;
  std::vector<Primitive> primitives_;
  int hx_ = 0, hy_ = 0;                 // hash cells
  std::vector<std::uint32_t> cell_start_;  // CSR over hash cells
  std::vector<std::uint32_t> cell_items_;
  // Bounding spheres parallel to cell_items_, so the per-ray rejection test
  // reads 20 contiguous bytes instead of a whole Primitive.
  struct ItemBound {
    float cx, cy, cz, r, z_min, z_max;
  };
  std::vector<ItemBound> cell_bounds_;
  // Two-level walk: super cells of kSuperCells x kSuperCells hash cells with
  // the max top of their primitives; empty or overflown super cells are
  // skipped whole (most of an open field is empty).
  static constexpr int kSuperCells = 8;
  int sx_ = 0, sy_ = 0;
  std::vector<float> super_top_;
};

}  // namespace farsight::sim
