#include "services/appearance/core/chromaticity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace farsight::appearance {

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

int binOf(double v) { return std::clamp(static_cast<int>(v * ChromaLut::kBins), 0, ChromaLut::kBins - 1); }
}  // namespace

cv::Mat chromaticityImage(const cv::Mat& bgr, const ChromaOptions& options) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return {};
  cv::Mat source;
  if (options.blur_radius_px > 0) {
    const int k = 2 * options.blur_radius_px + 1;
    bgr.convertTo(source, CV_32FC3);
    cv::blur(source, source, cv::Size(k, k), cv::Point(-1, -1), cv::BORDER_REFLECT);
  } else {
    bgr.convertTo(source, CV_32FC3);
  }
  cv::Mat chroma(bgr.size(), CV_32FC2);
  const float min_sum = static_cast<float>(std::max(options.min_intensity_sum, 1));
  for (int r = 0; r < source.rows; ++r) {
    const auto* in = source.ptr<cv::Vec3f>(r);
    auto* out = chroma.ptr<cv::Vec2f>(r);
    for (int c = 0; c < source.cols; ++c) {
      const float b = in[c][0], g = in[c][1], red = in[c][2];
      const float sum = b + g + red;
      out[c] = sum >= min_sum ? cv::Vec2f(red / sum, g / sum) : cv::Vec2f(kNaN, kNaN);
    }
  }
  return chroma;
}

LabelledSamples sampleLabelledPixels(const cv::Mat& chroma, const cv::Mat& label_cost, int max_samples,
                                     std::mt19937& rng) {
  LabelledSamples out;
  if (chroma.type() != CV_32FC2 || label_cost.type() != CV_8UC1 || chroma.size() != label_cost.size()) return out;
  std::vector<int> candidates;
  for (int r = 0; r < chroma.rows; ++r) {
    const auto* k = label_cost.ptr<std::uint8_t>(r);
    const auto* x = chroma.ptr<cv::Vec2f>(r);
    for (int c = 0; c < chroma.cols; ++c) {
      if (k[c] != 0 && std::isfinite(x[c][0])) candidates.push_back(r * chroma.cols + c);
    }
  }
  const std::size_t n = std::min(candidates.size(), static_cast<std::size_t>(std::max(max_samples, 0)));
  for (std::size_t i = 0; i < n; ++i) {  // partial Fisher-Yates: a uniform sample of n
    std::uniform_int_distribution<std::size_t> pick(i, candidates.size() - 1);
    std::swap(candidates[i], candidates[pick(rng)]);
  }
  candidates.resize(n);
  std::sort(candidates.begin(), candidates.end());  // image order: independent of the shuffle's internals
  out.chroma.reserve(n);
  out.cost.reserve(n);
  for (int idx : candidates) {
    const cv::Vec2f x = chroma.at<cv::Vec2f>(idx / chroma.cols, idx % chroma.cols);
    out.chroma.emplace_back(x[0], x[1]);
    out.cost.push_back(label_cost.at<std::uint8_t>(idx / chroma.cols, idx % chroma.cols));
  }
  return out;
}

double chromaSpread(const std::vector<Chroma>& samples) {
  if (samples.empty()) return 0.0;
  Chroma mean = Chroma::Zero();
  for (const Chroma& x : samples) mean += x;
  mean /= static_cast<double>(samples.size());
  double sq = 0.0;
  for (const Chroma& x : samples) sq += (x - mean).squaredNorm();
  return std::sqrt(sq / static_cast<double>(samples.size()));
}

std::string frameSkipReason(const AppearanceFrame& frame) {
  if (frame.image_bgr.empty() || frame.image_bgr.type() != CV_8UC3) return "no BGR image";
  if (frame.label_cost.empty()) return "no labels";
  if (frame.label_cost.type() != CV_8UC1 || frame.label_cost.size() != frame.image_bgr.size()) {
    return "labels are not CV_8U of the image's size";
  }
  if (!frame.ground.valid) return "no ground plane";
  return "";
}

std::uint8_t costFromMargin(double margin, double scale) {
  if (!std::isfinite(margin)) return margin > 0 ? 255 : 1;  // NaN counts as traversable-side
  const double s = scale > 0.0 ? scale : 1.0;
  const double t = std::tanh(std::abs(margin) / s);
  if (margin > 0.0) return static_cast<std::uint8_t>(128 + std::lround(127.0 * t));
  return static_cast<std::uint8_t>(127 - std::lround(126.0 * t));
}

void ChromaLut::build(const std::function<std::uint8_t(const Chroma&)>& cost_of) {
  table_.assign(static_cast<std::size_t>(kBins) * kBins, kNoPrediction);
  for (int i = 0; i < kBins; ++i) {
    const double r = (i + 0.5) / kBins;
    for (int j = 0; j < kBins; ++j) {  // r + g > 1 never occurs, but costs nothing to fill
      const double g = (j + 0.5) / kBins;
      table_[static_cast<std::size_t>(i) * kBins + static_cast<std::size_t>(j)] = cost_of(Chroma(r, g));
    }
  }
}

std::uint8_t ChromaLut::lookup(const Chroma& c) const {
  if (table_.empty() || !std::isfinite(c.x()) || !std::isfinite(c.y())) return kNoPrediction;
  return table_[static_cast<std::size_t>(binOf(c.x())) * kBins + static_cast<std::size_t>(binOf(c.y()))];
}

cv::Mat ChromaLut::apply(const cv::Mat& chroma) const {
  cv::Mat cost(chroma.size(), CV_8UC1, cv::Scalar(kNoPrediction));
  if (table_.empty() || chroma.type() != CV_32FC2) return cost;
  for (int r = 0; r < chroma.rows; ++r) {
    const auto* x = chroma.ptr<cv::Vec2f>(r);
    auto* out = cost.ptr<std::uint8_t>(r);
    for (int c = 0; c < chroma.cols; ++c) {
      if (!std::isfinite(x[c][0]) || !std::isfinite(x[c][1])) continue;
      out[c] = table_[static_cast<std::size_t>(binOf(x[c][0])) * kBins + static_cast<std::size_t>(binOf(x[c][1]))];
    }
  }
  return cost;
}

}  // namespace farsight::appearance
