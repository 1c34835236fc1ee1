// H §II.A's reason for eight features rather than a height test: tall grass
// is tall, but a classifier that also sees density and the spread of the
// points does not call it lethal as height variation alone does. Run on the
// simulator's tall_grass scenario (grass fields beside stiff bushes and rocks)
// and the hay-bale cul-de-sac (for enough solid obstacles), with the shipped
// model, against the simulator's truth.
#include <gtest/gtest.h>

#include "tools/offline/sim_geometry_eval.hpp"

namespace farsight::offline {
namespace {

TEST(TallGrass, TrainedClassifierMarksFarLessGrassLethalThanHeightAlone) {
  auto classifier = geometry::CellClassifier::load(geometry::defaultGeometryModelPath());
  ASSERT_TRUE(classifier) << classifier.error().message;
  SimLabelConfig config;
  config.scenarios = {"tall_grass", "culdesac"};
  config.seconds_per_scenario = 20.0;
  config.seed = 4;  // not the training data's seed (1): another path, one that crosses the grass field
  constexpr double kLethalThreshold = 200.0;  // the service's initial threshold
  constexpr double kStepHeightM = 0.3;        // what a height test would use for this robot
  auto e = evaluateGeometryOnSim(config, *classifier, kLethalThreshold, kStepHeightM);
  ASSERT_TRUE(e) << e.error().message;

  using T = CellTally;
  const double grass_mlp = T::pct(e->tall_grass.lethal_by_mlp, e->tall_grass.cells);
  const double grass_step = T::pct(e->tall_grass.lethal_by_step, e->tall_grass.cells);
  const double obstacles_mlp = T::pct(e->lethal.lethal_by_mlp, e->lethal.cells);
  const double obstacles_step = T::pct(e->lethal.lethal_by_step, e->lethal.cells);
  RecordProperty("tall_grass_cells", e->tall_grass.cells);
  RecordProperty("tall_grass_lethal_pct_mlp", std::to_string(grass_mlp));
  RecordProperty("tall_grass_lethal_pct_step_height", std::to_string(grass_step));
  RecordProperty("obstacle_lethal_pct_mlp", std::to_string(obstacles_mlp));

  ASSERT_GT(e->tall_grass.cells, 2000);
  ASSERT_GT(e->lethal.cells, 100);
  // Height alone calls a third of the grass an obstacle ...
  EXPECT_GT(grass_step, 25.0);
  // ... while the MLP catches most real obstacles and passes most of the grass.
  EXPECT_GT(obstacles_mlp, 70.0);
  EXPECT_LT(grass_mlp, 0.5 * grass_step);
  EXPECT_LT(grass_mlp, 15.0);
  // The classifiers compared at one operating point: a height threshold set to
  // catch exactly as many of the obstacles as the MLP does (the MLP's recall
  // moves by a few points with its training seed; 0.3 m's is 76 % here) calls
  // several times as much of the grass lethal.
  const double grass_equal_recall = T::pct(e->tall_grass.lethal_by_equal_recall, e->tall_grass.cells);
  RecordProperty("tall_grass_lethal_pct_equal_recall_height", std::to_string(grass_equal_recall));
  RecordProperty("obstacle_lethal_pct_step_height", std::to_string(obstacles_step));
  EXPECT_LT(grass_mlp, 0.5 * grass_equal_recall);
  // Inside the field, seen from above rather than at its front face, the
  // blades let rays through and the MLP calls almost none of it lethal.
  const double interior_mlp = T::pct(e->tall_grass_interior.lethal_by_mlp, e->tall_grass_interior.cells);
  const double interior_step = T::pct(e->tall_grass_interior.lethal_by_step, e->tall_grass_interior.cells);
  RecordProperty("tall_grass_interior_lethal_pct_mlp", std::to_string(interior_mlp));
  ASSERT_GT(e->tall_grass_interior.cells, 1000);
  EXPECT_LT(interior_mlp, 8.0);
  EXPECT_LT(interior_mlp, 0.25 * interior_step);
  // And it scores the grass as what it is, intermediate on average (H: 100).
  EXPECT_GT(e->mean_tall_grass_cost, 60.0);
  EXPECT_LT(e->mean_tall_grass_cost, 150.0);
}

}  // namespace
}  // namespace farsight::offline
