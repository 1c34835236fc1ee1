#include "services/appearance/core/combined_learner.hpp"

#include <algorithm>
#include <stdexcept>

namespace farsight::appearance {

CombinedLearner::CombinedLearner(std::vector<std::unique_ptr<AppearanceLearner>> members, Rule rule)
    : members_(std::move(members)), rule_(rule) {
  if (members_.size() < 2) throw std::invalid_argument("CombinedLearner: needs two or more members");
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
      o[c] = static_cast<std::uint8_t>(rule_ == Rule::kMin ? lowest : (sum + n / 2) / n);
    }
  }
  return out;
}

void CombinedLearner::reset() {
  for (auto& m : members_) m->reset();
}

}  // namespace farsight::appearance
