// TiledGrid: tiles allocated on demand, negative indices, iteration over a
// bounding box, memory following the written area.

#include <map>
#include <utility>

#include <gtest/gtest.h>

#include "services/map/core/tiled_grid.hpp"

namespace farsight::map {
namespace {

TEST(TiledGridTest, ReadsDefaultUntilWrittenAndAllocatesOneTilePerArea) {
  TiledGrid<int> grid(64, -7);
  EXPECT_EQ(grid.get({3, 4}), -7);
  EXPECT_EQ(grid.find({3, 4}), nullptr);
  EXPECT_EQ(grid.tileCount(), 0u);
  grid.at({3, 4}) = 5;
  grid.at({63, 63}) = 6;  // same tile
  EXPECT_EQ(grid.tileCount(), 1u);
  grid.at({64, 0}) = 8;   // next tile in x
  grid.at({-1, -1}) = 9;  // tile (-1, -1)
  EXPECT_EQ(grid.tileCount(), 3u);
  EXPECT_EQ(grid.get({3, 4}), 5);
  EXPECT_EQ(grid.get({63, 63}), 6);
  EXPECT_EQ(grid.get({64, 0}), 8);
  EXPECT_EQ(grid.get({-1, -1}), 9);
  EXPECT_EQ(grid.get({-64, -64}), -7);  // same tile as (-1, -1), unwritten
  EXPECT_EQ((grid.tileOf({-1, -1})), (CellIndex{-1, -1}));
  EXPECT_EQ((grid.tileOf({-64, 0})), (CellIndex{-1, 0}));
  EXPECT_EQ((grid.tileOf({-65, 0})), (CellIndex{-2, 0}));
  EXPECT_EQ(grid.allocatedBounds(), (CellBounds{-64, -64, 128, 64}));
}

TEST(TiledGridTest, BytesFollowTheWrittenAreaNotItsExtent) {
  TiledGrid<double> grid(64);
  grid.at({0, 0}) = 1.0;
  const std::size_t one_tile = grid.bytesUsed();
  EXPECT_GE(one_tile, 64u * 64u * sizeof(double));
  // Two cells 1000 tiles apart cost two tiles, not the box between them.
  grid.at({64 * 1000, 64 * 1000}) = 2.0;
  EXPECT_EQ(grid.tileCount(), 2u);
  EXPECT_LT(grid.bytesUsed(), 3 * one_tile);
  grid.eraseTile({0, 0});
  EXPECT_EQ(grid.tileCount(), 1u);
  EXPECT_EQ(grid.get({0, 0}), 0.0);
  grid.clear();
  EXPECT_EQ(grid.tileCount(), 0u);
}

TEST(TiledGridTest, ForEachInVisitsExactlyTheAllocatedCellsInsideTheBounds) {
  TiledGrid<int> grid(8);
  for (int ix = -10; ix < 10; ++ix) grid.at({ix, 0}) = ix;
  // Tiles along y = 0 cover iy 0..7; the bounds cut x to [-3, 5) and y to [0, 2).
  std::map<std::pair<int, int>, int> seen;
  grid.forEachIn(CellBounds{-3, 0, 5, 2}, [&](CellIndex c, const int& v) { seen[{c.ix, c.iy}] = v; });
  EXPECT_EQ(seen.size(), 8u * 2u);
  for (int ix = -3; ix < 5; ++ix) {
    EXPECT_EQ((seen[{ix, 0}]), ix);
    EXPECT_EQ((seen[{ix, 1}]), 0);  // default inside an allocated tile
  }
  // Bounds over unallocated space visit nothing.
  int count = 0;
  grid.forEachIn(CellBounds{100, 100, 200, 200}, [&](CellIndex, const int&) { ++count; });
  EXPECT_EQ(count, 0);
  // Mutable iteration writes through.
  grid.forEachIn(CellBounds{0, 0, 1, 1}, [](CellIndex, int& v) { v = 42; });
  EXPECT_EQ(grid.get({0, 0}), 42);
}

TEST(TiledGridTest, BoundsArithmetic) {
  CellBounds b;
  EXPECT_TRUE(b.empty());
  EXPECT_EQ(b.cellCount(), 0u);
  b.include(CellIndex{2, 3});
  b.include(CellIndex{-1, 5});
  EXPECT_EQ(b, (CellBounds{-1, 3, 3, 6}));
  EXPECT_EQ(b.width(), 4);
  EXPECT_EQ(b.height(), 3);
  EXPECT_TRUE(b.contains({-1, 3}));
  EXPECT_FALSE(b.contains({3, 3}));
  EXPECT_EQ(b.intersect(CellBounds{0, 0, 10, 4}), (CellBounds{0, 3, 3, 4}));
  EXPECT_TRUE(b.intersect(CellBounds{10, 10, 11, 11}).empty());
}

}  // namespace
}  // namespace farsight::map
