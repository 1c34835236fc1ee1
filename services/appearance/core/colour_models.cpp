#include "services/appearance/core/colour_models.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace farsight::appearance {

namespace {

int nearest(const Chroma& x, const std::vector<Chroma>& centres, double* dist_sq = nullptr) {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const double d = (x - centres[i]).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  if (dist_sq) *dist_sq = best_d;
  return best;
}

// k-means++ (Arthur & Vassilvitskii 2007): each next centre drawn with
// probability proportional to the squared distance to the nearest chosen one.
std::vector<Chroma> seedPlusPlus(const std::vector<Chroma>& points, int k, std::mt19937& rng) {
  std::vector<Chroma> centres;
  std::uniform_int_distribution<std::size_t> first(0, points.size() - 1);
  centres.push_back(points[first(rng)]);
  std::vector<double> d2(points.size());
  while (static_cast<int>(centres.size()) < k) {
    double total = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      nearest(points[i], centres, &d2[i]);
      total += d2[i];
    }
    if (!(total > 0.0)) {  // all points coincide with centres: duplicates are fine
      centres.push_back(points[first(rng)]);
      continue;
    }
    std::uniform_real_distribution<double> u(0.0, total);
    double target = u(rng);
    std::size_t pick = points.size() - 1;
    for (std::size_t i = 0; i < points.size(); ++i) {
      target -= d2[i];
      if (target <= 0.0) {
        pick = i;
        break;
      }
    }
    centres.push_back(points[pick]);
  }
  return centres;
}

constexpr double kLog2Pi = 1.8378770664093453;  // log(2 pi)

}  // namespace

std::vector<int> kmeans(const std::vector<Chroma>& points, int k, int iterations, std::vector<Chroma>& centres,
                        std::mt19937& rng) {
  if (points.empty() || k < 1) return {};
  if (static_cast<int>(centres.size()) != k) centres = seedPlusPlus(points, k, rng);
  std::vector<int> assign(points.size(), -1);
  for (int it = 0; it < std::max(iterations, 1); ++it) {
    bool changed = false;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const int c = nearest(points[i], centres);
      changed = changed || c != assign[i];
      assign[i] = c;
    }
    std::vector<Chroma> sum(static_cast<std::size_t>(k), Chroma::Zero());
    std::vector<int> count(static_cast<std::size_t>(k), 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      sum[static_cast<std::size_t>(assign[i])] += points[i];
      ++count[static_cast<std::size_t>(assign[i])];
    }
    for (int c = 0; c < k; ++c) {
      const auto uc = static_cast<std::size_t>(c);
      if (count[uc] > 0) {
        centres[uc] = sum[uc] / count[uc];
        continue;
      }
      // Empty cluster: restart at the worst-fitted point.
      std::size_t worst = 0;
      double worst_d = -1.0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        const double d = (points[i] - centres[static_cast<std::size_t>(assign[i])]).squaredNorm();
        if (d > worst_d) {
          worst_d = d;
          worst = i;
        }
      }
      centres[uc] = points[worst];
      changed = true;
    }
    if (!changed) break;
  }
  for (std::size_t i = 0; i < points.size(); ++i) assign[i] = nearest(points[i], centres);
  return assign;
}

void GaussianMixture::setCovariance(Component& c, const Eigen::Matrix2d& cov, double regularisation) {
  c.cov = 0.5 * (cov + cov.transpose()) + regularisation * Eigen::Matrix2d::Identity();
  const double det = c.cov.determinant();
  if (!(det > 0.0) || !std::isfinite(det)) {  // degenerate despite the ridge: fall back to isotropic
    c.cov = std::max(regularisation, 1e-12) * Eigen::Matrix2d::Identity();
  }
  c.inv = c.cov.inverse();
  c.log_norm = std::log(std::max(c.weight, 1e-300)) - kLog2Pi - 0.5 * std::log(c.cov.determinant());
}

