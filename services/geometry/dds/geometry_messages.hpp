#pragma once
// Message <-> core conversions of farsight-geometry (no participant needed,
// tested round-trip in tests/unit/geometry_dds).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/bus/messages.hpp"
#include "common/convert/cost_grid.hpp"
#include "services/geometry/core/cell_costing.hpp"  // ClassifiedCell
#include "services/geometry/core/cell_record.hpp"

namespace farsight::geometry {

// Storage the CellFeatures message borrows (keep it alive until written).
struct CellFeaturesStorage {
  std::string frame_id = "map";
  std::string source;
  std::vector<msg::Cell> cells;
};

msg::CellFeatures toMsg(const std::vector<ClassifiedCell>& cells, double resolution_m,
                        const Eigen::Isometry3d& T_odom_base, msg::Time stamp, const std::string& source,
                        CellFeaturesStorage& storage);

// Back to classified cells (the map, tests). Non-finite features are kept as
// they are; the caller validates.
std::vector<ClassifiedCell> fromMsg(const msg::CellFeatures& message);

// The local cost grid of one frame: the bounding box of `cells`, unknown
// where no cell was seen, layer "stereo", frame map.
msg::CostGrid toCostGrid(const std::vector<ClassifiedCell>& cells, double resolution_m, msg::Time stamp,
                         const std::string& source, convert::CostGridStorage& storage);

// The stereo head's GroundPlane (base_link) in odom at the frame's pose.
// nullopt when the message says the plane is not valid or is non-finite.
std::optional<GroundPlane> planeInOdom(const msg::GroundPlane& plane_base, const Eigen::Isometry3d& T_odom_base);

}  // namespace farsight::geometry
