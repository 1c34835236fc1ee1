// planOnMap: plans where the map is open, and when a ring of lethal cells
// closes the start in, names the layers the ring is made of.

#include <gtest/gtest.h>

#include <cmath>

#include "tools/farsight/plan_on_map.hpp"

namespace farsight::cli {
namespace {

constexpr double kRes = 0.2;  // the map's default resolution

// In the wedge x > 5 m, |y - 5| < x - 5 (an arc of the ring below) stereo
// knows only the ground within 1.8 m of (5, 5): appearance costs apply only
// where stereo knows nothing (H's merge).
bool inArc(double x, double y) { return x > 0 && std::abs(y) < x; }

map::LayeredMap openGround() {
  auto layers = map::LayeredMap::create();
  EXPECT_TRUE(layers.ok()) << layers.error().message;
  map::GeometryFrame ground;
  for (int iy = 0; iy < 100; ++iy) {
    for (int ix = 0; ix < 100; ++ix) {
      const double x = (ix + 0.5) * kRes - 5.0, y = (iy + 0.5) * kRes - 5.0;
      if (inArc(x, y) && std::hypot(x, y) > 1.8) continue;
      map::GeometryCell g;
      g.cell = {ix, iy};
      g.cost = 25;
      g.confidence = 0.5f;
      ground.cells.push_back(g);
    }
  }
  EXPECT_TRUE(layers->addGeometry(ground).ok());
  layers->update(0.0);
  return std::move(*layers);
}

// A ring of radius 2 m round (5, 5) m: stereo lethal, except the arc in
// x > 5 m (a quarter), which is left open or given to the appearance layer.
void addRing(map::LayeredMap& layers, bool appearance_arc) {
  map::GeometryFrame ring;
  ring.stamp_s = 1.0;
  for (int iy = 0; iy < 100; ++iy) {
    for (int ix = 0; ix < 100; ++ix) {
      const double x = (ix + 0.5) * kRes - 5.0, y = (iy + 0.5) * kRes - 5.0;
      if (std::abs(std::hypot(x, y) - 2.0) > 0.15) continue;
      const bool arc = inArc(x, y);
      if (arc && appearance_arc) {
        map::CostPatch cell;
        cell.stamp_s = 1.0;
        cell.origin = {ix, iy};
        cell.width = cell.height = 1;
        cell.cost = {255};
        cell.flags = {map::kPatchKnown | map::kPatchLethal};
        EXPECT_TRUE(layers.addAppearance(cell).ok());
        continue;
      }
      if (arc) continue;
      map::GeometryCell g;
      g.cell = {ix, iy};
      g.cost = 255;
      g.confidence = 0.9f;
      g.height_variation_m = 1.0f;
      g.lethal = true;
      ring.cells.push_back(g);
    }
  }
  EXPECT_TRUE(layers.addGeometry(ring).ok());
  layers.update(1.0);
}

planner::NavigatorConfig mapOnly(double escape_radius_m = 0.0) {
  planner::NavigatorConfig config;
  config.unknown_margin_m = 0.0;
  config.escape_radius_m = escape_radius_m;
  return config;
}

TEST(PlanOnMap, PlansThroughAnOpenRing) {
  map::LayeredMap layers = openGround();
  addRing(layers, false);
  auto report = planOnMap(layers, {5.0, 5.0}, {18.0, 5.0}, mapOnly());
  ASSERT_TRUE(report.ok()) << report.error().message;
  EXPECT_TRUE(report->planned) << report->why;
  EXPECT_NEAR(report->summary.length_m, 13.0, 1.5);
}

TEST(PlanOnMap, NamesTheLayersOfAClosedRing) {
  map::LayeredMap layers = openGround();
  addRing(layers, true);
  auto report = planOnMap(layers, {5.0, 5.0}, {18.0, 5.0}, mapOnly());
  ASSERT_TRUE(report.ok()) << report.error().message;
  ASSERT_FALSE(report->planned);
  EXPECT_NE(report->why.find("no path"), std::string::npos) << report->why;
  // Inside the ring: about pi (2 - 0.15 - 0.45)^2 m^2 of passable cells.
  const double inside_cells = M_PI * 1.4 * 1.4 / (kRes * kRes);
  EXPECT_NEAR(static_cast<double>(report->reachable_cells), inside_cells, 0.35 * inside_cells);
  // The start's region ends at the inflation of the ring's cells: three
  // quarters of it stereo, one quarter appearance.
  const auto stereo = report->boundary_inflated[static_cast<std::size_t>(map::CellSource::kStereo)];
  const auto appearance = report->boundary_inflated[static_cast<std::size_t>(map::CellSource::kAppearance)];
  EXPECT_GT(appearance, 0u);
  EXPECT_NEAR(static_cast<double>(stereo) / static_cast<double>(stereo + appearance), 0.75, 0.1);
  EXPECT_EQ(report->boundary_cells, stereo + appearance + report->boundary_other +
                                        report->boundary_lethal[static_cast<std::size_t>(map::CellSource::kStereo)] +
                                        report->boundary_lethal[static_cast<std::size_t>(map::CellSource::kAppearance)]);
}

TEST(PlanOnMap, AnEscapeThroughTheWallStillSaysWhatTheWallIs) {
  map::LayeredMap layers = openGround();
  addRing(layers, true);
  auto report = planOnMap(layers, {5.0, 5.0}, {18.0, 5.0}, mapOnly(3.0));
  ASSERT_TRUE(report.ok()) << report.error().message;
  ASSERT_TRUE(report->planned);
  EXPECT_TRUE(report->summary.escaped);
  EXPECT_GT(report->boundary_cells, 0u);
  EXPECT_GT(report->boundary_inflated[static_cast<std::size_t>(map::CellSource::kStereo)], 0u);
}

TEST(PlanOnMap, AnEmptyMapIsAnError) {
  auto layers = map::LayeredMap::create();
  ASSERT_TRUE(layers.ok());
  auto report = planOnMap(*layers, {0.0, 0.0}, {1.0, 1.0}, mapOnly());
  ASSERT_FALSE(report.ok());
  EXPECT_NE(report.error().message.find("knows no cell"), std::string::npos);
}

}  // namespace
}  // namespace farsight::cli
