// GlobalMap against the plain OcTree::insertPointCloud: identical trees
// where each voxel holds at most one point, close agreement on a dense
// ground-plane cloud; bad input; .bt round trip.

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "services/map/core/global_map.hpp"
#include "services/map/core/octree_compare.hpp"
#include "tests/unit/map/map_test_util.hpp"

namespace farsight::map {
namespace {

octomap::Pointcloud toOctomap(const std::vector<Eigen::Vector3f>& points) {
  octomap::Pointcloud cloud;
  for (const auto& p : points) cloud.push_back(p.x(), p.y(), p.z());
  return cloud;
}

// Every leaf of `a` exists in `b` at the same depth with the same log-odds,
// and both have the same number of nodes.
void expectSameTree(const octomap::OcTree& a, const octomap::OcTree& b) {
  ASSERT_EQ(a.size(), b.size());
  std::size_t leaves = 0;
  for (auto it = a.begin_leafs(), end = a.end_leafs(); it != end; ++it, ++leaves) {
    const octomap::OcTreeNode* other = b.search(it.getKey(), it.getDepth());
    ASSERT_NE(other, nullptr);
    EXPECT_FLOAT_EQ(other->getLogOdds(), it->getLogOdds());
  }
  EXPECT_EQ(leaves, b.getNumLeafNodes());
}

// Points on a sparse lattice (spacing > voxel size) on the ground and on a
// wall: at most one point per 0.1 m voxel.
std::vector<Eigen::Vector3f> sparseCloud() {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 30; ++i) {
    for (int j = -10; j <= 10; ++j) pts.emplace_back(1.03f + 0.23f * i, 0.27f * j + 0.01f, 0.02f);
  }
  for (int j = -5; j <= 5; ++j) {
    for (int k = 0; k < 6; ++k) pts.emplace_back(4.51f, 0.31f * j + 0.02f, 0.05f + 0.17f * k);
  }
  return pts;
}

TEST(GlobalMapTest, OnePointPerVoxelGivesExactlyInsertPointCloudsTree) {
  const auto pts = sparseCloud();
  const Eigen::Vector3f origin(0.05f, 0.0f, 1.0f);
  auto map = GlobalMap::create({});
  ASSERT_TRUE(map.ok());
  octomap::OcTree reference(0.1);
  auto stats = map->insertCloud(pts, origin);
  ASSERT_TRUE(stats.ok()) << stats.error().message;
  reference.insertPointCloud(toOctomap(pts), octomap::point3d(origin.x(), origin.y(), origin.z()), 12.0);
  EXPECT_EQ(stats->occupied_voxels, pts.size());
  expectSameTree(reference, map->octree());
  // A second view from elsewhere updates existing and pruned nodes alike.
  const Eigen::Vector3f origin2(2.0f, -1.5f, 0.8f);
  ASSERT_TRUE(map->insertCloud(pts, origin2).ok());
  reference.insertPointCloud(toOctomap(pts), octomap::point3d(origin2.x(), origin2.y(), origin2.z()), 12.0);
  expectSameTree(reference, map->octree());
  const LeafAgreement a = compareLeaves(reference, map->octree());
  EXPECT_EQ(a.occupiedAgreement(), 1.0);
  EXPECT_EQ(a.freeAgreement(), 1.0);
}

TEST(GlobalMapTest, RaysBeyondMaxRangeCarveFreeSpaceOnlyAsInsertPointCloud) {
  // Far points in distinct directions: one clipped ray per voxel.
  std::vector<Eigen::Vector3f> pts;
  for (int j = -6; j <= 6; ++j) pts.emplace_back(20.0f, 1.7f * j, -1.0f);
  pts.emplace_back(3.0f, 0.0f, 0.0f);  // one within range
  GlobalMapConfig config;
  config.max_range_m = 5.0;
  auto map = GlobalMap::create(config);
  ASSERT_TRUE(map.ok());
  auto stats = map->insertCloud(pts, Eigen::Vector3f(0.0f, 0.0f, 1.0f));
  ASSERT_TRUE(stats.ok());
  EXPECT_EQ(stats->max_range_rays, 13u);
  EXPECT_EQ(stats->occupied_voxels, 1u);
  octomap::OcTree reference(0.1);
  reference.insertPointCloud(toOctomap(pts), octomap::point3d(0.0f, 0.0f, 1.0f), 5.0);
  expectSameTree(reference, map->octree());
  // No endpoint marked at the far points; free space ends near 5 m.
  EXPECT_EQ(map->occupancyAt({20.0, 0.0, -1.0}), Occupancy::kUnknown);
  EXPECT_EQ(map->occupancyAt({3.05, 0.05, 0.05}), Occupancy::kOccupied);
  EXPECT_EQ(map->occupancyAt({1.55, 0.05, 0.45}), Occupancy::kFree);  // on the ray to (3, 0, 0)
}

TEST(GlobalMapTest, DenseGroundCloudAgreesWithInsertPointCloud) {
  // A 1 m high camera looking over a ground plane: many points per voxel
  // near the camera, where GlobalMap casts one ray per voxel.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 12000; ++i) {
    const float x = 1.0f + 5.0f * (0.5f + 0.5f * u(rng));
    const float y = 0.6f * x * u(rng);
    pts.emplace_back(x, y, 0.02f * u(rng));
  }
  const Eigen::Vector3f origin(0.0f, 0.0f, 1.0f);
  auto map = GlobalMap::create({});
  ASSERT_TRUE(map.ok());
  ASSERT_TRUE(map->insertCloud(pts, origin).ok());
  octomap::OcTree reference(0.1);
  reference.insertPointCloud(toOctomap(pts), octomap::point3d(0.0f, 0.0f, 1.0f), 12.0);
  const LeafAgreement a = compareLeaves(reference, map->octree());
  EXPECT_GE(a.occupiedAgreement(), 0.98);
  EXPECT_GE(a.freeAgreement(), 0.95);
  EXPECT_GT(a.reference_free, 1000u);
}

