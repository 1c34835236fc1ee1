#include "services/geometry/core/cell_classifier.hpp"

#include <algorithm>
#include <cmath>

#include "common/learn/model_io.hpp"

namespace farsight::geometry {

std::vector<std::string> cellFeatureNames() {
  std::vector<std::string> names;
  for (auto n : kCellFeatureNames) names.emplace_back(n);
  for (auto n : kVoxelFeatureNames) names.emplace_back(n);
  return names;
}

float cellFeatureColumn(const CellRecord& cell, int column) {
  return column < kCellFeatureCount ? cell.features[static_cast<std::size_t>(column)]
                                    : cell.voxel_features[static_cast<std::size_t>(column - kCellFeatureCount)];
}

std::string defaultGeometryModelPath() { return FARSIGHT_DEFAULT_GEOMETRY_MODEL; }

CellClassifier::CellClassifier(learn::MlpModel model, std::vector<int> columns)
    : model_(std::move(model)), columns_(std::move(columns)) {}

Result<CellClassifier> CellClassifier::create(learn::MlpModel model) {
  const auto names = cellFeatureNames();
  std::vector<int> columns;
  for (const auto& input : model.input_names) {
    const auto it = std::find(names.begin(), names.end(), input);
    if (it == names.end()) return makeError("unknown input feature '" + input + "'");
    columns.push_back(static_cast<int>(it - names.begin()));
  }
  if (model.class_costs.size() != 4) {
    return makeError("expected 4 classes (low, intermediate, high, lethal), the model has " +
                     std::to_string(model.class_costs.size()));
  }
  return CellClassifier(std::move(model), std::move(columns));
}

Result<CellClassifier> CellClassifier::load(const std::string& path) {
  auto model = learn::loadMlpModel(path);
  if (!model) return model.error();
  auto classifier = create(std::move(*model));
  if (!classifier) return makeError("model " + path + ": " + classifier.error().message);
  return classifier;
}

Status CellClassifier::classify(std::span<const CellRecord> cells, std::vector<CellClass>& out) {
  const auto n = static_cast<Eigen::Index>(cells.size());
  out.resize(cells.size());
  if (n == 0) return okStatus();
  features_.resize(n, static_cast<Eigen::Index>(columns_.size()));
  for (Eigen::Index i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < columns_.size(); ++j) {
      features_(i, static_cast<Eigen::Index>(j)) = cellFeatureColumn(cells[static_cast<std::size_t>(i)], columns_[j]);
    }
  }
  auto activations = model_.activations(features_);
  if (!activations) return activations.error();
  const Eigen::VectorXf costs = learn::costsFromActivations(*activations, model_.class_costs);  // H §II.A
  for (Eigen::Index i = 0; i < n; ++i) {
    CellClass& c = out[static_cast<std::size_t>(i)];
    for (int k = 0; k < 4; ++k) c.activations[static_cast<std::size_t>(k)] = (*activations)(i, k);
    c.cost = static_cast<std::uint8_t>(std::lround(std::clamp(costs(i), 0.0f, 255.0f)));
  }
  return okStatus();
}

}  // namespace farsight::geometry
