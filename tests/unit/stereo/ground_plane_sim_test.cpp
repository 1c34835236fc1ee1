// The stereo head's ground plane on simulator frames against the simulator's
// closed-form ground (issue #4: within 1 deg and 2 cm). The world here is a
// true plane (tilted 6 deg, no undulation) with rocks, bushes and a hay bale
// standing on it, so "ground truth" is one plane and the error is the
// estimator's alone (open_field's ground undulates by 12 cm, so no plane can
// match it to 2 cm; stereo_process_test checks that world more loosely).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "services/sim/core/scenario.hpp"
#include "tools/offline/sim_stereo_run.hpp"

namespace farsight {
namespace {

constexpr const char* kPlanarWorld = R"(
name: planar_test
seed: 7
description: A tilted plane with obstacles standing on it.
bounds: {min: [-20, -20], max: [40, 20]}
haze_visibility_m: 250
terrain:
  base: grass
  variant: 0
  roughness_m: 0.0
  features:
    - {type: plane, slope_deg: 6, direction_deg: 30, origin: [0, 0]}
regions:
  - {terrain: soil, shape: circle, center: [6, -2], radius_m: 2}
objects:
  - {type: rock, position: [5, 1], size_m: [0.8, 0.6, 0.5]}
  - {type: bush, position: [7, -2.5], radius_m: 0.7, height_m: 1.0}
  - {type: hay_bale, position: [9, 2]}
  - {type: rock, position: [4, -1.5], size_m: [0.4, 0.4, 0.3]}
start: {position: [0, 0], yaw_deg: 0}
goal: {position: [30, 0]}
lighting:
  - {time_s: 0, sun_elevation_deg: 45, sun_azimuth_deg: 60, exposure: 1.0}
)";

struct PlaneError {
  double angle_deg;
  double offset_m;
};

// The true ground plane in base_link: least squares through the ground
// height at a grid of points ahead (exact, since the ground is a plane).
PlaneError errorAgainstTruth(const sim::World& world, const Eigen::Isometry3d& T_map_base,
                             const stereo::Plane& fitted) {
  Eigen::MatrixXd A(121, 3);
  Eigen::VectorXd z(121);
  int n = 0;
  for (int i = 0; i < 11; ++i) {
    for (int j = 0; j < 11; ++j) {
      Eigen::Vector3d m = T_map_base * Eigen::Vector3d(1.0 + i, -5.0 + j, 0.0);
      m.z() = world.groundHeight(m.x(), m.y());
      const Eigen::Vector3d g = T_map_base.inverse() * m;
      A.row(n) << g.x(), g.y(), 1.0;
      z(n++) = g.z();
    }
  }
  const Eigen::Vector3d abc = A.colPivHouseholderQr().solve(z);  // z = a x + b y + c
  Eigen::Vector3d normal(-abc.x(), -abc.y(), 1.0);
  const double norm = normal.norm();
  normal /= norm;
  const double offset = -abc.z() / norm;
  const Eigen::Vector3d n_fit = fitted.normal_base.cast<double>();
  return {std::acos(std::min(1.0, n_fit.dot(normal))) * 180.0 / M_PI, fitted.offset_m - offset};
}

class GroundPlaneOnSimFrames : public ::testing::TestWithParam<stereo::GroundPlaneMethod> {};

TEST_P(GroundPlaneOnSimFrames, MatchesTheTruePlaneWithinOneDegreeAndTwoCentimetres) {
  auto scenario = sim::parseScenario(kPlanarWorld, "planar_test");
  ASSERT_TRUE(scenario.ok()) << scenario.error().message;
  offline::SimStereoConfig config;
  config.stereo.ground_plane.method = GetParam();
  auto run = offline::SimStereoRun::create(*scenario, config);
  ASSERT_TRUE(run.ok()) << run.error().message;
  int frames = 0;
  // Both heads, standing and after turning and driving onto the slope.
  for (int pose = 0; pose < 3; ++pose) {
    for (int head = 0; head < run->headCount(); ++head) {
      auto o = run->observe(head);
      ASSERT_TRUE(o.ok()) << o.error().message;
      const auto& plane = (*o)->stereo.ground_plane;
      ASSERT_TRUE(plane.valid) << "pose " << pose << " head " << head;
      const PlaneError e = errorAgainstTruth(run->simulator().world(), (*o)->T_map_base_true, plane.plane);
      std::cout << "pose=" << pose << " head=" << head << " ground_plane_error_deg=" << e.angle_deg
                << " ground_plane_offset_error_m=" << e.offset_m << " inlier_ratio=" << plane.inlier_ratio << "\n";
      EXPECT_LT(e.angle_deg, 1.0) << "pose " << pose << " head " << head;
      EXPECT_LT(std::abs(e.offset_m), 0.02) << "pose " << pose << " head " << head;
      ++frames;
    }
    run->drive(2.0, sim::DriveCommand{0.8, 0.3});
  }
  EXPECT_EQ(frames, 3 * run->headCount());
}

// Stereo's range on the plane's ground a few metres ahead, where the footprint
// of a pixel is several times longer than it is wide. A renderer that faded
// texture by the long side there left the ground without the lateral texture
// stereo matches, and SGBM's smoothing pulled it too far: here a median 0.48 px
// at 4-8 m, with 46 % (4-8 m) and 43 % (8-12 m) of the pixels within 10 % of
// the true depth (now 0.09 px, 95 % and 78 %).
TEST(StereoOnSimGround, RangeFourToTwelveMetresAheadWithinTenPercent) {
  auto scenario = sim::parseScenario(kPlanarWorld, "planar_test");
  ASSERT_TRUE(scenario.ok()) << scenario.error().message;
  auto run = offline::SimStereoRun::create(*scenario);
  ASSERT_TRUE(run.ok()) << run.error().message;
  struct Band {
    double min_m, max_m;
    std::vector<double> errors_px;  // measured - true disparity
    int within_10pct = 0;
  };
  std::vector<Band> bands{{4.0, 8.0, {}, 0}, {8.0, 12.0, {}, 0}};
  for (int head = 0; head < run->headCount(); ++head) {
    auto o = run->observe(head);
    ASSERT_TRUE(o.ok()) << o.error().message;
    const sim::CameraModel& cam = (*o)->frame.camera;
    const Eigen::Isometry3d T_map_camera = (*o)->T_map_base_true * cam.T_base_camera;
    const double fb = cam.fx * cam.baseline_m;
    const cv::Mat& disparity = (*o)->stereo.disparity.disparity_px;
    const cv::Mat& measured = (*o)->stereo.disparity.measured_mask;
    for (int v = 0; v < disparity.rows; ++v) {
      for (int u = 0; u < disparity.cols; ++u) {
        const float d = disparity.at<float>(v, u);
        if (!stereo::isValidDisparity(d) || measured.at<std::uint8_t>(v, u) == 0) continue;
        const Eigen::Vector3d ray_camera = cam.pixelRay(u, v);
        const sim::RayHit hit =
            run->simulator().world().castRay(T_map_camera.translation(), T_map_camera.linear() * ray_camera, 40.0);
        if (hit.kind != sim::RayHit::Kind::Terrain) continue;
        const double z_true = hit.t * ray_camera.z();
        for (Band& b : bands) {
          if (z_true < b.min_m || z_true >= b.max_m) continue;
          b.errors_px.push_back(d - fb / z_true);
          if (std::abs(fb / d - z_true) <= 0.1 * z_true) ++b.within_10pct;
        }
      }
    }
  }
  for (Band& b : bands) {
    ASSERT_GT(b.errors_px.size(), 1000U) << b.min_m << "-" << b.max_m << " m";
    std::nth_element(b.errors_px.begin(), b.errors_px.begin() + b.errors_px.size() / 2, b.errors_px.end());
    const double median_px = b.errors_px[b.errors_px.size() / 2];
    const double within = static_cast<double>(b.within_10pct) / static_cast<double>(b.errors_px.size());
    std::cout << "band=" << b.min_m << "-" << b.max_m << " ground_px=" << b.errors_px.size()
              << " disparity_bias_px=" << median_px << " within_10pct=" << within << "\n";
    EXPECT_LT(std::abs(median_px), 0.25) << b.min_m << "-" << b.max_m << " m";
  }
  EXPECT_GT(static_cast<double>(bands[0].within_10pct) / static_cast<double>(bands[0].errors_px.size()), 0.85);
  EXPECT_GT(static_cast<double>(bands[1].within_10pct) / static_cast<double>(bands[1].errors_px.size()), 0.6);
}

INSTANTIATE_TEST_SUITE_P(BothMethods, GroundPlaneOnSimFrames,
                         ::testing::Values(stereo::GroundPlaneMethod::kRansacWedge, stereo::GroundPlaneMethod::kHough));

}  // namespace
}  // namespace farsight
