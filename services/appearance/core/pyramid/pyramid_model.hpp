#pragma once
// The N learner's model file: offline CNN weights, RBF centres and the
// default classifier weights, with the pyramid geometry they were trained
// on (format: pyramid_model.proto, a versioned protobuf message).
// Errors name the file and what was wrong ("model.pb: cnn.c1_weights: wrong
// shape"). Thread safe (no shared state).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "services/appearance/core/pyramid/pyramid_cnn.hpp"
#include "services/appearance/core/pyramid/pyramid_geometry.hpp"
#include "services/appearance/core/pyramid/window_features.hpp"

namespace farsight::appearance::pyramid {

inline constexpr std::uint32_t kPyramidModelFormatVersion = 1;

struct RbfModel {
  int window_rows = 0;
  int window_cols = 0;
  FeatureMatrix centres;             // centres x (rows cols 3)
  std::vector<float> betas;
  Eigen::VectorXf default_weights;   // centres + 1, bias last
};

struct PyramidModel {
  PyramidConfig pyramid;             // geometry the features were trained on
  std::optional<CnnWeights> cnn;
  std::optional<RbfModel> rbf;
  std::string description;
  Status validate() const;
};

Status savePyramidModel(const PyramidModel& model, const std::string& path);
Result<PyramidModel> loadPyramidModel(const std::string& path);

// The shipped model, models/pyramid_model.pb of this checkout (set by CMake;
// rebuilt by `make models`): what n-cnn and n-rbf load when model_path is empty.
std::string defaultPyramidModelPath();

// The pyramid settings a model's features depend on must match the
// learner's (band_rows, band_height_m, footline_row, detail_distance_m,
// ground_mean_target); error names the field.
Status checkModelGeometry(const PyramidConfig& model, const PyramidConfig& learner);

}  // namespace farsight::appearance::pyramid
