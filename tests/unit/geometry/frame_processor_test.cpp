// GeometryFrameProcessor on bad input (NaN / inf points, points beyond range
// and outside the grid, empty clouds, missing and bad planes, bad poses),
// its determinism and its buffer reuse; GeometryConfig validation and YAML.

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "common/config/config_reader.hpp"
#include "services/geometry/core/geometry_frame_processor.hpp"

namespace farsight::geometry {
namespace {

using Points = std::vector<Eigen::Vector3f>;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

GeometryFrameInput frameOf(const Points& points, std::optional<GroundPlane> plane, double stamp_s = 0.0) {
  GeometryFrameInput in;
  in.points_odom = points;
  in.T_odom_camera.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  in.T_odom_camera.translation() = Eigen::Vector3f(0.0f, 0.1f, 1.0f);
  in.ground_plane_odom = plane;
  in.stamp_s = stamp_s;
  return in;
}

Points groundPatch() {
  Points p;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 20; ++j) p.emplace_back(1.01f + 0.02f * i, -0.19f + 0.02f * j, 0.0f);
  return p;
}

TEST(GeometryFrameProcessor, CountsAndSkipsBadPoints) {
  Points points = groundPatch();
  points.emplace_back(kNaN, 0.0f, 0.0f);
  points.emplace_back(1.0f, kInf, 0.0f);
  points.emplace_back(2.0f, 0.0f, -kInf);
  points.emplace_back(20.0f, 0.0f, 0.0f);    // 20 m from the camera
  points.emplace_back(1e30f, 0.0f, 0.0f);    // far outside everything
  points.emplace_back(0.1f, 7.5f, 0.0f);     // 7.5 m away: in range, outside the 5.5 m grid
  auto processor = GeometryFrameProcessor::create({});
  ASSERT_TRUE(processor.ok());
  GeometryFrameOutput out;
  ASSERT_TRUE(processor->process(frameOf(points, GroundPlane{}), out).ok());
  EXPECT_EQ(out.counters.points_in, 1006u);
  EXPECT_EQ(out.counters.non_finite, 3u);
  EXPECT_EQ(out.counters.beyond_range, 2u);
  EXPECT_EQ(out.counters.outside_grid, 1u);
  EXPECT_EQ(out.counters.points_binned, 1000u);
  EXPECT_EQ(out.cells.size(), 10u);  // 5 x 2 cells of 100 points
  for (const CellRecord& r : out.cells) {
    for (float f : r.features) EXPECT_TRUE(std::isfinite(f));
    for (float f : r.voxel_features) EXPECT_TRUE(std::isfinite(f));
  }
}

TEST(GeometryFrameProcessor, RaysToPointsOutsideTheGridStillPassThrough) {
  // H §II.A: rays are traced to points beyond the grid so that densities at
  // its edge are not automatically 1. One point in cell (0, 15), and a point
  // outside the grid whose ray crosses that cell.
  const Points points{{0.1f, 3.1f, 0.0f}, {0.1f, 7.5f, 0.0f}};
  GeometryConfig config;
  config.pass_through = PassThroughRule::kInfiniteColumn;
  auto processor = GeometryFrameProcessor::create(config);
  GeometryFrameOutput out;
  ASSERT_TRUE(processor->process(frameOf(points, GroundPlane{}), out).ok());
  ASSERT_EQ(out.cells.size(), 1u);
  EXPECT_EQ(out.cells[0].cell, (grid::CellIndex{0, 15}));
  EXPECT_EQ(out.cells[0].pass_count, 1u);
  EXPECT_FLOAT_EQ(out.cells[0].features[kDensity], 0.5f);
  EXPECT_EQ(out.counters.outside_grid, 1u);
}

TEST(GeometryFrameProcessor, EmptyCloudGivesNoCells) {
  auto processor = GeometryFrameProcessor::create({});
  GeometryFrameOutput out;
  out.cells.resize(3);  // replaced, not appended to
  ASSERT_TRUE(processor->process(frameOf({}, GroundPlane{}), out).ok());
  EXPECT_TRUE(out.cells.empty());
  EXPECT_EQ(out.counters.points_in, 0u);
}

TEST(GeometryFrameProcessor, MissingOrBadPlaneFallsBackAndIsCounted) {
  auto processor = GeometryFrameProcessor::create({});  // plane_max_age_s = 2
  const Points points = groundPatch();
  GeometryFrameOutput out;
  auto in = frameOf(points, std::nullopt, 0.0);
  in.T_odom_base.translation() = Eigen::Vector3f(0.0f, 0.0f, 0.3f);
  ASSERT_TRUE(processor->process(in, out).ok());
  EXPECT_EQ(out.counters.missing_plane, 1u);
  EXPECT_EQ(out.plane_source, PlaneSource::kFlat);  // through the control point
  EXPECT_FLOAT_EQ(out.plane_odom.offset_m, -0.3f);
  // The ground patch is 0.3 m below that plane: nothing above ground.
  EXPECT_EQ(out.cells.front().features[kNgp], 0.0f);

  // A plane given upside down and unnormalised is normalised, normal up.
  ASSERT_TRUE(processor->process(frameOf(points, GroundPlane{{0.0f, 0.0f, -2.0f}, 0.1f}, 1.0), out).ok());
  EXPECT_EQ(out.plane_source, PlaneSource::kGiven);
  EXPECT_EQ(out.counters.missing_plane, 0u);
  EXPECT_FLOAT_EQ(out.plane_odom.normal_odom.z(), 1.0f);
  EXPECT_FLOAT_EQ(out.plane_odom.offset_m, -0.05f);

  ASSERT_TRUE(processor->process(frameOf(points, std::nullopt, 2.5), out).ok());
  EXPECT_EQ(out.plane_source, PlaneSource::kLast);
  EXPECT_FLOAT_EQ(out.plane_odom.offset_m, -0.05f);
  EXPECT_EQ(out.counters.missing_plane, 1u);

  ASSERT_TRUE(processor->process(frameOf(points, GroundPlane{{kNaN, 0.0f, 1.0f}, 0.0f}, 2.6), out).ok());
  EXPECT_EQ(out.counters.rejected_plane, 1u);
  EXPECT_EQ(out.plane_source, PlaneSource::kLast);

  ASSERT_TRUE(processor->process(frameOf(points, GroundPlane{{1.0f, 0.0f, 0.5f}, 0.0f}, 2.7), out).ok());
  EXPECT_EQ(out.counters.rejected_plane, 1u);  // 63 deg tilt > 45

  ASSERT_TRUE(processor->process(frameOf(points, std::nullopt, 4.0), out).ok());
  EXPECT_EQ(out.plane_source, PlaneSource::kFlat);  // the last plane is 3 s old
}

TEST(GeometryFrameProcessor, NonFinitePoseIsAnError) {
  auto processor = GeometryFrameProcessor::create({});
  const Points points = groundPatch();
  GeometryFrameOutput out;
  auto in = frameOf(points, GroundPlane{});
  in.T_odom_camera.translation().x() = kNaN;
  const Status st = processor->process(in, out);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("T_odom_camera"), std::string::npos);
  in = frameOf(points, GroundPlane{});
  in.T_odom_base.linear()(0, 0) = kInf;
  EXPECT_FALSE(processor->process(in, out).ok());
}

