#pragma once
// Closed-form scenes for the N learner tests: a pinhole camera at height h
// over the flat ground z = 0 of a world frame (x forward at yaw 0), pitched
// down and optionally rolled, seeing world-anchored textures (so a texture
// shrinks with distance as in a real image): grass everywhere, an obstacle
// texture inside given XY rectangles, sky above the horizon. Labels and
// points come from the same geometry (a "stereo" range cut-off).
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "services/appearance/core/appearance_learner.hpp"

namespace farsight::appearance::test {

struct Rect2 {
  double x0, x1, y0, y1;
  bool contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

struct SceneCamera {
  int width = 320, height = 240;
  double f = 261.0;
  double height_m = 1.0;
  double pitch_deg = 15.0;
  double roll_deg = 0.0;
  Eigen::Vector2d position_xy = Eigen::Vector2d::Zero();
  double yaw_deg = 0.0;

  PinholeCamera pinhole() const { return {f, f, (width - 1) / 2.0, (height - 1) / 2.0, width, height}; }
  // Optical frame (x right, y down, z forward) in the world frame.
  Eigen::Isometry3d T_world_camera() const {
    const double a = pitch_deg * M_PI / 180.0;
    const Eigen::Matrix3d level = (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();  // columns: x,y,z of optical in world (forward-looking)
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                              Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix() * level *
                              Eigen::AngleAxisd(roll_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R;
    T.translation() = Eigen::Vector3d(position_xy.x(), position_xy.y(), height_m);
    return T;
  }
  CameraGroundPlane plane() const {
    const Eigen::Isometry3d T = T_world_camera();
    CameraGroundPlane g;
    g.normal = T.linear().transpose() * Eigen::Vector3d::UnitZ();
    g.offset_m = height_m;
    g.valid = true;
    return g;
  }
};

inline double hashNoise(std::int64_t i, std::int64_t j, std::uint32_t salt) {
  std::uint64_t h = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full ^ salt;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return static_cast<double>(h & 0xFFFF) / 65535.0;  // [0, 1]
}

// Per pixel: 0 sky, 1 grass, 2 obstacle; and the horizontal range [m] of its ground point.
struct SceneTruth {
  cv::Mat cls;      // CV_8U
  cv::Mat range_m;  // CV_32F, 0 for sky
};

// Renders the frame; pixels whose ground point is nearer than label_range_m
// get points and labels (255 inside an obstacle rectangle, 25 elsewhere).
inline AppearanceFrame renderScene(const SceneCamera& sc, const std::vector<Rect2>& obstacles, double label_range_m,
                                   double stamp_s = 0.0, SceneTruth* truth = nullptr) {
  AppearanceFrame f;
  f.stamp_s = stamp_s;
  f.camera = sc.pinhole();
  f.ground = sc.plane();
  f.T_odom_camera = sc.T_world_camera();
  f.image_bgr.create(sc.height, sc.width, CV_8UC3);
  f.points_camera.create(sc.height, sc.width, CV_32FC3);
  f.points_camera.setTo(cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
  f.label_cost = cv::Mat::zeros(sc.height, sc.width, CV_8UC1);
  if (truth) {
    truth->cls = cv::Mat::zeros(sc.height, sc.width, CV_8UC1);
    truth->range_m = cv::Mat::zeros(sc.height, sc.width, CV_32FC1);
  }
  const Eigen::Isometry3d T = f.T_odom_camera;
  const PinholeCamera cam = f.camera;
  for (int v = 0; v < sc.height; ++v) {
    for (int u = 0; u < sc.width; ++u) {
      const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const Eigen::Vector3d d = T.linear() * ray;
      cv::Vec3b& px = f.image_bgr.at<cv::Vec3b>(v, u);
      if (d.z() >= -1e-6) {
        px = cv::Vec3b(230, 200, 150);  // sky
        continue;
      }
      const double t = -T.translation().z() / d.z();
      const Eigen::Vector3d p = T.translation() + t * d;
      const bool obstacle = [&] {
        for (const Rect2& r : obstacles) {
          if (r.contains(p.x(), p.y())) return true;
        }
        return false;
      }();
      if (obstacle) {
        const bool dark = ((static_cast<int>(std::floor(p.x() / 0.25)) + static_cast<int>(std::floor(p.y() / 0.25))) & 1) != 0;
        px = dark ? cv::Vec3b(30, 40, 120) : cv::Vec3b(60, 90, 200);
      } else {
        const double n = hashNoise(static_cast<std::int64_t>(std::floor(p.x() / 0.15)),
                                   static_cast<std::int64_t>(std::floor(p.y() / 0.15)), 17);
        px = cv::Vec3b(static_cast<std::uint8_t>(45 + 20 * n), static_cast<std::uint8_t>(120 + 50 * n),
                       static_cast<std::uint8_t>(55 + 25 * n));
      }
      const double range = (p - T.translation()).head<2>().norm();
      if (truth) {
        truth->cls.at<std::uint8_t>(v, u) = obstacle ? 2 : 1;
        truth->range_m.at<float>(v, u) = static_cast<float>(range);
      }
      const Eigen::Vector3d p_cam = ray * t;  // camera frame (ray has z = 1, so t scales to depth)
      if (range < label_range_m) {
        f.points_camera.at<cv::Vec3f>(v, u) = cv::Vec3f(static_cast<float>(p_cam.x()), static_cast<float>(p_cam.y()),
                                                         static_cast<float>(p_cam.z()));
        f.label_cost.at<std::uint8_t>(v, u) = obstacle ? 255 : 25;
      }
    }
  }
  return f;
}

}  // namespace farsight::appearance::test
