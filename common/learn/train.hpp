#pragma once
// Offline training of the H §II.A classifier: standardise the inputs, fit an
// Mlp with 1-of-K logistic targets by scaled conjugate gradient (NETLAB
// netopt(net, options, x, t, 'scg')), report the training error and the
// confusion matrix. Deterministic for a given seed. Thread safe (no shared state).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"
#include "common/learn/labelled_set.hpp"
#include "common/learn/mlp.hpp"
#include "common/learn/mlp_model.hpp"
#include "common/learn/scg.hpp"

namespace farsight::learn {

struct TrainConfig {
  int hidden_units = 10;
  double weight_decay = 0.01;  // alpha of 0.5 alpha |w|^2, on the summed error
  int iterations = 300;        // SCG iterations (NETLAB options(14))
  std::uint32_t seed = 1;      // weight initialisation
  double x_tolerance = 1e-7;   // SCG stopping tolerances (see ScgConfig)
  double f_tolerance = 1e-7;
  // Weight each sample's error and its share of the standardiser's moments by
  // LabelledSample::weight (weight 0 = ignored).
  bool use_sample_weights = true;
  // One per class; empty means common/grid kClassCosts (needs 4 classes).
  std::vector<double> class_costs;
  Status validate() const;  // errors name the field ("train.hidden_units: ...")
};

struct TrainProgress {
  int iteration = 0;
  int max_iterations = 0;
  double error = 0.0;  // current objective
};
// Called after each SCG iteration; return false to stop early (the model so far is kept).
using TrainCallback = std::function<bool(const TrainProgress&)>;

struct TrainReport {
  double error = 0.0;               // final objective
  double error_per_sample = 0.0;    // cross-entropy per sample, no decay
  double training_error_pct = 0.0;  // misclassified training samples [%]
  Eigen::MatrixXi confusion;        // K x K, row = true class, column = predicted
  int iterations = 0;
  ScgStop stop = ScgStop::kIterationLimit;
  // Human-readable summary: error figures and the confusion matrix with class names.
  std::string text(const std::vector<std::string>& class_names) const;
};

struct TrainedModel {
  MlpModel model;
  TrainReport report;
};

// Errors: invalid config or set, fewer than 2 samples, a class count that
// does not match class_costs.
Result<TrainedModel> train(const LabelledSet& set, const TrainConfig& config, const TrainCallback& callback = {});

// The optimisation step alone, on standardised inputs and K-column targets:
// initialises `mlp` from `seed` and minimises Mlp::error by SCG. Shared by
// train() and the cross-validated MLP classifier.
Result<ScgResult> fitMlp(Mlp& mlp, const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                         const Eigen::VectorXd& sample_weights, double weight_decay, std::uint32_t seed,
                         const ScgConfig& scg, const ScgCallback& callback = {});

// K x K counts (row = true, column = predicted); labels outside [0, K) are ignored.
Eigen::MatrixXi confusionMatrix(const Eigen::VectorXi& truth, const Eigen::VectorXi& predicted, int class_count);

}  // namespace farsight::learn
