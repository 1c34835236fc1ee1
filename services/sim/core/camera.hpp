#pragma once
// Stereo heads of the LAGR-like robot and their rectified pinhole models.
//
// Frames: base_link is REP-103 (x forward, y left, z up, at the control
// point between the drive wheels). Each camera's optical frame has x right,
// y down, z forward. Pixel (u, v) = (column, row) with pixel centres at
// integer coordinates (OpenCV convention), so cx = (width - 1) / 2.
// The rig: two heads on a mast, baseline 0.11 m each, focal length 4 mm;
// the pixel pitch is chosen so each head sees ~63° horizontally, and the heads
// are yawed 20° towards the centre (the left head looks right, the right
// head looks left; fields cross in front) for a ~103° joint field of view,
// and pitched 15° down (DESIGN.md "The simulator").

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "common/core/result.hpp"

namespace farsight::sim {

struct CameraModel {
  int width = 320;
  int height = 240;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // [px]
  double baseline_m = 0.11;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  // Rectified projections (sensor_msgs/CameraInfo convention): P_right has
  // Tx = -fx * baseline in its fourth column; both live in the left optical frame.
  Eigen::Matrix<double, 3, 4> P_left = Eigen::Matrix<double, 3, 4>::Zero();
  Eigen::Matrix<double, 3, 4> P_right = Eigen::Matrix<double, 3, 4>::Zero();
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();        // left optical frame
  Eigen::Isometry3d T_base_right_camera = Eigen::Isometry3d::Identity();  // right optical frame

  // Projects a point in the left optical frame; false if behind the camera.
  bool project(const Eigen::Vector3d& p_camera, Eigen::Vector2d& uv) const;
  // Unit ray through pixel (u, v) in the optical frame.
  Eigen::Vector3d pixelRay(double u, double v) const;
  double horizontalFovDeg() const;
};

struct HeadConfig {
  Eigen::Vector3d position_base_m{0.2, 0.13, 1.0};  // left camera of the head, in base_link
  double yaw_deg = -20.0;                           // about base z; negative = looks right
  double pitch_down_deg = 15.0;
};

struct CameraRigConfig {
  int width = 320;
  int height = 240;
  double focal_length_mm = 4.0;
  // Pixel pitch at 320 px width: 4 mm / 15.3 µm = 261 px -> 63° HFOV per head.
  // Scaled with the resolution (binning), so 640x480 keeps the same field.
  double pixel_pitch_um_at_320 = 15.3;
  double baseline_m = 0.11;
  std::vector<HeadConfig> heads{HeadConfig{{0.2, 0.13, 1.0}, -20.0, 15.0}, HeadConfig{{0.2, -0.13, 1.0}, 20.0, 15.0}};
  Status validate() const;
};

// The rectified model of each head, index 0 = left head.
std::vector<CameraModel> makeHeadModels(const CameraRigConfig& config);

}  // namespace farsight::sim
