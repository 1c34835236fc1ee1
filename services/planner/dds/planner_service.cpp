#include "services/planner/dds/planner_service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "common/bus/sequence.hpp"
#include "common/bus/topics.hpp"
#include "common/runtime/clock.hpp"

namespace farsight::planner {
namespace {

double monotonicSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::chrono::milliseconds periodOf(double rate_hz) {
  return std::chrono::milliseconds(std::max<long>(1, std::lround(1000.0 / rate_hz)));
}

// Degraded while stopped for a reason that needs attention; idle without a
// goal and at the goal are normal states.
bool isFault(NavStatus status) {
  return status != NavStatus::kDriving && status != NavStatus::kGoalReached && status != NavStatus::kNoGoal;
}

}  // namespace

void PlannerService::configure(const runtime::ConfigReader& config) { config_.read(config); }

Status PlannerService::activate(runtime::ServiceContext& context) {
  context_ = &context;
  auto navigator = Navigator::create(config_.navigator);
  if (!navigator) return navigator.error();
  navigator_.emplace(std::move(*navigator));
  if (config_.goal_m) navigator_->setGoal(*config_.goal_m);

  auto& p = context.participant();
  const bus::QosOptions state{bus::QosProfile::kState};
  costmap_reader_ = std::make_unique<bus::Reader<msg::Costmap>>(p, topics::kGlobalCostmap, bus::ReaderOptions{state});
  pose_reader_ = std::make_unique<bus::Reader<msg::PoseStamped>>(
      p, topics::kPose, bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kSensor}});
  goal_reader_ = std::make_unique<bus::Reader<msg::PoseStamped>>(p, topics::kGoalPose, bus::ReaderOptions{state});
  bumper_reader_ = std::make_unique<bus::Reader<msg::BumperEvent>>(
      p, topics::kBumper, bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kEvent}});
  cmd_writer_ = std::make_unique<bus::Writer<msg::Twist>>(p, topics::kCmdVel, bus::QosOptions{bus::QosProfile::kEvent});
  plan_writer_ = std::make_unique<bus::Writer<msg::Path>>(p, topics::kPlan, state);

  auto& d = context.dispatcher();
  // Within one wake-up: goal, pose and bumper before the map, so a map update
  // plans with the pose that came with it and answers a hit that came with it
  // by backing up; the frame check of a pose that arrives before the very
  // first map is skipped.
  d.subscribe(*goal_reader_, [this](const msg::PoseStamped& m) { onGoal(m); });
  d.subscribe(*pose_reader_, [this](const msg::PoseStamped& m) { onPose(m); });
  d.subscribe(*bumper_reader_, [this](const msg::BumperEvent& m) { onBumper(m); });
  d.subscribe(*costmap_reader_, [this](const msg::Costmap& m) { onCostmap(m); });
  const char* algorithm = toString(config_.navigator.planner.algorithm);
  if (config_.plan_on == PlanTrigger::kTimer) {
    d.every(periodOf(config_.replan_rate_hz), "replan", [this] { replan(monotonicSeconds(), pose_stamp_); });
    d.every(periodOf(config_.control_rate_hz), "control", [this] { control(monotonicSeconds()); });
    spdlog::info("planning with {} at {} Hz, control at {} Hz", algorithm, config_.replan_rate_hz,
                 config_.control_rate_hz);
  } else {
    spdlog::info("planning with {} on every costmap update, one cmd_vel per plan", algorithm);
  }
  if (config_.goal_m) {
    spdlog::info("goal ({:.2f}, {:.2f}) from the config until one arrives on {}", config_.goal_m->x(),
                 config_.goal_m->y(), topics::kGoalPose);
  }
  return okStatus();
}

void PlannerService::shutdown() {
  // Leave the robot standing.
  if (cmd_writer_) cmd_writer_->publish(toTwistMsg({}));
}

void PlannerService::checkFrame(const char* frame_id, const char* what) const {
  const std::string_view frame = bus::view(frame_id);
  if (frame_.empty() || frame.empty() || frame == frame_) return;
  throw std::runtime_error(std::string(what) + " is in frame '" + std::string(frame) + "' but the costmap in '" +
                           frame_ + "'");
}

void PlannerService::onCostmap(const msg::Costmap& costmap) {
  auto grid = fromMsg(costmap);
  if (!grid) throw std::runtime_error(grid.error().message);
  const std::string frame(bus::view(costmap.header.frame_id));
  if (!frame_.empty() && frame != frame_) spdlog::warn("costmap frame changed from '{}' to '{}'", frame_, frame);
  if (!navigator_->hasMap()) {
    spdlog::info("first costmap: {} x {} cells of {} m in '{}'", grid->width(), grid->height(), grid->resolution(), frame);
  }
  frame_ = frame;
  navigator_->setMap(std::move(*grid));
  if (config_.plan_on == PlanTrigger::kMapUpdate) {
    const double now_s = runtime::toSeconds(costmap.header.stamp);
    replan(now_s, costmap.header.stamp);
    control(now_s);
  }
}

