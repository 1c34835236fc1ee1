// FrameBarrier (the map's lock-step inputs) and publishWindow: a frame is
// released once every source delivered it, in the sources' order whatever
// the arrival order; a stopped source does not make it hold everything; the
// published window covers the robot.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "services/map/core/frame_barrier.hpp"
#include "services/map/core/publish_window.hpp"
#include "tests/unit/map/map_test_util.hpp"

namespace farsight::map {
namespace {

GeometryFrame cellsAt(double stamp_s) {
  GeometryFrame f;
  f.stamp_s = stamp_s;
  f.cells.push_back(test::geometryCell(0, 0, 50, 0.5f));
  return f;
}

std::vector<std::string> sourcesOf(const FrameBarrier::Released& r) {
  std::vector<std::string> out;
  for (const auto& [source, input] : r.inputs) out.push_back(source);
  return out;
}

TEST(FrameBarrier, WithoutSourcesReleasesEveryInputAtOnce) {
  FrameBarrier barrier;
  const auto r = barrier.deliver("geometry:left", 1.0, LayerInput{cellsAt(1.0)});
  EXPECT_EQ(sourcesOf(r), std::vector<std::string>{"geometry:left"});
  EXPECT_FALSE(r.completed);
  EXPECT_TRUE(barrier.deliver("geometry:left", 1.0, std::nullopt).inputs.empty());
  EXPECT_EQ(barrier.pendingFrames(), 0u);
}

TEST(FrameBarrier, ReleasesACompleteFrameInTheSourcesOrder) {
  FrameBarrier barrier({"geometry:left", "appearance:left", "geometry:right"});
  // Arrival order differs from the list; one source delivers without an input.
  EXPECT_TRUE(barrier.deliver("geometry:right", 2.0, LayerInput{cellsAt(2.0)}).inputs.empty());
  EXPECT_TRUE(barrier.deliver("appearance:left", 2.0, LayerInput{test::uniformPatch({0, 0}, 2, 2, 100, 2.0)}).inputs.empty());
  const auto r = barrier.deliver("geometry:left", 2.0, std::nullopt);
  EXPECT_TRUE(r.completed);
  EXPECT_FALSE(r.given_up);
  EXPECT_EQ(sourcesOf(r), (std::vector<std::string>{"appearance:left", "geometry:right"}));
  EXPECT_TRUE(std::holds_alternative<CostPatch>(r.inputs[0].second));
  EXPECT_EQ(barrier.pendingFrames(), 0u);
}

TEST(FrameBarrier, AFrameCompletingReleasesTheEarlierIncompleteOnes) {
  FrameBarrier barrier({"a", "b"});
  (void)barrier.deliver("a", 1.0, LayerInput{cellsAt(1.0)});  // b never delivers 1.0
  (void)barrier.deliver("b", 2.0, LayerInput{cellsAt(2.0)});
  const auto r = barrier.deliver("a", 2.0, LayerInput{cellsAt(2.0)});
  EXPECT_TRUE(r.completed);
  ASSERT_EQ(r.inputs.size(), 3u);
  EXPECT_EQ(std::get<GeometryFrame>(r.inputs[0].second).stamp_s, 1.0);  // frame by frame
  EXPECT_EQ(sourcesOf(r), (std::vector<std::string>{"a", "a", "b"}));
  EXPECT_EQ(barrier.pendingFrames(), 0u);
}

TEST(FrameBarrier, GivesUpTheOldestFrameWhenASourceStopped) {
  FrameBarrier barrier({"a", "b"}, 3);
  for (int k = 0; k < 3; ++k) EXPECT_FALSE(barrier.deliver("a", k, LayerInput{cellsAt(k)}).given_up);
  const auto r = barrier.deliver("a", 3.0, LayerInput{cellsAt(3.0)});
  ASSERT_TRUE(r.given_up);
  EXPECT_EQ(r.given_up->first, 0.0);
  EXPECT_EQ(r.given_up->second, std::vector<std::string>{"b"});
  ASSERT_EQ(r.inputs.size(), 1u);
  EXPECT_EQ(std::get<GeometryFrame>(r.inputs[0].second).stamp_s, 0.0);
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(barrier.pendingFrames(), 3u);
  // A late delivery of a frame older than all held ones is given up at once.
  const auto late = barrier.deliver("a", -1.0, LayerInput{cellsAt(-1.0)});
  ASSERT_TRUE(late.given_up);
  EXPECT_EQ(late.given_up->first, -1.0);
  EXPECT_FALSE(late.completed);
  EXPECT_EQ(barrier.pendingFrames(), 3u);
}

TEST(PublishWindow, IsTheWindowAroundTheRobotOrTheKnownCellsAndTheRobot) {
  auto layers = LayeredMap::create({});
  ASSERT_TRUE(layers) << layers.error().message;
  const double res = layers->resolution();
  const auto cell = [res](double x, double y) { return grid::cellOf(x, y, res); };
  // Before anything is seen: the ground within 2 m of the robot.
  const CellBounds empty = publishWindow(*layers, {10.0, -4.0}, 0.0);
  EXPECT_EQ(empty.min_ix, cell(8.0, -6.0).ix);
  EXPECT_EQ(empty.min_iy, cell(8.0, -6.0).iy);
  EXPECT_EQ(empty.max_ix, cell(12.0, -2.0).ix + 1);
  EXPECT_EQ(empty.max_iy, cell(12.0, -2.0).iy + 1);

  // Known cells far from the robot widen it; the robot stays in.
  GeometryFrame far = cellsAt(1.0);
  far.cells[0].cell = cell(30.0, -4.0);
  ASSERT_TRUE(layers->addGeometry(far));
  layers->update(1.0);  // merged into the master, as the service does before publishing
  const CellBounds known = publishWindow(*layers, {10.0, -4.0}, 0.0);
  EXPECT_EQ(known.max_ix, cell(30.0, -4.0).ix + 1);
  EXPECT_EQ(known.min_ix, empty.min_ix);

  // A fixed window: window_m wide from the robot minus half of it.
  const CellBounds window = publishWindow(*layers, {10.0, -4.0}, 6.0);
  EXPECT_EQ(window.min_ix, cell(7.0, -7.0).ix);
  EXPECT_EQ(window.min_iy, cell(7.0, -7.0).iy);
  EXPECT_EQ(window.width(), static_cast<int>(std::ceil(6.0 / res)));
  EXPECT_EQ(window.height(), window.width());
  EXPECT_LT(window.max_ix, known.max_ix);  // the far cell is outside it
}

}  // namespace
}  // namespace farsight::map
