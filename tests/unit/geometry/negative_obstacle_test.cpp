// Negative obstacles (GeometryConfig::negative_obstacle) on analytic clouds:
// the simulator's ditch profile (a raised cosine 1.6 m wide and 0.5 m deep),
// seen whole and with its near wall hidden as a camera sees it; and what must
// not be one: flat ground beside a box, ground that merely lies below a
// wrong plane, a stray low point, a cell with too few points.
// Lattices as in cell_features_test: 10 x 10 points per 0.2 m cell, none on a
// cell boundary; the ground plane is z = 0.

#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "services/geometry/core/geometry_frame_processor.hpp"

namespace farsight::geometry {
namespace {

using Points = std::vector<Eigen::Vector3f>;

std::vector<float> lattice(float from, float to) {
  std::vector<float> v;
  for (float x = from + 0.01f; x < to; x += 0.02f) v.push_back(x);
  return v;
}

// A surface z(x, y) on the lattice over x in [x0, x1), y in [-0.6, 0.6).
template <typename Height>
Points surface(float x0, float x1, Height z) {
  Points points;
  for (float x : lattice(x0, x1)) {
    for (float y : lattice(-0.6f, 0.6f)) points.emplace_back(x, y, z(x, y));
  }
  return points;
}

// The cell x in [2.0, 2.2), y in [0, 0.2).
bool inCell10(float x, float y) { return x > 2.0f && x < 2.2f && y > 0.0f && y < 0.2f; }

GeometryFrameOutput run(const Points& points, const GeometryConfig& config = {}) {
  auto processor = GeometryFrameProcessor::create(config);
  EXPECT_TRUE(processor.ok());
  GeometryFrameInput in;
  in.points_odom = points;
  in.T_odom_camera.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical z along odom +x
  in.T_odom_camera.translation() = Eigen::Vector3f(0.0f, 0.1f, 1.0f);
  in.ground_plane_odom = GroundPlane{};
  GeometryFrameOutput out;
  EXPECT_TRUE(processor->process(in, out).ok());
  return out;
}

// The simulator's ditch (services/sim/core/world_build.cpp): centre line x = 3,
// 1.6 m wide, 0.5 m deep.
float ditchHeight(float x) {
  const float d = std::fabs(x - 3.0f);
  return d < 0.8f ? -0.25f * (1.0f + std::cos(std::numbers::pi_v<float> * d / 0.8f)) : 0.0f;
}

Points ditchCloud(bool near_wall_visible) {
  Points points = surface(1.0f, 5.0f, [](float x, float) { return ditchHeight(x); });
  // The near wall falls away from a camera 1 m high at x = 0 more steeply
  // than its rays: the stretch from the rim to the floor is not seen.
  if (!near_wall_visible) std::erase_if(points, [](const Eigen::Vector3f& p) { return p.x() > 2.2f && p.x() < 2.9f; });
  return points;
}

// Cell columns (ix) flagged, and how many cells each.
std::map<int, int> flaggedColumns(const GeometryFrameOutput& out) {
  std::map<int, int> columns;
  for (const CellRecord& r : out.cells) {
    if (r.negative_obstacle) ++columns[r.cell.ix];
  }
  return columns;
}

TEST(NegativeObstacles, TheDitchsFloorAndLowerWallsAreFlaggedItsRimsAreNot) {
  const auto out = run(ditchCloud(true));
  // Cells 13..16 span x 2.6..3.4, where the floor (the median height) is
  // at least 0.25 m down; cells 12 and 17 (x 2.4..2.6, 3.4..3.6) reach at
  // most 0.25 m down, so their floors are well above that.
  const std::map<int, int> expected{{13, 6}, {14, 6}, {15, 6}, {16, 6}};
  EXPECT_EQ(flaggedColumns(out), expected);
  EXPECT_EQ(out.counters.negative_obstacles, 24u);
  for (const CellRecord& r : out.cells) {
    const float centre = 0.2f * static_cast<float>(r.cell.ix) + 0.1f;
    if (r.cell.ix == 14 || r.cell.ix == 15) {  // the bottom: 0.5 m below the banks 0.6 m away
      EXPECT_LT(r.floor_m, -0.45f) << centre;
      EXPECT_GT(r.step_down_m, 0.25f) << centre;
    }
    if (std::fabs(centre - 3.0f) > 0.8f) {
      EXPECT_FLOAT_EQ(r.floor_m, 0.0f) << centre;
      EXPECT_FLOAT_EQ(r.step_down_m, 0.0f) << centre;
    }
  }
}

TEST(NegativeObstacles, TheDitchIsFlaggedWithItsNearWallHidden) {
  const auto out = run(ditchCloud(false));
  // The floor and the far wall are seen; the hidden near wall has no cells.
  // Cell 14 (x 2.8..3.0) keeps only its far half and its near neighbours
  // are gone: its step is measured to cell 17, 0.6 m on, the radius's last
  // ring (0.6 / 0.2 must not round down to 2 rings).
  const std::map<int, int> expected{{14, 6}, {15, 6}, {16, 6}};
  EXPECT_EQ(flaggedColumns(out), expected);
}

TEST(NegativeObstacles, GroundBesideABoxIsNotAHole) {
  // A neighbour's floor counts from ground level at most: the ground in
  // front of a 0.5 m box is not 0.5 m "below" the box's top.
  const auto out = run(surface(1.0f, 5.0f, [](float x, float) { return x > 3.0f && x < 3.6f ? 0.5f : 0.0f; }));
  EXPECT_EQ(out.counters.negative_obstacles, 0u);
  for (const CellRecord& r : out.cells) EXPECT_FLOAT_EQ(r.step_down_m, 0.0f);
}

TEST(NegativeObstacles, GroundBelowAWrongPlaneIsNotAHole) {
  // The stereo plane is 0.3 m too high: every floor is 0.3 m "down", but no
  // cell is lower than its neighbours.
  const auto out = run(surface(1.0f, 5.0f, [](float, float) { return -0.3f; }));
  EXPECT_EQ(out.counters.negative_obstacles, 0u);
  for (const CellRecord& r : out.cells) EXPECT_NEAR(r.floor_m, -0.3f, 1e-5f);
}

TEST(NegativeObstacles, AStrayLowPointOrAFewPointsMakeNoFloor) {
  Points points = surface(1.0f, 3.0f, [](float, float) { return 0.0f; });
  points.emplace_back(2.05f, 0.05f, -0.6f);  // a stereo mismatch in a cell of 100 ground points
  // Two points deep in a cell of their own (x 3.2..3.4): too few for a floor.
  points.emplace_back(3.25f, 0.05f, -0.6f);
  points.emplace_back(3.35f, 0.05f, -0.6f);
  const auto out = run(points);
  EXPECT_EQ(out.counters.negative_obstacles, 0u);
  for (const CellRecord& r : out.cells) {
    if (r.cell.ix == 10 && r.cell.iy == 0) {
      EXPECT_FLOAT_EQ(r.floor_m, 0.0f);
    }
  }
}

TEST(NegativeObstacles, ACellStereoSmearedDownIsNotAHole) {
  // What SGBM makes of a cell at an obstacle's edge 4-5 m out: its points
  // spread from 0.4 m below flat ground to 0.2 m above it. A low quantile
  // would call it 0.3 m deep; its median is at ground level.
  const Points points = surface(1.0f, 3.0f, [](float x, float y) {
    const float i = std::round((x - 2.01f) / 0.02f) * 10.0f + std::round((y - 0.01f) / 0.02f);  // 0..99 in the cell
    return inCell10(x, y) ? -0.4f + 0.6f * i / 99.0f : 0.0f;
  });
  const auto out = run(points);
  EXPECT_EQ(out.counters.negative_obstacles, 0u);
  GeometryConfig low_quantile;
  low_quantile.negative_obstacle.floor_quantile = 0.1;
  low_quantile.negative_obstacle.min_cells = 1;
  EXPECT_EQ(run(points, low_quantile).counters.negative_obstacles, 1u) << "the 10th percentile is fooled";
}

TEST(NegativeObstacles, ALoneDeepCellIsNotAHole) {
  // One cell's points coherently 0.6 m down among flat ground: a wrong
  // stereo blob, not a ditch, which spans cells.
  const Points points = surface(1.0f, 3.0f, [](float x, float y) { return inCell10(x, y) ? -0.6f : 0.0f; });
  EXPECT_EQ(run(points).counters.negative_obstacles, 0u);
  GeometryConfig single;
  single.negative_obstacle.min_cells = 1;
  EXPECT_EQ(run(points, single).counters.negative_obstacles, 1u);
}

TEST(NegativeObstacles, OnlyWithinMaxRange) {
  // The same ditch 1.6 m farther: its flagged cells 4.2-5.0 m from the
  // camera, beyond the 4 m where stereo's vertical error stays well under
  // its depth (its far rim still inside the 5.5 m grid).
  Points points;
  for (const auto& p : ditchCloud(true)) points.emplace_back(p.x() + 1.6f, p.y(), p.z());
  EXPECT_EQ(run(points).counters.negative_obstacles, 0u);
  GeometryConfig far;
  far.negative_obstacle.max_range_m = 6.0;
  EXPECT_EQ(run(points, far).counters.negative_obstacles, 24u);
}

TEST(NegativeObstacles, CanBeTurnedOff) {
  GeometryConfig config;
  config.negative_obstacle.enabled = false;
  const auto out = run(ditchCloud(true), config);
  EXPECT_EQ(out.counters.negative_obstacles, 0u);
  for (const CellRecord& r : out.cells) EXPECT_FALSE(r.negative_obstacle);
}

TEST(NegativeObstacles, ConfigErrorsNameTheField) {
  GeometryConfig c;
  c.negative_obstacle.min_step_m = 0.0;
  ASSERT_FALSE(c.validate().ok());
  EXPECT_EQ(c.validate().error().message, "negative_obstacle.min_step_m: must be > 0");
  c = {};
  c.negative_obstacle.floor_quantile = 1.5;
  EXPECT_EQ(c.validate().error().message.rfind("negative_obstacle.floor_quantile", 0), 0u);
  c = {};
  c.negative_obstacle.min_cells = 0;
  EXPECT_EQ(c.validate().error().message, "negative_obstacle.min_cells: must be >= 1");
  c = {};
  c.negative_obstacle.step_radius_m = NAN;
  EXPECT_EQ(c.validate().error().message.rfind("negative_obstacle.step_radius_m", 0), 0u);

  auto reader = config::ConfigReader::fromString("g: {negative_obstacle: {min_depth_m: 0.3, enabled: false}}");
  ASSERT_TRUE(reader.ok());
  GeometryConfig read;
  read.read(reader->section("g"));
  EXPECT_TRUE(reader->finish().ok());
  EXPECT_EQ(read.negative_obstacle.min_depth_m, 0.3);
  EXPECT_FALSE(read.negative_obstacle.enabled);
}

}  // namespace
}  // namespace farsight::geometry
