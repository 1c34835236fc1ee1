#pragma once
// The two density models of the J learners over chromaticity (r, g):
//   - K-means (Lloyd) with k-means++ seeding, warm-startable so a model
//     carried across frames moves instead of restarting (J §4.1);
//   - a full-covariance Gaussian mixture fitted by maximum likelihood with
//     EM (J §4.2), also warm-startable.
// Both are deterministic given the caller's generator. Not thread safe.

#include <random>
#include <vector>

#include <Eigen/Core>

#include "services/appearance/core/chromaticity.hpp"

namespace farsight::appearance {

// Lloyd's algorithm. `centres` holds the starting centres (warm start); when
// its size is not k they are seeded by k-means++ from rng. A cluster that
// loses all members restarts at the point farthest from its centre. Stops
// after `iterations` or when no assignment changes. Returns each point's
// cluster; `centres` ends as the final centres. No points: no change.
std::vector<int> kmeans(const std::vector<Chroma>& points, int k, int iterations, std::vector<Chroma>& centres,
                        std::mt19937& rng);

class GaussianMixture {
 public:
  struct Component {
    double weight = 0.0;
    Chroma mean = Chroma::Zero();
    Eigen::Matrix2d cov = Eigen::Matrix2d::Identity();
    Eigen::Matrix2d inv = Eigen::Matrix2d::Identity();
    double log_norm = 0.0;  // log(weight) - log(2 pi) - 0.5 log|cov|
  };

  // `iterations` EM steps on x, starting from the current components when
  // there are k of them, else from a k-means initialisation (seeded by rng).
  // regularisation [chromaticity^2] is added to every covariance's diagonal
  // so a tight cluster cannot collapse. Fewer than 2 points: no change.
  void fit(const std::vector<Chroma>& x, int k, int iterations, double regularisation, std::mt19937& rng);

  // log sum_k w_k N(x; mean_k, cov_k); -inf when empty.
  double logDensity(const Chroma& x) const;
  const std::vector<Component>& components() const { return components_; }
  bool empty() const { return components_.empty(); }
  void clear() { components_.clear(); }

 private:
  void setCovariance(Component& c, const Eigen::Matrix2d& cov, double regularisation);
  std::vector<Component> components_;
};

}  // namespace farsight::appearance
