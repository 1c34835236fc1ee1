#include "services/appearance/core/histogram_learner.hpp"

#include <algorithm>
#include <cmath>

namespace farsight::appearance {

Status HistogramLearnerConfig::validate() const {
  if (chroma_bins < 2 || chroma_bins > 256) return makeError("chroma_bins: must be in 2..256");
  if (intensity_bins < 1 || intensity_bins > 256) return makeError("intensity_bins: must be in 1..256");
  if (min_samples < 1) return makeError("min_samples: must be >= 1");
  if (!(min_rate >= 0.0 && min_rate < 1.0)) return makeError("min_rate: must be in [0, 1)");
  if (max_updates_per_frame < 0) return makeError("max_updates_per_frame: must be >= 0");
  return okStatus();
}

Result<std::unique_ptr<HistogramLearner>> HistogramLearner::create(const HistogramLearnerConfig& config, Mode mode,
                                                                   std::shared_ptr<const learn::MlpModel> model) {
  if (Status s = config.validate(); !s) return s.error();
  if (mode == Mode::kPredictedGeometry) {
    if (!model) return makeError("h: needs the geometry model");
    if (model->input_names.size() != 8 || model->class_costs.size() != 4) {
      return makeError("h: the geometry model must take H's 8 features and give 4 classes");
    }
  }
  return std::unique_ptr<HistogramLearner>(new HistogramLearner(config, mode, std::move(model)));
}

HistogramLearner::HistogramLearner(const HistogramLearnerConfig& config, Mode mode,
                                   std::shared_ptr<const learn::MlpModel> model)
    : config_(config), mode_(mode), model_(std::move(model)) {
  bins_ = config_.chroma_bins * config_.chroma_bins * config_.intensity_bins;
  reset();
}

void HistogramLearner::reset() {
  const auto n = static_cast<std::size_t>(bins_);
  count_.assign(n, 0.0f);
  mean_.assign(n * 8, 0.0f);
  var_.assign(n * 8, 0.0f);
  cost_mean_.assign(n, 0.0f);
  bin_cost_.assign(n, 0);
  dirty_.assign(n, 0);
  dirty_list_.clear();
}

int HistogramLearner::binOf(std::uint8_t b, std::uint8_t g, std::uint8_t r) const {
  const int sum = int{r} + g + b;
  if (sum == 0) return -1;  // black: no chromaticity
  const int cb = config_.chroma_bins;
  const int ri = std::min(cb - 1, r * cb / sum);
  const int gi = std::min(cb - 1, g * cb / sum);
  const int ii = std::min(config_.intensity_bins - 1, sum * config_.intensity_bins / 766);
  return (ii * cb + gi) * cb + ri;
}

bool HistogramLearner::update(std::uint8_t b, std::uint8_t g, std::uint8_t r, const float* features,
                              std::uint8_t cost) {
  const int bin = binOf(b, g, r);
  if (bin < 0) return false;
  const auto k = static_cast<std::size_t>(bin);
  if (mode_ == Mode::kPredictedGeometry && !std::isfinite(features[0])) return false;
  const float n = count_[k] + 1.0f;
  count_[k] = n;
  // H eq. 1-3 as an exponentially weighted running mean and variance.
  const float a = std::max(1.0f / n, static_cast<float>(config_.min_rate));
  if (mode_ == Mode::kPredictedGeometry) {
    float* m = &mean_[8 * k];
    float* v = &var_[8 * k];
    for (int i = 0; i < 8; ++i) {
      const float d = features[i] - m[i];
      m[i] += a * d;
      v[i] = (1.0f - a) * (v[i] + a * d * d);
    }
  } else {
    cost_mean_[k] += a * (static_cast<float>(cost) - cost_mean_[k]);
  }
  if (!dirty_[k]) {
    dirty_[k] = 1;
    dirty_list_.push_back(bin);
  }
  return true;
}

void HistogramLearner::learn(const AppearanceFrame& frame) {
  if (frame.image_bgr.empty() || frame.label_cost.empty() || frame.image_bgr.type() != CV_8UC3) return;
  if (mode_ == Mode::kPredictedGeometry &&
      (frame.cell_features.empty() || frame.cell_features.type() != CV_32FC(8))) {
    return;
  }
  const int rows = frame.image_bgr.rows, cols = frame.image_bgr.cols;
  if (frame.label_cost.rows != rows || frame.label_cost.cols != cols) return;
  const int labelled = cv::countNonZero(frame.label_cost);
  const int stride = config_.max_updates_per_frame > 0 ? std::max(1, labelled / config_.max_updates_per_frame) : 1;
  int seen = 0;
  for (int v = 0; v < rows; ++v) {
    const auto* px = frame.image_bgr.ptr<cv::Vec3b>(v);
    const auto* lab = frame.label_cost.ptr<std::uint8_t>(v);
    const float* f = mode_ == Mode::kPredictedGeometry ? frame.cell_features.ptr<float>(v) : nullptr;
    for (int u = 0; u < cols; ++u) {
      if (lab[u] == 0) continue;
      if (seen++ % stride != 0) continue;
      static constexpr float kNone[8] = {0, 0, 0, 0, 0, 0, 0, 0};
      update(px[u][0], px[u][1], px[u][2], f ? f + 8 * u : kNone, lab[u]);
    }
  }
}

void HistogramLearner::refreshCosts() {
  if (dirty_list_.empty()) return;
  const auto min_n = static_cast<float>(config_.min_samples);
  if (mode_ == Mode::kDirectCost) {
    for (int bin : dirty_list_) {
      const auto k = static_cast<std::size_t>(bin);
      bin_cost_[k] = count_[k] >= min_n ? static_cast<std::uint8_t>(std::clamp(std::lround(cost_mean_[k]), 1L, 255L)) : 0;
      dirty_[k] = 0;
    }
    dirty_list_.clear();
    return;
  }
  // H eq. 4: the predicted feature vectors of the bins that changed, through the MLP in one batch.
  std::vector<int> ready;
  for (int bin : dirty_list_) {
    if (count_[static_cast<std::size_t>(bin)] >= min_n) ready.push_back(bin);
  }
  Eigen::MatrixXf features(static_cast<Eigen::Index>(ready.size()), 8);
  for (std::size_t i = 0; i < ready.size(); ++i) {
    const float* m = &mean_[8 * static_cast<std::size_t>(ready[i])];
    for (int j = 0; j < 8; ++j) features(static_cast<Eigen::Index>(i), j) = m[j];
  }
  if (!ready.empty()) {
    if (auto costs = model_->costs(features)) {
      for (std::size_t i = 0; i < ready.size(); ++i) {
        bin_cost_[static_cast<std::size_t>(ready[i])] =
            static_cast<std::uint8_t>(std::clamp(std::lround((*costs)(static_cast<Eigen::Index>(i))), 1L, 255L));
      }
    }
  }
  for (int bin : dirty_list_) dirty_[static_cast<std::size_t>(bin)] = 0;
  dirty_list_.clear();
}

cv::Mat HistogramLearner::predict(const AppearanceFrame& frame) {
  cv::Mat out = cv::Mat::zeros(frame.image_bgr.size(), CV_8U);
  if (frame.image_bgr.empty() || frame.image_bgr.type() != CV_8UC3) return out;
  refreshCosts();
  for (int v = 0; v < out.rows; ++v) {
    const auto* px = frame.image_bgr.ptr<cv::Vec3b>(v);
    auto* o = out.ptr<std::uint8_t>(v);
    for (int u = 0; u < out.cols; ++u) {
      const int bin = binOf(px[u][0], px[u][1], px[u][2]);
      if (bin >= 0) o[u] = bin_cost_[static_cast<std::size_t>(bin)];
    }
  }
  return out;
}

std::size_t HistogramLearner::populatedBins() const {
  const auto min_n = static_cast<float>(config_.min_samples);
  return static_cast<std::size_t>(std::count_if(count_.begin(), count_.end(), [&](float c) { return c >= min_n; }));
}

}  // namespace farsight::appearance

namespace farsight::appearance {

HistogramLearner::BinMoments HistogramLearner::binMoments(int bin) const {
  BinMoments m;
  if (bin < 0 || bin >= bins_) return m;
  const auto k = static_cast<std::size_t>(bin);
  m.count = static_cast<int>(count_[k]);
  for (std::size_t i = 0; i < 8; ++i) {
    m.mean[i] = mean_[8 * k + i];
    m.stddev[i] = std::sqrt(std::max(0.0f, var_[8 * k + i]));
  }
  m.cost_mean = cost_mean_[k];
  return m;
}

}  // namespace farsight::appearance
