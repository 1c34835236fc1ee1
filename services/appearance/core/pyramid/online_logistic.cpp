#include "services/appearance/core/pyramid/online_logistic.hpp"

#include <algorithm>
#include <cmath>

namespace farsight::appearance::pyramid {

OnlineLogistic::OnlineLogistic(Eigen::VectorXf default_weights)
    : weights_(default_weights), defaults_(std::move(default_weights)) {}

float OnlineLogistic::logit(const float* features) const {
  const int d = dim();
  return Eigen::Map<const Eigen::VectorXf>(features, d).dot(weights_.head(d)) + weights_[d];
}

float OnlineLogistic::probability(const float* features) const { return 1.0f / (1.0f + std::exp(-logit(features))); }

void OnlineLogistic::predict(const FeatureMatrix& features, Eigen::VectorXf& probability) const {
  const int d = dim();
  probability.noalias() = features * weights_.head(d);
  probability = (1.0f / (1.0f + (-(probability.array() + weights_[d])).exp())).matrix();
}

float OnlineLogistic::sgdStep(const float* features, bool obstacle, float learning_rate, float weight_decay) {
  const int d = dim();
  const float p = probability(features);
  const float y = obstacle ? 1.0f : 0.0f;
  const float pc = std::clamp(p, 1e-7f, 1.0f - 1e-7f);
  const float loss = -(y * std::log(pc) + (1.0f - y) * std::log(1.0f - pc));
  const float g = p - y;
  const Eigen::Map<const Eigen::VectorXf> x(features, d);
  weights_.head(d) -= learning_rate * (g * x + weight_decay * (weights_.head(d) - defaults_.head(d)));
  weights_[d] -= learning_rate * (g + weight_decay * (weights_[d] - defaults_[d]));
  return loss;
}

}  // namespace farsight::appearance::pyramid
