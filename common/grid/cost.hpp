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

// The wire scales start at H's low class: a cell of cost kCostLow or less is
// free (Nav2 0, occupancy 0), and (kCostLow, kCostLethal) scales linearly
// onto the rest (up to Nav2 252, occupancy 99). Free ground that is known
// must be no dearer to a planner than ground it has never seen: when 25 went
// out as Nav2 25 (m = 3.0 at w = 20) and unknown cells as 8 (m = 1.6), a
// cell the appearance layer called traversable at 30 m repelled the planner
// more than no knowledge at all, and the long-range layers could only ever
// add detours (sim-test, forest_path and open_field, session 6).
constexpr unsigned aboveLow(std::uint8_t cost) { return cost > kCostLow ? static_cast<unsigned>(cost - kCostLow) : 0u; }
inline constexpr unsigned kCostSpan = kCostLethal - 1 - kCostLow;  // 229: cost 254 is the top of the scale

// Internal cost -> Nav2: unknown 255, lethal 254, otherwise 0..252.
constexpr std::uint8_t toNav2Cost(std::uint8_t cost, bool known, bool lethal) {
  if (!known) return kNav2Unknown;
  if (lethal || cost == kCostLethal) return kNav2Lethal;
  return static_cast<std::uint8_t>((aboveLow(cost) * 252u + kCostSpan / 2) / kCostSpan);
}

// Internal cost -> OccupancyGrid: 0..100, -1 unknown, 100 lethal.
constexpr std::int8_t toOccupancy(std::uint8_t cost, bool known, bool lethal) {
  if (!known) return -1;
  if (lethal || cost == kCostLethal) return 100;
  return static_cast<std::int8_t>((aboveLow(cost) * 99u + kCostSpan / 2) / kCostSpan);
}

static_assert(toNav2Cost(kCostLow, true, false) == kNav2Free && toNav2Cost(254, true, false) == 252);
static_assert(toOccupancy(kCostLow, true, false) == 0 && toOccupancy(254, true, false) == 99);

}  // namespace farsight::grid
