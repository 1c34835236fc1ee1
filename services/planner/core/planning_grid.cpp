#include "services/planner/core/planning_grid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace farsight::planner {

Result<PlanningGrid> PlanningGrid::create(int width, int height, double resolution_m, const Eigen::Vector2d& origin_m,
                                          std::vector<std::uint8_t> cost) {
  if (width < 1 || height < 1) {
    return makeError("planning grid size must be at least 1 x 1, got " + std::to_string(width) + " x " +
                     std::to_string(height));
  }
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    return makeError("planning grid resolution must be a positive number of metres");
  }
  if (!origin_m.allFinite()) return makeError("planning grid origin must be finite");
  const std::size_t cells = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (cost.size() != cells) {
    return makeError("planning grid of " + std::to_string(width) + " x " + std::to_string(height) + " needs " +
                     std::to_string(cells) + " costs, got " + std::to_string(cost.size()));
  }
  PlanningGrid g;
  g.width_ = width;
  g.height_ = height;
  g.resolution_m_ = resolution_m;
  g.origin_m_ = origin_m;
  g.cost_ = std::move(cost);
  return g;
}

Result<PlanningGrid> PlanningGrid::filled(int width, int height, double resolution_m, const Eigen::Vector2d& origin_m,
                                          std::uint8_t cost) {
  const std::size_t cells = width > 0 && height > 0 ? static_cast<std::size_t>(width) * static_cast<std::size_t>(height) : 0;
  return create(width, height, resolution_m, origin_m, std::vector<std::uint8_t>(cells, cost));
}

std::optional<CellIndex> PlanningGrid::cellOf(const Eigen::Vector2d& p_m) const {
  if (!p_m.allFinite()) return std::nullopt;
  const Eigen::Vector2d local = p_m - origin_m_;
  // Reject far-away points before the integer conversion can overflow.
  if (local.x() < 0.0 || local.y() < 0.0 || local.x() >= width_ * resolution_m_ || local.y() >= height_ * resolution_m_) {
    return std::nullopt;
  }
  const CellIndex c = grid::cellOf(local, resolution_m_);
  if (!contains(c)) return std::nullopt;  // rounding at the far edge
  return c;
}

bool PlanningGrid::sameGeometry(const PlanningGrid& other) const {
  return width_ == other.width_ && height_ == other.height_ && resolution_m_ == other.resolution_m_ &&
         origin_m_ == other.origin_m_;
}

Status InflationConfig::validate() const {
  if (!(radius_m >= 0.0) || !std::isfinite(radius_m)) return makeError("inflation.radius_m: must be >= 0");
  if (!(falloff_m >= 0.0) || !std::isfinite(falloff_m)) return makeError("inflation.falloff_m: must be >= 0");
  return okStatus();
}

