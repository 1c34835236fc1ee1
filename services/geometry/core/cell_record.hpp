#pragma once
// What the geometry core says about one cell of one frame: H's eight
// features, J's five voxel-column features, the raw counts and the H eq. 5-8
// confidence. The feature arrays are in the order of the IDL's
// farsight::msg::dds_::Cell_::features / voxel_features, ready for a
// classifier (common/learn) to consume.
//
// Feature definitions (H §II.A; where H is vague the choice and reason are
// given). "Above ground" = vertical distance to the ground plane
// z - z_plane(x, y) >= GeometryConfig::above_ground_m (H: 10 cm).
//  0 height variation [m]: max z - min z of the cell's points.
//  1 slope [deg]: angle to vertical of the normal of a RANSAC plane through
//    the cell's points, refined by least squares on its inliers. 0 when the
//    cell has fewer than 3 points or they are collinear (no plane).
//  2 point count, range-adjusted: sum over the points of range / range_ref
//    (range = distance from the camera). A pixel's footprint widens in
//    proportion to range, so a fixed-width cell catches 1/range as many
//    points across the line of sight; H compensates this lateral spread
//    only, which leaves the along-the-line-of-sight term (flat ground thins
//    out with range, a facing wall does not) as information.
//  3 points above ground, range-adjusted the same way.
//  4 density: points / (points + pass-throughs), raw counts; see
//    PassThroughRule for which ray crossings count.
//  5 MeanZ [m]: mean vertical distance to the plane of the points above ground; 0 if none.
//  6 StdZ [m]: their standard deviation (population, 1/N as H eq. 3); 0 if none.
//  7 NGP [%]: 100 * points above ground / points (raw counts; H: "percent").
//
// Voxel features (J §3), over the voxels of the cell's column above its
// ground voxel (the lowest voxel whose density hits/passes exceeds
// VoxelGridConfig::ground_density_threshold; if none does, the lowest voxel
// with a hit) that at least one ray passed:
//  0 rho*: the highest density; ties go to the voxel with more passes (better
//    observed), then to the lower one.
//  1 rho**: the next highest by the same order.
//  2 h* [m]: height of rho*'s voxel above the ground voxel; 0 when rho* = 0
//    (nothing above ground was hit, so there is no height to report).
//  3 h** [m]: the same for rho**.
//  4 passes of rho*'s voxel (J: "an indication of its confidence"); when
//    rho* = 0 this is the most passes any voxel above ground got: how well
//    the empty space over the ground was seen.
// All five are 0 for a column with nothing in the voxel range. The grid is
// rebuilt each frame: the features describe what this frame's rays saw.
//
// Negative obstacles (NegativeObstacleConfig) are not a per-cell feature: the
// floor is the cell's own, the step down compares it with its neighbours'.

#include <array>
#include <cstdint>
#include <string_view>

#include <Eigen/Core>

#include "common/grid/cell_index.hpp"

namespace farsight::geometry {

inline constexpr int kCellFeatureCount = 8;
inline constexpr int kVoxelFeatureCount = 5;
using CellFeatures = std::array<float, kCellFeatureCount>;
using VoxelFeatures = std::array<float, kVoxelFeatureCount>;

enum CellFeatureIndex : int {
  kHeightVariation = 0,
  kSlope = 1,
  kPointCount = 2,
  kPointCountAboveGround = 3,
  kDensity = 4,
  kMeanZ = 5,
  kStdZ = 6,
  kNgp = 7,
};

enum VoxelFeatureIndex : int {
  kRhoMax = 0,
  kRhoSecond = 1,
  kHeightRhoMax = 2,
  kHeightRhoSecond = 3,
  kPassesRhoMax = 4,
};

// Short names for tables and data-set columns, in feature order.
inline constexpr std::array<std::string_view, kCellFeatureCount> kCellFeatureNames{
    "height_variation_m", "slope_deg", "point_count_adj", "points_above_ground_adj",
    "density",            "mean_z_m",  "std_z_m",         "ngp_pct"};
inline constexpr std::array<std::string_view, kVoxelFeatureCount> kVoxelFeatureNames{
    "rho_max", "rho_second", "h_rho_max_m", "h_rho_second_m", "passes_rho_max"};

// n . x + d = 0 in odom, |n| = 1, n.z() > 0; d [m].
struct GroundPlane {
  Eigen::Vector3f normal_odom = Eigen::Vector3f::UnitZ();
  float offset_m = 0.0f;

  // Height of the plane below (x, y) [m]; needs normal_odom.z() > 0.
  float heightAt(float x_m, float y_m) const {
    return -(normal_odom.x() * x_m + normal_odom.y() * y_m + offset_m) / normal_odom.z();
  }
  // Vertical (not perpendicular) distance of p above the plane [m], as H's MeanZ.
  float heightAbove(const Eigen::Vector3f& p_odom) const { return p_odom.z() - heightAt(p_odom.x(), p_odom.y()); }
};

struct CellRecord {
  grid::CellIndex cell;  // odom-aligned, GeometryConfig::resolution_m
  CellFeatures features{};
  VoxelFeatures voxel_features{};
  std::uint32_t point_count = 0;  // raw points in the cell
  std::uint32_t pass_count = 0;   // pass-throughs (the rule of GeometryConfig::pass_through)
  float confidence = 0.0f;        // H eq. 5-8, (0, 1]
  // Height of the cell's floor above the ground plane [m] (below: negative);
  // 0 when the cell has too few points to have one.
  float floor_m = 0.0f;
  // How far the floor lies below the floor of the highest cell around it,
  // counted from ground level at most [m]; 0 when no neighbour is higher.
  float step_down_m = 0.0f;
  bool negative_obstacle = false;  // a ditch or hole: lethal whatever the classifier says
};

}  // namespace farsight::geometry