TEST(GeometryFrameProcessor, DeterministicAndReusesItsBuffers) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> x(0.5f, 9.0f), y(-4.0f, 4.0f), z(0.0f, 0.8f);
  Points points;
  for (int i = 0; i < 20000; ++i) points.emplace_back(x(rng), y(rng), i % 3 == 0 ? z(rng) : 0.01f * z(rng));
  auto processor = GeometryFrameProcessor::create({});
  GeometryFrameOutput first, second;
  ASSERT_TRUE(processor->process(frameOf(points, GroundPlane{}), first).ok());
  ASSERT_TRUE(processor->process(frameOf(points, GroundPlane{}), second).ok());
  const CellRecord* data = second.cells.data();
  const std::size_t capacity = second.cells.capacity();
  ASSERT_TRUE(processor->process(frameOf(points, GroundPlane{}), second).ok());
  EXPECT_EQ(second.cells.data(), data);
  EXPECT_EQ(second.cells.capacity(), capacity);
  ASSERT_EQ(first.cells.size(), second.cells.size());
  ASSERT_GT(first.cells.size(), 500u);
  for (std::size_t i = 0; i < first.cells.size(); ++i) {
    const CellRecord& a = first.cells[i];
    const CellRecord& b = second.cells[i];
    ASSERT_EQ(a.cell, b.cell);
    EXPECT_EQ(0, std::memcmp(a.features.data(), b.features.data(), sizeof(a.features)));
    EXPECT_EQ(0, std::memcmp(a.voxel_features.data(), b.voxel_features.data(), sizeof(a.voxel_features)));
    EXPECT_EQ(a.confidence, b.confidence);
  }
}

