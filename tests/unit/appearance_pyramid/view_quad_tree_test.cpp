// Quad-tree of past views: queries against brute force, removal and merging,
// growth, and the bounded ViewMemory dropping its oldest views.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "services/appearance/core/pyramid/view_quad_tree.hpp"

namespace farsight::appearance::pyramid {
namespace {

TEST(ViewQuadTree, QueryMatchesBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-50.0f, 50.0f);
  ViewQuadTree tree(8);
  std::vector<Eigen::Vector2f> pts;
  for (std::uint32_t i = 0; i < 3000; ++i) {
    pts.emplace_back(u(rng), u(rng));
    tree.insert(i, pts.back());
  }
  EXPECT_EQ(tree.size(), 3000u);
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector2f c(u(rng), u(rng));
    const float r = 0.5f + 4.0f * static_cast<float>(q % 5);
    std::set<std::uint32_t> expect, got;
    for (std::uint32_t i = 0; i < pts.size(); ++i) {
      if ((pts[i] - c).squaredNorm() <= r * r) expect.insert(i);
    }
    tree.query(c, r, [&](std::uint32_t id, const Eigen::Vector2f& xy) {
      EXPECT_EQ(xy, pts[id]);
      got.insert(id);
    });
    EXPECT_EQ(got, expect) << "query " << q;
  }
}

TEST(ViewQuadTree, GrowsToFarPointsAndMergesBackWhenEmptied) {
  ViewQuadTree tree(4, 24, 8.0f);
  std::vector<Eigen::Vector2f> pts;
  for (std::uint32_t i = 0; i < 400; ++i) {
    // A robot driving 2 km east: points far outside the first root.
    pts.emplace_back(5.0f * static_cast<float>(i), 0.1f * static_cast<float>(i % 7));
    tree.insert(i, pts.back());
  }
  EXPECT_GE(tree.rootHalfExtent(), 1000.0f);
  int found = 0;
  tree.query(Eigen::Vector2f(1000.0f, 0.0f), 0.5f, [&](std::uint32_t id, const Eigen::Vector2f&) {
    EXPECT_EQ(id, 200u);
    ++found;
  });
  EXPECT_EQ(found, 1);
  EXPECT_GT(tree.nodeCount(), 20u);
  EXPECT_FALSE(tree.remove(7, Eigen::Vector2f(-999.0f, 0.0f)));  // not there
  EXPECT_FALSE(tree.remove(999, pts[3]));                          // wrong id
  for (std::uint32_t i = 0; i < pts.size(); ++i) ASSERT_TRUE(tree.remove(i, pts[i])) << i;
  EXPECT_EQ(tree.size(), 0u);
  EXPECT_EQ(tree.nodeCount(), 1u);  // every split merged back into the root
}

TEST(ViewQuadTree, DuplicatePointsDoNotSplitForever) {
  ViewQuadTree tree(2, 10);
  for (std::uint32_t i = 0; i < 100; ++i) tree.insert(i, Eigen::Vector2f(1.0f, 1.0f));
  int n = 0;
  tree.query(Eigen::Vector2f(1.0f, 1.0f), 0.01f, [&](std::uint32_t, const Eigen::Vector2f&) { ++n; });
  EXPECT_EQ(n, 100);
}

TEST(ViewMemory, DropsTheOldestWhenFullAndDequantises) {
  ViewMemory memory(3, 100, -1.0f, 1.0f);
  for (std::uint32_t i = 0; i < 150; ++i) {
    const float f[3] = {-1.0f, 0.0f, static_cast<float>(i) / 150.0f};
    memory.add(Eigen::Vector2f(static_cast<float>(i), 0.0f), 10.0f, i, f);
  }
  EXPECT_EQ(memory.size(), 100u);
  EXPECT_EQ(memory.dropped(), 50u);
  EXPECT_EQ(memory.tree().size(), 100u);
  for (std::uint32_t i = 0; i < 150; ++i) {
    int hits = 0;
    memory.query(Eigen::Vector2f(static_cast<float>(i), 0.0f), 0.2f, [&](std::uint32_t slot, StoredView& v) {
      ++hits;
      EXPECT_EQ(v.frame, i);
      float out[3];
      memory.features(slot, out);
      EXPECT_NEAR(out[0], -1.0f, 1e-6f);
      EXPECT_NEAR(out[1], 0.0f, 1.01f / 255.0f);  // half a step of 2/255
      EXPECT_NEAR(out[2], static_cast<float>(i) / 150.0f, 1.01f / 255.0f);
    });
    EXPECT_EQ(hits, i < 50 ? 0 : 1) << i;
  }
}

}  // namespace
}  // namespace farsight::appearance::pyramid
