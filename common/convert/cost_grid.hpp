#pragma once
// A set of grid cells -> farsight CostGrid_ covering their bounding box
// (cells not in the set are unknown: flags 0). Used by every layer producer
// (geometry's local grid, the appearance grid).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/bus/messages.hpp"
#include "common/grid/cell_index.hpp"

namespace farsight::convert {

struct GridCell {
  grid::CellIndex index;
  std::uint8_t cost = 0;        // H scale
  std::uint8_t confidence = 0;  // 0-255
  bool lethal = false;
};

// Storage the message borrows (keep it alive until written).
struct CostGridStorage {
  std::string frame_id, layer, source;
  std::vector<std::uint8_t> cost, confidence, flags;
};

// with_confidence: fill CostGrid_.confidence (else it is left empty).
msg::CostGrid toCostGridMsg(std::span<const GridCell> cells, double resolution_m, msg::Time stamp,
                            const std::string& frame_id, const std::string& layer, const std::string& source,
                            bool with_confidence, CostGridStorage& storage);

}  // namespace farsight::convert
