#pragma once
// N §IV-D's online classifier: logistic regression y = g(W'D) on a window's
// feature vector D (plus a bias), trained by stochastic gradient descent on
// the cross-entropy loss, dL/dW = -(y - g(W'D)) D, with weight decay towards
// a previously learned set of default weights (the regulariser N names):
//   W <- W - eta * ((g(W'D) - y) D + lambda (W - W_default)).
// Labels: 1 = not traversable (obstacle), 0 = traversable. Not thread safe.
#include <Eigen/Core>

#include "services/appearance/core/pyramid/window_features.hpp"

namespace farsight::appearance::pyramid {

class OnlineLogistic {
 public:
  // default_weights: dim + 1 values, the bias last.
  explicit OnlineLogistic(Eigen::VectorXf default_weights);

  int dim() const { return static_cast<int>(weights_.size()) - 1; }
  float logit(const float* features) const;
  float probability(const float* features) const;
  // P(obstacle) of every row of `features`.
  void predict(const FeatureMatrix& features, Eigen::VectorXf& probability) const;
  // One SGD step on one sample; returns its loss before the step.
  float sgdStep(const float* features, bool obstacle, float learning_rate, float weight_decay);
  void reset() { weights_ = defaults_; }

  const Eigen::VectorXf& weights() const { return weights_; }
  const Eigen::VectorXf& defaultWeights() const { return defaults_; }

 private:
  Eigen::VectorXf weights_;
  Eigen::VectorXf defaults_;
};

}  // namespace farsight::appearance::pyramid
