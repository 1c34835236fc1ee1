#include "services/geometry/dds/geometry_messages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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
                         const std::string& source, CostGridStorage& storage) {
  storage.source = source;
  std::int32_t x0 = std::numeric_limits<std::int32_t>::max(), y0 = x0;
  std::int32_t x1 = std::numeric_limits<std::int32_t>::min(), y1 = x1;
  for (const auto& c : cells) {
    x0 = std::min(x0, c.record.cell.ix);
    y0 = std::min(y0, c.record.cell.iy);
    x1 = std::max(x1, c.record.cell.ix);
    y1 = std::max(y1, c.record.cell.iy);
  }
  const std::uint32_t w = cells.empty() ? 0 : static_cast<std::uint32_t>(x1 - x0 + 1);
  const std::uint32_t h = cells.empty() ? 0 : static_cast<std::uint32_t>(y1 - y0 + 1);
  storage.cost.assign(static_cast<std::size_t>(w) * h, 0);
  storage.confidence.assign(storage.cost.size(), 0);
  storage.flags.assign(storage.cost.size(), 0);
  for (const auto& c : cells) {
    const std::size_t i = static_cast<std::size_t>(c.record.cell.iy - y0) * w + static_cast<std::size_t>(c.record.cell.ix - x0);
    storage.cost[i] = c.cost;
    storage.confidence[i] = static_cast<std::uint8_t>(std::lround(std::clamp(c.record.confidence, 0.0f, 1.0f) * 255.0f));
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
