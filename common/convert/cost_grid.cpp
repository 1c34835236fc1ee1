#include "common/convert/cost_grid.hpp"

#include <algorithm>
#include <limits>

#include "common/bus/sequence.hpp"

namespace farsight::convert {

msg::CostGrid toCostGridMsg(std::span<const GridCell> cells, double resolution_m, msg::Time stamp,
                            const std::string& frame_id, const std::string& layer, const std::string& source,
                            bool with_confidence, CostGridStorage& storage) {
  storage.frame_id = frame_id;
  storage.layer = layer;
  storage.source = source;
  std::int32_t x0 = std::numeric_limits<std::int32_t>::max(), y0 = x0;
  std::int32_t x1 = std::numeric_limits<std::int32_t>::min(), y1 = x1;
  for (const auto& c : cells) {
    x0 = std::min(x0, c.index.ix);
    y0 = std::min(y0, c.index.iy);
    x1 = std::max(x1, c.index.ix);
    y1 = std::max(y1, c.index.iy);
  }
  const std::uint32_t w = cells.empty() ? 0 : static_cast<std::uint32_t>(x1 - x0 + 1);
  const std::uint32_t h = cells.empty() ? 0 : static_cast<std::uint32_t>(y1 - y0 + 1);
  storage.cost.assign(static_cast<std::size_t>(w) * h, 0);
  storage.confidence.assign(with_confidence ? storage.cost.size() : 0, 0);
  storage.flags.assign(storage.cost.size(), 0);
  for (const auto& c : cells) {
    const std::size_t i = static_cast<std::size_t>(c.index.iy - y0) * w + static_cast<std::size_t>(c.index.ix - x0);
    storage.cost[i] = c.cost;
    if (with_confidence) storage.confidence[i] = c.confidence;
    storage.flags[i] = static_cast<std::uint8_t>(farsight_msg_CostGrid_Constants_FLAG_KNOWN |
                                                 (c.lethal ? farsight_msg_CostGrid_Constants_FLAG_LETHAL : 0));
  }
  msg::CostGrid out{};
  out.header.stamp = stamp;
  out.header.frame_id = bus::borrow(storage.frame_id);
  out.layer = bus::borrow(storage.layer);
  out.source = bus::borrow(storage.source);
  out.resolution_m = static_cast<float>(resolution_m);
  out.origin_ix = cells.empty() ? 0 : x0;
  out.origin_iy = cells.empty() ? 0 : y0;
  out.width = w;
  out.height = h;
  bus::borrow(out.cost, storage.cost);
  bus::borrow(out.confidence, storage.confidence);
  bus::borrow(out.flags, storage.flags);
  return out;
}

}  // namespace farsight::convert