void PlannerService::onPose(const msg::PoseStamped& pose) {
  checkFrame(pose.header.frame_id, "pose");
  auto planar = planarPoseFromMsg(pose);
  if (!planar) throw std::runtime_error(planar.error().message);
  // Timer mode ages the pose on the wall clock, map-update mode by its stamp.
  navigator_->setPose(*planar, config_.plan_on == PlanTrigger::kTimer ? monotonicSeconds()
                                                                       : runtime::toSeconds(pose.header.stamp));
  pose_stamp_ = pose.header.stamp;
}

void PlannerService::onGoal(const msg::PoseStamped& goal) {
  checkFrame(goal.header.frame_id, "goal");
  auto planar = planarPoseFromMsg(goal);
  if (!planar) throw std::runtime_error(planar.error().message);
  const Eigen::Vector2d g(planar->x_m, planar->y_m);
  if (!navigator_->goal() || (*navigator_->goal() - g).norm() > 1e-9) {
    spdlog::info("goal ({:.2f}, {:.2f}) from {}", g.x(), g.y(), topics::kGoalPose);
  }
  navigator_->setGoal(g);
}

void PlannerService::onBumper(const msg::BumperEvent& event) {
  if (!event.pressed) return;
  const double now_s =
      config_.plan_on == PlanTrigger::kTimer ? monotonicSeconds() : runtime::toSeconds(event.header.stamp);
  navigator_->onBumperHit(now_s);
  if (navigator_->backingUp()) {
    spdlog::info("bumper hit: backing up {:.2f} m", config_.navigator.back_up.distance_m);
  }
}

void PlannerService::replan(double now_s, msg::Time plan_stamp) {
  if (!navigator_->goalReached()) {
    const auto summary = navigator_->replan(now_s);
    if (!summary) {
      // A missing map, pose or goal is what control() reports already.
      const bool prerequisite = reported_status_ == NavStatus::kNoMap || reported_status_ == NavStatus::kNoPose ||
                                reported_status_ == NavStatus::kPoseStale || reported_status_ == NavStatus::kNoGoal;
      if (summary.error().message != last_replan_error_ && !prerequisite) {
        spdlog::warn("cannot plan: {}", summary.error().message);
      }
      last_replan_error_ = summary.error().message;
    } else {
      if (!last_replan_error_.empty()) {
        spdlog::info("planned: {} cells, {:.2f} m, cost {:.2f}, {} expansions{}{}", summary->cells, summary->length_m,
                     summary->cost, summary->expansions, summary->start_moved ? " (from the nearest free cell)" : "",
                     summary->goal_moved ? " (to the nearest free cell: the goal's is blocked)" : "");
      }
      last_replan_error_.clear();
      spdlog::debug("plan: {} cells, {:.2f} m, cost {:.2f} (optimum {:.2f}){}{}, {} changed cells, {} expansions",
                    summary->cells, summary->length_m, summary->cost, summary->optimum_cost,
                    summary->kept_path ? ", kept" : "", summary->escaped ? ", escaped" : "", summary->changed_cells,
                    summary->expansions);
      if (summary->escaped != escaping_) {
        if (summary->escaped) {
          spdlog::warn("walled in: no path leaves the robot's pocket; driving out through the blocked cells within "
                       "{} m (escape_radius_m)", config_.navigator.escape_radius_m);
        } else {
          spdlog::info("out of the pocket: planning on the map as it is again");
        }
        escaping_ = summary->escaped;
      }
    }
  }
  const std::string frame = frame_.empty() ? "map" : frame_;
  plan_writer_->publish(toPathMsg(navigator_->path(), frame, plan_stamp, path_storage_));
}

void PlannerService::control(double now_s) {
  const NavCommand command = navigator_->control(now_s);
  cmd_writer_->publish(toTwistMsg(command.cmd));
  report(command);
}

void PlannerService::report(const NavCommand& command) {
  if (reported_status_ == command.status) return;
  reported_status_ = command.status;
  if (isFault(command.status)) spdlog::warn("{}", command.detail);
  else spdlog::info("{}", command.detail);
  context_->lifecycle().transition(isFault(command.status) ? runtime::LifecycleState::kDegraded
                                                           : runtime::LifecycleState::kActive,
                                   command.detail);
}

}  // namespace farsight::planner
