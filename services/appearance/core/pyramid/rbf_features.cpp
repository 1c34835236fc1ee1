#include "services/appearance/core/pyramid/rbf_features.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace farsight::appearance::pyramid {

Status RbfConfig::validate() const {
  if (centre_count < 2 || centre_count > 4096) return makeError("rbf.centre_count: must be within 2..4096");
  if (window_cols < 1 || window_cols > 64) return makeError("rbf.window_cols: must be within 1..64");
  if (window_rows < 1 || window_rows > 64) return makeError("rbf.window_rows: must be within 1..64");
  if (kmeans_iterations < 1) return makeError("rbf.kmeans_iterations: must be >= 1");
  if (max_training_patches < centre_count) return makeError("rbf.max_training_patches: must be >= centre_count");
  return okStatus();
}

Result<RbfFeatures> RbfFeatures::create(int window_rows, int window_cols, FeatureMatrix centres,
                                        std::vector<float> betas) {
  if (window_rows < 1 || window_cols < 1) return makeError("rbf: window size must be positive");
  if (centres.rows() < 1 || centres.cols() != window_rows * window_cols * 3) {
    return makeError("rbf: centres must have window_rows * window_cols * 3 columns");
  }
  if (static_cast<Eigen::Index>(betas.size()) != centres.rows()) return makeError("rbf: one beta per centre");
  if (!centres.allFinite()) return makeError("rbf: centres not finite");
  for (float b : betas) {
    if (!(b > 0.0f) || !std::isfinite(b)) return makeError("rbf: betas must be finite and > 0");
  }
  RbfFeatures f;
  f.rows_ = window_rows;
  f.cols_ = window_cols;
  f.centres_ = std::move(centres);
  f.centre_sq_ = f.centres_.rowwise().squaredNorm();
  f.betas_ = std::move(betas);
  f.betas_vec_ = Eigen::Map<const Eigen::VectorXf>(f.betas_.data(), static_cast<Eigen::Index>(f.betas_.size()));
  return f;
}

namespace {

// Squared distances of every patch (rows of X) to every centre (rows of C).
void squaredDistances(const FeatureMatrix& X, const FeatureMatrix& C, const Eigen::VectorXf& c_sq, FeatureMatrix& d2) {
  d2.noalias() = X * C.transpose();
  d2 *= -2.0f;
  const Eigen::VectorXf x_sq = X.rowwise().squaredNorm();
  d2.colwise() += x_sq;
  d2.rowwise() += c_sq.transpose();
  d2 = d2.cwiseMax(0.0f);
}

}  // namespace

namespace {

// Deterministic subsample of at most max_rows patches (a seeded partial
// shuffle of the row indices).
FeatureMatrix subsamplePatches(const FeatureMatrix& all_patches, Eigen::Index max_rows, std::mt19937& rng) {
  const Eigen::Index n_all = all_patches.rows();
  const Eigen::Index n = std::min<Eigen::Index>(n_all, max_rows);
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n_all));
  for (Eigen::Index i = 0; i < n_all; ++i) order[static_cast<std::size_t>(i)] = i;
  for (Eigen::Index i = 0; i < n; ++i) {
    std::uniform_int_distribution<Eigen::Index> pick(i, n_all - 1);
    std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(pick(rng))]);
  }
  FeatureMatrix X(n, all_patches.cols());
  for (Eigen::Index i = 0; i < n; ++i) X.row(i) = all_patches.row(order[static_cast<std::size_t>(i)]);
  return X;
}

// K-means++ seeding: each next centre drawn with probability ~ D(x)^2.
FeatureMatrix seedCentres(const FeatureMatrix& X, int k, std::mt19937& rng) {
  const Eigen::Index n = X.rows();
  FeatureMatrix C(k, X.cols());
  std::vector<double> nearest(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  C.row(0) = X.row(std::uniform_int_distribution<Eigen::Index>(0, n - 1)(rng));
  for (int c = 1; c < k; ++c) {
    double total = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double d = (X.row(i) - C.row(c - 1)).squaredNorm();
      nearest[static_cast<std::size_t>(i)] = std::min(nearest[static_cast<std::size_t>(i)], d);
      total += nearest[static_cast<std::size_t>(i)];
    }
    Eigen::Index chosen = 0;
    if (total > 0.0) {
      double r = std::uniform_real_distribution<double>(0.0, total)(rng);
      for (Eigen::Index i = 0; i < n; ++i) {
        r -= nearest[static_cast<std::size_t>(i)];
        if (r <= 0.0) {
          chosen = i;
          break;
        }
      }
    } else {
      chosen = std::uniform_int_distribution<Eigen::Index>(0, n - 1)(rng);
    }
    C.row(c) = X.row(chosen);
  }
  return C;
}

