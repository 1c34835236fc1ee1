#pragma once
// Geometry of N's distance-normalised pyramid (Hadsell et al. §IV-B): the
// ground plane fixes a roll (horizon levelling) and, for each of the
// geometrically spaced distances D_k = D_0 * ratio^k, a footline: the image
// of the ground points at forward distance D_k. Because those points all
// have the same camera depth Z_k, a footline is a straight line parallel to
// the horizon (N computes it from the plane in disparity space; depth is the
// same thing), and a sub-image cropped around it and scaled by Z_k shows a
// ground object at the same size whatever its distance.
//
// Coordinates: image pixels (u, v) = (column, row), centres at integers.
// Levelled coordinates (u', v') are the image rotated about the principal
// point so that the horizon is horizontal: p = c + u' t + v' m, with t the
// unit direction of the footlines (pointing right) and m the unit normal
// pointing down the image. A footline is a constant v'.
// Distance D: forward distance on the ground plane from the camera's foot
// point, along the optical axis projected on the plane [m].
// Pure functions and plain data; thread safe.
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"
#include "services/appearance/core/appearance_learner.hpp"

namespace farsight::appearance::pyramid {

struct PyramidConfig {
  // D_0, the distance of the first footline [m]. 1.25 m puts the 36th at 71 m,
  // past the 40-70 m evaluation band; the first is under the sim camera's
  // lowest row (1.2 m).
  double min_distance_m = 1.25;
  int scale_count = 36;               // N §IV-B: 36 scales ...
  double scale_ratio = 1.122462048309373;  // ... 2^(1/6) apart
  int band_rows = 20;                 // N §IV-B: each band subsampled to 20 px high
  // World height a band spans at its footline depth [m]: a crop of
  // f * band_height_m / Z_k image rows becomes band_rows band rows.
  double band_height_m = 1.5;
  // Band row the footline runs through (N: bands are centred on it).
  int footline_row = 10;
  // Resolution equalisation: nearer bands are low-pass filtered to the detail
  // an image pixel carries at this distance, so near windows (where labels
  // are) look as sharp as far ones (where predictions are). 0 = off (N has
  // no such step; 40 m lowers the offline RBF error but not the online one,
  // see README). [m]
  double detail_distance_m = 0.0;
  // Exposure / colour-cast normalisation: each channel is scaled so its mean
  // over the pixels below the horizon becomes this (8-bit counts); features
  // then follow lighting changes less. 0 = off.
  double ground_mean_target = 0.0;
  Status validate() const;  // errors name the field: "pyramid.band_rows: must be >= 4"
};

// The levelling and footline maths for one camera and ground plane.
class PyramidGeometry {
 public:
  // Errors: invalid or non-finite plane, |normal| not ~1, camera not above
  // the plane (offset_m <= 0), camera looking along the normal (no horizon
  // direction), bad intrinsics.
  static Result<PyramidGeometry> create(const PinholeCamera& camera, const CameraGroundPlane& ground);

  // Camera depth Z [m] of the ground points at forward distance D [m].
  double depthOfDistance(double distance_m) const;
  // Forward distance [m] of the ground points at camera depth Z [m].
  double distanceOfDepth(double depth_m) const;
  // Levelled row v' of the footline at distance D [px].
  double footlineLevelledRow(double distance_m) const;
  // Levelled row of the horizon (D -> infinity) [px].
  double horizonLevelledRow() const;
  // Forward ground distance seen at levelled row v'; false above the horizon.
  bool distanceAtLevelledRow(double v_levelled, double& distance_m) const;

  // Image <-> levelled coordinates.
  Eigen::Vector2d toLevelled(const Eigen::Vector2d& pixel) const;
  Eigen::Vector2d toImage(const Eigen::Vector2d& levelled) const;
  // Image row of the footline at distance D in image column u (the line is
  // straight but tilted by the roll); NaN if the line is vertical.
  double footlineRowAtColumn(double distance_m, double u) const;

  // Ground point [m, camera frame] seen through pixel (u, v); false at or
  // above the horizon.
  bool groundPointOfPixel(const Eigen::Vector2d& pixel, Eigen::Vector3d& point_camera) const;

  // Roll of the horizon in the image [rad]: angle of the footline direction
  // t from the image u axis (positive = clockwise on screen, v down).
  double rollRad() const { return std::atan2(t_.y(), t_.x()); }
  const Eigen::Vector2d& footlineDirection() const { return t_; }
  const Eigen::Vector2d& downNormal() const { return m_; }
  const PinholeCamera& camera() const { return camera_; }
  // Geometric mean focal length used for isotropic band scaling [px].
  double focalPx() const { return f_; }
  // Levelled u' range covered by the image corners [px].
  double levelledUMin() const { return u_min_; }
  double levelledUMax() const { return u_max_; }

 private:
  PyramidGeometry() = default;
  PinholeCamera camera_;
  Eigen::Vector3d n_ = Eigen::Vector3d::Zero();
  double d0_ = 0.0;        // camera height above the plane [m]
  double g_norm_ = 0.0;    // |(n_x / fx, n_y / fy)| [1/px]
  double cos_tilt_ = 1.0;  // sqrt(1 - n_z^2)
  double f_ = 1.0;
  Eigen::Vector2d c_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d t_ = Eigen::Vector2d::UnitX();
  Eigen::Vector2d m_ = Eigen::Vector2d::UnitY();
  double u_min_ = 0.0, u_max_ = 0.0;
};

// One band of the pyramid: a band_rows x width sub-image whose pixel (bx, by)
// samples image point A * (bx, by, 1) (affine map, pixel centres).
struct BandGeometry {
  int index = 0;            // scale k
  double distance_m = 0.0;  // D_k
  double depth_m = 0.0;     // Z_k
  double scale = 1.0;       // band px per image px
  double footline_v_levelled = 0.0;
  int width = 0;            // band columns
  double pad_cols = 0.0;    // band columns left of the image's levelled edge
  double u_min_levelled = 0.0;
  Eigen::Matrix<double, 2, 3> band_to_image = Eigen::Matrix<double, 2, 3>::Zero();
  Eigen::Vector2d imagePoint(double bx, double by) const { return band_to_image * Eigen::Vector3d(bx, by, 1.0); }
  // Band column (pixel-centre coordinate) of levelled coordinate u'.
  double bandColumn(double u_levelled) const { return (u_levelled - u_min_levelled) * scale + pad_cols - 0.5; }
};

// The bands whose footline crosses the image (at least one column of the
// footline inside it), in order of increasing distance. Each covers the
// image's levelled width plus pad_cols band columns either side, so windows
// pad_cols wide of centre reach the image edges. Bands wider than
// max_band_width are skipped (a camera looking nearly along the horizon);
// max_band_width <= 0 means no limit.
std::vector<BandGeometry> layoutBands(const PyramidGeometry& geometry, const PyramidConfig& config,
                                      double pad_cols = 0.0, int max_band_width = 8192);

}  // namespace farsight::appearance::pyramid
