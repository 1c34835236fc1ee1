// The stereo core's YAML document: sections override defaults, errors name
// the full key path.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "services/stereo/core/stereo_config.hpp"

namespace farsight::stereo {
namespace {

std::string errorOf(const char* text) {
  auto r = stereoCoreConfigFromYaml(YAML::Load(text));
  return r.ok() ? std::string("<ok>") : r.error().message;
}

TEST(StereoCoreConfigTest, EmptyDocumentGivesDefaults) {
  auto c = stereoCoreConfigFromYaml(YAML::Load("{}"));
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_TRUE(c->validate().ok());
  EXPECT_DOUBLE_EQ(c->point_cloud.max_range_m, 12.0);
  EXPECT_EQ(c->ground_plane.method, GroundPlaneMethod::kRansacWedge);
  EXPECT_DOUBLE_EQ(c->ground_plane.wedge.half_angle_deg, 15.0);
}

TEST(StereoCoreConfigTest, SectionsOverride) {
  auto c = stereoCoreConfigFromYaml(YAML::Load(R"(
disparity: {sgbm: {block_size: 5}, median: {method: median, radius_px: 1}}
point_cloud: {max_range_m: 10, stride_px: 2}
point_cloud_measured_only: true
ground_plane:
  method: hough
  min_inliers: 50
  wedge: {control_point: [0.3, 0.0, 0.0], seed: 7}
  hough: {angle_step_deg: 0.5})"));
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->disparity.sgbm.block_size, 5);
  EXPECT_EQ(c->disparity.median.method, MedianMethod::kMedian);
  EXPECT_DOUBLE_EQ(c->point_cloud.max_range_m, 10.0);
  EXPECT_EQ(c->point_cloud.stride_px, 2);
  EXPECT_TRUE(c->point_cloud_measured_only);
  EXPECT_EQ(c->ground_plane.method, GroundPlaneMethod::kHough);
  EXPECT_EQ(c->ground_plane.min_inliers, 50);
  EXPECT_FLOAT_EQ(c->ground_plane.wedge.control_point_base.x(), 0.3f);
  EXPECT_EQ(c->ground_plane.wedge.seed, 7u);
  EXPECT_DOUBLE_EQ(c->ground_plane.hough.angle_step_deg, 0.5);
}

TEST(StereoCoreConfigTest, ErrorsNameTheKeyPath) {
  EXPECT_NE(errorOf("disparity: {sgbm: {block_size: 4}}").find("disparity.sgbm.block_size"), std::string::npos);
  EXPECT_NE(errorOf("disparity: {sgbm: {bogus: 1}}").find("disparity.sgbm.bogus: unknown key"), std::string::npos);
  EXPECT_NE(errorOf("point_cloud: {max_range_m: -1}").find("point_cloud.max_range_m"), std::string::npos);
  EXPECT_NE(errorOf("point_cloud: {stride: 2}").find("point_cloud.stride: unknown key"), std::string::npos);
  EXPECT_NE(errorOf("ground_plane: {method: lsq}").find("ground_plane.method: unknown value 'lsq'"), std::string::npos);
  EXPECT_NE(errorOf("ground_plane: {wedge: {control_point: [1, 2]}}").find("ground_plane.wedge.control_point"),
            std::string::npos);
  EXPECT_NE(errorOf("ground_plane: {hough: {height_step_m: 0}}").find("ground_plane.hough.height_step_m"),
            std::string::npos);
  EXPECT_NE(errorOf("stereo: {}").find("stereo: unknown key"), std::string::npos);
  EXPECT_FALSE(loadStereoCoreConfigFile("/nonexistent/stereo.yaml").ok());
}

}  // namespace
}  // namespace farsight::stereo
