#include "services/appearance/core/pyramid/pyramid_geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace farsight::appearance::pyramid {

Status PyramidConfig::validate() const {
  if (!(min_distance_m > 0.0) || !std::isfinite(min_distance_m)) {
    return makeError("pyramid.min_distance_m: must be > 0");
  }
  if (scale_count < 1 || scale_count > 256) return makeError("pyramid.scale_count: must be within 1..256");
  if (!(scale_ratio > 1.0) || !(scale_ratio < 4.0)) return makeError("pyramid.scale_ratio: must be within (1, 4)");
  if (band_rows < 4 || band_rows > 256) return makeError("pyramid.band_rows: must be within 4..256");
  if (!(band_height_m > 0.0) || !std::isfinite(band_height_m)) {
    return makeError("pyramid.band_height_m: must be > 0");
  }
  if (!(detail_distance_m >= 0.0) || !std::isfinite(detail_distance_m)) {
    return makeError("pyramid.detail_distance_m: must be >= 0");
  }
  if (!(ground_mean_target >= 0.0 && ground_mean_target <= 255.0)) {
    return makeError("pyramid.ground_mean_target: must be within 0..255");
  }
  if (footline_row < 0 || footline_row >= band_rows) {
    return makeError("pyramid.footline_row: must be within 0..band_rows-1");
  }
  return okStatus();
}

Result<PyramidGeometry> PyramidGeometry::create(const PinholeCamera& camera, const CameraGroundPlane& ground) {
  if (!(camera.fx > 0.0) || !(camera.fy > 0.0) || !std::isfinite(camera.fx) || !std::isfinite(camera.fy) ||
      !std::isfinite(camera.cx) || !std::isfinite(camera.cy) || camera.width <= 0 || camera.height <= 0) {
    return makeError("camera: needs fx, fy > 0, finite cx, cy and a positive size");
  }
  if (!ground.valid) return makeError("ground plane: not valid");
  if (!ground.normal.allFinite() || !std::isfinite(ground.offset_m)) return makeError("ground plane: not finite");
  const double norm = ground.normal.norm();
  if (std::abs(norm - 1.0) > 1e-3) return makeError("ground plane: normal is not a unit vector");
  if (!(ground.offset_m > 0.0)) return makeError("ground plane: camera is not above the plane (offset_m <= 0)");

  PyramidGeometry g;
  g.camera_ = camera;
  g.n_ = ground.normal / norm;
  g.d0_ = ground.offset_m;
  const Eigen::Vector2d grad(g.n_.x() / camera.fx, g.n_.y() / camera.fy);
  g.g_norm_ = grad.norm();
  const double nz = g.n_.z();
  g.cos_tilt_ = std::sqrt(std::max(0.0, 1.0 - nz * nz));
  // A horizon direction needs the normal to lean out of the optical axis; a
  // camera within ~6 deg of looking straight down (or up) has none.
  if (g.g_norm_ * std::min(camera.fx, camera.fy) < 0.1 || g.cos_tilt_ < 0.1) {
    return makeError("ground plane: camera looks along the plane normal (no horizon)");
  }
  // t: footline direction (perpendicular to the image gradient of the plane
  // depth), pointing right; m: down the image, away from the horizon.
  g.m_ = -grad / g.g_norm_;
  g.t_ = Eigen::Vector2d(g.m_.y(), -g.m_.x());
  if (g.t_.x() < 0.0) {
    // Only possible for a camera rolled past 90 deg; keep t right-handed with m.
    g.t_ = -g.t_;
    g.m_ = -g.m_;
  }
  g.f_ = std::sqrt(camera.fx * camera.fy);
  g.c_ = Eigen::Vector2d(camera.cx, camera.cy);
  const std::array<Eigen::Vector2d, 4> corners{
      Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(camera.width - 0.5, -0.5),
      Eigen::Vector2d(-0.5, camera.height - 0.5), Eigen::Vector2d(camera.width - 0.5, camera.height - 0.5)};
  g.u_min_ = std::numeric_limits<double>::infinity();
  g.u_max_ = -std::numeric_limits<double>::infinity();
  for (const auto& p : corners) {
    const double u = g.t_.dot(p - g.c_);
    g.u_min_ = std::min(g.u_min_, u);
    g.u_max_ = std::max(g.u_max_, u);
  }
  return g;
}

