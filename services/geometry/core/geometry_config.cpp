#include "services/geometry/core/geometry_config.hpp"

#include <cmath>
#include <string>

namespace farsight::geometry {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool nonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

// The dense per-frame window and voxel column sizes these imply must stay small.
constexpr double kMaxCellsAcross = 1000.0;
constexpr double kMaxLayers = 1000.0;

}  // namespace

Status ConfidenceConfig::validate() const {
  if (!(std::isfinite(fov_deg) && fov_deg > 0.0 && fov_deg < 180.0)) {
    return makeError("confidence.fov_deg: must be within (0, 180)");
  }
  if (!nonNegative(fov_start_m)) return makeError("confidence.fov_start_m: must be >= 0");
  if (!positive(peak_range_m)) return makeError("confidence.peak_range_m: must be > 0");
  return okStatus();
}

Status NegativeObstacleConfig::validate() const {
  if (!nonNegative(min_depth_m)) return makeError("negative_obstacle.min_depth_m: must be >= 0");
  if (!positive(min_step_m)) return makeError("negative_obstacle.min_step_m: must be > 0");
  if (!(std::isfinite(step_radius_m) && step_radius_m > 0.0 && step_radius_m <= 5.0)) {
    return makeError("negative_obstacle.step_radius_m: must be within (0, 5]");
  }
  if (min_points < 1) return makeError("negative_obstacle.min_points: must be >= 1");
  if (!positive(max_range_m)) return makeError("negative_obstacle.max_range_m: must be > 0");
  if (min_cells < 1) return makeError("negative_obstacle.min_cells: must be >= 1");
  if (!(std::isfinite(floor_quantile) && floor_quantile >= 0.0 && floor_quantile <= 1.0)) {
    return makeError("negative_obstacle.floor_quantile: must be within [0, 1]");
  }
  return okStatus();
}

Status GeometryConfig::validate() const {
  if (!positive(resolution_m)) return makeError("resolution_m: must be > 0");
  if (!positive(grid_extent_m)) return makeError("grid_extent_m: must be > 0");
  if (grid_extent_m / resolution_m > kMaxCellsAcross / 2.0) {
    return makeError("grid_extent_m: at most " + std::to_string(static_cast<int>(kMaxCellsAcross / 2.0)) +
                     " cells of resolution_m from the control point");
  }
  if (!positive(max_point_range_m)) return makeError("max_point_range_m: must be > 0");
  if (!nonNegative(pass_margin_m)) return makeError("pass_margin_m: must be >= 0");
  if (!nonNegative(above_ground_m)) return makeError("above_ground_m: must be >= 0");
  if (!positive(range_reference_m)) return makeError("range_reference_m: must be > 0");
  if (!nonNegative(plane_max_age_s)) return makeError("plane_max_age_s: must be >= 0");
  if (!(std::isfinite(max_plane_tilt_deg) && max_plane_tilt_deg > 0.0 && max_plane_tilt_deg < 90.0)) {
    return makeError("max_plane_tilt_deg: must be within (0, 90)");
  }
  if (slope.iterations < 1) return makeError("slope.iterations: must be >= 1");
  if (slope.max_points < 3) return makeError("slope.max_points: must be >= 3");
  if (!positive(slope.inlier_threshold_m)) return makeError("slope.inlier_threshold_m: must be > 0");
  if (!positive(voxel.height_m)) return makeError("voxel.height_m: must be > 0");
  if (!nonNegative(voxel.below_ground_m)) return makeError("voxel.below_ground_m: must be >= 0");
  if (!nonNegative(voxel.above_ground_m)) return makeError("voxel.above_ground_m: must be >= 0");
  if ((voxel.below_ground_m + voxel.above_ground_m) / voxel.height_m > kMaxLayers) {
    return makeError("voxel.height_m: at most " + std::to_string(static_cast<int>(kMaxLayers)) +
                     " layers between below_ground_m and above_ground_m");
  }
  if (!(std::isfinite(voxel.ground_density_threshold) && voxel.ground_density_threshold >= 0.0 &&
        voxel.ground_density_threshold < 1.0)) {
    return makeError("voxel.ground_density_threshold: must be within [0, 1)");
  }
  if (Status st = negative_obstacle.validate(); !st) return st;
  return confidence.validate();
}

void GeometryConfig::read(const config::ConfigReader& reader) {
  reader.read("resolution_m", resolution_m);
  reader.read("grid_extent_m", grid_extent_m);
  reader.read("max_point_range_m", max_point_range_m);
  std::string rule = pass_through == PassThroughRule::kBelowCellTop ? "below_cell_top" : "infinite_column";
  reader.read("pass_through", rule);
  if (rule == "below_cell_top") {
    pass_through = PassThroughRule::kBelowCellTop;
  } else if (rule == "infinite_column") {
    pass_through = PassThroughRule::kInfiniteColumn;
  } else {
    reader.fail("pass_through", "must be below_cell_top or infinite_column, got '" + rule + "'");
  }
  reader.read("pass_margin_m", pass_margin_m);
  reader.read("above_ground_m", above_ground_m);
  reader.read("range_reference_m", range_reference_m);
  reader.read("plane_max_age_s", plane_max_age_s);
  reader.read("max_plane_tilt_deg", max_plane_tilt_deg);
  const auto s = reader.section("slope");
  s.read("iterations", slope.iterations);
  s.read("max_points", slope.max_points);
  s.read("inlier_threshold_m", slope.inlier_threshold_m);
  s.read("seed", slope.seed);
  const auto v = reader.section("voxel");
  v.read("height_m", voxel.height_m);
  v.read("below_ground_m", voxel.below_ground_m);
  v.read("above_ground_m", voxel.above_ground_m);
  v.read("ground_density_threshold", voxel.ground_density_threshold);
  const auto c = reader.section("confidence");
  c.read("fov_deg", confidence.fov_deg);
  c.read("fov_start_m", confidence.fov_start_m);
  c.read("peak_range_m", confidence.peak_range_m);
  const auto neg = reader.section("negative_obstacle");
  neg.read("enabled", negative_obstacle.enabled);
  neg.read("min_depth_m", negative_obstacle.min_depth_m);
  neg.read("min_step_m", negative_obstacle.min_step_m);
  neg.read("step_radius_m", negative_obstacle.step_radius_m);
  neg.read("min_points", negative_obstacle.min_points);
  neg.read("floor_quantile", negative_obstacle.floor_quantile);
  neg.read("max_range_m", negative_obstacle.max_range_m);
  neg.read("min_cells", negative_obstacle.min_cells);
  if (Status st = validate(); !st) {
    // validate() names the field by its path below this section.
    const std::string& message = st.error().message;
    const auto colon = message.find(':');
    reader.fail(message.substr(0, colon), message.substr(colon + 2));
  }
}

}  // namespace farsight::geometry
