// The stereo head's ground plane on simulator frames against the simulator's
// closed-form ground (issue #4: within 1 deg and 2 cm). The world here is a
// true plane (tilted 6 deg, no undulation) with rocks, bushes and a hay bale
// standing on it, so "ground truth" is one plane and the error is the
// estimator's alone (open_field's ground undulates by 12 cm, so no plane can
// match it to 2 cm; stereo_process_test checks that world more loosely).
#include <gtest/gtest.h>

#include <cmath>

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
    run->drive(2.0, sim::VelocityCommand{0.8, 0.3});
  }
  EXPECT_EQ(frames, 3 * run->headCount());
}

INSTANTIATE_TEST_SUITE_P(BothMethods, GroundPlaneOnSimFrames,
                         ::testing::Values(stereo::GroundPlaneMethod::kRansacWedge, stereo::GroundPlaneMethod::kHough));

}  // namespace
}  // namespace farsight