void GaussianMixture::fit(const std::vector<Chroma>& x, int k, int iterations, double regularisation,
                          std::mt19937& rng) {
  if (x.size() < 2 || k < 1) return;
  const std::size_t n = x.size();
  const auto uk = static_cast<std::size_t>(k);

  Chroma global_mean = Chroma::Zero();
  for (const Chroma& p : x) global_mean += p;
  global_mean /= static_cast<double>(n);
  Eigen::Matrix2d global_cov = Eigen::Matrix2d::Zero();
  for (const Chroma& p : x) global_cov += (p - global_mean) * (p - global_mean).transpose();
  global_cov /= static_cast<double>(n);

  if (components_.size() != uk) {
    std::vector<Chroma> centres;
    const std::vector<int> assign = kmeans(x, k, 10, centres, rng);
    components_.assign(uk, Component{});
    std::vector<Eigen::Matrix2d> cov(uk, Eigen::Matrix2d::Zero());
    std::vector<int> count(uk, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const auto c = static_cast<std::size_t>(assign[i]);
      cov[c] += (x[i] - centres[c]) * (x[i] - centres[c]).transpose();
      ++count[c];
    }
    for (std::size_t c = 0; c < uk; ++c) {
      components_[c].mean = centres[c];
      components_[c].weight = std::max(count[c], 1) / static_cast<double>(n);
      setCovariance(components_[c], count[c] > 1 ? Eigen::Matrix2d(cov[c] / count[c]) : global_cov, regularisation);
    }
  }

  std::vector<double> resp(n * uk);
  std::vector<double> logp(uk);
  for (int it = 0; it < iterations; ++it) {
    // E step (log-sum-exp for stability).
    for (std::size_t i = 0; i < n; ++i) {
      double mx = -std::numeric_limits<double>::infinity();
      for (std::size_t c = 0; c < uk; ++c) {
        const Component& comp = components_[c];
        const Chroma d = x[i] - comp.mean;
        logp[c] = comp.log_norm - 0.5 * d.dot(comp.inv * d);
        mx = std::max(mx, logp[c]);
      }
      double s = 0.0;
      for (std::size_t c = 0; c < uk; ++c) s += std::exp(logp[c] - mx);
      for (std::size_t c = 0; c < uk; ++c) resp[i * uk + c] = std::exp(logp[c] - mx) / s;
    }
    // M step.
    for (std::size_t c = 0; c < uk; ++c) {
      double nk = 0.0;
      Chroma mean = Chroma::Zero();
      for (std::size_t i = 0; i < n; ++i) {
        nk += resp[i * uk + c];
        mean += resp[i * uk + c] * x[i];
      }
      Component& comp = components_[c];
      if (nk < 1e-3) {  // a component nobody owns: restart it on a random point with the global spread
        std::uniform_int_distribution<std::size_t> pick(0, n - 1);
        comp.mean = x[pick(rng)];
        comp.weight = 1.0 / static_cast<double>(n);
        setCovariance(comp, global_cov, regularisation);
        continue;
      }
      mean /= nk;
      Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
      for (std::size_t i = 0; i < n; ++i) cov += resp[i * uk + c] * (x[i] - mean) * (x[i] - mean).transpose();
      comp.mean = mean;
      comp.weight = nk / static_cast<double>(n);
      setCovariance(comp, cov / nk, regularisation);
    }
  }
}

double GaussianMixture::logDensity(const Chroma& x) const {
  if (components_.empty()) return -std::numeric_limits<double>::infinity();
  double mx = -std::numeric_limits<double>::infinity();
  double logp[16];
  std::vector<double> big;
  double* lp = logp;
  if (components_.size() > 16) {
    big.resize(components_.size());
    lp = big.data();
  }
  for (std::size_t c = 0; c < components_.size(); ++c) {
    const Component& comp = components_[c];
    const Chroma d = x - comp.mean;
    lp[c] = comp.log_norm - 0.5 * d.dot(comp.inv * d);
    mx = std::max(mx, lp[c]);
  }
  double s = 0.0;
  for (std::size_t c = 0; c < components_.size(); ++c) s += std::exp(lp[c] - mx);
  return mx + std::log(s);
}

}  // namespace farsight::appearance
