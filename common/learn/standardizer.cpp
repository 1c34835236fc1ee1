#include "common/learn/standardizer.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace farsight::learn {
namespace {

// Relative spread below which an input counts as constant: far below any
// physical variation, far above the rounding noise of a mean of equal values.
constexpr double kRelativeMinStddev = 1e-12;

bool isConstant(double mean, double stddev) {
  return !(stddev > kRelativeMinStddev * std::max(1.0, std::abs(mean)));
}

template <typename Matrix>
Status checkColumns(const Matrix& samples, int dimension) {
  if (samples.cols() != dimension) {
    return makeError("standardizer: " + std::to_string(samples.cols()) + " inputs, fitted on " +
                     std::to_string(dimension));
  }
  return okStatus();
}

}  // namespace

Standardizer::Standardizer(Eigen::VectorXd mean, Eigen::VectorXd stddev)
    : mean_(std::move(mean)), stddev_(std::move(stddev)), scale_(mean_.size()) {
  for (Eigen::Index i = 0; i < mean_.size(); ++i) {
    scale_(i) = isConstant(mean_(i), stddev_(i)) ? 0.0 : 1.0 / stddev_(i);
  }
  mean_f_ = mean_.transpose().cast<float>();
  scale_f_ = scale_.cast<float>();
}

Result<Standardizer> Standardizer::fit(const Eigen::MatrixXd& samples, const Eigen::VectorXd& weights) {
  if (samples.rows() == 0) return makeError("standardizer: no samples to fit");
  if (samples.cols() == 0) return makeError("standardizer: samples have no inputs");
  for (Eigen::Index c = 0; c < samples.cols(); ++c) {
    for (Eigen::Index r = 0; r < samples.rows(); ++r) {
      if (!std::isfinite(samples(r, c))) {
        return makeError("standardizer: sample " + std::to_string(r) + " input " + std::to_string(c) +
                         " is not finite");
      }
    }
  }
  Eigen::VectorXd w = weights.size() == 0 ? Eigen::VectorXd::Ones(samples.rows()) : weights;
  if (w.size() != samples.rows()) {
    return makeError("standardizer: " + std::to_string(w.size()) + " weights for " + std::to_string(samples.rows()) +
                     " samples");
  }
  if (!w.allFinite() || (w.array() < 0.0).any()) return makeError("standardizer: weights must be finite and >= 0");
  const double total = w.sum();
  if (!(total > 0.0)) return makeError("standardizer: the sample weights sum to 0");
  const Eigen::VectorXd mean = samples.transpose() * w / total;
  const Eigen::VectorXd stddev =
      ((samples.rowwise() - mean.transpose()).array().square().matrix().transpose() * w / total).array().sqrt();
  return Standardizer(mean, stddev);
}

Result<Standardizer> Standardizer::fromMoments(const Eigen::VectorXd& mean, const Eigen::VectorXd& stddev) {
  if (mean.size() == 0) return makeError("standardizer: no inputs");
  if (mean.size() != stddev.size()) {
    return makeError("standardizer: " + std::to_string(mean.size()) + " means but " + std::to_string(stddev.size()) +
                     " standard deviations");
  }
  for (Eigen::Index i = 0; i < mean.size(); ++i) {
    if (!std::isfinite(mean(i)) || !std::isfinite(stddev(i)) || stddev(i) < 0.0) {
      return makeError("standardizer: input " + std::to_string(i) + " has a non-finite mean or invalid stddev");
    }
  }
  return Standardizer(mean, stddev);
}

std::vector<int> Standardizer::constantInputs() const {
  std::vector<int> constant;
  for (Eigen::Index i = 0; i < scale_.size(); ++i) {
    if (scale_(i) == 0.0) constant.push_back(static_cast<int>(i));
  }
  return constant;
}

Result<Eigen::MatrixXd> Standardizer::apply(const Eigen::MatrixXd& samples) const {
  if (auto st = checkColumns(samples, dimension()); !st) return st.error();
  Eigen::MatrixXd out = (samples.rowwise() - mean_.transpose()).array().rowwise() * scale_.array();
  return out;
}

Result<Eigen::MatrixXf> Standardizer::apply(const Eigen::MatrixXf& samples) const {
  if (auto st = checkColumns(samples, dimension()); !st) return st.error();
  Eigen::MatrixXf out = (samples.rowwise() - mean_f_).array().rowwise() * scale_f_.array();
  return out;
}

}  // namespace farsight::learn
