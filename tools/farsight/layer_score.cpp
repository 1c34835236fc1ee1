#include "tools/farsight/layer_score.hpp"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>

#include "common/grid/cell_index.hpp"
#include "common/grid/cost.hpp"

namespace farsight::cli {
namespace {
constexpr std::uint8_t kNotTraversableFrom = 128;  // appearance::kTraversableBelow

double pct(long part, long whole) { return whole > 0 ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : -1.0; }
}  // namespace

LayerScore::LayerScore(const sim::World& world, std::vector<double> band_edges_m) : world_(world) {
  for (std::size_t i = 1; i < band_edges_m.size(); ++i) bands_.push_back({band_edges_m[i - 1], band_edges_m[i]});
}

void LayerScore::add(const msg::CostGrid& grid, const Eigen::Vector2d& robot_map) {
  const std::size_t n = static_cast<std::size_t>(grid.width) * grid.height;
  if (grid.cost._length != n || grid.flags._length != n || !(grid.resolution_m > 0.0f)) return;  // malformed: not scored
  const double res = grid.resolution_m;
  for (std::uint32_t y = 0; y < grid.height; ++y) {
    for (std::uint32_t x = 0; x < grid.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * grid.width + x;
      const std::uint8_t flags = grid.flags._buffer[i];
      if ((flags & farsight_msg_CostGrid_Constants_FLAG_KNOWN) == 0) continue;
      const Eigen::Vector2d c = grid::cellCenter(
          grid::CellIndex{grid.origin_ix + static_cast<std::int32_t>(x), grid.origin_iy + static_cast<std::int32_t>(y)}, res);
      const bool flagged = grid.cost._buffer[i] >= kNotTraversableFrom || (flags & farsight_msg_CostGrid_Constants_FLAG_LETHAL) != 0;
      addCell(c, res, flagged, robot_map);
    }
  }
}

void LayerScore::addCell(const Eigen::Vector2d& c, double resolution_m, bool flagged, const Eigen::Vector2d& robot_map) {
  const double range = (c - robot_map).norm();
  Band* band = nullptr;
  for (auto& b : bands_) {
    if (range >= b.from_m && range < b.to_m) band = &b;
  }
  if (band == nullptr) return;
  resolution_m_ = resolution_m;
  const std::uint8_t truth = world_.groundTruth(c.x(), c.y()).geometric_cost;
  const grid::CellIndex cell = grid::cellOf(c.x(), c.y(), resolution_m);
  if (truth >= grid::kCostLethal) {
    ++band->obstacles;
    if (!flagged) ++band->obstacles_missed;
    verdicts_[cell] = flagged ? Verdict::kObstacleOk : Verdict::kMissed;
  } else if (truth <= grid::kCostIntermediate) {
    ++band->traversable;
    if (flagged) ++band->traversable_flagged;
    verdicts_[cell] = flagged ? Verdict::kFalseAlarm : Verdict::kTraversableOk;
  }
}

Status LayerScore::writeVerdictPng(const std::string& path) const {
  if (verdicts_.empty()) return makeError(path + ": no cell was scored");
  int min_x = verdicts_.begin()->first.ix, max_x = min_x, min_y = verdicts_.begin()->first.iy, max_y = min_y;
  for (const auto& [c, v] : verdicts_) {
    min_x = std::min(min_x, c.ix);
    max_x = std::max(max_x, c.ix);
    min_y = std::min(min_y, c.iy);
    max_y = std::max(max_y, c.iy);
  }
  cv::Mat image(max_y - min_y + 1, max_x - min_x + 1, CV_8UC3, cv::Scalar(128, 128, 128));
  for (const auto& [c, v] : verdicts_) {
    const cv::Vec3b colour = v == Verdict::kTraversableOk ? cv::Vec3b(60, 170, 60)   // BGR
                             : v == Verdict::kFalseAlarm  ? cv::Vec3b(40, 40, 230)
                             : v == Verdict::kMissed      ? cv::Vec3b(230, 80, 30)
                                                          : cv::Vec3b(0, 0, 0);
    image.at<cv::Vec3b>(max_y - c.iy, c.ix - min_x) = colour;  // y up
  }
  try {
    if (!cv::imwrite(path, image)) return makeError(path + ": cannot write the PNG");
  } catch (const cv::Exception& e) {
    return makeError(path + ": " + e.what());
  }
  return okStatus();
}

double LayerScore::Band::missRatePct() const { return pct(obstacles_missed, obstacles); }
double LayerScore::Band::falseAlarmRatePct() const { return pct(traversable_flagged, traversable); }
double LayerScore::Band::balancedErrorPct() const {
  if (obstacles == 0 || traversable == 0) return -1.0;
  return 0.5 * (missRatePct() + falseAlarmRatePct());
}

LayerScore::Band& LayerScore::Band::operator+=(const Band& other) {
  obstacles += other.obstacles;
  obstacles_missed += other.obstacles_missed;
  traversable += other.traversable;
  traversable_flagged += other.traversable_flagged;
  return *this;
}

std::string bandKeyValues(const std::string& prefix, const std::vector<LayerScore::Band>& bands) {
  std::string out;
  char line[160];
  for (const auto& b : bands) {
    const std::string band = std::to_string(static_cast<int>(b.from_m)) + "_" + std::to_string(static_cast<int>(b.to_m));
    std::snprintf(line, sizeof line, "%s_balanced_error_pct_%s=%.1f\n%s_miss_pct_%s=%.1f\n%s_false_alarm_pct_%s=%.1f\n",
                  prefix.c_str(), band.c_str(), b.balancedErrorPct(), prefix.c_str(), band.c_str(), b.missRatePct(),
                  prefix.c_str(), band.c_str(), b.falseAlarmRatePct());
    out += line;
    std::snprintf(line, sizeof line, "%s_cells_%s=%ld\n", prefix.c_str(), band.c_str(), b.obstacles + b.traversable);
    out += line;
  }
  return out;
}

}  // namespace farsight::cli
