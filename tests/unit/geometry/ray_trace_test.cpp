// traverseCells: exact cells and t intervals on hand-checked segments, and on
// random segments the same cells as dense sampling along the segment.

#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "services/geometry/core/ray_trace.hpp"

namespace farsight::geometry {
namespace {

struct Visit {
  int ix, iy;
  float t_in, t_out;
  bool at_b;
};

std::vector<Visit> trace(float ax, float ay, float bx, float by, int n, bool* hit_window = nullptr) {
  std::vector<Visit> visits;
  const bool hit = traverseCells(ax, ay, bx, by, CellBox::square(n), [&](int ix, int iy, float t0, float t1, bool at_b) {
    visits.push_back({ix, iy, t0, t1, at_b});
  });
  if (hit_window) *hit_window = hit;
  return visits;
}

TEST(TraverseCells, AxisAlignedSegmentInsideTheWindow) {
  const auto v = trace(0.5f, 0.5f, 3.5f, 0.5f, 5);
  ASSERT_EQ(v.size(), 4u);
  const float edges[] = {0.0f, 1.0f / 6.0f, 0.5f, 5.0f / 6.0f, 1.0f};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(v[i].ix, i);
    EXPECT_EQ(v[i].iy, 0);
    EXPECT_NEAR(v[i].t_in, edges[i], 1e-6);
    EXPECT_NEAR(v[i].t_out, edges[i + 1], 1e-6);
    EXPECT_EQ(v[i].at_b, i == 3);
  }
}

TEST(TraverseCells, SegmentLeavingTheWindowIsClippedAndNotAtB) {
  const auto v = trace(0.5f, 0.5f, 10.5f, 0.5f, 5);
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(v.back().ix, 4);
  EXPECT_FALSE(v.back().at_b);
  EXPECT_NEAR(v.back().t_out, 0.45f, 1e-6);
}

TEST(TraverseCells, SegmentEnteringFromOutside) {
  const auto v = trace(-3.5f, 2.5f, 1.5f, 2.5f, 5);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].ix, 0);
  EXPECT_EQ(v[0].iy, 2);
  EXPECT_NEAR(v[0].t_in, 0.7f, 1e-6);
  EXPECT_EQ(v[1].ix, 1);
  EXPECT_TRUE(v[1].at_b);
}

TEST(TraverseCells, DiagonalSegmentStepsOneAxisAtATime) {
  const auto v = trace(0.25f, 0.5f, 2.75f, 2.25f, 4);
  ASSERT_FALSE(v.empty());
  for (std::size_t i = 1; i < v.size(); ++i) {
    EXPECT_EQ(std::abs(v[i].ix - v[i - 1].ix) + std::abs(v[i].iy - v[i - 1].iy), 1);
  }
  EXPECT_EQ(v.back().ix, 2);
  EXPECT_EQ(v.back().iy, 2);
}

TEST(TraverseCells, MissingSegmentVisitsNothing) {
  bool hit = true;
  EXPECT_TRUE(trace(-1.0f, -1.0f, -2.0f, 3.0f, 5, &hit).empty());
  EXPECT_FALSE(hit);
  EXPECT_TRUE(trace(6.0f, 1.0f, 9.0f, 1.0f, 5, &hit).empty());
  EXPECT_FALSE(hit);
}

TEST(TraverseCells, ClipsToABoxOffTheOrigin) {
  std::vector<Visit> v;
  const bool hit = traverseCells(0.5f, 3.5f, 9.5f, 3.5f, CellBox{2, 3, 6, 5}, [&](int ix, int iy, float t0, float t1, bool b) {
    v.push_back({ix, iy, t0, t1, b});
  });
  EXPECT_TRUE(hit);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v.front().ix, 2);
  EXPECT_EQ(v.back().ix, 5);
  EXPECT_EQ(v.back().iy, 3);
  EXPECT_NEAR(v.front().t_in, 1.5f / 9.0f, 1e-6);
  EXPECT_NEAR(v.back().t_out, 5.5f / 9.0f, 1e-6);
  EXPECT_FALSE(v.back().at_b);
}

TEST(TraverseCells, DegenerateSegmentVisitsItsCell) {
  const auto v = trace(2.5f, 1.5f, 2.5f, 1.5f, 5);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].ix, 2);
  EXPECT_EQ(v[0].iy, 1);
  EXPECT_TRUE(v[0].at_b);
}

TEST(TraverseCells, RandomSegmentsMatchDenseSampling) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coord(-6.0f, 26.0f);
  constexpr int n = 20;
  for (int trial = 0; trial < 500; ++trial) {
    const float ax = coord(rng), ay = coord(rng), bx = coord(rng), by = coord(rng);
    const auto v = trace(ax, ay, bx, by, n);
    std::set<std::pair<int, int>> visited;
    for (std::size_t i = 0; i < v.size(); ++i) {
      visited.insert({v[i].ix, v[i].iy});
      ASSERT_LE(v[i].t_in, v[i].t_out);
      if (i > 0) {
        ASSERT_EQ(v[i].t_in, v[i - 1].t_out);  // contiguous
      }
      // A piece of positive length lies in the cell it is reported for.
      if (v[i].t_out - v[i].t_in > 1e-4f) {
        const float tm = 0.5f * (v[i].t_in + v[i].t_out);
        EXPECT_EQ(static_cast<int>(std::floor(ax + (bx - ax) * tm)), v[i].ix) << "trial " << trial;
        EXPECT_EQ(static_cast<int>(std::floor(ay + (by - ay) * tm)), v[i].iy) << "trial " << trial;
      }
    }
    // Every cell dense sampling finds inside the window is visited.
    for (int s = 0; s <= 4000; ++s) {
      const float t = static_cast<float>(s) / 4000.0f;
      const float x = ax + (bx - ax) * t, y = ay + (by - ay) * t;
      if (x < 0.0f || y < 0.0f || x >= n || y >= n) continue;
      const std::pair<int, int> cell{static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y))};
      EXPECT_TRUE(visited.count(cell)) << "trial " << trial << " missed " << cell.first << "," << cell.second;
    }
    const bool b_inside = bx >= 0.0f && by >= 0.0f && bx < n && by < n;
    if (b_inside) {
      ASSERT_FALSE(v.empty());
      EXPECT_TRUE(v.back().at_b);
      EXPECT_EQ(v.back().ix, static_cast<int>(std::floor(bx)));
      EXPECT_EQ(v.back().iy, static_cast<int>(std::floor(by)));
    } else if (!v.empty()) {
      EXPECT_FALSE(v.back().at_b);
    }
  }
}

}  // namespace
}  // namespace farsight::geometry
