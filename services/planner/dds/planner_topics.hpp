#pragma once
// Topics farsight-planner uses beside the shared ones of common/bus/topics.hpp
// (kPose in, kCmdVel out). ROS names; the bus adds "rt/".

namespace farsight::planner {

inline constexpr const char* kGlobalCostmapTopic = "global_costmap/costmap";  // nav2_msgs/Costmap, state QoS (from farsight-map)
inline constexpr const char* kGoalPoseTopic = "goal_pose";                    // geometry_msgs/PoseStamped, state QoS
inline constexpr const char* kPlanTopic = "plan";                             // nav_msgs/Path, state QoS

}  // namespace farsight::planner
