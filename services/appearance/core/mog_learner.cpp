#include "services/appearance/core/mog_learner.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace farsight::appearance {

Status MogLearnerConfig::validate() const {
  if (components < 1 || components > 16) return makeError("components: must be within 1..16");
  if (em_iterations < 1) return makeError("em_iterations: must be >= 1");
  if (!(regularisation > 0.0 && regularisation < 1.0)) return makeError("regularisation: must be within (0, 1)");
  if (!(traversable_prior > 0.0 && traversable_prior < 1.0)) return makeError("traversable_prior: must be within (0, 1)");
  if (!std::isfinite(log_ratio_offset)) return makeError("log_ratio_offset: must be finite");
  if (!(llr_scale > 0.0)) return makeError("llr_scale: must be > 0");
  if (max_samples_per_frame < 1) return makeError("max_samples_per_frame: must be >= 1");
  if (min_samples_per_class < 2) return makeError("min_samples_per_class: must be >= 2");
  if (buffer_samples_per_class < min_samples_per_class) {
    return makeError("buffer_samples_per_class: must be >= min_samples_per_class");
  }
  if (!(min_spread >= 0.0)) return makeError("min_spread: must be >= 0");
  if (chroma.blur_radius_px < 0 || chroma.blur_radius_px > 50) return makeError("chroma.blur_radius_px: must be within 0..50");
  if (chroma.min_intensity_sum < 0 || chroma.min_intensity_sum > 765) {
    return makeError("chroma.min_intensity_sum: must be within 0..765");
  }
  return okStatus();
}

Result<std::unique_ptr<MogLearner>> MogLearner::create(const MogLearnerConfig& config) {
  if (Status s = config.validate(); !s) return makeError("j-mog." + s.error().message);
  return std::unique_ptr<MogLearner>(new MogLearner(config));
}

MogLearner::MogLearner(const MogLearnerConfig& config) : config_(config), rng_(config.seed) {}

void MogLearner::reset() {
  rng_.seed(config_.seed);
  for (int c = 0; c < 2; ++c) {
    buffers_[c].clear();
    mixtures_[c].clear();
  }
  lut_.clear();
  skip_reason_.clear();
}

double MogLearner::logLikelihoodRatio(const Chroma& u) const {
  if (mixtures_[0].empty() || mixtures_[1].empty()) return std::numeric_limits<double>::quiet_NaN();
  return mixtures_[0].logDensity(u) - mixtures_[1].logDensity(u);
}

void MogLearner::learn(const AppearanceFrame& frame) {
  skip_reason_ = frameSkipReason(frame);
  if (!skip_reason_.empty()) return;
  const cv::Mat chroma = chromaticityImage(frame.image_bgr, config_.chroma);
  const LabelledSamples samples = sampleLabelledPixels(chroma, frame.label_cost, config_.max_samples_per_frame, rng_);
  if (samples.chroma.empty()) {
    skip_reason_ = "no labelled pixels with a colour";
    return;
  }
  if (chromaSpread(samples.chroma) < config_.min_spread) {
    skip_reason_ = "labelled pixels of one colour";
    return;
  }
  for (std::size_t i = 0; i < samples.chroma.size(); ++i) {
    auto& buffer = buffers_[samples.cost[i] >= kTraversableBelow ? 1 : 0];
    buffer.push_back(samples.chroma[i]);
    if (static_cast<int>(buffer.size()) > config_.buffer_samples_per_class) buffer.pop_front();
  }
  for (const auto& buffer : buffers_) {
    if (static_cast<int>(buffer.size()) < config_.min_samples_per_class) {
      skip_reason_ = "both classes need " + std::to_string(config_.min_samples_per_class) + " samples (have " +
                     std::to_string(buffers_[0].size()) + " traversable, " + std::to_string(buffers_[1].size()) +
                     " not)";
      return;  // the samples stay buffered for later frames
    }
  }
  for (int c = 0; c < 2; ++c) {
    const std::vector<Chroma> x(buffers_[c].begin(), buffers_[c].end());
    mixtures_[c].fit(x, config_.components, config_.em_iterations, config_.regularisation, rng_);
  }
  // J §4.2: traversable iff log p0/p1 > L; L from the prior (Bayes decision).
  const double L = std::log((1.0 - config_.traversable_prior) / config_.traversable_prior) + config_.log_ratio_offset;
  lut_.build([this, L](const Chroma& u) { return costFromMargin(L - logLikelihoodRatio(u), config_.llr_scale); });
}

cv::Mat MogLearner::predict(const AppearanceFrame& frame) {
  if (frame.image_bgr.empty() || frame.image_bgr.type() != CV_8UC3) return {};
  if (lut_.empty()) return cv::Mat(frame.image_bgr.size(), CV_8UC1, cv::Scalar(kNoPrediction));
  return lut_.apply(chromaticityImage(frame.image_bgr, config_.chroma));
}

}  // namespace farsight::appearance
