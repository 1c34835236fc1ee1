#include "services/appearance/core/evaluation.hpp"

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <limits>
#include <ostream>
#include <sstream>

#include "services/appearance/core/appearance_learner.hpp"
#include "services/appearance/core/near_range_labeler.hpp"

namespace farsight::appearance {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(std::int64_t num, std::int64_t den) {
  return den > 0 ? static_cast<double>(num) / static_cast<double>(den) : kNaN;
}

std::string formatNumber(double v) {
  if (!std::isfinite(v)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

std::string formatMetres(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::string RangeBand::name() const { return formatMetres(min_m) + "-" + formatMetres(max_m); }

Result<std::vector<RangeBand>> parseBands(const std::string& text) {
  std::vector<RangeBand> bands;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    RangeBand b;
    char dash = 0;
    std::istringstream one(item);
    if (!(one >> b.min_m >> dash >> b.max_m) || dash != '-' || !(b.min_m >= 0.0) || !(b.max_m > b.min_m)) {
      return makeError("bands: '" + item + "' is not MIN-MAX with 0 <= MIN < MAX (metres)");
    }
    bands.push_back(b);
  }
  if (bands.empty()) return makeError("bands: empty (expected e.g. 20-30,30-45)");
  return bands;
}

double BandStats::traversableError() const { return ratio(traversable_wrong, traversable_predicted); }
double BandStats::obstacleError() const { return ratio(obstacle_wrong, obstacle_predicted); }
double BandStats::balancedError() const { return 0.5 * (traversableError() + obstacleError()); }
double BandStats::coverage() const {
  return ratio(traversable_predicted + obstacle_predicted, traversable + obstacle);
}

void BandStats::add(const BandStats& o) {
  traversable += o.traversable;
  obstacle += o.obstacle;
  traversable_predicted += o.traversable_predicted;
  obstacle_predicted += o.obstacle_predicted;
  traversable_wrong += o.traversable_wrong;
  obstacle_wrong += o.obstacle_wrong;
}

BandedScore::BandedScore(std::vector<RangeBand> bands) {
  for (const RangeBand& b : bands) stats_.push_back(BandStats{b});
}

Status BandedScore::add(const cv::Mat& truth, const cv::Mat& depth_m, const cv::Mat& predicted) {
  if (truth.type() != CV_8UC1) return makeError("evaluation: truth must be CV_8U HeightClass");
  if (depth_m.type() != CV_32FC1 || depth_m.size() != truth.size()) {
    return makeError("evaluation: depth must be CV_32F of the truth's size");
  }
  if (predicted.type() != CV_8UC1 || predicted.size() != truth.size()) {
    return makeError("evaluation: prediction must be CV_8U of the truth's size");
  }
  for (int r = 0; r < truth.rows; ++r) {
    const auto* t = truth.ptr<std::uint8_t>(r);
    const auto* z = depth_m.ptr<float>(r);
    const auto* p = predicted.ptr<std::uint8_t>(r);
    for (int c = 0; c < truth.cols; ++c) {
      const auto cls = static_cast<HeightClass>(t[c]);
      if (cls == HeightClass::kNone || !std::isfinite(z[c])) continue;
      for (BandStats& s : stats_) {
        if (!(z[c] >= s.band.min_m && z[c] < s.band.max_m)) continue;
        const bool has = p[c] != kNoPrediction;
        const bool says_obstacle = p[c] >= kTraversableBelow;
        if (cls == HeightClass::kObstacle) {
          ++s.obstacle;
          if (has) {
            ++s.obstacle_predicted;
            if (!says_obstacle) ++s.obstacle_wrong;
          }
        } else {
          ++s.traversable;
          if (has) {
            ++s.traversable_predicted;
            if (says_obstacle) ++s.traversable_wrong;
          }
        }
      }
    }
  }
  return okStatus();
}

Result<BandStats> scoreAgainstLabels(const cv::Mat& label_cost, const cv::Mat& predicted) {
  if (label_cost.type() != CV_8UC1) return makeError("near-range agreement: labels must be CV_8U costs");
  if (predicted.type() != CV_8UC1 || predicted.size() != label_cost.size()) {
    return makeError("near-range agreement: prediction must be CV_8U of the labels' size");
  }
  BandStats s;
  for (int r = 0; r < label_cost.rows; ++r) {
    const auto* l = label_cost.ptr<std::uint8_t>(r);
    const auto* p = predicted.ptr<std::uint8_t>(r);
    for (int c = 0; c < label_cost.cols; ++c) {
      if (l[c] == 0) continue;
      const bool has = p[c] != kNoPrediction;
      const bool says_obstacle = p[c] >= kTraversableBelow;
      if (l[c] >= kTraversableBelow) {
        ++s.obstacle;
        s.obstacle_predicted += has;
        s.obstacle_wrong += has && !says_obstacle;
      } else {
        ++s.traversable;
        s.traversable_predicted += has;
        s.traversable_wrong += has && says_obstacle;
      }
    }
  }
  return s;
}

BandStats BandedScore::combined(double min_m, double max_m) const {
  BandStats out{RangeBand{min_m, max_m}};
  for (const BandStats& s : stats_) {
    if (s.band.min_m >= min_m && s.band.max_m <= max_m) out.add(s);
  }
  return out;
}

double CostDifference::mean() const { return samples > 0 ? sum_abs / static_cast<double>(samples) : kNaN; }
double CostDifference::bias() const { return samples > 0 ? sum_signed / static_cast<double>(samples) : kNaN; }

Status addCostDifference(const cv::Mat& reference, const cv::Mat& predicted, const cv::Mat& mask, CostDifference& out) {
  if (reference.type() != CV_8UC1) return makeError("cost difference: reference must be CV_8U");
  if (predicted.type() != CV_8UC1 || predicted.size() != reference.size()) {
    return makeError("cost difference: prediction must be CV_8U of the reference's size");
  }
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != reference.size())) {
    return makeError("cost difference: mask must be CV_8U of the reference's size");
  }
  for (int r = 0; r < reference.rows; ++r) {
    const auto* ref = reference.ptr<std::uint8_t>(r);
    const auto* p = predicted.ptr<std::uint8_t>(r);
    const auto* m = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < reference.cols; ++c) {
      if (ref[c] == 0 || p[c] == kNoPrediction || (m && m[c] == 0)) continue;
      const int d = static_cast<int>(p[c]) - static_cast<int>(ref[c]);
      ++out.samples;
      out.sum_abs += std::abs(d);
      out.sum_signed += d;
    }
  }
  return okStatus();
}

void printBandStats(std::ostream& out, const std::string& prefix, const BandStats& s) {
  const std::int64_t labelled = s.traversable + s.obstacle;
  out << prefix << (prefix.empty() ? "" : " ") << "band=" << s.band.name()
      << " balanced_error=" << formatNumber(s.balancedError()) << " coverage=" << formatNumber(s.coverage())
      << " traversable_error=" << formatNumber(s.traversableError())
      << " obstacle_error=" << formatNumber(s.obstacleError()) << " labelled=" << labelled
      << " obstacle_share=" << formatNumber(ratio(s.obstacle, labelled)) << "\n";
}

}  // namespace farsight::appearance
