#pragma once
// Simulator core types -> bus messages (toMsg), for the farsight-sim adapter.
// Pure functions, tested without a participant.

#include <string>
#include <vector>

#include "common/bus/messages.hpp"
#include "services/sim/core/camera.hpp"
#include "services/sim/core/robot.hpp"
#include "services/sim/core/sensors.hpp"
#include "services/sim/core/world.hpp"

namespace farsight::sim {

// Frame names the simulator publishes in (REP-105).
inline constexpr const char* kMapFrame = "map";
inline constexpr const char* kOdomFrame = "odom";
inline constexpr const char* kBaseFrame = "base_link";

// Rectified CameraInfo of one camera of a head ("left" or "right"): K, R = I,
// P (with Tx = -fx * baseline for the right camera), no distortion.
msg::CameraInfo toCameraInfo(const CameraModel& camera, bool right, const std::string& frame_id, double stamp_s,
                             std::vector<double>& distortion_storage);

msg::Odometry toMsg(const Odometry& odom, const std::string& odom_frame, const std::string& base_frame);
msg::Imu toMsg(const ImuSample& imu, const std::string& base_frame);
msg::PoseStamped toMsg(const PoseStamped& pose, const std::string& map_frame);
// robot_pose: the odometry pose when the bumper fired.
msg::BumperEvent toMsg(const BumperEvent& event, const Odometry& odom_at_event, const std::string& base_frame);
DriveCommand fromMsg(const msg::Twist& twist);

// The ground-truth cost grid as a CostGrid tile aligned to the resolution
// (origin_ix = round(origin_x / resolution)); every cell is known, lethal
// cells flagged. The message borrows `storage`.
struct TruthGridStorage {
  std::vector<std::uint8_t> cost, flags;
  std::string layer, source, frame;
};
msg::CostGrid toMsg(const CostGrid& grid, double stamp_s, TruthGridStorage& storage);

}  // namespace farsight::sim
