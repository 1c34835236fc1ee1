#pragma once
// Navigator: what farsight-planner does, without the bus. It keeps the
// latest cost map, pose and goal; replan() plans from the pose to the goal
// with the configured PathPlanner on the map inflated for the robot (and
// grown with unknown cells to a goal beyond it), where D* Lite gets a map of
// the same geometry as the last one as changed cells only; it keeps the path
// it follows while that is still nearly the cheapest (keep_path_margin);
// control() turns the path into a velocity command with the PathFollower.
// It stops — zero command and a reason — when there is no map,
// no pose or only a stale one (older than pose_timeout_s), no goal, no path,
// or the goal is reached.
//
// Times (now_s, pose receipt) are any monotonic clock in seconds, the same
// for every call. Coordinates are in the map's frame [m]; the caller checks
// that pose, goal and map share it. Not thread safe.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"
#include "services/planner/core/path_follower.hpp"
#include "services/planner/core/path_planner.hpp"
#include "services/planner/core/planning_grid.hpp"

namespace farsight::planner {

struct NavigatorConfig {
  PlannerConfig planner;
  InflationConfig inflation{0.45, 0.6};  // the LAGR robot is 0.76 m wide
  FollowerConfig follower;
  double pose_timeout_s = 0.5;          // older poses stop the robot
  // A robot whose cell is blocked (it drifted into the inflation) plans from
  // the nearest passable cell within this distance [m].
  double start_search_radius_m = 1.0;
  // A goal whose cell is blocked (an obstacle on it, or a far false alarm
  // that nearer views will correct) is approached through the nearest
  // passable cell within this distance [m] (Nav2 NavFn's `tolerance`); the
  // robot waits there while the goal stays blocked. 0: a blocked goal is an error.
  double goal_search_radius_m = 5.0;
  // A goal beyond the costmap: plan through unknown cells (CostModel's
  // unknown_cost) added around the map to reach it, goal_margin_m beyond
  // it, up to max_grid_cells in all; off: the goal must lie on the map.
  bool extend_to_goal = true;
  double goal_margin_m = 2.0;
  // Unknown cells (unknown_cost) added all round the map: a path may leave
  // what was seen to go round an obstacle that spans it (open_field's 40 m
  // ditch: without them, "no path" until the map had grown past its ends).
  double unknown_margin_m = 15.0;
  // Hysteresis between routes: the path being followed is kept while its
  // rest, costed on the new map, is at most (1 + keep_path_margin) times the
  // new least-cost path's cost; 0: always switch to the new optimum. Where
  // two routes cost about the same (round either end of open_field's ditch,
  // or along forest_path's trail versus round the wood), each new far-field
  // view tips the balance, and a robot that always takes the optimum turns
  // back and forth between them instead of driving either.
  double keep_path_margin = 0.1;
  // Escape from a pocket: when no path leaves the robot's region, plan once
  // more with the blocked cells within escape_radius_m of the robot made
  // passable at the dearest free cost (252), so that it drives out through
  // the thinnest, cheapest part of the wall (Nav2's recovery clears the
  // costmap round the robot for the same reason). Walls farther away still
  // block. What walls a robot in within a metre or two is, in the closed
  // loop, cells it saw wrongly while turning on the spot (open_field's
  // ditch: 2-8 m^2 pockets, the robot stood for up to 110 s); a real
  // obstacle that close is one the robot would have had to drive through to
  // get there. 0: never.
  double escape_radius_m = 1.5;
  // After a bumper hit, reverse straight back this far before following a
  // path again (Nav2's BackUp behaviour): the simulator, like a real robot,
  // stalls against what it hit, and a path that still leads through it
  // (stereo did not see it; the map marks it only now) would keep it pushing.
  // It ends early after timeout_s (something behind). distance_m 0: never.
  struct BackUp {
    double distance_m = 0.5;
    double speed_mps = 0.3;
    double timeout_s = 4.0;
  } back_up;
  std::size_t max_grid_cells = 4'000'000;  // 200 m x 200 m at 0.1 m
  Status validate() const;  // errors name the field ("follower.lookahead_m: ...")
};

enum class NavStatus {
  kDriving,
  kNoMap,
  kNoPose,
  kPoseStale,
  kNoGoal,
  kNoPath,       // the last replan failed (detail says why) or none ran yet
  kGoalReached,
  kBackingUp,    // reversing after a bumper hit (back_up)
};
const char* toString(NavStatus status);

struct NavCommand {
  VelocityCommand cmd;  // zero unless kDriving
  NavStatus status = NavStatus::kNoMap;
  FollowState follow = FollowState::kNoPath;
  std::string detail;   // why it stopped, or what it does, in words
};

struct ReplanSummary {
  std::size_t cells = 0;       // path length in cells
  double cost = 0.0;           // [m of free travel]
  double length_m = 0.0;
  std::size_t expansions = 0;
  std::size_t changed_cells = 0;  // cells handed to the planner since the last successful replan
  bool start_moved = false;       // planned from a nearby passable cell instead of the robot's blocked one
  bool goal_moved = false;        // planned to the nearest passable cell of a blocked goal
  bool kept_path = false;         // the path being followed was kept (keep_path_margin); cost is its cost
  bool escaped = false;           // no path left the robot's pocket: planned through its wall (escape_radius_m)
  double optimum_cost = 0.0;      // the least-cost path's cost [m of free travel]
};

class Navigator {
 public:
  static Result<Navigator> create(const NavigatorConfig& config);

