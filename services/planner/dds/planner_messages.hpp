#pragma once
// Bus messages <-> planner core types, for the farsight-planner adapter.
// Pure functions, tested without a participant.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/bus/messages.hpp"
#include "common/core/result.hpp"
#include "services/planner/core/path_follower.hpp"
#include "services/planner/core/planning_grid.hpp"

namespace farsight::planner {

// nav2_msgs/Costmap -> PlanningGrid (data copied; Nav2 cost semantics kept).
// Errors: empty grid, a size that does not match the data, a bad
// resolution, or an origin rotated about z (the planner needs an axis-aligned
// grid) or tilted.
Result<PlanningGrid> fromMsg(const msg::Costmap& costmap);

// PlanningGrid -> nav2_msgs/Costmap (borrows `storage`, which must outlive the write).
struct CostmapStorage {
  std::vector<std::uint8_t> data;
  std::string frame, layer;
};
msg::Costmap toMsg(const PlanningGrid& grid, const std::string& frame, msg::Time stamp, CostmapStorage& storage);

// The planar pose (x, y, yaw about z) of a PoseStamped. Errors: non-finite
// values or a quaternion that is not a rotation.
Result<Pose2D> planarPoseFromMsg(const msg::PoseStamped& pose);

msg::Twist toTwistMsg(const VelocityCommand& cmd);

// A path of planar points as nav_msgs/Path, each pose heading along the
// path (the last keeps the heading of the segment before it). Borrows
// `storage`.
struct PathStorage {
  std::vector<msg::PoseStamped> poses;
  std::string frame;
};
msg::Path toPathMsg(const std::vector<Eigen::Vector2d>& path_m, const std::string& frame, msg::Time stamp,
                    PathStorage& storage);

}  // namespace farsight::planner
