#include "services/geometry/core/lethal_threshold.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/config/config_reader.hpp"

namespace farsight::geometry {
namespace {

constexpr double kMaxCost = 255.0;

bool finiteNonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

Status LethalThresholdConfig::validate() const {
  if (!(std::isfinite(initial_threshold) && initial_threshold > 0.0 && initial_threshold <= kMaxCost)) {
    return makeError("initial_threshold: must be within (0, 255]");
  }
  if (!(std::isfinite(floor) && floor > 0.0)) return makeError("floor: must be > 0");
  if (floor > initial_threshold) return makeError("floor: must be <= initial_threshold");
  if (!finiteNonNegative(margin)) return makeError("margin: must be >= 0");
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) return makeError("resolution_m: must be > 0");
  if (!std::isfinite(bumper_front_m)) return makeError("bumper_front_m: must be finite");
  if (!finiteNonNegative(reach_ahead_m)) return makeError("reach_ahead_m: must be >= 0");
  if (!finiteNonNegative(depth_behind_m)) return makeError("depth_behind_m: must be >= 0");
  if (!(std::isfinite(half_width_m) && half_width_m > 0.0)) return makeError("half_width_m: must be > 0");
  if (!finiteNonNegative(contact_radius_m)) return makeError("contact_radius_m: must be >= 0");
  if (!(std::isfinite(history_s) && history_s > 0.0)) return makeError("history_s: must be > 0");
  if (max_history_cells < 1) return makeError("max_history_cells: must be >= 1");
  return okStatus();
}

std::string LethalThresholdState::toYaml() const {
  std::ostringstream out;
  out.precision(17);
  out << "lethal_threshold: " << threshold << "\n"
      << "bumper_events: " << bumper_events << "\n"
      << "adjustments: " << adjustments << "\n"
      << "unexplained: " << unexplained << "\n";
  return out.str();
}

Result<LethalThresholdState> LethalThresholdState::fromYaml(const std::string& text) {
  auto reader = config::ConfigReader::fromString(text, "lethal threshold state");
  if (!reader) return reader.error();
  LethalThresholdState s;
  reader->read("lethal_threshold", s.threshold);
  reader->read("bumper_events", s.bumper_events);
  reader->read("adjustments", s.adjustments);
  reader->read("unexplained", s.unexplained);
  if (!(std::isfinite(s.threshold) && s.threshold > 0.0 && s.threshold <= kMaxCost)) {
    reader->fail("lethal_threshold", "must be within (0, 255]");
  }
  if (Status st = reader->finish(); !st) return st.error();
  return s;
}

Result<LethalThreshold> LethalThreshold::create(const LethalThresholdConfig& config,
                                                std::optional<LethalThresholdState> restored) {
  if (Status st = config.validate(); !st) return st.error();
  LethalThreshold lethal(config);
  if (restored) lethal.state_ = *restored;
  lethal.state_.threshold =
      restored ? std::clamp(restored->threshold, config.floor, config.initial_threshold) : config.initial_threshold;
  return lethal;
}

void LethalThreshold::observe(double stamp_s, grid::CellIndex cell, double cost, double confidence) {
  if (!std::isfinite(stamp_s) || !std::isfinite(cost) || !std::isfinite(confidence)) return;
  auto [it, inserted] = history_.try_emplace(cell, Seen{cost, confidence, stamp_s});
  if (!inserted) {
    Seen& seen = it->second;
    if (confidence >= seen.confidence || stamp_s - seen.stamp_s > config_.history_s) seen = {cost, confidence, stamp_s};
  }
  if (history_.size() > config_.max_history_cells) prune(stamp_s);
}

void LethalThreshold::prune(double now_s) {
  // Forget what is too old to be blamed; if the robot still saw too many
  // cells in the window, keep only the more recent half of it, repeatedly.
  double horizon_s = config_.history_s;
  std::erase_if(history_, [&](const auto& item) { return now_s - item.second.stamp_s > horizon_s; });
  while (history_.size() > config_.max_history_cells && horizon_s > 1e-3) {
    horizon_s *= 0.5;
    std::erase_if(history_, [&](const auto& item) { return now_s - item.second.stamp_s > horizon_s; });
  }
}

BlameResult LethalThreshold::onBumper(const BumperContact& contact) {
  BlameResult result;
  result.threshold_before = state_.threshold;
  result.threshold_after = state_.threshold;
  ++state_.bumper_events;

  const double res = config_.resolution_m;
  const Eigen::Isometry3d T_base_odom = contact.T_odom_base.inverse();
  const double x_lo = config_.bumper_front_m - config_.depth_behind_m;
  const double x_hi = config_.bumper_front_m + config_.reach_ahead_m;
  const Eigen::Vector2d contact_xy = contact.contact_odom.head<2>();
  // Odom box around the footprint rectangle (grown by a cell) and the contact disc.
  Eigen::Vector2d lo = contact_xy.array() - config_.contact_radius_m;
  Eigen::Vector2d hi = contact_xy.array() + config_.contact_radius_m;
  for (double x : {x_lo - res, x_hi + res}) {
    for (double y : {-config_.half_width_m - res, config_.half_width_m + res}) {
      const Eigen::Vector2d corner = (contact.T_odom_base * Eigen::Vector3d(x, y, 0.0)).head<2>();
      lo = lo.cwiseMin(corner);
      hi = hi.cwiseMax(corner);
    }
  }
  if (!lo.allFinite() || !hi.allFinite()) {
    ++state_.unexplained;
    return result;
  }
  const grid::CellIndex c_lo = grid::cellOf(lo, res);
  const grid::CellIndex c_hi = grid::cellOf(hi, res);
  const double r2 = config_.contact_radius_m * config_.contact_radius_m;
  const double x_mid = 0.5 * (x_lo + x_hi);
  const double x_half = 0.5 * (x_hi - x_lo);
  const double grow = 0.5 * res - 1e-6;
  for (std::int32_t iy = c_lo.iy; iy <= c_hi.iy; ++iy) {
    for (std::int32_t ix = c_lo.ix; ix <= c_hi.ix; ++ix) {
      const auto it = history_.find({ix, iy});
      if (it == history_.end()) continue;
      const Seen& seen = it->second;
      const double age_s = contact.stamp_s - seen.stamp_s;
      if (age_s > config_.history_s) continue;
      const Eigen::Vector2d center = grid::cellCenter({ix, iy}, res);
      const Eigen::Vector3d in_base = T_base_odom * Eigen::Vector3d(center.x(), center.y(), contact.T_odom_base.translation().z());
      // Any part of the cell under the footprint (cells merely touching its
      // edge are not): the centre within the footprint grown by half a cell.
      const bool under_bumper = std::fabs(in_base.x() - x_mid) < x_half + grow &&
                                std::fabs(in_base.y()) < config_.half_width_m + grow;
      const bool at_contact = (center - contact_xy).squaredNorm() <= r2;
      if (!under_bumper && !at_contact) continue;
      ++result.candidates;
      if (!result.found || seen.cost > result.culprit_cost) {
        result.found = true;
        result.culprit = {ix, iy};
        result.culprit_cost = seen.cost;
      }
    }
  }
  if (!result.found) {
    ++state_.unexplained;
    return result;
  }
  const double lowered = std::max(config_.floor, std::min(state_.threshold, result.culprit_cost - config_.margin));
  if (lowered < state_.threshold) {
    state_.threshold = lowered;
    ++state_.adjustments;
  }
  result.threshold_after = state_.threshold;
  return result;
}

}  // namespace farsight::geometry
