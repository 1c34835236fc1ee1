#include "services/appearance/core/combined_learner.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace farsight::appearance {

namespace {

// Lowest (kMin) or rounded mean (kMean) of the costs that are predictions.
cv::Mat combineCosts(const std::vector<cv::Mat>& costs, CombinedLearner::Rule rule) {
  cv::Mat out(costs.front().size(), CV_8UC1, cv::Scalar(kNoPrediction));
  for (int r = 0; r < out.rows; ++r) {
    auto* o = out.ptr<std::uint8_t>(r);
    for (int c = 0; c < out.cols; ++c) {
      int lowest = 256, sum = 0, n = 0;
      for (const cv::Mat& m : costs) {
        const std::uint8_t k = m.ptr<std::uint8_t>(r)[c];
        if (k == kNoPrediction) continue;
        lowest = std::min<int>(lowest, k);
        sum += k;
        ++n;
      }
      if (n == 0) continue;
      o[c] = static_cast<std::uint8_t>(rule == CombinedLearner::Rule::kMean ? (sum + n / 2) / n : lowest);
    }
  }
  return out;
}

// The coarse traversable pixels connected (8-neighbourhood) to a column's
// lowest coarse prediction: the ground in front of the robot and what joins
// it in the image without crossing a coarse obstacle. A coarse traversable
// island inside obstacles (stray windows in ORFD's canopy) is left out.
cv::Mat groundConnected(const cv::Mat& coarse_low, const cv::Mat& coarse) {
  cv::Mat component;
  const int components = cv::connectedComponents(coarse_low, component, 8, CV_32S);
  std::vector<std::uint8_t> seeded(static_cast<std::size_t>(components), 0);
  for (int c = 0; c < coarse.cols; ++c) {
    for (int r = coarse.rows - 1; r >= 0; --r) {
      if (coarse.at<std::uint8_t>(r, c) == kNoPrediction) continue;
      seeded[static_cast<std::size_t>(component.at<int>(r, c))] = 1;
      break;
    }
  }
  seeded[0] = 0;  // component 0 is everything not coarse traversable
  cv::Mat out(coarse.size(), CV_8UC1);
  for (int r = 0; r < out.rows; ++r) {
    const int* k = component.ptr<int>(r);
    auto* o = out.ptr<std::uint8_t>(r);
    for (int c = 0; c < out.cols; ++c) o[c] = seeded[static_cast<std::size_t>(k[c])] ? 255 : 0;
  }
  return out;
}

// The coarse verdict, with the fine member's traversable pixels kept near the
// coarse traversable ones that join the ground in front of the robot; where
// the coarse members are silent, the fine member's obstacle pixels (its
// traversable ones only near those pixels, as everywhere).
cv::Mat refineCosts(const cv::Mat& fine, const cv::Mat& coarse, double radius_fraction) {
  if (coarse.empty()) return coarse.clone();  // an empty frame: nothing to refine (OpenCV's filters reject it)
  const int radius = std::max(1, static_cast<int>(std::lround(radius_fraction * coarse.cols)));
  const cv::Mat coarse_low = groundConnected((coarse > kNoPrediction) & (coarse < kTraversableBelow), coarse);
  cv::Mat near_low;
  cv::dilate(coarse_low, near_low, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * radius + 1, 2 * radius + 1)));
  cv::Mat out = coarse.clone();
  for (int r = 0; r < out.rows; ++r) {
    const auto* f = fine.ptr<std::uint8_t>(r);
    const auto* near = near_low.ptr<std::uint8_t>(r);
    auto* o = out.ptr<std::uint8_t>(r);
    for (int c = 0; c < out.cols; ++c) {
      if (f[c] == kNoPrediction) continue;
      const bool fine_low = f[c] < kTraversableBelow;
      if (fine_low ? near[c] != 0 : o[c] == kNoPrediction) o[c] = f[c];
    }
  }
  return out;
}

}  // namespace

CombinedLearner::CombinedLearner(std::vector<std::unique_ptr<AppearanceLearner>> members, Rule rule,
                                 double refine_radius_fraction)
    : members_(std::move(members)), rule_(rule), refine_radius_fraction_(refine_radius_fraction) {
  if (members_.size() < 2) throw std::invalid_argument("CombinedLearner: needs two or more members");
  if (!isValidRefineRadiusFraction(refine_radius_fraction_)) {
    throw std::invalid_argument("CombinedLearner: refine_radius_fraction must lie in (0, 0.25]");
  }
  for (const auto& m : members_) name_ += (name_.empty() ? "" : "+") + std::string(m->name());
}

void CombinedLearner::learn(const AppearanceFrame& frame) {
  for (auto& m : members_) m->learn(frame);
}

cv::Mat CombinedLearner::predict(const AppearanceFrame& frame) {
  std::vector<cv::Mat> costs;
  costs.reserve(members_.size());
  for (auto& m : members_) {
    cv::Mat c = m->predict(frame);
    if (c.type() != CV_8UC1 || (!costs.empty() && c.size() != costs.front().size())) {
      throw std::logic_error("CombinedLearner: member '" + std::string(m->name()) + "' predicted no CV_8U image of the frame's size");
    }
    costs.push_back(std::move(c));
  }
  if (rule_ != Rule::kRefine) return combineCosts(costs, rule_);
  const cv::Mat fine = costs.front();
  costs.erase(costs.begin());
  const cv::Mat coarse = costs.size() == 1 ? costs.front() : combineCosts(costs, Rule::kMin);
  return refineCosts(fine, coarse, refine_radius_fraction_);
}

void CombinedLearner::reset() {
  for (auto& m : members_) m->reset();
}

}  // namespace farsight::appearance
