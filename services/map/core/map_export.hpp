#pragma once
// Export of the map for tools outside FarSight (`farsight map export`):
//   map.bt              the GlobalMap, plain OctoMap binary (octomap-tools,
//                       octovis)
//   costmap.png         8-bit grey, one pixel per cell, row 0 = highest y:
//                       loads as a ROS map_server map with costmap.yaml
//   costmap.yaml        map_server format: image, mode trinary, resolution,
//                       origin [x, y, yaw], negate 0, occupied_thresh,
//                       free_thresh
//   costmap_legend.png  the legend: which grey is which cost, and what
//                       map_server makes of it (kept out of costmap.png so
//                       that the map loads unchanged)
//
// Pixel values: a known cell of occupancy o (common/grid/cost.hpp, 0-100)
// gets v = 255 * (1 - o / 100), darker = costlier, lethal black, nudged by
// at most one grey level so that map_server's trinary reading of the pixel,
// p = (255 - v) / 255 against the thresholds, classifies it exactly as it
// classifies o / 100. Unknown cells get the grey 205 of map_saver (or, for
// thresholds that would not read 205 as unknown, the grey halfway between
// them). In trinary mode map_server keeps only occupied / free / unknown:
// costs between the thresholds read as unknown, a limit of the format.
//
// Stateless; thread safe for const maps.

#include <cstdint>
#include <optional>
#include <string>

#include "common/core/result.hpp"
#include "services/map/core/global_map.hpp"
#include "services/map/core/layered_map.hpp"

namespace farsight::map {

struct ExportConfig {
  double occupied_thresh = 0.65;  // map_server: p > this is occupied
  double free_thresh = 0.196;     // map_server: p < this is free (map_saver's defaults)
  // Cells to export; none: the known cells' bounds.
  std::optional<CellBounds> window;

  Status validate() const;  // "export.free_thresh: must be < occupied_thresh"
};

struct ExportInfo {
  std::string octree_path;
  std::string image_path;
  std::string yaml_path;
  std::string legend_path;
  CellBounds window;
};

// Writes the four files into dir (created if needed), each atomically.
// Errors: invalid config, nothing known and no window given, I/O failures.
Result<ExportInfo> exportMap(const std::string& dir, const LayeredMap& layers, const GlobalMap& octree,
                             const ExportConfig& config = {});

// The grey level costmap.png holds for an OccupancyGrid value (-1 unknown).
std::uint8_t exportPixel(std::int8_t occupancy, const ExportConfig& config);

// map_server's trinary classification of a pixel / of an occupancy in 0-1:
// 100 occupied, 0 free, -1 unknown.
std::int8_t mapServerTrinary(double occupancy_probability, const ExportConfig& config);

}  // namespace farsight::map
