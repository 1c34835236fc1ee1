#pragma once
// "j-mog": J §4.2, the two-class mixture-of-Gaussians discriminant over
// chromaticity.
//
// The labels split the samples into T0 (label_cost < 128, traversable) and T1
// (not traversable); each learn() adds up to max_samples_per_frame labelled
// pixels to the two classes' buffers (the most recent
// buffer_samples_per_class each), then refits the two mixtures p0, p1 (K = 5
// components each, full covariance, maximum likelihood by EM), warm-started
// from the previous frame's fit (the state carried across frames). A colour u
// is traversable when
//     log p0(u) / p1(u) > L,  L = log((1 - prior) / prior)
// (the Bayes decision with J's prior Pr(T = 0) = 0.65) plus log_ratio_offset;
// the cost grows with L - log p0/p1 (costFromMargin, scale llr_scale).
// Until both classes have min_samples_per_class samples there is no model
// and predict() says kNoPrediction. predict() reads a 256x256 (r, g) table
// built after each fit. Deterministic (seed); not thread safe.

#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <string>

#include "common/core/result.hpp"
#include "services/appearance/core/appearance_learner.hpp"
#include "services/appearance/core/chromaticity.hpp"
#include "services/appearance/core/colour_models.hpp"

namespace farsight::appearance {

struct MogLearnerConfig {
  int components = 5;                // per class, J §4.2
  int em_iterations = 20;            // per learn() (warm-started)
  // Added to each covariance's diagonal [chromaticity^2]: a floor of 0.02 on
  // each component's spread, so a class seen only near by keeps some tail
  // far away (haze, lighting). J gives none; 4e-4 measured best of 1e-5..4e-3
  // on the simulator scenarios (`farsight eval appearance --sim`).
  double regularisation = 4e-4;
  double traversable_prior = 0.65;   // Pr(T = 0), J §4.2
  double log_ratio_offset = 0.0;     // added to L
  double llr_scale = 2.0;            // log-ratio units over which the cost saturates
  int max_samples_per_frame = 2000;
  int buffer_samples_per_class = 5000;
  int min_samples_per_class = 30;
  double min_spread = 1e-3;          // chromaSpread below this: "one colour", nothing learned
  ChromaOptions chroma;
  std::uint32_t seed = 1;

  Status validate() const;  // names the bad field
};

class MogLearner final : public AppearanceLearner {
 public:
  static Result<std::unique_ptr<MogLearner>> create(const MogLearnerConfig& config);

  std::string_view name() const override { return "j-mog"; }
  void learn(const AppearanceFrame& frame) override;
  cv::Mat predict(const AppearanceFrame& frame) override;
  void reset() override;

  const std::string& lastSkipReason() const { return skip_reason_; }
  bool hasModel() const { return !lut_.empty(); }
  // log p0(u) - log p1(u) of the current mixtures (NaN without a model).
  double logLikelihoodRatio(const Chroma& u) const;
  const GaussianMixture& traversableMixture() const { return mixtures_[0]; }
  const GaussianMixture& obstacleMixture() const { return mixtures_[1]; }

 private:
  explicit MogLearner(const MogLearnerConfig& config);

  MogLearnerConfig config_;
  std::mt19937 rng_;
  std::deque<Chroma> buffers_[2];  // 0: traversable, 1: not
  GaussianMixture mixtures_[2];
  ChromaLut lut_;
  std::string skip_reason_;
};

}  // namespace farsight::appearance
