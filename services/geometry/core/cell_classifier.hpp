#pragma once
// The geometry classifier of H §II.A at run time: a cell's features ->
// standardised -> MLP (one tanh hidden layer, logistic outputs over low,
// intermediate, high, lethal) -> cost = sum a_i s_i / sum a_i with
// s = 25, 100, 150, 255. The model names its inputs; they are looked up among
// the 13 columns a cell has (H's eight, then J's five), so one model file
// fits any selection `farsight train geometry --features` made.
//
// Not thread safe (one feature buffer is reused across calls).
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"
#include "common/learn/mlp_model.hpp"
#include "services/geometry/core/cell_record.hpp"

namespace farsight::geometry {

// The 13 feature columns of a cell in the order `farsight label` writes
// them: kCellFeatureNames, then kVoxelFeatureNames.
std::vector<std::string> cellFeatureNames();
// Column `column` (0..12) of that order.
float cellFeatureColumn(const CellRecord& cell, int column);

// The model shipped with the sources (models/geometry_mlp.pb, `make models`).
std::string defaultGeometryModelPath();

struct CellClass {
  std::array<float, 4> activations{};  // low, intermediate, high, lethal
  std::uint8_t cost = 0;               // H scale, rounded
};

class CellClassifier {
 public:
  // Errors: a model input that is not a cell feature, or not 4 classes.
  static Result<CellClassifier> create(learn::MlpModel model);
  // Loads a model file (farsight train geometry). Errors name the file.
  static Result<CellClassifier> load(const std::string& path);

  // Classifies every cell; `out` is resized to cells.size(). Errors only on a
  // model that cannot evaluate (a corrupt weight count).
  Status classify(std::span<const CellRecord> cells, std::vector<CellClass>& out);

  const learn::MlpModel& model() const { return model_; }

 private:
  CellClassifier(learn::MlpModel model, std::vector<int> columns);

  learn::MlpModel model_;
  std::vector<int> columns_;  // model input i = cell feature column columns_[i]
  Eigen::MatrixXf features_;
};

}  // namespace farsight::geometry
