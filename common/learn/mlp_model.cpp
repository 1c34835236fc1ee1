#include "common/learn/mlp_model.hpp"

#include <cassert>
#include <cmath>
#include <numeric>
#include <string>

namespace farsight::learn {
namespace {

template <typename Matrix>
Status checkFeatures(const Matrix& features, int inputs) {
  if (features.cols() != inputs) {
    return makeError("model: features have " + std::to_string(features.cols()) + " columns, the model takes " +
                     std::to_string(inputs));
  }
  if (!features.allFinite()) {
    for (Eigen::Index r = 0; r < features.rows(); ++r) {
      for (Eigen::Index c = 0; c < features.cols(); ++c) {
        if (!std::isfinite(features(r, c))) {
          return makeError("model: feature row " + std::to_string(r) + " column " + std::to_string(c) +
                           " is not finite");
        }
      }
    }
  }
  return okStatus();
}

template <typename Matrix>
Eigen::VectorXi argmaxImpl(const Matrix& m) {
  Eigen::VectorXi out(m.rows());
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    Eigen::Index best = 0;
    m.row(r).maxCoeff(&best);
    out(r) = static_cast<int>(best);
  }
  return out;
}

}  // namespace

double costFromActivations(const Eigen::Ref<const Eigen::VectorXd>& activations, std::span<const double> costs) {
  assert(static_cast<std::size_t>(activations.size()) == costs.size());
  const double sum = activations.sum();
  if (!(sum > 0.0)) return std::accumulate(costs.begin(), costs.end(), 0.0) / static_cast<double>(costs.size());
  double weighted = 0.0;
  for (Eigen::Index i = 0; i < activations.size(); ++i) weighted += activations(i) * costs[static_cast<std::size_t>(i)];
  return weighted / sum;  // H §II.A
}

Eigen::VectorXf costsFromActivations(const Eigen::MatrixXf& activations, std::span<const double> costs) {
  assert(static_cast<std::size_t>(activations.cols()) == costs.size());
  Eigen::VectorXf s(activations.cols());
  for (Eigen::Index k = 0; k < s.size(); ++k) s(k) = static_cast<float>(costs[static_cast<std::size_t>(k)]);
  const float mean_cost = s.mean();
  const Eigen::VectorXf sums = activations.rowwise().sum();
  Eigen::VectorXf out = (activations * s).cwiseQuotient(sums);
  for (Eigen::Index r = 0; r < out.size(); ++r) {
    if (!(sums(r) > 0.0f)) out(r) = mean_cost;
  }
  return out;
}

Status MlpModel::validate() const {
  const int k = mlp.outputCount();
  if (mlp.inputCount() < 1) return makeError("model: empty network");
  if (standardizer.dimension() != mlp.inputCount()) {
    return makeError("model: standardizer has " + std::to_string(standardizer.dimension()) + " inputs, network " +
                     std::to_string(mlp.inputCount()));
  }
  if (static_cast<int>(input_names.size()) != mlp.inputCount()) {
    return makeError("model.input_names: " + std::to_string(input_names.size()) + " names for " +
                     std::to_string(mlp.inputCount()) + " inputs");
  }
  if (static_cast<int>(class_names.size()) != k) {
    return makeError("model.class_names: " + std::to_string(class_names.size()) + " names for " + std::to_string(k) +
                     " outputs");
  }
  if (static_cast<int>(class_costs.size()) != k) {
    return makeError("model.class_costs: " + std::to_string(class_costs.size()) + " costs for " + std::to_string(k) +
                     " outputs");
  }
  for (double c : class_costs) {
    if (!std::isfinite(c)) return makeError("model.class_costs: not finite");
  }
  return okStatus();
}

Result<Eigen::MatrixXf> MlpModel::activations(const Eigen::MatrixXf& features) const {
  if (auto st = checkFeatures(features, mlp.inputCount()); !st) return st.error();
  auto standardised = standardizer.apply(features);
  if (!standardised) return standardised.error();
  return mlp.forward(*standardised);
}

Result<Eigen::VectorXf> MlpModel::costs(const Eigen::MatrixXf& features) const {
  auto a = activations(features);
  if (!a) return a.error();
  return costsFromActivations(*a, class_costs);
}

Result<Eigen::VectorXi> MlpModel::classes(const Eigen::MatrixXf& features) const {
  auto a = activations(features);
  if (!a) return a.error();
  return argmaxRows(*a);
}

Result<double> MlpModel::cost(const Eigen::VectorXd& features) const {
  const Eigen::MatrixXd row = features.transpose();
  if (auto st = checkFeatures(row, mlp.inputCount()); !st) return st.error();
  auto standardised = standardizer.apply(row);
  if (!standardised) return standardised.error();
  const Eigen::VectorXd a = mlp.forward(Eigen::VectorXd(standardised->row(0).transpose()));
  return costFromActivations(a, class_costs);
}

Eigen::VectorXi argmaxRows(const Eigen::MatrixXf& m) { return argmaxImpl(m); }
Eigen::VectorXi argmaxRows(const Eigen::MatrixXd& m) { return argmaxImpl(m); }

}  // namespace farsight::learn
