#pragma once
// Per-input standardisation to zero mean and unit variance (H §II.A: "The
// inputs are adjusted to be zero mean with unit variance"), shared by the MLP
// and every baseline classifier.
//
// Samples are rows, inputs are columns. An input whose spread in the fitted
// data is (numerically) zero carries no information: it is mapped to 0 for
// every sample rather than divided by ~0. Immutable after construction;
// const methods are thread safe.
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"

namespace farsight::learn {

class Standardizer {
 public:
  Standardizer() = default;

  // Population mean and standard deviation of each column of `samples`,
  // weighted by `weights` (one >= 0 per row; empty = all 1, so a zero-weight
  // sample has no influence). Errors: no rows, no columns, a non-finite
  // value (names row and column), bad weights or a zero weight sum.
  static Result<Standardizer> fit(const Eigen::MatrixXd& samples, const Eigen::VectorXd& weights = {});
  // From stored moments (model files): equal lengths, finite, stddev >= 0.
  static Result<Standardizer> fromMoments(const Eigen::VectorXd& mean, const Eigen::VectorXd& stddev);

  int dimension() const { return static_cast<int>(mean_.size()); }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& stddev() const { return stddev_; }
  // Inputs treated as constant (mapped to 0), by column index.
  std::vector<int> constantInputs() const;

  // (x - mean) / stddev per column; error when the column count differs.
  Result<Eigen::MatrixXd> apply(const Eigen::MatrixXd& samples) const;
  // Float fast path for run-time classification; same error.
  Result<Eigen::MatrixXf> apply(const Eigen::MatrixXf& samples) const;

 private:
  Standardizer(Eigen::VectorXd mean, Eigen::VectorXd stddev);

  Eigen::VectorXd mean_;
  Eigen::VectorXd stddev_;
  Eigen::RowVectorXd scale_;  // 1 / stddev, or 0 for a constant input
  Eigen::RowVectorXf mean_f_;
  Eigen::RowVectorXf scale_f_;
};

}  // namespace farsight::learn