// Lloyd iterations until no assignment changes (or `iterations`).
void runKMeans(const FeatureMatrix& X, int iterations, FeatureMatrix& C) {
  const Eigen::Index n = X.rows();
  const int k = static_cast<int>(C.rows());
  std::vector<int> assign(static_cast<std::size_t>(n), 0);
  std::vector<double> best(static_cast<std::size_t>(n), 0.0);
  FeatureMatrix d2;
  for (int it = 0; it < iterations; ++it) {
    const Eigen::VectorXf c_sq = C.rowwise().squaredNorm();
    squaredDistances(X, C, c_sq, d2);
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index j = 0;
      best[static_cast<std::size_t>(i)] = d2.row(i).minCoeff(&j);
      if (assign[static_cast<std::size_t>(i)] != static_cast<int>(j) || it == 0) changed = true;
      assign[static_cast<std::size_t>(i)] = static_cast<int>(j);
    }
    FeatureMatrix sum = FeatureMatrix::Zero(k, X.cols());
    std::vector<int> count(static_cast<std::size_t>(k), 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      sum.row(assign[static_cast<std::size_t>(i)]) += X.row(i);
      ++count[static_cast<std::size_t>(assign[static_cast<std::size_t>(i)])];
    }
    for (int c = 0; c < k; ++c) {
      if (count[static_cast<std::size_t>(c)] > 0) {
        C.row(c) = sum.row(c) / static_cast<float>(count[static_cast<std::size_t>(c)]);
      } else {
        // An empty cluster takes the patch farthest from its centre.
        const auto far = std::max_element(best.begin(), best.end());
        const Eigen::Index i = far - best.begin();
        C.row(c) = X.row(i);
        *far = 0.0;
        changed = true;
      }
    }
    if (!changed) break;
  }
}

// Each centre's beta: 1 / the spread of its cluster around it.
std::vector<float> clusterBetas(const FeatureMatrix& X, const FeatureMatrix& C) {
  const Eigen::Index n = X.rows();
  const int k = static_cast<int>(C.rows());
  FeatureMatrix d2;
  const Eigen::VectorXf c_sq = C.rowwise().squaredNorm();
  squaredDistances(X, C, c_sq, d2);
  std::vector<double> spread(static_cast<std::size_t>(k), 0.0);
  std::vector<int> count(static_cast<std::size_t>(k), 0);
  double all_spread = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Index j = 0;
    const double d = d2.row(i).minCoeff(&j);
    spread[static_cast<std::size_t>(j)] += d;
    ++count[static_cast<std::size_t>(j)];
    all_spread += d;
  }
  // Singleton or duplicate clusters have no spread of their own: use the mean.
  const double floor_spread = std::max(1e-4, all_spread / static_cast<double>(n));
  std::vector<float> betas(static_cast<std::size_t>(k));
  for (int c = 0; c < k; ++c) {
    const std::size_t ci = static_cast<std::size_t>(c);
    const double s2 = count[ci] > 1 ? spread[ci] / count[ci] : floor_spread;
    betas[ci] = static_cast<float>(1.0 / std::max(s2, 0.1 * floor_spread));
  }
  return betas;
}

}  // namespace

Result<RbfFeatures> RbfFeatures::train(const FeatureMatrix& all_patches, const RbfConfig& config) {
  if (Status s = config.validate(); !s) return s.error();
  const int dim = config.window_rows * config.window_cols * 3;
  if (all_patches.cols() != dim) return makeError("rbf.train: patches must have window_rows * window_cols * 3 columns");
  if (all_patches.rows() < config.centre_count) return makeError("rbf.train: fewer patches than centres");
  if (!all_patches.allFinite()) return makeError("rbf.train: patches not finite");

  std::mt19937 rng(config.seed);
  const FeatureMatrix X = subsamplePatches(all_patches, config.max_training_patches, rng);
  FeatureMatrix C = seedCentres(X, config.centre_count, rng);
  runKMeans(X, config.kmeans_iterations, C);
  std::vector<float> betas = clusterBetas(X, C);
  return create(config.window_rows, config.window_cols, std::move(C), std::move(betas));
}

void RbfFeatures::computePatches(const FeatureMatrix& patches, FeatureMatrix& out) const {
  FeatureMatrix d2;
  squaredDistances(patches, centres_, centre_sq_, d2);
  out = (-(d2.array().rowwise() * betas_vec_.transpose().array())).exp().matrix();
}

void RbfFeatures::computeBand(const cv::Mat& band, int row0, const int* col0, int count, FeatureMatrix& out,
                              int first_row) {
  if (count <= 0) return;
  const int d = rows_ * cols_ * 3;
  scratch_.resize(count, d);
  for (int i = 0; i < count; ++i) copyWindow(band, row0, col0[i], rows_, cols_, scratch_.row(i).data());
  FeatureMatrix f;
  computePatches(scratch_, f);
  out.middleRows(first_row, count) = f;
}

}  // namespace farsight::appearance::pyramid
