// classifyCells, the service's last per-frame step: the classifier's cost,
// a negative obstacle's floor lethal whatever the classifier says, every
// cell observed by the lethal threshold (so a bumper hit can blame it).
#include <gtest/gtest.h>

#include "common/grid/cell_index.hpp"
#include "common/learn/model_io.hpp"
#include "services/geometry/core/cell_costing.hpp"

namespace farsight::geometry {
namespace {

CellClassifier shippedClassifier() {
  auto model = learn::loadMlpModel(defaultGeometryModelPath());
  EXPECT_TRUE(model) << model.error().message;
  auto classifier = CellClassifier::create(model ? std::move(*model) : learn::MlpModel{});
  EXPECT_TRUE(classifier) << classifier.error().message;
  return std::move(*classifier);
}

// Flat, dense ground: cheap to the classifier.
CellRecord flatCell(grid::CellIndex cell) {
  CellRecord c;
  c.cell = cell;
  c.features[kHeightVariation] = 0.02F;
  c.features[kDensity] = 0.9F;
  c.features[kPointCount] = 20.0F;
  c.voxel_features[kRhoMax] = 0.25F;
  c.confidence = 0.8F;
  return c;
}

TEST(ClassifyCells, KeepsTheClassifiersCostAndMakesDitchFloorsLethal) {
  CellClassifier classifier = shippedClassifier();
  auto lethal = LethalThreshold::create({});  // initial threshold 200
  ASSERT_TRUE(lethal) << lethal.error().message;
  const grid::CellIndex ahead = grid::cellOf(10.6, 2.0, 0.2);
  std::vector<CellRecord> cells{flatCell({ahead.ix - 3, ahead.iy}), flatCell(ahead)};
  cells[1].negative_obstacle = true;  // the same shape, but the floor of a ditch

  std::vector<CellClass> classes;
  std::vector<ClassifiedCell> out;
  ASSERT_TRUE(classifyCells(cells, 1.0, classifier, *lethal, classes, out));
  ASSERT_EQ(out.size(), 2u);
  std::vector<CellClass> expected;
  ASSERT_TRUE(classifier.classify(cells, expected));
  EXPECT_EQ(out[0].cost, expected[0].cost);
  EXPECT_EQ(out[0].activations, expected[0].activations);
  EXPECT_LT(out[0].cost, 200);
  EXPECT_FALSE(out[0].lethal);
  EXPECT_EQ(out[1].cost, 255);
  EXPECT_TRUE(out[1].lethal);
  EXPECT_EQ(out[1].record.cell, ahead);

  // Both were observed: a bumper hit with the ditch cell under the bumper
  // blames it, at the cost the service published.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(10.0, 2.0, 0.0);
  const BlameResult blame = lethal->onBumper({4.0, T, T * Eigen::Vector3d(0.45, 0.0, 0.3)});
  ASSERT_TRUE(blame.found);
  EXPECT_EQ(blame.culprit, ahead);
  EXPECT_EQ(blame.culprit_cost, 255.0);
}

TEST(ClassifyCells, NoCellsGiveNoOutput) {
  CellClassifier classifier = shippedClassifier();
  auto lethal = LethalThreshold::create({});
  ASSERT_TRUE(lethal);
  std::vector<CellClass> classes;
  std::vector<ClassifiedCell> out(3);
  ASSERT_TRUE(classifyCells({}, 0.0, classifier, *lethal, classes, out));
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace farsight::geometry
