// Baselines written on Eigen (baseline_classifiers.hpp): Gaussian naive
// Bayes, Parzen windows, Fisher's linear discriminant.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "common/learn/baseline_classifiers.hpp"
#include "common/learn/labelled_set.hpp"
#include "common/learn/mlp_model.hpp"

namespace farsight::learn {
namespace {

Eigen::VectorXd logPriors(const Eigen::VectorXi& labels, int class_count) {
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(class_count);
  for (Eigen::Index i = 0; i < labels.size(); ++i) counts(labels(i)) += 1.0;
  // A class absent from the training data can never win.
  return (counts / static_cast<double>(labels.size())).array().log();
}

class NaiveBayes final : public Classifier {
 public:
  explicit NaiveBayes(const NaiveBayesConfig& config) : config_(config) {}
  std::string name() const override { return "naive_bayes"; }

 protected:
  Status trainStandardised(const Eigen::MatrixXd& inputs, const Eigen::VectorXi& labels, int class_count) override {
    const auto d = inputs.cols();
    mean_ = Eigen::MatrixXd::Zero(class_count, d);
    inv_var_ = Eigen::MatrixXd::Zero(class_count, d);
    log_norm_ = logPriors(labels, class_count);
    Eigen::VectorXd counts = Eigen::VectorXd::Zero(class_count);
    for (Eigen::Index i = 0; i < inputs.rows(); ++i) {
      mean_.row(labels(i)) += inputs.row(i);
      counts(labels(i)) += 1.0;
    }
    Eigen::MatrixXd var = Eigen::MatrixXd::Zero(class_count, d);
    for (int c = 0; c < class_count; ++c) {
      if (counts(c) > 0.0) mean_.row(c) /= counts(c);
    }
    for (Eigen::Index i = 0; i < inputs.rows(); ++i) var.row(labels(i)) += (inputs.row(i) - mean_.row(labels(i))).array().square().matrix();
    for (int c = 0; c < class_count; ++c) {
      for (Eigen::Index j = 0; j < d; ++j) {
        const double v = std::max(counts(c) > 0.0 ? var(c, j) / counts(c) : 1.0, config_.min_variance);
        inv_var_(c, j) = 1.0 / v;
        log_norm_(c) -= 0.5 * std::log(2.0 * std::numbers::pi * v);
      }
    }
    return okStatus();
  }

  Eigen::VectorXi predictStandardised(const Eigen::MatrixXd& inputs) const override {
    Eigen::MatrixXd log_post(inputs.rows(), mean_.rows());
    for (Eigen::Index c = 0; c < mean_.rows(); ++c) {
      log_post.col(c) = (log_norm_(c) - 0.5 * ((inputs.rowwise() - mean_.row(c)).array().square().rowwise() *
                                               inv_var_.row(c).array())
                                                  .rowwise()
                                                  .sum())
                            .matrix();
    }
    return argmaxRows(log_post);
  }

 private:
  NaiveBayesConfig config_;
  Eigen::MatrixXd mean_;     // classes x inputs
  Eigen::MatrixXd inv_var_;  // classes x inputs
  Eigen::VectorXd log_norm_; // log prior + Gaussian normalisers per class
};

// Squared Euclidean distances between the rows of a (m x d) and b (n x d).
Eigen::MatrixXd squaredDistances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::VectorXd& b_sq) {
  Eigen::MatrixXd d2 = (-2.0 * a * b.transpose()).rowwise() + b_sq.transpose();
  d2.colwise() += a.rowwise().squaredNorm();
  return d2.cwiseMax(0.0);
}

// Class scores sum_{j in c} exp(-(d2_ij - min_j d2_ij) / (2 h^2)); the row
// minimum is subtracted so the nearest kernel never underflows.
Eigen::MatrixXd kernelClassSums(const Eigen::MatrixXd& d2, const Eigen::MatrixXd& one_hot, double h) {
  const Eigen::VectorXd row_min = d2.rowwise().minCoeff();
  const Eigen::MatrixXd k = ((d2.colwise() - row_min) * (-0.5 / (h * h))).array().exp().matrix();
  return k * one_hot;
}

class Parzen final : public Classifier {
 public:
  explicit Parzen(const ParzenConfig& config) : config_(config) {}
  std::string name() const override { return "parzen"; }
  std::string summary() const override {
    std::ostringstream s;
    s << "bandwidth=" << bandwidth_ << " loo_error_pct=" << selection_error_pct_;
    return s.str();
  }