  // A new cost map (Nav2 semantics). Inflated (and grown) at the next replan().
  void setMap(PlanningGrid grid);
  void setPose(const Pose2D& pose, double now_s);
  void setGoal(const Eigen::Vector2d& goal_m);

  // Plans from the latest pose to the goal. On error (no map, pose or goal,
  // stale pose, robot or goal outside the map, goal blocked with no passable
  // cell within goal_search_radius_m, no path) the
  // path is dropped, so control() stops, and the error says why. Once the
  // goal is reached it does not plan again until a new goal is set (error
  // "goal reached").
  Result<ReplanSummary> replan(double now_s);

  // Velocity command for now: the path follower's, a stop with the reason,
  // or reversing after a bumper hit.
  NavCommand control(double now_s);
  // The bumper hit something: back up (NavigatorConfig::back_up) from the
  // latest pose before driving on. A hit while backing up restarts it.
  void onBumperHit(double now_s);
  bool backingUp() const { return backing_up_.has_value(); }

  // The path being followed, robot position first, goal last [m]; empty when none.
  const std::vector<Eigen::Vector2d>& path() const { return follower_.path(); }
  // The inflated grid the planner searched last (empty before the first replan with a map).
  const PlanningGrid& plannedGrid() const { return planner_->grid(); }
  bool hasMap() const { return has_map_; }
  bool goalReached() const { return reached_; }
  const std::optional<Eigen::Vector2d>& goal() const { return goal_; }

 private:
  explicit Navigator(const NavigatorConfig& config, std::unique_ptr<PathPlanner> planner)
      : config_(config), planner_(std::move(planner)), follower_(config.follower) {}
  // The nearest passable cell to `cell` within radius_m (itself if passable).
  std::optional<CellIndex> nearestPassable(CellIndex cell, double radius_m) const;
  Status refreshPlanningGrid();
  // The rest of the path being followed, from `start` on the current grid:
  // its cells from the one nearest `start` within its first 2 lookaheads on
  // (the next one if the robot is past it), joined to `start` by a line of
  // neighbouring cells; empty when there is none, its target is not
  // `target`, or it lies farther than the follower's lookahead from `start`.
  std::vector<CellIndex> followedPathFrom(CellIndex start, CellIndex target) const;
  // A* from `from` to `target` on the planning grid with the blocked cells
  // within escape_radius_m of `from` made passable (cost 252).
  Result<Plan> planEscape(CellIndex from, CellIndex target) const;
  Status poseStatus(double now_s) const;
  void dropPath(std::string why);

  NavigatorConfig config_;
  std::unique_ptr<PathPlanner> planner_;
  PathFollower follower_;
  bool has_map_ = false;
  PlanningGrid map_;        // the latest map as received
  bool grid_stale_ = false; // map or goal changed since the planner's grid was built
  std::size_t pending_changes_ = 0;
  std::optional<Pose2D> pose_;
  double pose_time_s_ = 0.0;
  std::optional<Eigen::Vector2d> goal_;
  std::optional<CellIndex> goal_cell_;  // set in the planner (the goal's, or its stand-in's)
  bool goal_moved_ = false;             // the path ends at a stand-in: reaching it is not reaching the goal
  // The cell centres of the path being followed [m] (centres, not indices:
  // the planning grid may grow between plans); empty when there is none.
  std::vector<Eigen::Vector2d> followed_cells_m_;
  bool reached_ = false;
  std::string no_path_why_ = "not planned yet";
  struct BackingUp {
    Pose2D from;
    double since_s = 0.0;
  };
  std::optional<BackingUp> backing_up_;
};

}  // namespace farsight::planner
