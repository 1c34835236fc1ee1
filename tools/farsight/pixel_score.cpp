#include "tools/farsight/pixel_score.hpp"

#include <cmath>
#include <cstdio>
#include <iterator>

#include "tools/farsight/pixel_truth.hpp"

namespace farsight::cli {
namespace {
constexpr double kStampToleranceS = 1e-3;
constexpr double kTruthKeptS = 30.0;

double pctOrMinusOne(double fraction) { return std::isfinite(fraction) ? 100.0 * fraction : -1.0; }
}  // namespace

PixelScore::PixelScore(const sim::World& world, std::vector<sim::CameraModel> heads,
                       std::vector<appearance::RangeBand> bands, int stride)
    : world_(world), heads_(std::move(heads)), score_(std::move(bands)), stride_(stride) {}

void PixelScore::addTruthPose(double stamp_s, const Eigen::Isometry3d& T_map_base) {
  truth_[stamp_s] = T_map_base;
  truth_.erase(truth_.begin(), truth_.lower_bound(stamp_s - kTruthKeptS));
}

void PixelScore::add(int head_index, double stamp_s, const cv::Mat& cost) {
  // The pose nearest the stamp, if it is the stamp's own (the simulator
  // publishes the truth with each frame).
  auto it = truth_.lower_bound(stamp_s - kStampToleranceS);
  const bool known_head = head_index >= 0 && head_index < static_cast<int>(heads_.size());
  if (!known_head || it == truth_.end() || std::abs(it->first - stamp_s) > kStampToleranceS || cost.type() != CV_8UC1) {
    ++skipped_;
    return;
  }
  const sim::CameraModel& camera = heads_[static_cast<std::size_t>(head_index)];
  if (cost.cols != camera.width || cost.rows != camera.height) {
    ++skipped_;
    return;
  }
  const PixelTruth truth = pixelTruth(world_, camera, it->second * camera.T_base_camera, stride_);
  if (!score_.add(truth.cls, truth.depth_m, cost)) {
    ++skipped_;
    return;
  }
  ++scored_;
}

std::string pixelBandKeyValues(const std::string& prefix, const std::vector<appearance::BandStats>& bands) {
  std::string out;
  char line[400];
  for (const auto& b : bands) {
    const std::string band =
        std::to_string(static_cast<int>(b.band.min_m)) + "_" + std::to_string(static_cast<int>(b.band.max_m));
    std::snprintf(line, sizeof line,
                  "%s_balanced_error_pct_%s=%.1f\n%s_miss_pct_%s=%.1f\n%s_false_alarm_pct_%s=%.1f\n"
                  "%s_coverage_pct_%s=%.1f\n%s_labelled_%s=%lld\n",
                  prefix.c_str(), band.c_str(), pctOrMinusOne(b.balancedError()), prefix.c_str(), band.c_str(),
                  pctOrMinusOne(b.obstacleError()), prefix.c_str(), band.c_str(), pctOrMinusOne(b.traversableError()),
                  prefix.c_str(), band.c_str(), pctOrMinusOne(b.coverage()), prefix.c_str(), band.c_str(),
                  static_cast<long long>(b.traversable + b.obstacle));
    out += line;
  }
  return out;
}

}  // namespace farsight::cli
