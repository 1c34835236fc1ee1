#pragma once
// "j-kmeans": J §4.1, unsupervised K-means over chromaticity with the
// traversability proxy interpolated from the clusters.
//
// Every learn() adds up to max_samples_per_frame labelled pixels (r, g,
// z = label_cost / 255, J's per-cell height-sigma proxy) to a buffer of the
// most recent buffer_samples, then re-runs K-means (K = 5) on the buffer,
// warm-started from the previous centres (the state carried across frames).
// z_k is the mean z of cluster k; a colour u gets (J §4.1)
//     Z(u) = sum_k z_k exp(-r_k(u)^2 / sigma^2) / sum_k exp(-r_k(u)^2 / sigma^2)
// with r_k(u) the distance of u to centre k. The threshold Z_thr is the
// traversable_share quantile of Z over the buffer, "so that 65 % of the data
// is traversable"; Z > Z_thr is not traversable. sigma is chosen on every
// learn() among sigma_candidates by the balanced error of that rule on the
// buffer (J selects it by cross-validation); a single candidate fixes it.
// predict() reads a 256x256 (r, g) table built after each learn().
// Deterministic (seed); not thread safe.

#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "services/appearance/core/appearance_learner.hpp"
#include "services/appearance/core/chromaticity.hpp"

namespace farsight::appearance {

struct KMeansLearnerConfig {
  int clusters = 5;                 // K, J §4.1
  std::vector<double> sigma_candidates{0.01, 0.02, 0.04, 0.08};  // [chromaticity units]
  double traversable_share = 0.65;  // J §4.1
  bool share_from_labels = false;   // true: use the buffer's share of traversable labels instead
  int max_samples_per_frame = 2000;
  int buffer_samples = 10000;       // J trains on ~4500 samples from 10 frames
  int min_samples = 50;             // fewer labelled pixels in a frame: nothing learned
  double min_spread = 1e-3;         // chromaSpread below this: "one colour", nothing learned
  int iterations = 20;              // Lloyd iterations per learn()
  ChromaOptions chroma;
  std::uint32_t seed = 1;

  Status validate() const;  // names the bad field
};

class KMeansLearner final : public AppearanceLearner {
 public:
  static Result<std::unique_ptr<KMeansLearner>> create(const KMeansLearnerConfig& config);

  std::string_view name() const override { return "j-kmeans"; }
  void learn(const AppearanceFrame& frame) override;
  cv::Mat predict(const AppearanceFrame& frame) override;
  void reset() override;

  // Why the last learn() learned nothing ("" if it learned).
  const std::string& lastSkipReason() const { return skip_reason_; }
  const std::vector<Chroma>& centres() const { return centres_; }
  const std::vector<double>& clusterZ() const { return cluster_z_; }
  double sigma() const { return sigma_; }
  double threshold() const { return z_threshold_; }
  // Z(u) of the current model (J §4.1); NaN before any model.
  double interpolatedZ(const Chroma& u) const { return interpolate(u, sigma_); }

 private:
  explicit KMeansLearner(const KMeansLearnerConfig& config);
  double interpolate(const Chroma& u, double sigma) const;
  void retrain();

  struct Sample {
    Chroma chroma;
    double z = 0.0;
    bool obstacle = false;
  };
  KMeansLearnerConfig config_;
  std::mt19937 rng_;
  std::deque<Sample> buffer_;
  std::vector<Chroma> centres_;
  std::vector<double> cluster_z_;
  double sigma_ = 0.0;
  double z_threshold_ = 0.0;
  double z_scale_ = 1.0;
  ChromaLut lut_;
  std::string skip_reason_;
};

}  // namespace farsight::appearance
