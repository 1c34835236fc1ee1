#pragma once
// "h" and "h-direct": Happold et al. §II.B, colour-predicted geometry.
//
// Colour space: intensity-normalised red r = R / (R + G + B), green
// g = G / (R + G + B) and intensity I = (R + G + B) / 3, binned 64 x 64 x 16
// (H). Every bin keeps, for each of the 8 geometric features of the cells
// under the stereo points of that colour, an online mean and standard
// deviation (H eq. 1-3): 16 histograms. A pixel's predicted feature vector
// is its bin's means; it goes through the geometry MLP to a cost (H eq. 4).
// "h-direct" is H's baseline (Table II): each bin keeps the mean geometric
// cost of its pixels instead, and a pixel's cost is that mean.
//
// Adaptation: the mean and variance are exponentially weighted with a floor
// on the update rate (1/n at first, never below min_rate), so the histograms
// follow a change of light within seconds instead of averaging over the
// whole run (H eq. 1-3 are the min_rate = 0 case).
// Deterministic; not thread safe.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "common/learn/mlp_model.hpp"
#include "services/appearance/core/appearance_learner.hpp"

namespace farsight::appearance {

struct HistogramLearnerConfig {
  int chroma_bins = 64;      // per normalised colour (H)
  int intensity_bins = 16;   // H
  int min_samples = 3;       // a bin predicts once it has seen this many points
  double min_rate = 0.02;    // floor of the exponential update rate (0 = H's running mean)
  int max_updates_per_frame = 0;  // 0: every labelled pixel; else an even subsample
  std::string model_path;    // geometry MLP; empty: the shipped model (h only)
  Status validate() const;   // names the bad field
};

class HistogramLearner final : public AppearanceLearner {
 public:
  enum class Mode { kPredictedGeometry, kDirectCost };
  // kPredictedGeometry needs `model` (8 inputs, 4 classes). Errors: bad
  // config, a model of another shape.
  static Result<std::unique_ptr<HistogramLearner>> create(const HistogramLearnerConfig& config, Mode mode,
                                                          std::shared_ptr<const learn::MlpModel> model);

  std::string_view name() const override { return mode_ == Mode::kDirectCost ? "h-direct" : "h"; }
  void learn(const AppearanceFrame& frame) override;
  cv::Mat predict(const AppearanceFrame& frame) override;
  void reset() override;

  // The update alone, for benchmarks: one sample of colour (b, g, r) with
  // its cell's 8 features and cost. Returns false when the sample is unusable.
  bool update(std::uint8_t b, std::uint8_t g, std::uint8_t r, const float* features, std::uint8_t cost);
  std::size_t populatedBins() const;
  // The bin of colour (b, g, r), -1 for black (no chromaticity).
  int binOf(std::uint8_t b, std::uint8_t g, std::uint8_t r) const;
  // One bin's statistics (H eq. 1-3), for tests and inspection; `bin` from binOf().
  struct BinMoments {
    int count = 0;
    std::array<float, 8> mean{}, stddev{};
    float cost_mean = 0.0f;  // h-direct
  };
  BinMoments binMoments(int bin) const;

 private:
  HistogramLearner(const HistogramLearnerConfig& config, Mode mode, std::shared_ptr<const learn::MlpModel> model);
  void refreshCosts();

  HistogramLearnerConfig config_;
  Mode mode_;
  std::shared_ptr<const learn::MlpModel> model_;
  int bins_ = 0;
  // Per bin: count, 8 means, 8 variances, mean cost (struct of arrays).
  std::vector<float> count_, mean_, var_, cost_mean_;
  std::vector<std::uint8_t> bin_cost_;   // cached predicted cost per bin (0 = none)
  std::vector<std::uint8_t> dirty_;      // bins updated since the last refresh
  std::vector<int> dirty_list_;
};

}  // namespace farsight::appearance
