#pragma once
// Confidence of a stereo-grid cell update (H §II.C, eq. 5-8): highest at
// H's best stereo range (2 m) on the centre line of the head's field of
// view, falling with the square of the range error and exponentially with
// the lateral offset relative to the field's width at that range. The map
// service overwrites a cell when an update's confidence is at least the
// stored one. Stateless; thread safe.

#include <Eigen/Geometry>

#include "services/geometry/core/geometry_config.hpp"

namespace farsight::geometry {

// H eq. 5: Confidence(x, r) = G(F(r), x) / U(r), with
//   eq. 6  U(r) = (1 + |r - peak|)^2   (H: (3 - r)^2 for r <= 2, (r - 1)^2 above)
//   eq. 7  G(a, b) = exp(-b^2 / a^2)
//   eq. 8  F(r) = 2 (r - p) tan(fov / 2), the field's width at range r.
// lateral_m: offset x from the centre line; forward_m: distance along it
// (the r of eq. 8, so F is the true width there); range_m: the r of eq. 6.
// In (0, 1], exactly 1 at range = peak on the centre line; 0 where the field
// has not started (forward_m <= p) or for non-finite input.
double stereoConfidence(double lateral_m, double forward_m, double range_m, const ConfidenceConfig& config);

// The confidence of an update to the cell centred at cell_center_odom [m]
// seen by a camera at T_odom_camera (optical frame: z forward). Cells have
// infinite height, so everything is measured in the horizontal plane: the
// centre line is the optical axis projected onto it, range_m the horizontal
// distance from the camera. A camera looking straight down has no centre
// line; the lateral term is then left out (G = 1).
double cellConfidence(const Eigen::Vector2d& cell_center_odom, const Eigen::Isometry3f& T_odom_camera,
                      const ConfidenceConfig& config);

}  // namespace farsight::geometry
