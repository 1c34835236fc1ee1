#pragma once
// Topic names every service agrees on (ROS style; the bus adds "rt/").
// One place, so a rename cannot leave a subscriber listening to nothing.

#include <string>

namespace farsight::topics {

inline constexpr const char* kCmdVel = "cmd_vel";                 // geometry_msgs/Twist
inline constexpr const char* kOdom = "odom";                      // nav_msgs/Odometry, odom -> base_link
inline constexpr const char* kImu = "imu/data";                   // sensor_msgs/Imu
inline constexpr const char* kPose = "pose";                      // geometry_msgs/PoseStamped, estimated, in map
inline constexpr const char* kGroundTruthPose = "ground_truth/pose";  // simulator only, evaluation
inline constexpr const char* kBumper = "bumper";                  // farsight BumperEvent
inline constexpr const char* kTfStatic = "tf_static";             // tf2_msgs/TFMessage, state QoS
inline constexpr const char* kSimGroundTruth = "farsight/sim/ground_truth";  // CostGrid, evaluation tools only
inline constexpr const char* kSimTick = "farsight/sim/tick";      // SimStep, sim -> consumer (stepped mode)
inline constexpr const char* kSimStep = "farsight/sim/step";      // SimStep, consumer -> sim (stepped mode)

// Perception and mapping outputs.
inline constexpr const char* kGeometryCells = "geometry/cells";                  // CellFeatures, per head frame
inline constexpr const char* kGeometryLocalCostmap = "geometry/local_costmap";  // CostGrid, layer "stereo"
inline constexpr const char* kLethalThreshold = "geometry/lethal_threshold";    // LethalThreshold, state QoS
inline constexpr const char* kAppearanceGrid = "appearance/grid";               // CostGrid, layer "appearance"
inline constexpr const char* kMap = "map";                                      // nav_msgs/OccupancyGrid, state QoS
inline constexpr const char* kGlobalCostmap = "global_costmap/costmap";         // nav2_msgs/Costmap, state QoS
inline constexpr const char* kOctomap = "octomap_binary";                       // octomap_msgs/Octomap
inline constexpr const char* kMapTiles = "farsight/map/tiles";                  // CostGrid, changed tiles only
inline constexpr const char* kPlan = "plan";                                    // nav_msgs/Path
inline constexpr const char* kGoalPose = "goal_pose";                           // geometry_msgs/PoseStamped, state QoS

// Per-pixel appearance cost of a head's left image (mono8, H scale, 0 = none).
inline std::string appearanceCostImage(const std::string& head) { return "appearance/" + head + "/cost_image"; }

// A stereo head's topics, as stereo_image_proc names them under its namespace.
inline std::string stereoImage(const std::string& head, const std::string& side) {
  return "stereo/" + head + "/" + side + "/image_rect_color";
}
inline std::string stereoCameraInfo(const std::string& head, const std::string& side) {
  return "stereo/" + head + "/" + side + "/camera_info";
}
// What farsight-stereo publishes for a head.
inline std::string stereoDisparity(const std::string& head) { return "stereo/" + head + "/disparity"; }
inline std::string stereoPoints(const std::string& head) { return "stereo/" + head + "/points"; }            // range-limited
inline std::string stereoPointsFull(const std::string& head) { return "stereo/" + head + "/points_full"; }
inline std::string stereoGroundPlane(const std::string& head) { return "stereo/" + head + "/ground_plane"; }

// Optical frame of one camera of a head (x right, y down, z forward).
inline std::string opticalFrame(const std::string& head, const std::string& side) {
  return "stereo_" + head + "_" + side + "_optical_frame";
}

}  // namespace farsight::topics
