#pragma once
// Configuration of the geometry core (farsight::geometry_core): the cell grid
// and ray traces of H §II.A, J's voxel density grid, and H eq. 5-8
// confidence. Defaults are the papers' values where they give one.
//
// YAML shape (every key optional; GeometryConfig::read):
//   resolution_m: 0.2          grid_extent_m: 5.5        max_point_range_m: 10
//   pass_through: below_cell_top | infinite_column          pass_margin_m: 0.05
//   above_ground_m: 0.10       range_reference_m: 1.0
//   plane_max_age_s: 2.0       max_plane_tilt_deg: 45
//   slope:      {iterations: 16, max_points: 64, inlier_threshold_m: 0.03, seed: 1}
//   voxel:      {height_m: 0.1, below_ground_m: 1.0, above_ground_m: 2.0, ground_density_threshold: 0.2}
//   confidence: {fov_deg: 63, fov_start_m: 0, peak_range_m: 2}
//   negative_obstacle: {enabled: true, min_depth_m: 0.25, min_step_m: 0.25, step_radius_m: 0.6,
//                       min_points: 8, floor_quantile: 0.5, max_range_m: 4, min_cells: 2}
// Stateless; thread safe.

#include <cstdint>

#include "common/config/config_reader.hpp"
#include "common/core/result.hpp"

namespace farsight::geometry {

// Which ray crossings of a cell count as its pass-throughs (H feature 5,
// density = points / (points + pass-throughs)).
enum class PassThroughRule {
  // A ray counts when it crosses the cell's column more than pass_margin_m
  // below the cell's highest point: it went through the space the cell's
  // contents claim. A ray passing above everything in the cell says nothing
  // about whether the cell can be seen through, and counting it makes a
  // solid 0.5 m box seen over from a 1 m camera as "penetrable" as a bush.
  // The margin keeps rays grazing flat ground within the stereo height noise
  // of its top from counting (on simulator clouds, cells with under 10 cm
  // of height variation have mean density 0.49 without it, 0.81 with the
  // 5 cm default; H's infinite columns give them 0.07). The default.
  // (The top is the whole cell's: a ray skimming a surface that rises away
  // from the camera, where it is lower than at the cell's far side, counts.)
  kBelowCellTop,
  // H's literal definition: cells have infinite height, every crossing counts.
  kInfiniteColumn,
};

// RANSAC plane per cell for H feature 2 (slope).
struct SlopeFitConfig {
  int iterations = 16;               // random 3-point hypotheses per cell
  int max_points = 64;               // cells with more points are subsampled evenly for RANSAC
  double inlier_threshold_m = 0.03;  // |point-plane distance| for inliers
  std::uint32_t seed = 1;            // mixed with the cell index: same cell, same samples
};

// J's voxel density grid. Voxels share the cells' footprint; layers are
// `height_m` thick and centred on the ground plane's height below the control
// point, from below_ground_m under it to above_ground_m over it.
struct VoxelGridConfig {
  double height_m = 0.1;
  double below_ground_m = 1.0;
  double above_ground_m = 2.0;
  // The ground voxel of a column is the lowest whose density exceeds this
  // (J §3 "preset threshold"). Rays grazing flat ground at a few metres pass
  // through the ground voxel of the cells before their end, so flat ground
  // has densities well below 1 there; 0.2 keeps it the ground voxel.
  double ground_density_threshold = 0.2;
};

// H eq. 5-8 confidence of a cell update.
struct ConfidenceConfig {
  double fov_deg = 63.0;      // horizontal field of view of one head (the simulator's heads: ~63 deg)
  double fov_start_m = 0.0;   // p of eq. 8: distance at which the field of view starts [m]
  double peak_range_m = 2.0;  // H's empirically best range; eq. 6 is (1 + |r - peak|)^2
  Status validate() const;
};

// Negative obstacles: ditches and holes. H's and J's features describe each
// cell alone, and the floor of a ditch looks like any flat ground to them
// (on the simulator's open_field, 98 % of the cells seen in a 0.5 m ditch
// were classed low). So the step down into a cell is measured across cells:
// a cell is a negative obstacle when its floor (the median of its points'
// heights above the ground plane) lies at least min_depth_m below the plane
// and at least min_step_m below the floor of some cell within step_radius_m.
// A neighbour's floor counts from ground level at most, so a bush or a rock
// does not make the ground beside it a hole; the plane test keeps a gentle
// dip, all of whose cells are low, from being one.
struct NegativeObstacleConfig {
  bool enabled = true;
  double min_depth_m = 0.25;    // below the ground plane
  double min_step_m = 0.25;     // below a neighbour's floor: 0.25 m in 0.6 m is a 23 deg wall at least
  double step_radius_m = 0.6;   // neighbours: cells whose centres are at most this far
  int min_points = 8;           // a cell with fewer points has no floor
  // Only cells whose centre lies within this horizontal distance of the
  // camera. A disparity pixel at 320x240 moves a point 5 m out by about
  // 0.2 m vertically, so flat ground there reads 0.25 m low in whole
  // cells (farsight-bench-geometry: 80 % of the false cells lay beyond 4 m).
  double max_range_m = 4.0;
  // A flagged cell needs this many flagged cells in its 8-connected group
  // (itself included): a ditch or hole spans cells, a wrong stereo blob
  // (coherent points 0.5-0.9 m "down" in one cell beside a bale) does not.
  int min_cells = 2;
  // Of the cell's point heights. The median, not a low quantile: SGBM
  // smears cells at obstacle edges 4-5 m out down to 0.3-0.5 m below flat
  // ground (their height variation 0.3-0.5 m; the median stays near 0),
  // where a ditch's floor and walls are smooth (farsight-bench-geometry on
  // open_field: with the 10th percentile, 2.8 such cells a frame and none
  // of them in a dip; with the median, NONE).
  double floor_quantile = 0.5;
  Status validate() const;
};

struct GeometryConfig {
  double resolution_m = 0.2;       // cell edge (H: 20 cm x 20 cm, infinite height)
  double grid_extent_m = 5.5;      // cells whose centre lies within this of the control point
  double max_point_range_m = 10.0;  // points farther from the camera are not used at all
  PassThroughRule pass_through = PassThroughRule::kBelowCellTop;
  double pass_margin_m = 0.05;      // kBelowCellTop: how far below the top a ray must pass [m]
  double above_ground_m = 0.10;     // H features 4, 6, 7, 8: points at least this far above the plane
  double range_reference_m = 1.0;   // H features 3, 4: each point counts range / this
  double plane_max_age_s = 2.0;     // a missing plane falls back to the last one if at most this old
  double max_plane_tilt_deg = 45.0;  // a given plane tilted more than this is rejected (counted)
  SlopeFitConfig slope;
  VoxelGridConfig voxel;
  ConfidenceConfig confidence;
  NegativeObstacleConfig negative_obstacle;

  // Errors name the field ("voxel.height_m: must be > 0").
  Status validate() const;
  // Reads the keys above from a section; type and range errors, and
  // validate()'s, are recorded in the reader (ConfigReader::finish reports them).
  void read(const config::ConfigReader& reader);
};

}  // namespace farsight::geometry