 protected:
  Status trainStandardised(const Eigen::MatrixXd& inputs, const Eigen::VectorXi& labels, int class_count) override {
    train_ = inputs;
    train_sq_ = inputs.rowwise().squaredNorm();
    one_hot_ = oneHot(labels, class_count);
    const auto n = static_cast<double>(inputs.rows());
    const auto d = static_cast<double>(inputs.cols());
    const double h_silverman = std::pow(4.0 / (d + 2.0), 1.0 / (d + 4.0)) * std::pow(n, -1.0 / (d + 4.0));

    // Held-out subset for the leave-one-out choice of h.
    std::vector<int> held(static_cast<std::size_t>(inputs.rows()));
    std::iota(held.begin(), held.end(), 0);
    if (static_cast<int>(held.size()) > config_.max_selection_samples) {
      std::mt19937 rng(config_.seed);
      std::shuffle(held.begin(), held.end(), rng);
      held.resize(static_cast<std::size_t>(config_.max_selection_samples));
    }
    Eigen::MatrixXd held_x(static_cast<Eigen::Index>(held.size()), inputs.cols());
    for (std::size_t i = 0; i < held.size(); ++i) held_x.row(static_cast<Eigen::Index>(i)) = inputs.row(held[i]);
    Eigen::MatrixXd d2 = squaredDistances(held_x, train_, train_sq_);
    // Leave one out: a sample's own kernel is excluded (pushed to +inf distance).
    for (std::size_t i = 0; i < held.size(); ++i) {
      d2(static_cast<Eigen::Index>(i), held[i]) = std::numeric_limits<double>::infinity();
    }
    std::vector<double> factors = config_.bandwidth_factors;
    std::sort(factors.begin(), factors.end());
    double best_error = std::numeric_limits<double>::infinity();
    for (double factor : factors) {
      const double h = factor * h_silverman;
      const Eigen::VectorXi predicted = argmaxRows(kernelClassSums(d2, one_hot_, h));
      int wrong = 0;
      for (std::size_t i = 0; i < held.size(); ++i) wrong += predicted(static_cast<Eigen::Index>(i)) != labels(held[i]);
      const double error = static_cast<double>(wrong) / static_cast<double>(held.size());
      if (error <= best_error) {  // factors ascend: ties go to the smoother h
        best_error = error;
        bandwidth_ = h;
      }
    }
    selection_error_pct_ = 100.0 * best_error;
    return okStatus();
  }

  Eigen::VectorXi predictStandardised(const Eigen::MatrixXd& inputs) const override {
    // Blocks bound the m x n distance matrix's memory.
    constexpr Eigen::Index kBlock = 256;
    Eigen::VectorXi out(inputs.rows());
    for (Eigen::Index start = 0; start < inputs.rows(); start += kBlock) {
      const Eigen::Index rows = std::min(kBlock, inputs.rows() - start);
      const Eigen::MatrixXd d2 = squaredDistances(inputs.middleRows(start, rows), train_, train_sq_);
      out.segment(start, rows) = argmaxRows(kernelClassSums(d2, one_hot_, bandwidth_));
    }
    return out;
  }

 private:
  ParzenConfig config_;
  Eigen::MatrixXd train_;
  Eigen::VectorXd train_sq_;
  Eigen::MatrixXd one_hot_;
  double bandwidth_ = 1.0;
  double selection_error_pct_ = 0.0;
};

class Lda final : public Classifier {
 public:
  explicit Lda(const LdaConfig& config) : config_(config) {}
  std::string name() const override { return "lda"; }
  std::string summary() const override { return "components=" + std::to_string(projection_.cols()); }

