// CellClassifier: model inputs looked up among a cell's 13 columns, the cost
// of H §II.A, and errors for models that do not fit.
#include <gtest/gtest.h>

#include "common/learn/model_io.hpp"
#include "services/geometry/core/cell_classifier.hpp"

namespace farsight::geometry {
namespace {

learn::MlpModel shippedModel() {
  auto model = learn::loadMlpModel(defaultGeometryModelPath());
  EXPECT_TRUE(model) << model.error().message;
  return model ? std::move(*model) : learn::MlpModel{};
}

CellRecord cellWith(float height_variation_m, float density) {
  CellRecord c;
  c.features[kHeightVariation] = height_variation_m;
  c.features[kDensity] = density;
  c.features[kPointCount] = 20.0F;
  c.voxel_features[kRhoMax] = 0.25F;
  return c;
}

TEST(CellClassifier, MatchesTheModelOnItsOwnColumns) {
  learn::MlpModel model = shippedModel();
  auto classifier = CellClassifier::create(model);
  ASSERT_TRUE(classifier) << classifier.error().message;
  const std::vector<CellRecord> cells{cellWith(0.02F, 0.9F), cellWith(0.6F, 0.95F)};
  std::vector<CellClass> out;
  ASSERT_TRUE(classifier->classify(cells, out));
  ASSERT_EQ(out.size(), 2u);
  const auto names = cellFeatureNames();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    Eigen::VectorXd x(static_cast<Eigen::Index>(model.input_names.size()));
    for (std::size_t j = 0; j < model.input_names.size(); ++j) {
      const auto column = std::find(names.begin(), names.end(), model.input_names[j]) - names.begin();
      x(static_cast<Eigen::Index>(j)) = cellFeatureColumn(cells[i], static_cast<int>(column));
    }
    auto cost = model.cost(x);
    ASSERT_TRUE(cost);
    EXPECT_NEAR(out[i].cost, *cost, 1.0) << "cell " << i;
    float sum = 0.0F;
    for (float a : out[i].activations) sum += a;
    EXPECT_GT(sum, 0.0F);
  }
}

TEST(CellClassifier, ColumnsAreHsEightThenJsFive) {
  CellRecord c;
  for (int k = 0; k < kCellFeatureCount; ++k) c.features[static_cast<std::size_t>(k)] = static_cast<float>(k);
  for (int k = 0; k < kVoxelFeatureCount; ++k) c.voxel_features[static_cast<std::size_t>(k)] = 100.0F + static_cast<float>(k);
  ASSERT_EQ(cellFeatureNames().size(), 13u);
  EXPECT_EQ(cellFeatureNames()[0], "height_variation_m");
  EXPECT_EQ(cellFeatureColumn(c, 7), 7.0F);
  EXPECT_EQ(cellFeatureColumn(c, 8), 100.0F);
  EXPECT_EQ(cellFeatureColumn(c, 12), 104.0F);
}

TEST(CellClassifier, RejectsModelsThatDoNotFitACell) {
  learn::MlpModel unknown_input = shippedModel();
  unknown_input.input_names[0] = "colour";
  auto a = CellClassifier::create(unknown_input);
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find("colour"), std::string::npos) << a.error().message;

  learn::MlpModel three_classes = shippedModel();
  three_classes.class_costs.pop_back();
  auto b = CellClassifier::create(three_classes);
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("4 classes"), std::string::npos) << b.error().message;

  auto missing = CellClassifier::load("/nonexistent/model.pb");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/nonexistent/model.pb"), std::string::npos) << missing.error().message;
}

TEST(CellClassifier, NoCellsIsNoWork) {
  auto classifier = CellClassifier::load(defaultGeometryModelPath());
  ASSERT_TRUE(classifier);
  std::vector<CellClass> out(3);
  ASSERT_TRUE(classifier->classify({}, out));
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace farsight::geometry