PlanningGrid inflate(const PlanningGrid& grid, const InflationConfig& config) {
  if (grid.size() == 0 || (config.radius_m <= 0.0 && config.falloff_m <= 0.0)) return grid;
  const double r = grid.resolution();
  const double reach_m = config.radius_m + config.falloff_m;
  const int reach = static_cast<int>(std::floor(reach_m / r + 1e-9));

  // The disk of offsets a lethal cell marks, with the cost each one gets.
  struct Offset {
    int dx, dy;
    std::uint8_t cost;
  };
  std::vector<Offset> disk;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const double d = std::hypot(dx, dy) * r;
      if (d > reach_m + 1e-9) continue;
      std::uint8_t cost = 0;
      if (d <= config.radius_m + 1e-9) {
        cost = grid::kNav2Inscribed;
      } else {
        const double ramp = 1.0 - (d - config.radius_m) / config.falloff_m;
        cost = static_cast<std::uint8_t>(std::lround(std::clamp(ramp, 0.0, 1.0) * 252.0));
      }
      if (cost > 0) disk.push_back({dx, dy, cost});
    }
  }

  const int w = grid.width(), h = grid.height();
  const auto costs = grid.costs();
  auto lethalAt = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < w && y < h && costs[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                                                         static_cast<std::size_t>(x)] == grid::kNav2Lethal;
  };
  // The nearest lethal cell to any other cell is on the boundary of its
  // obstacle (a step towards the cell from an interior one is lethal and
  // closer), so only boundary cells need to stamp their disk.
  std::vector<std::uint8_t> inflation(grid.size(), 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!lethalAt(x, y)) continue;
      bool boundary = false;
      for (int dy = -1; dy <= 1 && !boundary; ++dy)
        for (int dx = -1; dx <= 1 && !boundary; ++dx) boundary = !lethalAt(x + dx, y + dy);
      if (!boundary) continue;
      for (const Offset& o : disk) {
        const int cx = x + o.dx, cy = y + o.dy;
        if (cx < 0 || cy < 0 || cx >= w || cy >= h) continue;
        std::uint8_t& v = inflation[static_cast<std::size_t>(cy) * static_cast<std::size_t>(w) + static_cast<std::size_t>(cx)];
        v = std::max(v, o.cost);
      }
    }
  }

  std::vector<std::uint8_t> out(costs.begin(), costs.end());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::uint8_t own = out[i];
    if (own == grid::kNav2Lethal) continue;
    if (own == grid::kNav2Unknown) {
      if (inflation[i] == grid::kNav2Inscribed) out[i] = grid::kNav2Inscribed;
      continue;
    }
    out[i] = std::max(own, inflation[i]);
  }
  return PlanningGrid::create(w, h, r, grid.origin(), std::move(out)).value();
}

Result<PlanningGrid> extendToCover(const PlanningGrid& grid, const Eigen::Vector2d& p_m, double margin_m,
                                   std::size_t max_cells) {
  if (!p_m.allFinite() || !std::isfinite(margin_m)) return makeError("point to cover is not finite");
  const double r = grid.resolution();
  const Eigen::Vector2d local = (p_m - grid.origin()) / r;
  const double m = std::max(0.0, margin_m) / r;
  // Cell bounds in the grid's own indices, in doubles first: a far point must not overflow an int.
  const double lo_x = std::min(0.0, std::floor(local.x() - m)), lo_y = std::min(0.0, std::floor(local.y() - m));
  const double hi_x = std::max(grid.width() - 1.0, std::floor(local.x() + m));
  const double hi_y = std::max(grid.height() - 1.0, std::floor(local.y() + m));
  const double cells = (hi_x - lo_x + 1.0) * (hi_y - lo_y + 1.0);
  if (cells > static_cast<double>(max_cells)) {
    return makeError("covering it would take a grid of " + std::to_string(static_cast<long long>(cells)) +
                     " cells, more than the limit of " + std::to_string(max_cells));
  }
  if (lo_x == 0.0 && lo_y == 0.0 && hi_x == grid.width() - 1.0 && hi_y == grid.height() - 1.0) return grid;
  const int width = static_cast<int>(hi_x - lo_x) + 1, height = static_cast<int>(hi_y - lo_y) + 1;
  const int dx = static_cast<int>(-lo_x), dy = static_cast<int>(-lo_y);
  std::vector<std::uint8_t> cost(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), grid::kNav2Unknown);
  const auto src = grid.costs();
  for (int y = 0; y < grid.height(); ++y) {
    std::copy_n(src.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * static_cast<std::size_t>(grid.width())),
                grid.width(),
                cost.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y + dy) * static_cast<std::size_t>(width) +
                                                           static_cast<std::size_t>(dx)));
  }
  return PlanningGrid::create(width, height, r, grid.origin() + r * Eigen::Vector2d(lo_x, lo_y), std::move(cost));
}

Result<std::vector<CellChange>> changedCells(const PlanningGrid& before, const PlanningGrid& after) {
  if (!before.sameGeometry(after)) {
    return makeError("grids differ in size, resolution or origin: cell changes are undefined");
  }
  std::vector<CellChange> changes;
  const auto a = before.costs(), b = after.costs();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) changes.push_back({after.cellAt(i), b[i]});
  }
  return changes;
}

}  // namespace farsight::planner
