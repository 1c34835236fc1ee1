#pragma once
// Closed-form test scenes for the appearance core: a level pinhole camera
// h above a flat ground, and a two-colour frame whose near rows carry labels.

#include <cstdint>
#include <random>

#include <opencv2/core.hpp>

#include "common/grid/cost.hpp"
#include "services/appearance/core/appearance_learner.hpp"

namespace farsight::appearance::test {

inline PinholeCamera smallCamera() { return PinholeCamera{200.0, 200.0, 79.5, 59.5, 160, 120}; }

// Level camera height_m above flat ground: n = -y, d = height.
inline CameraGroundPlane levelGround(double height_m) {
  CameraGroundPlane g;
  g.normal = -Eigen::Vector3d::UnitY();
  g.offset_m = height_m;
  g.valid = true;
  return g;
}

// Colours in BGR with seeded noise of +-noise per channel.
inline cv::Vec3b noisy(cv::Vec3b bgr, int noise, std::mt19937& rng) {
  std::uniform_int_distribution<int> d(-noise, noise);
  cv::Vec3b out;
  for (int i = 0; i < 3; ++i) out[i] = cv::saturate_cast<std::uint8_t>(bgr[i] + d(rng));
  return out;
}

inline const cv::Vec3b kBrown{60, 100, 150};  // BGR: reddish soil, traversable
inline const cv::Vec3b kGreen{50, 140, 60};   // BGR: foliage, an obstacle

// A frame of 160x120: columns [0, obstacle_cols) are green, the rest brown,
// with noise. The lower `labelled_rows` rows carry labels by colour (green
// 255, brown 25); the rows above carry none. Ground plane valid.
inline AppearanceFrame twoColourFrame(int obstacle_cols, int labelled_rows, std::uint32_t seed, int noise = 6) {
  std::mt19937 rng(seed);
  AppearanceFrame f;
  f.camera = smallCamera();
  f.ground = levelGround(1.0);
  f.image_bgr = cv::Mat(f.camera.height, f.camera.width, CV_8UC3);
  f.label_cost = cv::Mat(f.camera.height, f.camera.width, CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < f.camera.height; ++r) {
    for (int c = 0; c < f.camera.width; ++c) {
      const bool obstacle = c < obstacle_cols;
      f.image_bgr.at<cv::Vec3b>(r, c) = noisy(obstacle ? kGreen : kBrown, noise, rng);
      if (r >= f.camera.height - labelled_rows) {
        f.label_cost.at<std::uint8_t>(r, c) = obstacle ? grid::kCostLethal : grid::kCostLow;
      }
    }
  }
  return f;
}

}  // namespace farsight::appearance::test
