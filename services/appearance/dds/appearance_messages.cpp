#include "services/appearance/dds/appearance_messages.hpp"

#include <algorithm>
#include <iterator>

#include "common/bus/sequence.hpp"

namespace farsight::appearance {

std::vector<SupervisionCell> supervisionCellsFromMsg(const msg::CellFeatures& m) {
  const auto cells = bus::view(m.cells);
  std::vector<SupervisionCell> out;
  out.reserve(cells.size());
  for (const msg::Cell& c : cells) {
    SupervisionCell g;
    g.index = grid::CellIndex{c.ix, c.iy};
    g.cost = c.cost;
    std::copy(std::begin(c.features), std::end(c.features), g.features.begin());
    out.push_back(g);
  }
  return out;
}

std::optional<BaseGroundPlane> groundPlaneFromMsg(const msg::GroundPlane& m) {
  if (!m.valid) return std::nullopt;
  return BaseGroundPlane{Eigen::Vector3d(m.normal[0], m.normal[1], m.normal[2]), m.offset_m};
}

std::string headOfCellSource(const std::string& source) {
  const auto colon = source.rfind(':');
  return colon == std::string::npos ? source : source.substr(colon + 1);
}

}  // namespace farsight::appearance
