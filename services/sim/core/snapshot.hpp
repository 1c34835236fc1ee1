#pragma once
// Snapshot images of a scenario for humans: what the left head sees at the
// start pose and the top-down ground-truth cost map.

#include <string>
#include <vector>

#include <Eigen/Core>

#include <opencv2/core.hpp>

#include "common/core/result.hpp"
#include "services/sim/core/scenario.hpp"
#include "services/sim/core/world.hpp"

namespace farsight::sim {

// Writes <out_dir>/<name>_left.png (left camera of head 0 at the start pose,
// 640x480) and <out_dir>/<name>_ground_truth.png (cost map over the whole
// scenario: lethal black, high orange, intermediate yellow, low green / tan
// (soil) / grey (gravel); start in blue with heading, goal in magenta), with
// `route` (map-frame points, e.g. a planned path) drawn on it in white when
// given. out_dir must exist. Errors name the file that could not be written.
Status writeSnapshot(const Scenario& scenario, const std::string& out_dir,
                     const std::vector<Eigen::Vector2d>& route = {});

// The coloured top-down map (BGR, north = +y up), scaled to ~px_per_m, with
// `route` in white and `driven` (e.g. the path a robot drove) in cyan.
cv::Mat renderGroundTruthMap(const World& world, double resolution_m, int px_per_cell,
                             const std::vector<Eigen::Vector2d>& route = {},
                             const std::vector<Eigen::Vector2d>& driven = {});

// renderGroundTruthMap at the resolution and scale writeSnapshot uses, written to path.
Status writeGroundTruthMap(const World& world, const std::string& path, const std::vector<Eigen::Vector2d>& route,
                           const std::vector<Eigen::Vector2d>& driven = {});

}  // namespace farsight::sim