// On the plane n.X + d0 = 0, with f the forward unit vector in the plane:
// Z = e_z . X = D * sqrt(1 - n_z^2) - d0 * n_z (the component of X along n is -d0).
double PyramidGeometry::depthOfDistance(double distance_m) const { return distance_m * cos_tilt_ - d0_ * n_.z(); }
double PyramidGeometry::distanceOfDepth(double depth_m) const { return (depth_m + d0_ * n_.z()) / cos_tilt_; }

// Ground pixels at depth Z satisfy n_x (u-cx)/fx + n_y (v-cy)/fy = -(n_z + d0/Z),
// i.e. grad . (p - c) = -(n_z + d0/Z); with m = -grad/|grad|, v' = m . (p - c).
double PyramidGeometry::footlineLevelledRow(double distance_m) const {
  return (n_.z() + d0_ / depthOfDistance(distance_m)) / g_norm_;
}
double PyramidGeometry::horizonLevelledRow() const { return n_.z() / g_norm_; }

bool PyramidGeometry::distanceAtLevelledRow(double v_levelled, double& distance_m) const {
  const double denom = v_levelled * g_norm_ - n_.z();
  if (!(denom > 0.0)) return false;
  distance_m = distanceOfDepth(d0_ / denom);
  return distance_m > 0.0 && std::isfinite(distance_m);
}

Eigen::Vector2d PyramidGeometry::toLevelled(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d d = pixel - c_;
  return {t_.dot(d), m_.dot(d)};
}
Eigen::Vector2d PyramidGeometry::toImage(const Eigen::Vector2d& levelled) const {
  return c_ + levelled.x() * t_ + levelled.y() * m_;
}

double PyramidGeometry::footlineRowAtColumn(double distance_m, double u) const {
  if (std::abs(t_.x()) < 1e-9) return std::numeric_limits<double>::quiet_NaN();
  const double v_l = footlineLevelledRow(distance_m);
  const double u_l = (u - c_.x() - v_l * m_.x()) / t_.x();
  return c_.y() + u_l * t_.y() + v_l * m_.y();
}

bool PyramidGeometry::groundPointOfPixel(const Eigen::Vector2d& pixel, Eigen::Vector3d& point_camera) const {
  const Eigen::Vector3d ray = camera_.ray(pixel.x(), pixel.y());
  const double denom = n_.dot(ray);
  if (!(denom < -1e-12)) return false;
  point_camera = ray * (-d0_ / denom);
  return true;
}

std::vector<BandGeometry> layoutBands(const PyramidGeometry& geometry, const PyramidConfig& config,
                                      double pad_cols, int max_band_width) {
  std::vector<BandGeometry> bands;
  const PinholeCamera& cam = geometry.camera();
  // Levelled rows of the image corners bound the footlines that cross it.
  double v_min = std::numeric_limits<double>::infinity();
  double v_max = -v_min;
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(cam.width - 0.5, -0.5),
                                   Eigen::Vector2d(-0.5, cam.height - 0.5),
                                   Eigen::Vector2d(cam.width - 0.5, cam.height - 0.5)}) {
    const double v = geometry.toLevelled(p).y();
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
  }
  const double u_min = geometry.levelledUMin();
  const double u_span = geometry.levelledUMax() - u_min;
  const Eigen::Vector2d& t = geometry.footlineDirection();
  const Eigen::Vector2d& m = geometry.downNormal();
  const Eigen::Vector2d c(cam.cx, cam.cy);
  double distance = config.min_distance_m;
  for (int k = 0; k < config.scale_count; ++k, distance *= config.scale_ratio) {
    const double v_l = geometry.footlineLevelledRow(distance);
    if (!(v_l >= v_min && v_l <= v_max)) continue;
    BandGeometry band;
    band.index = k;
    band.distance_m = distance;
    band.depth_m = geometry.depthOfDistance(distance);
    // N §IV-B: the crop of f * H / Z rows around the footline becomes band_rows rows.
    band.scale = config.band_rows * band.depth_m / (geometry.focalPx() * config.band_height_m);
    band.footline_v_levelled = v_l;
    const double width = std::ceil(u_span * band.scale + 2.0 * pad_cols);
    if (max_band_width > 0 && width > max_band_width) continue;
    band.width = std::max(1, static_cast<int>(width));
    band.pad_cols = pad_cols;
    band.u_min_levelled = u_min;
    const double inv = 1.0 / band.scale;
    band.band_to_image.col(0) = t * inv;
    band.band_to_image.col(1) = m * inv;
    band.band_to_image.col(2) = c + (u_min + (0.5 - pad_cols) * inv) * t + (v_l - config.footline_row * inv) * m;
    bands.push_back(band);
  }
  return bands;
}

}  // namespace farsight::appearance::pyramid
