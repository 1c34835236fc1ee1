#include "services/sim/core/camera.hpp"

#include <cmath>

namespace farsight::sim {

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}

bool CameraModel::project(const Eigen::Vector3d& p_camera, Eigen::Vector2d& uv) const {
  if (p_camera.z() <= 1e-9) return false;
  uv = Eigen::Vector2d(fx * p_camera.x() / p_camera.z() + cx, fy * p_camera.y() / p_camera.z() + cy);
  return true;
}

Eigen::Vector3d CameraModel::pixelRay(double u, double v) const {
  return Eigen::Vector3d((u - cx) / fx, (v - cy) / fy, 1.0).normalized();
}

double CameraModel::horizontalFovDeg() const { return 2.0 * std::atan(0.5 * width / fx) / kDegToRad; }

Status CameraRigConfig::validate() const {
  if (width < 16 || height < 16 || width > 4096 || height > 4096) return makeError("cameras.width/height: must be within [16, 4096]");
  if (!(focal_length_mm > 0.0)) return makeError("cameras.focal_length_mm: must be > 0");
  if (!(pixel_pitch_um_at_320 > 0.0)) return makeError("cameras.pixel_pitch_um_at_320: must be > 0");
  if (!(baseline_m > 0.0 && baseline_m < 2.0)) return makeError("cameras.baseline_m: must be within (0, 2)");
  if (heads.empty()) return makeError("cameras.heads: need at least one head");
  for (std::size_t i = 0; i < heads.size(); ++i) {
    if (std::abs(heads[i].pitch_down_deg) > 80.0) {
      return makeError("cameras.heads[" + std::to_string(i) + "].pitch_down_deg: must be within [-80, 80]");
    }
  }
  return okStatus();
}

std::vector<CameraModel> makeHeadModels(const CameraRigConfig& config) {
  std::vector<CameraModel> models;
  const double pitch_um = config.pixel_pitch_um_at_320 * 320.0 / config.width;
  const double f_px = config.focal_length_mm * 1000.0 / pitch_um;
  // Optical frame axes in a "body-aligned" camera frame (x fwd, y left, z up):
  // optical x = -y, optical y = -z, optical z = x.
  Eigen::Matrix3d R_body_optical;
  R_body_optical << 0, 0, 1,  //
      -1, 0, 0,               //
      0, -1, 0;
  for (const HeadConfig& h : config.heads) {
    CameraModel m;
    m.width = config.width;
    m.height = config.height;
    m.fx = m.fy = f_px;
    m.cx = 0.5 * (config.width - 1);
    m.cy = 0.5 * (config.height - 1);
    m.baseline_m = config.baseline_m;
    m.K << m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1;
    m.P_left.leftCols<3>() = m.K;
    m.P_right.leftCols<3>() = m.K;
    m.P_right(0, 3) = -m.fx * config.baseline_m;
    // Yaw about base z, then pitch down about the head's own y (REP-103:
    // positive pitch about y tilts x towards -z), so the optical x axis stays
    // horizontal and ground-plane disparity is constant along each row.
    const Eigen::Matrix3d R_base_head =
        (Eigen::AngleAxisd(h.yaw_deg * kDegToRad, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(h.pitch_down_deg * kDegToRad, Eigen::Vector3d::UnitY()))
            .toRotationMatrix();
    m.T_base_camera = Eigen::Isometry3d::Identity();
    m.T_base_camera.linear() = R_base_head * R_body_optical;
    m.T_base_camera.translation() = h.position_base_m;
    m.T_base_right_camera = m.T_base_camera;
    // The right camera sits baseline_m along the optical +x axis (to the right).
    m.T_base_right_camera.translation() = h.position_base_m + m.T_base_camera.linear().col(0) * config.baseline_m;
    models.push_back(m);
  }
  return models;
}

}  // namespace farsight::sim