TEST(GlobalMapTest, SkipsBadPointsAndRejectsABadOrigin) {
  auto map = GlobalMap::create({});
  ASSERT_TRUE(map.ok());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Eigen::Vector3f> pts{{1.0f, 0.0f, 0.0f}, {nan, 0.0f, 0.0f}, {1e7f, 0.0f, 0.0f},
                                         {0.0f, std::numeric_limits<float>::infinity(), 0.0f}};
  GlobalMapConfig unlimited;
  unlimited.max_range_m = 1e9;
  auto far_map = GlobalMap::create(unlimited);
  ASSERT_TRUE(far_map.ok());
  auto stats = far_map->insertCloud(pts, Eigen::Vector3f::Zero());
  ASSERT_TRUE(stats.ok());
  EXPECT_EQ(stats->points_in, 4u);
  EXPECT_EQ(stats->points_skipped, 3u);  // NaN, inf, outside the octree's extent
  EXPECT_EQ(stats->occupied_voxels, 1u);

  auto bad = map->insertCloud(pts, Eigen::Vector3f(nan, 0.0f, 0.0f));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("origin"), std::string::npos);
  EXPECT_FALSE(map->insertCloud(pts, Eigen::Vector3f(1e7f, 0.0f, 0.0f)).ok());
  EXPECT_EQ(map->nodeCount(), 0u);  // unchanged
  auto empty = map->insertCloud({}, Eigen::Vector3f::Zero());
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(map->leafCount(), 0u);
}

TEST(GlobalMapTest, ConfigErrorsNameTheField) {
  GlobalMapConfig c;
  c.max_range_m = 0.0;
  auto r = GlobalMap::create(c);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "octree.max_range_m: must be > 0");
  c = {};
  c.prob_hit = 0.4;
  EXPECT_FALSE(GlobalMap::create(c).ok());
}

TEST(GlobalMapTest, BtRoundTripKeepsTheMaximumLikelihoodMap) {
  auto map = GlobalMap::create({});
  ASSERT_TRUE(map.ok());
  ASSERT_TRUE(map->insertCloud(sparseCloud(), Eigen::Vector3f(0.05f, 0.0f, 1.0f)).ok());
  const std::string bt = map->toBtBytes();
  ASSERT_GT(bt.size(), 100u);
  auto back = GlobalMap::fromBtBytes(bt);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_DOUBLE_EQ(back->resolution(), 0.1);
  const LeafAgreement a = compareLeaves(map->octree(), back->octree());
  EXPECT_EQ(a.occupiedAgreement(), 1.0);
  EXPECT_EQ(a.freeAgreement(), 1.0);
  EXPECT_FALSE(GlobalMap::fromBtBytes(bt.substr(0, bt.size() / 2)).ok());
  EXPECT_FALSE(GlobalMap::fromBtBytes("not an octree").ok());
  EXPECT_FALSE(GlobalMap::readBt("/nonexistent/map.bt").ok());
  const std::string path = (test::scratchDir() / "map.bt").string();
  ASSERT_TRUE(map->writeBt(path).ok());
  auto from_file = GlobalMap::readBt(path);
  ASSERT_TRUE(from_file.ok()) << from_file.error().message;
  EXPECT_EQ(from_file->leafCount(), back->leafCount());
  // The message payload is the .bt without its header.
  const auto data = map->binaryMessageData();
  ASSERT_FALSE(data.empty());
  EXPECT_LT(data.size(), bt.size());
  EXPECT_EQ(static_cast<char>(data.back()), bt.back());
}

}  // namespace
}  // namespace farsight::map
