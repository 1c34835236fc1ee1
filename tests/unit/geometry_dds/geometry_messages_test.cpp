#include "services/geometry/dds/geometry_messages.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/bus/sequence.hpp"

namespace farsight::geometry {
namespace {

ClassifiedCell cell(int ix, int iy, std::uint8_t cost, bool lethal, float confidence) {
  ClassifiedCell c;
  c.record.cell = {ix, iy};
  for (int i = 0; i < kCellFeatureCount; ++i) c.record.features[static_cast<std::size_t>(i)] = 0.1f * (i + 1) + ix;
  for (int i = 0; i < kVoxelFeatureCount; ++i) c.record.voxel_features[static_cast<std::size_t>(i)] = 0.2f * i - iy;
  c.record.confidence = confidence;
  c.activations = {0.1f, 0.2f, 0.3f, 0.4f};
  c.cost = cost;
  c.lethal = lethal;
  return c;
}

TEST(GeometryMessagesTest, CellFeaturesRoundTrip) {
  const std::vector<ClassifiedCell> cells{cell(3, -2, 25, false, 0.5f), cell(-7, 11, 255, true, 1.0f)};
  CellFeaturesStorage storage;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(1, 2, 0);
  const msg::CellFeatures m = toMsg(cells, 0.2, T, msg::Time{5, 0}, "geometry:left", storage);
  EXPECT_EQ(bus::view(m.source), "geometry:left");
  EXPECT_EQ(bus::view(m.header.frame_id), "map");
  EXPECT_FLOAT_EQ(m.resolution_m, 0.2f);
  EXPECT_DOUBLE_EQ(m.robot_pose.position.y, 2.0);
  const auto back = fromMsg(m);
  ASSERT_EQ(back.size(), cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    EXPECT_EQ(back[i].record.cell, cells[i].record.cell);
    EXPECT_EQ(back[i].record.features, cells[i].record.features);
    EXPECT_EQ(back[i].record.voxel_features, cells[i].record.voxel_features);
    EXPECT_EQ(back[i].activations, cells[i].activations);
    EXPECT_EQ(back[i].cost, cells[i].cost);
    EXPECT_EQ(back[i].lethal, cells[i].lethal);
    EXPECT_FLOAT_EQ(back[i].record.confidence, cells[i].record.confidence);
  }
}

TEST(GeometryMessagesTest, CostGridCoversTheCellsBoundingBox) {
  const std::vector<ClassifiedCell> cells{cell(3, -2, 25, false, 0.5f), cell(5, 0, 255, true, 1.0f)};
  convert::CostGridStorage storage;
  const msg::CostGrid g = toCostGrid(cells, 0.2, msg::Time{}, "geometry:left", storage);
  EXPECT_EQ(g.origin_ix, 3);
  EXPECT_EQ(g.origin_iy, -2);
  ASSERT_EQ(g.width, 3u);
  ASSERT_EQ(g.height, 3u);
  const auto cost = bus::view(g.cost);
  const auto flags = bus::view(g.flags);
  EXPECT_EQ(cost[0], 25);
  EXPECT_EQ(flags[0], farsight_msg_CostGrid_Constants_FLAG_KNOWN);
  EXPECT_EQ(cost[2 * 3 + 2], 255);
  EXPECT_EQ(flags[2 * 3 + 2], farsight_msg_CostGrid_Constants_FLAG_KNOWN | farsight_msg_CostGrid_Constants_FLAG_LETHAL);
  EXPECT_EQ(flags[1], 0);  // not seen: unknown
  const msg::CostGrid empty = toCostGrid({}, 0.2, msg::Time{}, "x", storage);
  EXPECT_EQ(empty.width, 0u);
  EXPECT_EQ(empty.cost._length, 0u);
}

TEST(GeometryMessagesTest, PlaneInOdomKeepsPointsOnThePlane) {
  msg::GroundPlane p{};
  p.valid = true;
  p.normal[0] = 0.0;
  p.normal[1] = std::sin(0.1);
  p.normal[2] = std::cos(0.1);
  p.offset_m = 0.3;  // ground 0.3 m below base_link, tilted
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(4, -1, 0.5);
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  auto g = planeInOdom(p, T);
  ASSERT_TRUE(g.has_value());
  // A point on the plane in base_link stays on it in odom.
  const Eigen::Vector3d n_b(p.normal[0], p.normal[1], p.normal[2]);
  const Eigen::Vector3d on_b = -p.offset_m * n_b + Eigen::Vector3d(1.0, 0.0, 0.0).cross(n_b);
  const Eigen::Vector3d on_o = T * on_b;
  EXPECT_NEAR(g->normal_odom.cast<double>().dot(on_o) + g->offset_m, 0.0, 1e-5);
  p.valid = false;
  EXPECT_FALSE(planeInOdom(p, T).has_value());
  p.valid = true;
  p.normal[2] = std::nan("");
  EXPECT_FALSE(planeInOdom(p, T).has_value());
}

}  // namespace
}  // namespace farsight::geometry
