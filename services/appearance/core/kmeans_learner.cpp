#include "services/appearance/core/kmeans_learner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "services/appearance/core/colour_models.hpp"

namespace farsight::appearance {

Status KMeansLearnerConfig::validate() const {
  if (clusters < 1 || clusters > 64) return makeError("clusters: must be within 1..64");
  if (sigma_candidates.empty()) return makeError("sigma_candidates: need at least one value");
  for (double s : sigma_candidates) {
    if (!(s > 0.0 && s < 10.0)) return makeError("sigma_candidates: every value must be within (0, 10)");
  }
  if (!(traversable_share > 0.0 && traversable_share < 1.0)) return makeError("traversable_share: must be within (0, 1)");
  if (max_samples_per_frame < 1) return makeError("max_samples_per_frame: must be >= 1");
  if (buffer_samples < clusters) return makeError("buffer_samples: must be >= clusters");
  if (min_samples < 1) return makeError("min_samples: must be >= 1");
  if (!(min_spread >= 0.0)) return makeError("min_spread: must be >= 0");
  if (iterations < 1) return makeError("iterations: must be >= 1");
  if (chroma.blur_radius_px < 0 || chroma.blur_radius_px > 50) return makeError("chroma.blur_radius_px: must be within 0..50");
  if (chroma.min_intensity_sum < 0 || chroma.min_intensity_sum > 765) {
    return makeError("chroma.min_intensity_sum: must be within 0..765");
  }
  return okStatus();
}

Result<std::unique_ptr<KMeansLearner>> KMeansLearner::create(const KMeansLearnerConfig& config) {
  if (Status s = config.validate(); !s) return makeError("j-kmeans." + s.error().message);
  return std::unique_ptr<KMeansLearner>(new KMeansLearner(config));
}

KMeansLearner::KMeansLearner(const KMeansLearnerConfig& config) : config_(config), rng_(config.seed) {}

void KMeansLearner::reset() {
  rng_.seed(config_.seed);
  buffer_.clear();
  centres_.clear();
  cluster_z_.clear();
  sigma_ = z_threshold_ = 0.0;
  z_scale_ = 1.0;
  lut_.clear();
  skip_reason_.clear();
}

double KMeansLearner::interpolate(const Chroma& u, double sigma) const {
  if (centres_.empty()) return std::numeric_limits<double>::quiet_NaN();
  // J §4.1, with the distances shifted by the nearest one so far colours do not underflow to 0/0.
  double d_min = std::numeric_limits<double>::infinity();
  for (const Chroma& c : centres_) d_min = std::min(d_min, (u - c).squaredNorm());
  double num = 0.0, den = 0.0;
  const double inv_s2 = 1.0 / (sigma * sigma);
  for (std::size_t k = 0; k < centres_.size(); ++k) {
    const double w = std::exp(-((u - centres_[k]).squaredNorm() - d_min) * inv_s2);
    num += cluster_z_[k] * w;
    den += w;
  }
  return num / den;
}

void KMeansLearner::learn(const AppearanceFrame& frame) {
  skip_reason_ = frameSkipReason(frame);
  if (!skip_reason_.empty()) return;
  const cv::Mat chroma = chromaticityImage(frame.image_bgr, config_.chroma);
  LabelledSamples samples = sampleLabelledPixels(chroma, frame.label_cost, config_.max_samples_per_frame, rng_);
  if (static_cast<int>(samples.chroma.size()) < config_.min_samples) {
    skip_reason_ = "too few labelled pixels (" + std::to_string(samples.chroma.size()) + ")";
    return;
  }
  if (chromaSpread(samples.chroma) < config_.min_spread) {
    skip_reason_ = "labelled pixels of one colour";
    return;
  }
  for (std::size_t i = 0; i < samples.chroma.size(); ++i) {
    buffer_.push_back({samples.chroma[i], samples.cost[i] / 255.0, samples.cost[i] >= kTraversableBelow});
  }
  while (static_cast<int>(buffer_.size()) > config_.buffer_samples) buffer_.pop_front();
  retrain();
}

void KMeansLearner::retrain() {
  std::vector<Chroma> points;
  points.reserve(buffer_.size());
  for (const Sample& s : buffer_) points.push_back(s.chroma);
  const int k = std::min<int>(config_.clusters, static_cast<int>(points.size()));
  const std::vector<int> assign = kmeans(points, k, config_.iterations, centres_, rng_);

  double z_mean = 0.0;
  for (const Sample& s : buffer_) z_mean += s.z;
  z_mean /= static_cast<double>(buffer_.size());
  std::vector<double> sum(centres_.size(), 0.0);
  std::vector<int> count(centres_.size(), 0);
  for (std::size_t i = 0; i < buffer_.size(); ++i) {
    sum[static_cast<std::size_t>(assign[i])] += buffer_[i].z;
    ++count[static_cast<std::size_t>(assign[i])];
  }
  cluster_z_.assign(centres_.size(), z_mean);
  for (std::size_t c = 0; c < centres_.size(); ++c) {
    if (count[c] > 0) cluster_z_[c] = sum[c] / count[c];
  }

  double share = config_.traversable_share;
  if (config_.share_from_labels) {
    const auto traversable = std::count_if(buffer_.begin(), buffer_.end(), [](const Sample& s) { return !s.obstacle; });
    share = std::clamp(static_cast<double>(traversable) / static_cast<double>(buffer_.size()), 0.01, 0.99);
  }
  // For each sigma: the share quantile of Z over the buffer is the threshold;
  // keep the sigma whose rule has the lowest balanced error on the buffer.
  // The threshold sits halfway between the q-th and (q+1)-th smallest Z, so
  // that exactly the share q / n of the buffer is traversable even when
  // whole clusters share one Z.
  double best_error = std::numeric_limits<double>::infinity();
  std::vector<double> z(buffer_.size()), sorted;
  const std::size_t n = buffer_.size();
  const auto q = static_cast<std::size_t>(
      std::clamp(std::lround(share * static_cast<double>(n)), 1L, static_cast<long>(std::max<std::size_t>(n, 2) - 1)));
  for (double sigma : config_.sigma_candidates) {
    for (std::size_t i = 0; i < n; ++i) z[i] = interpolate(buffer_[i].chroma, sigma);
    sorted = z;
    std::sort(sorted.begin(), sorted.end());
    const double thr = n < 2 ? sorted[0] : 0.5 * (sorted[q - 1] + sorted[std::min(q, n - 1)]);
    std::int64_t per_class[2] = {0, 0}, wrong[2] = {0, 0};
    for (std::size_t i = 0; i < n; ++i) {
      const int cls = buffer_[i].obstacle ? 1 : 0;
      ++per_class[cls];
      if ((z[i] > thr) != buffer_[i].obstacle) ++wrong[cls];
    }
    double error = 0.0;
    int classes = 0;
    for (int c = 0; c < 2; ++c) {
      if (per_class[c] > 0) {
        error += static_cast<double>(wrong[c]) / static_cast<double>(per_class[c]);
        ++classes;
      }
    }
    error /= std::max(classes, 1);
    if (error < best_error) {
      best_error = error;
      sigma_ = sigma;
      z_threshold_ = thr;
    }
  }
  const auto [zmin, zmax] = std::minmax_element(cluster_z_.begin(), cluster_z_.end());
  z_scale_ = std::max(0.25 * (*zmax - *zmin), 1e-6);
  lut_.build([this](const Chroma& u) { return costFromMargin(interpolate(u, sigma_) - z_threshold_, z_scale_); });
}

cv::Mat KMeansLearner::predict(const AppearanceFrame& frame) {
  if (frame.image_bgr.empty() || frame.image_bgr.type() != CV_8UC3) return {};
  if (lut_.empty()) return cv::Mat(frame.image_bgr.size(), CV_8UC1, cv::Scalar(kNoPrediction));
  return lut_.apply(chromaticityImage(frame.image_bgr, config_.chroma));
}

}  // namespace farsight::appearance
