#include "services/planner/dds/planner_messages.hpp"

#include <cmath>

#include "common/bus/sequence.hpp"
#include "common/convert/pose.hpp"

namespace farsight::planner {

Result<PlanningGrid> fromMsg(const msg::Costmap& costmap) {
  const auto& meta = costmap.metadata;
  auto T = convert::fromMsg(meta.origin);
  if (!T) return makeError("costmap origin: " + T.error().message);
  // An axis-aligned grid: the origin's rotation is the identity (within float rounding).
  const Eigen::Matrix3d R = T->linear();
  if ((R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6) {
    return makeError("costmap origin is rotated; the planner needs a grid aligned with its frame");
  }
  const auto data = bus::view(costmap.data);
  if (meta.size_x == 0 || meta.size_y == 0) return makeError("costmap is empty (size 0)");
  if (meta.size_x > 100000 || meta.size_y > 100000) return makeError("costmap is larger than 100000 cells a side");
  return PlanningGrid::create(static_cast<int>(meta.size_x), static_cast<int>(meta.size_y), meta.resolution,
                              T->translation().head<2>(), std::vector<std::uint8_t>(data.begin(), data.end()));
}

msg::Costmap toMsg(const PlanningGrid& grid, const std::string& frame, msg::Time stamp, CostmapStorage& storage) {
  storage.data.assign(grid.costs().begin(), grid.costs().end());
  storage.frame = frame;
  storage.layer = "master";
  msg::Costmap m{};
  m.header.stamp = stamp;
  m.header.frame_id = bus::borrow(storage.frame);
  m.metadata.map_load_time = stamp;
  m.metadata.update_time = stamp;
  m.metadata.layer = bus::borrow(storage.layer);
  m.metadata.resolution = static_cast<float>(grid.resolution());
  m.metadata.size_x = static_cast<std::uint32_t>(grid.width());
  m.metadata.size_y = static_cast<std::uint32_t>(grid.height());
  m.metadata.origin.position.x = grid.origin().x();
  m.metadata.origin.position.y = grid.origin().y();
  m.metadata.origin.orientation.w = 1.0;
  bus::borrow(m.data, storage.data);
  return m;
}

Result<Pose2D> planarPoseFromMsg(const msg::PoseStamped& pose) {
  auto T = convert::fromMsg(pose.pose);
  if (!T) return T.error();
  const Eigen::Matrix3d R = T->linear();
  // Heading of base_link's x axis projected on the ground plane.
  return Pose2D{T->translation().x(), T->translation().y(), std::atan2(R(1, 0), R(0, 0))};
}

msg::Twist toTwistMsg(const VelocityCommand& cmd) {
  msg::Twist t{};
  t.linear.x = cmd.linear_mps;
  t.angular.z = cmd.angular_rps;
  return t;
}

msg::Path toPathMsg(const std::vector<Eigen::Vector2d>& path_m, const std::string& frame, msg::Time stamp,
                    PathStorage& storage) {
  storage.frame = frame;
  storage.poses.assign(path_m.size(), msg::PoseStamped{});
  double yaw = 0.0;
  for (std::size_t i = 0; i < path_m.size(); ++i) {
    if (i + 1 < path_m.size()) {
      const Eigen::Vector2d d = path_m[i + 1] - path_m[i];
      yaw = std::atan2(d.y(), d.x());
    }
    msg::PoseStamped& p = storage.poses[i];
    p.header.stamp = stamp;
    p.header.frame_id = bus::borrow(storage.frame);
    p.pose.position.x = path_m[i].x();
    p.pose.position.y = path_m[i].y();
    p.pose.orientation.z = std::sin(0.5 * yaw);
    p.pose.orientation.w = std::cos(0.5 * yaw);
  }
  msg::Path m{};
  m.header.stamp = stamp;
  m.header.frame_id = bus::borrow(storage.frame);
  bus::borrow(m.poses, storage.poses);
  return m;
}

}  // namespace farsight::planner
