#include "services/geometry/dds/geometry_messages.hpp"

#include <algorithm>
#include <cmath>

#include "common/bus/sequence.hpp"
#include "common/convert/pose.hpp"

namespace farsight::geometry {

msg::CellFeatures toMsg(const std::vector<ClassifiedCell>& cells, double resolution_m,
                        const Eigen::Isometry3d& T_odom_base, msg::Time stamp, const std::string& source,
                        CellFeaturesStorage& storage) {
  storage.source = source;
  storage.cells.resize(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const ClassifiedCell& c = cells[i];
    msg::Cell& m = storage.cells[i];
    m.ix = c.record.cell.ix;
    m.iy = c.record.cell.iy;
    std::copy(c.record.features.begin(), c.record.features.end(), m.features);
    std::copy(c.record.voxel_features.begin(), c.record.voxel_features.end(), m.voxel_features);
    std::copy(c.activations.begin(), c.activations.end(), m.activations);
    m.cost = c.cost;
    m.lethal = c.lethal;
    m.confidence = c.record.confidence;
  }
  msg::CellFeatures out{};
  out.header.stamp = stamp;
  out.header.frame_id = bus::borrow(storage.frame_id);
  out.source = bus::borrow(storage.source);
  out.resolution_m = static_cast<float>(resolution_m);
  out.robot_pose = convert::toMsg(T_odom_base);
  bus::borrow(out.cells, storage.cells);
  return out;
}

std::vector<ClassifiedCell> fromMsg(const msg::CellFeatures& message) {
  std::vector<ClassifiedCell> out;
  const auto cells = bus::view(message.cells);
  out.reserve(cells.size());
  for (const msg::Cell& m : cells) {
    ClassifiedCell c;
    c.record.cell = {m.ix, m.iy};
    std::copy(std::begin(m.features), std::end(m.features), c.record.features.begin());
    std::copy(std::begin(m.voxel_features), std::end(m.voxel_features), c.record.voxel_features.begin());
    std::copy(std::begin(m.activations), std::end(m.activations), c.activations.begin());
    c.cost = m.cost;
    c.lethal = m.lethal;
    c.record.confidence = m.confidence;
    out.push_back(c);
  }
  return out;
}

msg::CostGrid toCostGrid(const std::vector<ClassifiedCell>& cells, double resolution_m, msg::Time stamp,
                         const std::string& source, convert::CostGridStorage& storage) {
  std::vector<convert::GridCell> grid_cells;
  grid_cells.reserve(cells.size());
  for (const auto& c : cells) {
    const auto confidence = static_cast<std::uint8_t>(std::lround(std::clamp(c.record.confidence, 0.0f, 1.0f) * 255.0f));
    grid_cells.push_back({c.record.cell, c.cost, confidence, c.lethal});
  }
  return convert::toCostGridMsg(grid_cells, resolution_m, stamp, "map", "stereo", source, true, storage);
}

std::optional<GroundPlane> planeInOdom(const msg::GroundPlane& plane_base, const Eigen::Isometry3d& T_odom_base) {
  if (!plane_base.valid) return std::nullopt;
  const Eigen::Vector3d n_base(plane_base.normal[0], plane_base.normal[1], plane_base.normal[2]);
  if (!n_base.allFinite() || !std::isfinite(plane_base.offset_m) || n_base.norm() < 0.5) return std::nullopt;
  const Eigen::Vector3d n = T_odom_base.linear() * n_base.normalized();
  GroundPlane g;
  g.normal_odom = n.cast<float>();
  g.offset_m = static_cast<float>(plane_base.offset_m / n_base.norm() - n.dot(T_odom_base.translation()));
  return g;
}

}  // namespace farsight::geometry
