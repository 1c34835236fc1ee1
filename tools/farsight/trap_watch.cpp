#include "tools/farsight/trap_watch.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/grid/cost.hpp"

namespace farsight::cli {

TrapWatch::TrapWatch(const sim::Scenario& scenario, const sim::World& world, double resolution_m) : res_(resolution_m) {
  if (!scenario.trap) return;
  trap_ = *scenario.trap;
  const double reach = 1.5 + std::max(trap_->radius_m, trap_->size_m.maxCoeff());
  const int sector_count = static_cast<int>(360.0 / kSectorDeg);
  for (double x = trap_->center_map.x() - reach; x <= trap_->center_map.x() + reach; x += res_) {
    for (double y = trap_->center_map.y() - reach; y <= trap_->center_map.y() + reach; y += res_) {
      const Eigen::Vector2d p(x, y);
      if (trap_->signedDistance(p) > 1.5) continue;
      if (world.groundTruth(x, y).geometric_cost < grid::kCostLethal) continue;
      const Eigen::Vector2d d = p - trap_->center_map;
      const double bearing_deg = std::atan2(d.y(), d.x()) * 180.0 / std::numbers::pi + 180.0;  // 0..360
      const int sector = std::min(static_cast<int>(bearing_deg / kSectorDeg), sector_count - 1);
      walls_.push_back({grid::cellOf(p, res_), sector});
    }
  }
}

double TrapWatch::distance(const Eigen::Vector2d& p_map) const {
  return trap_ ? std::max(0.0, trap_->signedDistance(p_map)) : 0.0;
}

std::vector<int> TrapWatch::sectorStates(const msg::Costmap& map) const {
  std::vector<int> state(static_cast<std::size_t>(360.0 / kSectorDeg), -1);
  const auto& md = map.metadata;
  const bool sized = map.data._length >= static_cast<std::size_t>(md.size_x) * md.size_y && md.resolution > 0.0f;
  for (const auto& [c, sector] : walls_) {
    int& s = state[static_cast<std::size_t>(sector)];
    s = std::max(s, 0);
    if (!sized) continue;  // a malformed costmap marks nothing
    const Eigen::Vector2d p = grid::cellCenter(c, res_);
    const int mx = static_cast<int>(std::floor((p.x() - md.origin.position.x) / md.resolution));
    const int my = static_cast<int>(std::floor((p.y() - md.origin.position.y) / md.resolution));
    if (mx < 0 || my < 0 || mx >= static_cast<int>(md.size_x) || my >= static_cast<int>(md.size_y)) continue;
    const std::uint8_t v = map.data._buffer[static_cast<std::size_t>(my) * md.size_x + static_cast<std::size_t>(mx)];
    if (v != grid::kNav2Unknown && v >= grid::toNav2Cost(grid::kCostHigh, true, false)) s = 1;
  }
  return state;
}

TrapWatch::Marking TrapWatch::marking(const msg::Costmap& map) const {
  const std::vector<int> state = sectorStates(map);
  Marking m;
  const auto walls = std::count_if(state.begin(), state.end(), [](int s) { return s >= 0; });
  m.share = walls == 0 ? 0.0 : static_cast<double>(std::count(state.begin(), state.end(), 1)) / static_cast<double>(walls);
  // Twice round, so a gap across 0/360 degrees is one run; sectors without walls end a run.
  int run = 0;
  const std::size_t n = state.size();
  for (std::size_t i = 0; i < 2 * n; ++i) {
    run = state[i % n] == 0 ? run + 1 : 0;
    m.widest_gap_sectors = std::max(m.widest_gap_sectors, std::min(run, static_cast<int>(n)));
  }
  for (const int s : state) m.sectors += s < 0 ? '-' : s == 0 ? '.' : '#';
  m.fully = active() && m.widest_gap_sectors <= 1;
  return m;
}

}  // namespace farsight::cli
