#include "services/sim/dds/sim_messages.hpp"

#include <cmath>

#include "common/bus/sequence.hpp"
#include "common/convert/camera_info.hpp"
#include "common/convert/pose.hpp"
#include "common/runtime/clock.hpp"

namespace farsight::sim {

msg::CameraInfo toCameraInfo(const CameraModel& camera, bool right, const std::string& frame_id, double stamp_s,
                             std::vector<double>& distortion_storage) {
  const auto& P = right ? camera.P_right : camera.P_left;
  const convert::RectifiedCamera rectified{static_cast<std::uint32_t>(camera.width),
                                           static_cast<std::uint32_t>(camera.height),
                                           P(0, 0), P(1, 1), P(0, 2), P(1, 2), P(0, 3)};
  return convert::toCameraInfoMsg(rectified, frame_id, runtime::toTime(stamp_s), distortion_storage);
}

msg::Odometry toMsg(const Odometry& odom, const std::string& odom_frame, const std::string& base_frame) {
  msg::Odometry m{};
  m.header.stamp = runtime::toTime(odom.stamp_s);
  m.header.frame_id = bus::borrow(odom_frame);
  m.child_frame_id = bus::borrow(base_frame);
  m.pose.pose = convert::toMsg(odom.T_odom_base);
  m.twist.twist.linear.x = odom.linear_mps;
  m.twist.twist.angular.z = odom.angular_rps;
  return m;
}

msg::Imu toMsg(const ImuSample& imu, const std::string& base_frame) {
  msg::Imu m{};
  m.header.stamp = runtime::toTime(imu.stamp_s);
  m.header.frame_id = bus::borrow(base_frame);
  m.orientation.x = imu.q_map_base.x();
  m.orientation.y = imu.q_map_base.y();
  m.orientation.z = imu.q_map_base.z();
  m.orientation.w = imu.q_map_base.w();
  m.angular_velocity = convert::toVectorMsg(imu.angular_velocity_base_rps);
  m.linear_acceleration = convert::toVectorMsg(imu.linear_acceleration_base_mps2);
  return m;
}

msg::PoseStamped toMsg(const PoseStamped& pose, const std::string& map_frame) {
  msg::PoseStamped m{};
  m.header.stamp = runtime::toTime(pose.stamp_s);
  m.header.frame_id = bus::borrow(map_frame);
  m.pose = convert::toMsg(pose.T_map_base);
  return m;
}

msg::BumperEvent toMsg(const BumperEvent& event, const Odometry& odom_at_event, const std::string& base_frame) {
  msg::BumperEvent m{};
  m.header.stamp = runtime::toTime(event.stamp_s);
  m.header.frame_id = bus::borrow(base_frame);
  m.pressed = true;
  m.contact_point = convert::toPointMsg(event.contact_base);
  m.robot_pose = convert::toMsg(odom_at_event.T_odom_base);
  return m;
}

DriveCommand fromMsg(const msg::Twist& twist) { return DriveCommand{twist.linear.x, twist.angular.z}; }

msg::CostGrid toMsg(const CostGrid& grid, double stamp_s, TruthGridStorage& storage) {
  storage.layer = "ground_truth";
  storage.source = "sim";
  storage.frame = kMapFrame;
  const int w = grid.cost.cols, h = grid.cost.rows;
  storage.cost.assign(grid.cost.begin<std::uint8_t>(), grid.cost.end<std::uint8_t>());
  storage.flags.resize(storage.cost.size());
  for (std::size_t i = 0; i < storage.cost.size(); ++i) {
    storage.flags[i] = static_cast<std::uint8_t>(farsight_msg_CostGrid_Constants_FLAG_KNOWN |
                                                 (storage.cost[i] >= 255 ? farsight_msg_CostGrid_Constants_FLAG_LETHAL : 0));
  }
  msg::CostGrid m{};
  m.header.stamp = runtime::toTime(stamp_s);
  m.header.frame_id = bus::borrow(storage.frame);
  m.layer = bus::borrow(storage.layer);
  m.source = bus::borrow(storage.source);
  m.resolution_m = static_cast<float>(grid.resolution_m);
  m.origin_ix = static_cast<std::int32_t>(std::lround(grid.origin_map.x() / grid.resolution_m));
  m.origin_iy = static_cast<std::int32_t>(std::lround(grid.origin_map.y() / grid.resolution_m));
  m.width = static_cast<std::uint32_t>(w);
  m.height = static_cast<std::uint32_t>(h);
  bus::borrow(m.cost, storage.cost);
  bus::borrow(m.flags, storage.flags);
  return m;
}

}  // namespace farsight::sim
