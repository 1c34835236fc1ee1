#include "common/learn/train.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "common/grid/cost.hpp"

namespace farsight::learn {

Status TrainConfig::validate() const {
  if (hidden_units < 1) return makeError("train.hidden_units: must be >= 1");
  if (!(weight_decay >= 0.0) || !std::isfinite(weight_decay)) return makeError("train.weight_decay: must be >= 0");
  if (iterations < 1) return makeError("train.iterations: must be >= 1");
  if (!(x_tolerance >= 0.0)) return makeError("train.x_tolerance: must be >= 0");
  if (!(f_tolerance >= 0.0)) return makeError("train.f_tolerance: must be >= 0");
  for (double c : class_costs) {
    if (!std::isfinite(c)) return makeError("train.class_costs: must be finite");
  }
  return okStatus();
}

Eigen::MatrixXi confusionMatrix(const Eigen::VectorXi& truth, const Eigen::VectorXi& predicted, int class_count) {
  Eigen::MatrixXi c = Eigen::MatrixXi::Zero(class_count, class_count);
  for (Eigen::Index i = 0; i < std::min(truth.size(), predicted.size()); ++i) {
    if (truth(i) >= 0 && truth(i) < class_count && predicted(i) >= 0 && predicted(i) < class_count) {
      ++c(truth(i), predicted(i));
    }
  }
  return c;
}

std::string TrainReport::text(const std::vector<std::string>& class_names) const {
  std::ostringstream out;
  out << std::fixed << std::setprecision(4) << "error=" << error << " error_per_sample=" << error_per_sample
      << std::setprecision(2) << " training_error_pct=" << training_error_pct << " iterations=" << iterations
      << " stop=" << toString(stop) << "\n";
  std::size_t width = 9;
  for (const auto& n : class_names) width = std::max(width, n.size() + 1);
  out << std::setw(static_cast<int>(width)) << "true\\pred";
  for (Eigen::Index k = 0; k < confusion.cols(); ++k) {
    out << std::setw(static_cast<int>(width)) << (k < static_cast<Eigen::Index>(class_names.size()) ? class_names[k] : "?");
  }
  out << "\n";
  for (Eigen::Index r = 0; r < confusion.rows(); ++r) {
    out << std::setw(static_cast<int>(width)) << (r < static_cast<Eigen::Index>(class_names.size()) ? class_names[r] : "?");
    for (Eigen::Index k = 0; k < confusion.cols(); ++k) out << std::setw(static_cast<int>(width)) << confusion(r, k);
    out << "\n";
  }
  return out.str();
}

Result<ScgResult> fitMlp(Mlp& mlp, const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                         const Eigen::VectorXd& sample_weights, double weight_decay, std::uint32_t seed,
                         const ScgConfig& scg, const ScgCallback& callback) {
  if (inputs.rows() != targets.rows() || inputs.cols() != mlp.inputCount() || targets.cols() != mlp.outputCount() ||
      (sample_weights.size() != 0 && sample_weights.size() != inputs.rows())) {
    return makeError("fit_mlp: inputs, targets, weights and network sizes disagree");
  }
  mlp.initialise(seed);
  Mlp probe = mlp;  // evaluated at trial weights; `mlp` receives the result
  const Objective objective = [&](const Eigen::VectorXd& w, Eigen::VectorXd* gradient) {
    // Weights from SCG are finite unless the objective was; a failed set leaves NaN to reject the step.
    if (!probe.setWeights(w)) return std::numeric_limits<double>::quiet_NaN();
    return probe.error(inputs, targets, sample_weights, weight_decay, gradient);
  };
  auto result = minimiseScg(objective, mlp.weights(), scg, callback);
  if (!result) return result.error();
  if (auto st = mlp.setWeights(result->x); !st) return st.error();
  return result;
}

Result<TrainedModel> train(const LabelledSet& set, const TrainConfig& config, const TrainCallback& callback) {
  if (auto st = config.validate(); !st) return st.error();
  if (auto st = set.validate(); !st) return st.error();
  if (set.size() < 2) return makeError("train: the labelled set '" + set.name + "' has fewer than 2 samples");
  const int k = set.classCount();
  std::vector<double> costs = config.class_costs;
  if (costs.empty()) {
    if (k != grid::kClassCount) {
      return makeError("train.class_costs: needed for " + std::to_string(k) + " classes (the defaults are for " +
                       std::to_string(grid::kClassCount) + ")");
    }
    costs.assign(grid::kClassCosts.begin(), grid::kClassCosts.end());
  }
  if (static_cast<int>(costs.size()) != k) {
    return makeError("train.class_costs: " + std::to_string(costs.size()) + " costs for " + std::to_string(k) +
                     " classes");
  }

  const Eigen::MatrixXd raw = set.featureMatrix();
  const Eigen::VectorXd weights = config.use_sample_weights ? set.weights() : Eigen::VectorXd();
  auto standardizer = Standardizer::fit(raw, weights);
  if (!standardizer) return makeError("train: " + standardizer.error().message);
  const Eigen::MatrixXd x = std::move(standardizer->apply(raw).value());
  const Eigen::VectorXi labels = set.labels();
  const Eigen::MatrixXd t = oneHot(labels, k);

  auto mlp = Mlp::create(set.featureCount(), config.hidden_units, k);
  if (!mlp) return mlp.error();
  ScgConfig scg;
  scg.max_iterations = config.iterations;
  scg.x_tolerance = config.x_tolerance;
  scg.f_tolerance = config.f_tolerance;
  ScgCallback scg_callback;
  if (callback) {
    scg_callback = [&](const ScgProgress& p) { return callback(TrainProgress{p.iteration, p.max_iterations, p.value}); };
  }
  auto fit = fitMlp(*mlp, x, t, weights, config.weight_decay, config.seed, scg, scg_callback);
  if (!fit) return fit.error();

  TrainedModel out;
  out.model.input_names = set.feature_names;
  out.model.class_names = set.class_names;
  out.model.standardizer = std::move(*standardizer);
  out.model.mlp = std::move(*mlp);
  out.model.class_costs = costs;

  const Eigen::VectorXi predicted = argmaxRows(out.model.mlp.forward(x));
  auto& r = out.report;
  r.error = fit->value;
  const double total_weight = weights.size() != 0 ? weights.sum() : static_cast<double>(set.size());
  r.error_per_sample = total_weight > 0.0 ? out.model.mlp.error(x, t, weights, 0.0, nullptr) / total_weight : 0.0;
  r.confusion = confusionMatrix(labels, predicted, k);
  r.training_error_pct = 100.0 * (1.0 - static_cast<double>(r.confusion.trace()) / set.size());
  r.iterations = fit->iterations;
  r.stop = fit->stop;

  auto& info = out.model.training;
  info.seed = config.seed;
  info.data_set = set.name;
  info.sample_count = set.size();
  info.hidden_units = config.hidden_units;
  info.weight_decay = config.weight_decay;
  info.iterations = r.iterations;
  info.error = r.error;
  info.error_per_sample = r.error_per_sample;
  info.training_error_pct = r.training_error_pct;
  return out;
}

}  // namespace farsight::learn
