#pragma once
// The far-field oracle: what a perfect camera-based appearance layer would
// send the map, for the closed loop's upper bound (`farsight sim-test
// --layers oracle`, standing in for farsight-appearance). Every stride-th
// pixel of a head is cast into the world at the true pose (pixelTruth's
// truthAlongRay); the first surface it meets within max_range_m, ground or
// a solid, gives its cell the world's truth cost there (objects lethal).
// What the camera cannot see (behind a bush, beyond a crest, the sky) gets
// no cell, as for a real learner; a perfect classifier with perfect range
// sees nothing more. Each hit is placed with the robot's pose *estimate*,
// as the live service places its pixels, so the oracle differs from the
// service only in what it knows, not in where the map puts it.
//
// The speed-up the oracle gives over `--layers stereo` is the most any
// far-field learner can give on that course with this planner; the truth
// route (truth_route.hpp) bounds it further by the world itself, unseen.
// Stateless; thread safe.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "common/convert/cost_grid.hpp"
#include "services/sim/core/camera.hpp"
#include "services/sim/core/world.hpp"

namespace farsight::cli {

struct FarFieldOracleConfig {
  int stride = 1;             // every stride-th pixel in u and v
  double max_range_m = 40.0;  // horizontal distance from the camera (the appearance service's max_range_m)
  double cell_size_m = 0.2;   // the appearance grid's resolution
  // A stereo-like range error, to ask how much of it the far field
  // tolerates: each hit moves along its ray to the depth a disparity error
  // drawn from N(0, disparity_noise_px) gives (z' = fB / (fB / z + e), the
  // head's f and baseline; a disparity at or below zero drops the hit).
  // Independent per pixel, seeded by noise_seed; real SGBM errors are
  // correlated along edges. 0: exact range.
  double disparity_noise_px = 0.0;
  std::uint64_t noise_seed = 0;
  // Which hits become cells, to ask what part of the far field the planner
  // uses: everything, only solids (obstacle faces), or only the ground.
  enum class Surfaces { kAll, kObstacles, kGround };
  Surfaces surfaces = Surfaces::kAll;
};

// The cells one head sees from T_map_base_truth, placed by
// T_map_base_estimate, sorted by (iy, ix): the highest truth cost of the
// hits in each cell, flagged lethal where it is 255 (solids, lethal ground),
// as the live service flags its cells.
std::vector<convert::GridCell> farFieldOracleCells(const sim::World& world, const sim::CameraModel& head,
                                                   const Eigen::Isometry3d& T_map_base_truth,
                                                   const Eigen::Isometry3d& T_map_base_estimate,
                                                   const FarFieldOracleConfig& config);

}  // namespace farsight::cli
