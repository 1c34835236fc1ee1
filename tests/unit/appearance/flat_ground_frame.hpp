#pragma once
// A level camera over flat ground as the appearance service receives it
// (StereoFrameInput), with a closed form: row v below the centre sees the
// ground at depth f h / (v - cy). Two geometry cells of cost 200 lie under
// the ground 5 m and 20 m ahead of the robot.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "common/grid/cell_index.hpp"
#include "services/appearance/core/frame_assembly.hpp"

namespace farsight::appearance::test {

constexpr int kWidth = 64, kHeight = 48;
constexpr double kFocalPx = 50.0, kCx = 32.0, kCy = 24.0, kBaselineM = 0.2, kHeightM = 1.0;

// Camera kHeightM above base_link, optical z along base x.
inline Eigen::Isometry3d levelCamera() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Eigen::Vector3d(0.0, 0.0, kHeightM);
  return T;
}

// Flat ground: disparity f b / z of the ground below the horizon, none above.
inline StereoFrameInput flatGround() {
  StereoFrameInput in;
  in.stamp_s = 3.5;
  in.image_bgr = cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar(40, 120, 90));
  in.disparity_px = cv::Mat(kHeight, kWidth, CV_32F, cv::Scalar(0.0F));
  for (int v = 0; v < kHeight; ++v) {
    if (v <= kCy) continue;
    const double z = kFocalPx * kHeightM / (v - kCy);
    in.disparity_px.row(v).setTo(static_cast<float>(kFocalPx * kBaselineM / z));
  }
  in.baseline_m = kBaselineM;
  in.camera = PinholeCamera{kFocalPx, kFocalPx, kCx, kCy, kWidth, kHeight};
  in.T_odom_base.translation() = Eigen::Vector3d(10.0, -4.0, 0.0);
  in.T_base_camera = levelCamera();
  in.ground_base = BaseGroundPlane{Eigen::Vector3d::UnitZ(), 0.0};
  in.cell_resolution_m = 0.5;
  // A cell of cost 200 under the ground 5 m ahead of the robot, and one 20 m ahead.
  for (const double ahead_m : {5.0, 20.0}) {
    SupervisionCell c;
    c.index = grid::cellOf(10.0 + ahead_m, -4.0, in.cell_resolution_m);
    c.cost = 200;
    for (int j = 0; j < 8; ++j) c.features[static_cast<std::size_t>(j)] = 0.5F * static_cast<float>(j);
    in.cells.push_back(c);
  }
  return in;
}

}  // namespace farsight::appearance::test
