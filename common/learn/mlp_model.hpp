#pragma once
// A trained traversability classifier (H §II.A): standardiser + MLP + the
// cost of each output class. The same model classifies measured geometry
// (farsight-geometry) and colour-predicted geometry (farsight-appearance,
// H §II.B). Saved and loaded by model_io.hpp.
//
// cost = sum_i a_i s_i / sum_i a_i over the output activations a and class
// costs s (H §II.A; s = 25, 100, 150, 255 from common/grid/cost.hpp).
// Const methods are thread safe.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"
#include "common/learn/mlp.hpp"
#include "common/learn/standardizer.hpp"

namespace farsight::learn {

// How a model came about, stored with it.
struct TrainingInfo {
  std::uint64_t seed = 0;
  std::string data_set;
  int sample_count = 0;
  int hidden_units = 0;
  double weight_decay = 0.0;
  int iterations = 0;
  double error = 0.0;               // final objective (cross-entropy + decay)
  double error_per_sample = 0.0;    // cross-entropy per sample
  double training_error_pct = 0.0;  // misclassified training samples [%]
};

// H cost of one sample's activations; costs.size() must equal
// activations.size() (asserted). All-zero activations (only by underflow)
// give the mean of the costs.
double costFromActivations(const Eigen::Ref<const Eigen::VectorXd>& activations, std::span<const double> costs);
// Row-wise for N x K activations.
Eigen::VectorXf costsFromActivations(const Eigen::MatrixXf& activations, std::span<const double> costs);

struct MlpModel {
  std::vector<std::string> input_names;  // one per input
  std::vector<std::string> class_names;  // one per output
  Standardizer standardizer;
  Mlp mlp;
  std::vector<double> class_costs;       // one per output
  TrainingInfo training;

  // Sizes agree (names, standardiser, network, costs); costs finite.
  Status validate() const;

  // Run-time path: raw features (N x inputs, float) -> output activations
  // N x K, costs N, or the most active class per row. Errors: column count,
  // a non-finite feature (names the row and column).
  Result<Eigen::MatrixXf> activations(const Eigen::MatrixXf& features) const;
  Result<Eigen::VectorXf> costs(const Eigen::MatrixXf& features) const;
  Result<Eigen::VectorXi> classes(const Eigen::MatrixXf& features) const;
  // One raw sample (double path) -> its cost.
  Result<double> cost(const Eigen::VectorXd& features) const;
};

// Index of the largest value in each row.
Eigen::VectorXi argmaxRows(const Eigen::MatrixXf& m);
Eigen::VectorXi argmaxRows(const Eigen::MatrixXd& m);

}  // namespace farsight::learn
