#pragma once
// farsight-planner: the reference consumer of the map. Subscribes to
//   global_costmap/costmap  nav2_msgs/Costmap (state QoS), Nav2 costs
//   pose                    geometry_msgs/PoseStamped, the robot in the costmap's frame (sensor QoS)
//   goal_pose               geometry_msgs/PoseStamped (state QoS: a planner started late still gets it);
//                           until one arrives, the config's goal, if set
// and publishes
//   plan                    nav_msgs/Path from the robot to the goal after every replan (empty when
//                           there is none; state QoS)
//   cmd_vel                 geometry_msgs/Twist (event QoS, as farsight-sim reads it)
// It plans with D* Lite (or A*, `algorithm`) on the inflated costmap and
// follows the path with the pure-pursuit follower (core/navigator.hpp).
// When it plans (`plan_on`):
//   timer       replan at replan_rate_hz and command at control_rate_hz;
//               the pose times out after pose_timeout_s of wall clock
//               (time of receipt).
//   map_update  on every costmap: replan, publish the plan stamped with the
//               costmap's stamp and one cmd_vel; the pose times out by its
//               stamp against the costmap's (sim time). This is how `farsight
//               sim-test` lock-steps the simulator to the planner's answers.
// It commands zero velocity when there is no map, no (fresh) pose, no goal
// or no path, and says why: the lifecycle goes degraded with the reason
// (shown in health) and the log says it once per change. Samples it cannot
// use (a rotated or malformed costmap, a pose or goal in another frame than
// the costmap) are rejected with the reason and counted.

#include <memory>
#include <optional>
#include <string>

#include "common/bus/reader.hpp"
#include "common/bus/writer.hpp"
#include "common/runtime/service.hpp"
#include "services/planner/core/navigator.hpp"
#include "services/planner/core/planner_service_config.hpp"
#include "services/planner/dds/planner_messages.hpp"

namespace farsight::planner {

class PlannerService : public runtime::Service {
 public:
  void configure(const runtime::ConfigReader& config) override;
  Status activate(runtime::ServiceContext& context) override;
  void shutdown() override;

 private:
  void onCostmap(const msg::Costmap& costmap);
  void onPose(const msg::PoseStamped& pose);
  void onGoal(const msg::PoseStamped& goal);
  void onBumper(const msg::BumperEvent& event);
  void replan(double now_s, msg::Time plan_stamp);
  void control(double now_s);
  void checkFrame(const char* frame_id, const char* what) const;
  void report(const NavCommand& command);

  PlannerServiceConfig config_;
  std::optional<Navigator> navigator_;
  runtime::ServiceContext* context_ = nullptr;
  std::string frame_;        // the costmap's frame; pose and goal must share it
  msg::Time pose_stamp_{};   // stamp of the latest pose, for the plan's header in timer mode
  std::optional<NavStatus> reported_status_;
  bool escaping_ = false;    // the last plan escaped from a pocket (logged on change)
  std::string last_replan_error_ = "not planned yet";  // the first success is logged
  PathStorage path_storage_;

  std::unique_ptr<bus::Reader<msg::Costmap>> costmap_reader_;
  std::unique_ptr<bus::Reader<msg::PoseStamped>> pose_reader_, goal_reader_;
  std::unique_ptr<bus::Reader<msg::BumperEvent>> bumper_reader_;
  std::unique_ptr<bus::Writer<msg::Twist>> cmd_writer_;
  std::unique_ptr<bus::Writer<msg::Path>> plan_writer_;
};

}  // namespace farsight::planner