 protected:
  Status trainStandardised(const Eigen::MatrixXd& inputs, const Eigen::VectorXi& labels, int class_count) override {
    const auto d = inputs.cols();
    const auto n = inputs.rows();
    Eigen::MatrixXd means = Eigen::MatrixXd::Zero(class_count, d);
    Eigen::VectorXd counts = Eigen::VectorXd::Zero(class_count);
    for (Eigen::Index i = 0; i < n; ++i) {
      means.row(labels(i)) += inputs.row(i);
      counts(labels(i)) += 1.0;
    }
    int present = 0;
    for (int c = 0; c < class_count; ++c) {
      if (counts(c) > 0.0) {
        means.row(c) /= counts(c);
        ++present;
      }
    }
    if (present < 2) return makeError("fewer than 2 classes in the training data");
    Eigen::MatrixXd centred = inputs;
    for (Eigen::Index i = 0; i < n; ++i) centred.row(i) -= means.row(labels(i));
    Eigen::MatrixXd sw = centred.transpose() * centred / static_cast<double>(std::max<Eigen::Index>(n - present, 1));
    const Eigen::RowVectorXd overall = inputs.colwise().mean();
    Eigen::MatrixXd sb = Eigen::MatrixXd::Zero(d, d);
    for (int c = 0; c < class_count; ++c) {
      const Eigen::RowVectorXd diff = means.row(c) - overall;
      sb += counts(c) / static_cast<double>(n) * diff.transpose() * diff;
    }
    const double scale = std::max(sw.trace() / static_cast<double>(d), 1e-12);
    sw.diagonal().array() += config_.ridge * scale;
    // Sb v = lambda Sw v, v^T Sw v = 1; eigenvalues ascend.
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(sb, sw);
    if (solver.info() != Eigen::Success) return makeError("generalised eigenproblem failed");
    const Eigen::Index components = std::min<Eigen::Index>(present - 1, d);
    projection_ = solver.eigenvectors().rightCols(components);
    projected_means_ = means * projection_;
    log_priors_ = logPriors(labels, class_count);
    return okStatus();
  }

  Eigen::VectorXi predictStandardised(const Eigen::MatrixXd& inputs) const override {
    const Eigen::MatrixXd z = inputs * projection_;
    Eigen::MatrixXd score(z.rows(), projected_means_.rows());
    for (Eigen::Index c = 0; c < projected_means_.rows(); ++c) {
      score.col(c) = (log_priors_(c) - 0.5 * (z.rowwise() - projected_means_.row(c)).rowwise().squaredNorm().array()).matrix();
    }
    return argmaxRows(score);
  }

 private:
  LdaConfig config_;
  Eigen::MatrixXd projection_;       // inputs x components
  Eigen::MatrixXd projected_means_;  // classes x components
  Eigen::VectorXd log_priors_;
};

}  // namespace

Status NaiveBayesConfig::validate() const {
  if (!(min_variance > 0.0)) return makeError("naive_bayes.min_variance: must be > 0");
  return okStatus();
}

Status ParzenConfig::validate() const {
  if (bandwidth_factors.empty()) return makeError("parzen.bandwidth_factors: empty");
  for (double f : bandwidth_factors) {
    if (!(f > 0.0) || !std::isfinite(f)) return makeError("parzen.bandwidth_factors: must be finite and > 0");
  }
  if (max_selection_samples < 1) return makeError("parzen.max_selection_samples: must be >= 1");
  return okStatus();
}

Status LdaConfig::validate() const {
  if (!(ridge > 0.0)) return makeError("lda.ridge: must be > 0");
  return okStatus();
}

Result<std::unique_ptr<Classifier>> makeNaiveBayesClassifier(const NaiveBayesConfig& config) {
  if (auto st = config.validate(); !st) return st.error();
  return std::unique_ptr<Classifier>(std::make_unique<NaiveBayes>(config));
}

Result<std::unique_ptr<Classifier>> makeParzenClassifier(const ParzenConfig& config) {
  if (auto st = config.validate(); !st) return st.error();
  return std::unique_ptr<Classifier>(std::make_unique<Parzen>(config));
}

Result<std::unique_ptr<Classifier>> makeLdaClassifier(const LdaConfig& config) {
  if (auto st = config.validate(); !st) return st.error();
  return std::unique_ptr<Classifier>(std::make_unique<Lda>(config));
}

}  // namespace farsight::learn
