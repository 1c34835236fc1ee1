#include "common/learn/classifier.hpp"

#include <string>

namespace farsight::learn {

Status Classifier::train(const Eigen::MatrixXd& features, const Eigen::VectorXi& labels) {
  trained_ = false;
  if (features.rows() != labels.size()) {
    return makeError(name() + ": " + std::to_string(features.rows()) + " samples but " +
                     std::to_string(labels.size()) + " labels");
  }
  if (features.rows() < 2) return makeError(name() + ": fewer than 2 training samples");
  if (labels.minCoeff() < 0) return makeError(name() + ": negative label");
  auto standardizer = Standardizer::fit(features);
  if (!standardizer) return makeError(name() + ": " + standardizer.error().message);
  standardizer_ = std::move(*standardizer);
  class_count_ = labels.maxCoeff() + 1;
  const Eigen::MatrixXd inputs = std::move(standardizer_.apply(features).value());
  if (auto st = trainStandardised(inputs, labels, class_count_); !st) return makeError(name() + ": " + st.error().message);
  trained_ = true;
  return okStatus();
}

Result<Eigen::VectorXi> Classifier::predict(const Eigen::MatrixXd& features) const {
  if (!trained_) return makeError(name() + ": predict before a successful train");
  if (!features.allFinite()) return makeError(name() + ": features are not all finite");
  auto inputs = standardizer_.apply(features);
  if (!inputs) return makeError(name() + ": " + inputs.error().message);
  if (inputs->rows() == 0) return Eigen::VectorXi();
  return predictStandardised(*inputs);
}

}  // namespace farsight::learn
