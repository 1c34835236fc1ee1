#include "services/appearance/core/cell_fusion.hpp"

#include <algorithm>
#include <cmath>

namespace farsight::appearance {

Status CellFusionConfig::validate() const {
  if (!(reference_range_m > 0.0)) return makeError("fusion.reference_range_m: must be > 0");
  if (!(max_weight >= 1.0)) return makeError("fusion.max_weight: must be >= 1 (one near view)");
  if (!(forget_after_s > 0.0)) return makeError("fusion.forget_after_s: must be > 0");
  return okStatus();
}

void CellFusionConfig::read(const config::ConfigReader& f) {
  f.read("enabled", enabled);
  f.readInRange("reference_range_m", reference_range_m, 0.1, 1000.0);
  f.readInRange("max_weight", max_weight, 1.0, 1e6);
  f.readInRange("forget_after_s", forget_after_s, 0.1, 1e6);
}

std::vector<RasterCell> CellFusion::fuse(std::vector<RasterCell> cells, const Eigen::Vector2d& camera_xy, double cell_size_m,
                                       double stamp_s) {
  if (!config_.enabled) return cells;
  for (RasterCell& c : cells) {
    const double r = (grid::cellCenter(c.index, cell_size_m) - camera_xy).norm();
    const double w = r <= config_.reference_range_m ? 1.0 : std::pow(config_.reference_range_m / r, 2);
    Fused& f = cells_[c.index];
    Fused::Side& side = c.cost >= high_cost_ ? f.high : f.low;
    side.mean = (side.mean * side.weight + c.cost * w) / (side.weight + w);
    side.weight += w;
    // The cap scales both sides down alike, so the vote's balance is kept.
    if (const double total = f.high.weight + f.low.weight; total > config_.max_weight) {
      f.high.weight *= config_.max_weight / total;
      f.low.weight *= config_.max_weight / total;
    }
    f.last_seen_s = stamp_s;
    const Fused::Side& verdict = f.high.weight >= f.low.weight ? f.high : f.low;
    c.cost = static_cast<std::uint8_t>(std::clamp(std::round(verdict.mean), 1.0, 255.0));
  }
  forget(stamp_s);
  return cells;
}

void CellFusion::forget(double now_s) {
  // A sweep at most every tenth of the horizon keeps the cost per frame low.
  if (now_s - last_forget_s_ < 0.1 * config_.forget_after_s && now_s >= last_forget_s_) return;
  last_forget_s_ = now_s;
  std::erase_if(cells_, [&](const auto& kv) { return now_s - kv.second.last_seen_s > config_.forget_after_s; });
}

}  // namespace farsight::appearance
