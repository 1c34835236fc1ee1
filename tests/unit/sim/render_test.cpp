// Renderer: rectified-pair geometry (disparity matches the analytic value on
// a textured ground plane) and determinism of the seeded images.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "services/sim/core/simulator.hpp"
#include "tests/unit/sim/test_worlds.hpp"

namespace farsight::sim {
namespace {

// Sub-pixel disparity of one row: minimise the SSD between left(u) and
// right(u - d) over a wide window, right sampled with linear interpolation;
// coarse integer search, then 0.01 px refinement.
double rowDisparity(const cv::Mat& left_gray, const cv::Mat& right_gray, int v, int u0, int u1, double d_max) {
  auto ssd = [&](double d) {
    double s = 0.0;
    int n = 0;
    for (int u = u0; u < u1; ++u) {
      const double ur = u - d;
      const int i = static_cast<int>(std::floor(ur));
      if (i < 0 || i + 1 >= right_gray.cols) continue;
      const double f = ur - i;
      const double r = (1.0 - f) * right_gray.at<float>(v, i) + f * right_gray.at<float>(v, i + 1);
      const double e = left_gray.at<float>(v, u) - r;
      s += e * e;
      ++n;
    }
    return n > 0 ? s / n : 1e30;
  };
  double best = 0.0, best_cost = 1e300;
  for (double d = 0.0; d <= d_max; d += 1.0) {
    const double c = ssd(d);
    if (c < best_cost) {
      best_cost = c;
      best = d;
    }
  }
  const double center = best;
  for (double d = center - 1.0; d <= center + 1.0; d += 0.01) {
    const double c = ssd(d);
    if (c < best_cost) {
      best_cost = c;
      best = d;
    }
  }
  return best;
}

cv::Mat grayFloat(const cv::Mat& rgb) {
  cv::Mat g, f;
  cv::cvtColor(rgb, g, cv::COLOR_RGB2GRAY);
  g.convertTo(f, CV_32F);
  return f;
}

TEST(sim_render, GroundPlaneDisparityMatchesAnalytic) {
  // Flat textured ground; the optical x axis is horizontal (yaw then pitch,
  // no roll), so ground disparity is constant along a row:
  //   Z(v) = h / (−n_y (v − cy) / fy − n_z),  d(v) = fx·B / Z(v),
  // with n the map's up axis expressed in the optical frame and h the
  // camera height. Measured errors are ~0.05 px; the bound is 0.25 px.
  for (TerrainType terrain : {TerrainType::Soil, TerrainType::Gravel, TerrainType::Grass}) {
    SimConfig cfg;
    cfg.render.noise_sigma_dn = 0.0;
    auto sim = Simulator::create(test::flatWorld(terrain), cfg);
    ASSERT_TRUE(sim.ok()) << sim.error().message;
    const StereoFrame f = sim->renderHead(0);
    const CameraModel& cam = f.camera;
    const Eigen::Isometry3d T_map_cam = sim->truePose().T_map_base * cam.T_base_camera;
    const Eigen::Vector3d up_cam = T_map_cam.linear().transpose() * Eigen::Vector3d::UnitZ();
    ASSERT_NEAR(up_cam.x(), 0.0, 1e-12);
    const double h = T_map_cam.translation().z();
    const cv::Mat lg = grayFloat(f.left), rg = grayFloat(f.right);
    int rows_checked = 0;
    for (int v = 150; v < cam.height; v += 15) {
      const double denom = -up_cam.y() * (v - cam.cy) / cam.fy - up_cam.z();
      ASSERT_GT(denom, 0.0);
      const double Z = h / denom;
      const double d_true = cam.fx * cam.baseline_m / Z;
      const double d_meas = rowDisparity(lg, rg, v, 70, cam.width - 10, 60.0);
      EXPECT_NEAR(d_meas, d_true, 0.25) << toString(terrain) << " row " << v << " Z=" << Z;
      ++rows_checked;
    }
    EXPECT_GE(rows_checked, 5);
  }
}

TEST(sim_render, SameSeedIsByteIdenticalDifferentSeedDiffers) {
  auto sc = loadBundledScenario("culdesac");
  ASSERT_TRUE(sc.ok());
  auto run = [](const Scenario& s) {
    SimConfig cfg;
    auto sim = Simulator::create(s, cfg);
    EXPECT_TRUE(sim.ok());
    for (int i = 0; i < 5; ++i) sim->step(0.1, {1.0, 0.2});
    return sim->renderHead(1);
  };
  const StereoFrame a = run(*sc);
  const StereoFrame b = run(*sc);
  ASSERT_EQ(a.left.size(), b.left.size());
  EXPECT_EQ(cv::norm(a.left, b.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.right, b.right, cv::NORM_INF), 0.0);
  Scenario other = *sc;
  other.seed += 1;
  const StereoFrame c = run(other);
  EXPECT_GT(cv::norm(a.left, c.left, cv::NORM_L1), 0.0);
  // Left and right differ (different viewpoints and noise).
  EXPECT_GT(cv::norm(a.left, a.right, cv::NORM_L1), 0.0);
}

TEST(sim_render, ImagesHaveSkyGroundAndTexture) {
  auto sc = loadBundledScenario("open_field");
  ASSERT_TRUE(sc.ok());
  auto sim = Simulator::create(*sc);
  ASSERT_TRUE(sim.ok());
  const StereoFrame f = sim->renderHead(0);
  ASSERT_EQ(f.left.type(), CV_8UC3);
  ASSERT_EQ(f.left.cols, 320);
  ASSERT_EQ(f.left.rows, 240);
  // Sky at the top is bluer and brighter than the ground at the bottom (RGB order).
  const cv::Scalar top = cv::mean(f.left.rowRange(0, 10));
  const cv::Scalar bottom = cv::mean(f.left.rowRange(230, 240));
  EXPECT_GT(top[2], bottom[2]);
  EXPECT_GT(top[0] + top[1] + top[2], bottom[0] + bottom[1] + bottom[2]);
  // Ground texture: stereo needs local contrast.
  cv::Mat g = grayFloat(f.left.rowRange(180, 240)), lap;
  cv::Laplacian(g, lap, CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(lap, mean, stddev);
  EXPECT_GT(stddev[0], 3.0);
}

TEST(sim_render, LightingChangesOverTime) {
  auto sc = loadBundledScenario("open_field");
  ASSERT_TRUE(sc.ok());
  SimConfig cfg;
  cfg.render.noise_sigma_dn = 0.0;
  auto sim = Simulator::create(*sc, cfg);
  ASSERT_TRUE(sim.ok());
  const cv::Scalar m0 = cv::mean(sim->renderHead(0).left);
  for (int i = 0; i < 120; ++i) sim->step(5.0, {0.0, 0.0});  // 600 s later
  const cv::Scalar m1 = cv::mean(sim->renderHead(0).left);
  EXPECT_GT(std::abs(m1[0] - m0[0]) + std::abs(m1[1] - m0[1]) + std::abs(m1[2] - m0[2]), 1.0);
}

}  // namespace
}  // namespace farsight::sim
