#pragma once
// FarSight's internal cost scale (DESIGN.md "Costs") and its mapping to the
// wire semantics of Nav2 costmaps and OccupancyGrid.
//
// Internal: 0-255 as in H, the four classes' costs 25 (low), 100
// (intermediate), 150 (high), 255 (lethal); "unknown" is a separate flag,
// never a cost value.
#include <array>
#include <cstdint>

namespace farsight::grid {

inline constexpr std::uint8_t kCostLow = 25;
inline constexpr std::uint8_t kCostIntermediate = 100;
inline constexpr std::uint8_t kCostHigh = 150;
inline constexpr std::uint8_t kCostLethal = 255;
// H §II.A: cost = sum(a_i * s_i) / sum(a_i) over the four classes.
inline constexpr std::array<double, 4> kClassCosts{kCostLow, kCostIntermediate, kCostHigh, kCostLethal};
inline constexpr int kClassCount = 4;

// Nav2 costmap_2d values (nav2_costmap_2d/cost_values.hpp).
inline constexpr std::uint8_t kNav2Free = 0;
inline constexpr std::uint8_t kNav2Inscribed = 253;
inline constexpr std::uint8_t kNav2Lethal = 254;
inline constexpr std::uint8_t kNav2Unknown = 255;

// Internal cost -> Nav2: lethal stays lethal, the rest scales into 0..252.
constexpr std::uint8_t toNav2Cost(std::uint8_t cost, bool known, bool lethal) {
  if (!known) return kNav2Unknown;
  if (lethal || cost == kCostLethal) return kNav2Lethal;
  return static_cast<std::uint8_t>((static_cast<unsigned>(cost) * 252u + 127u) / 254u);
}

// Internal cost -> OccupancyGrid: 0..100, -1 unknown, 100 lethal.
constexpr std::int8_t toOccupancy(std::uint8_t cost, bool known, bool lethal) {
  if (!known) return -1;
  if (lethal || cost == kCostLethal) return 100;
  return static_cast<std::int8_t>((static_cast<unsigned>(cost) * 99u + 127u) / 254u);
}

}  // namespace farsight::grid