TEST(GeometryConfig, ValidateNamesTheField) {
  GeometryConfig c;
  EXPECT_TRUE(c.validate().ok());
  c.voxel.height_m = 0.0;
  ASSERT_FALSE(c.validate().ok());
  EXPECT_EQ(c.validate().error().message.rfind("voxel.height_m", 0), 0u);
  c = {};
  c.confidence.fov_deg = 200.0;
  EXPECT_EQ(c.validate().error().message.rfind("confidence.fov_deg", 0), 0u);
  c = {};
  c.resolution_m = NAN;
  EXPECT_EQ(c.validate().error().message.rfind("resolution_m", 0), 0u);
  c = {};
  c.resolution_m = 0.001;  // a 11000 x 11000 window
  EXPECT_FALSE(c.validate().ok());
  EXPECT_FALSE(GeometryFrameProcessor::create(c).ok());
}

TEST(GeometryConfig, ReadsYamlAndReportsBadKeys) {
  auto reader = config::ConfigReader::fromString(
      "geometry:\n  resolution_m: 0.25\n  pass_through: infinite_column\n  slope: {iterations: 8}\n"
      "  voxel: {height_m: 0.2}\n  confidence: {fov_deg: 50}\n");
  ASSERT_TRUE(reader.ok());
  GeometryConfig c;
  c.read(reader->section("geometry"));
  EXPECT_TRUE(reader->finish().ok());
  EXPECT_EQ(c.resolution_m, 0.25);
  EXPECT_EQ(c.pass_through, PassThroughRule::kInfiniteColumn);
  EXPECT_EQ(c.slope.iterations, 8);
  EXPECT_EQ(c.voxel.height_m, 0.2);
  EXPECT_EQ(c.confidence.fov_deg, 50.0);

  for (const auto& [yaml, key] : std::vector<std::pair<std::string, std::string>>{
           {"geometry: {pass_through: sideways}", "geometry.pass_through"},
           {"geometry: {voxel: {height_m: -1}}", "geometry.voxel.height_m"},
           {"geometry: {voxel: {heigth_m: 1}}", "geometry.voxel.heigth_m"},
           {"geometry: {slope: {iterations: many}}", "geometry.slope.iterations"}}) {
    auto bad = config::ConfigReader::fromString(yaml);
    ASSERT_TRUE(bad.ok());
    GeometryConfig g;
    g.read(bad->section("geometry"));
    const Status st = bad->finish();
    ASSERT_FALSE(st.ok()) << yaml;
    EXPECT_NE(st.error().message.find(key), std::string::npos) << st.error().message;
  }
}

}  // namespace
}  // namespace farsight::geometry
