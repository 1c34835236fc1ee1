#include "services/planner/core/navigator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <limits>

#include "services/planner/core/astar_planner.hpp"

namespace farsight::planner {
namespace {

std::string formatPoint(const Eigen::Vector2d& p) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.2f, %.2f)", p.x(), p.y());
  return text;
}

std::string describeExtent(const PlanningGrid& grid) {
  const Eigen::Vector2d lo = grid.origin();
  const Eigen::Vector2d hi = lo + grid.resolution() * Eigen::Vector2d(grid.width(), grid.height());
  char text[128];
  std::snprintf(text, sizeof text, "[%.2f, %.2f] x [%.2f, %.2f] m", lo.x(), hi.x(), lo.y(), hi.y());
  return text;
}

}  // namespace

Status NavigatorConfig::validate() const {
  if (Status s = planner.validate(); !s) return makeError("planner." + s.error().message);
  if (Status s = inflation.validate(); !s) return s;
  if (Status s = follower.validate(); !s) return makeError("follower." + s.error().message);
  if (!(pose_timeout_s > 0.0) || !std::isfinite(pose_timeout_s)) return makeError("pose_timeout_s: must be > 0");
  if (!(unknown_margin_m >= 0.0) || !std::isfinite(unknown_margin_m)) return makeError("unknown_margin_m: must be >= 0");
  if (!(keep_path_margin >= 0.0) || !std::isfinite(keep_path_margin)) return makeError("keep_path_margin: must be >= 0");
  if (!(escape_radius_m >= 0.0) || !std::isfinite(escape_radius_m)) return makeError("escape_radius_m: must be >= 0");
  if (!(back_up.distance_m >= 0.0) || !std::isfinite(back_up.distance_m)) return makeError("back_up.distance_m: must be >= 0");
  if (!(back_up.speed_mps > 0.0) || !std::isfinite(back_up.speed_mps)) return makeError("back_up.speed_mps: must be > 0");
  if (!(back_up.timeout_s > 0.0) || !std::isfinite(back_up.timeout_s)) return makeError("back_up.timeout_s: must be > 0");
  if (!(goal_search_radius_m >= 0.0) || !std::isfinite(goal_search_radius_m)) {
    return makeError("goal_search_radius_m: must be >= 0");
  }
  if (!(start_search_radius_m >= 0.0) || !std::isfinite(start_search_radius_m)) {
    return makeError("start_search_radius_m: must be >= 0");
  }
  return okStatus();
}

const char* toString(NavStatus status) {
  switch (status) {
    case NavStatus::kDriving: return "driving";
    case NavStatus::kNoMap: return "no map";
    case NavStatus::kNoPose: return "no pose";
    case NavStatus::kPoseStale: return "pose stale";
    case NavStatus::kNoGoal: return "no goal";
    case NavStatus::kNoPath: return "no path";
    case NavStatus::kGoalReached: return "goal reached";
    case NavStatus::kBackingUp: return "backing up";
  }
  return "unknown";
}

Result<Navigator> Navigator::create(const NavigatorConfig& config) {
  if (Status s = config.validate(); !s) return s.error();
  auto planner = PathPlanner::create(config.planner);
  if (!planner) return planner.error();
  return Navigator(config, std::move(*planner));
}

void Navigator::setMap(PlanningGrid grid) {
  map_ = std::move(grid);
  has_map_ = true;
  grid_stale_ = true;
}

Status Navigator::refreshPlanningGrid() {
  const PlanningGrid* base = &map_;
  PlanningGrid grown;
  if (config_.extend_to_goal && goal_ && !map_.cellOf(*goal_)) {
    auto extended = extendToCover(map_, *goal_, config_.goal_margin_m, config_.max_grid_cells);
    if (!extended) {
      return makeError("goal " + formatPoint(*goal_) + " is too far beyond the costmap " + describeExtent(map_) + ": " +
                       extended.error().message);
    }
    grown = std::move(*extended);
    base = &grown;
  }
  if (config_.unknown_margin_m > 0.0 && base->size() > 0) {
    // The centres of the first and last cells, each covered with the margin.
    const double res = base->resolution();
    const Eigen::Vector2d first = base->origin() + Eigen::Vector2d::Constant(0.5 * res);
    const Eigen::Vector2d last = base->origin() + Eigen::Vector2d((base->width() - 0.5) * res, (base->height() - 0.5) * res);
    auto low = extendToCover(*base, first, config_.unknown_margin_m, config_.max_grid_cells);
    if (!low) return makeError("unknown_margin_m: " + low.error().message);
    auto both = extendToCover(*low, last, config_.unknown_margin_m, config_.max_grid_cells);
    if (!both) return makeError("unknown_margin_m: " + both.error().message);
    grown = std::move(*both);
    base = &grown;
  }
  PlanningGrid inflated = inflate(*base, config_.inflation);
  if (planner_->grid().size() > 0 && planner_->grid().sameGeometry(inflated)) {
    // Same cells as before: only what changed reaches the planner (for D*
    // Lite, the part of the search to repair).
    auto changes = changedCells(planner_->grid(), inflated);
    pending_changes_ += changes->size();
    (void)planner_->updateCells(*changes);  // cells come from the same geometry: always inside
  } else {
    planner_->setGrid(std::move(inflated));
    goal_cell_.reset();  // cell indices changed meaning
    pending_changes_ = planner_->grid().size();
  }
  grid_stale_ = false;
  return okStatus();
}

void Navigator::setPose(const Pose2D& pose, double now_s) {
  pose_ = pose;
  pose_time_s_ = now_s;
}

void Navigator::setGoal(const Eigen::Vector2d& goal_m) {
  if (goal_ && (*goal_ - goal_m).norm() < 1e-9) return;  // the same goal again (state topics repeat)
  goal_ = goal_m;
  goal_cell_.reset();
  reached_ = false;
  grid_stale_ = true;  // a goal beyond the map may grow the planning grid
  dropPath("not planned to the new goal yet");
}

void Navigator::dropPath(std::string why) {
  follower_.clear();
  followed_cells_m_.clear();
  no_path_why_ = std::move(why);
}

Status Navigator::poseStatus(double now_s) const {
  if (!pose_) return makeError("no pose received");
  const double age = now_s - pose_time_s_;
  if (age > config_.pose_timeout_s) {
    char text[96];
    std::snprintf(text, sizeof text, "no pose for %.2f s (timeout %.2f s)", age, config_.pose_timeout_s);
    return makeError(text);
  }
  return okStatus();
}

std::optional<CellIndex> Navigator::nearestPassable(CellIndex cell, double radius_m) const {
  const PlanningGrid& grid = planner_->grid();
  const GridGraph graph(grid, config_.planner.cost);
  if (!graph.blocked(cell)) return cell;
  // The nearest passable cell by centre distance; ties to the first in scan order.
  const int reach = static_cast<int>(std::floor(radius_m / grid.resolution() + 1e-9));
  std::optional<CellIndex> best;
  int best_d2 = std::numeric_limits<int>::max();
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const int d2 = dx * dx + dy * dy;
      if (d2 >= best_d2 || d2 > reach * reach) continue;
      const CellIndex c{cell.ix + dx, cell.iy + dy};
      if (!grid.contains(c) || graph.blocked(c)) continue;
      best = c;
      best_d2 = d2;
    }
  }
  return best;
}

std::vector<CellIndex> Navigator::followedPathFrom(CellIndex start, CellIndex target) const {
  const PlanningGrid& grid = planner_->grid();
  std::vector<CellIndex> cells;
  cells.reserve(followed_cells_m_.size());
  for (const Eigen::Vector2d& centre : followed_cells_m_) {
    const auto cell = grid.cellOf(centre);
    if (!cell) return {};
    cells.push_back(*cell);
  }
  if (cells.empty() || !(cells.back() == target)) return {};
  // Join at the nearest cell (ties to the farthest along), or at the next
  // one when the robot is already past it: a join that went back to a cell
  // behind the robot, as the first cell of a tie does, made the path start
  // with a step backwards every frame, and the robot crawled (0.4 m/s).
  const auto d2 = [start](CellIndex c) {
    const long dx = c.ix - start.ix, dy = c.iy - start.iy;
    return dx * dx + dy * dy;
  };
  // Only near the path's start, where the robot was one plan ago: a path
  // that comes back past the robot later must not be short-cut.
  const auto window = std::min(cells.size(), static_cast<std::size_t>(std::ceil(2.0 * config_.follower.lookahead_m /
                                                                                   grid.resolution())) + 1);
  std::size_t nearest = 0;
  for (std::size_t i = 1; i < window; ++i) {
    if (d2(cells[i]) <= d2(cells[nearest])) nearest = i;
  }
  if (nearest + 1 < cells.size()) {
    const long ax = start.ix - cells[nearest].ix, ay = start.iy - cells[nearest].iy;
    const long bx = cells[nearest + 1].ix - cells[nearest].ix, by = cells[nearest + 1].iy - cells[nearest].iy;
    if (ax * bx + ay * by > 0) ++nearest;  // past it, towards the next
  }
  const int join = std::max(std::abs(cells[nearest].ix - start.ix), std::abs(cells[nearest].iy - start.iy));
  if (join * grid.resolution() > config_.follower.lookahead_m) return {};
  std::vector<CellIndex> rest{start};
  for (CellIndex c = start; !(c == cells[nearest]);) {
    c.ix += (cells[nearest].ix > c.ix) - (cells[nearest].ix < c.ix);
    c.iy += (cells[nearest].iy > c.iy) - (cells[nearest].iy < c.iy);
    rest.push_back(c);
  }
  rest.insert(rest.end(), cells.begin() + static_cast<std::ptrdiff_t>(nearest) + 1, cells.end());
  return rest;
}

Result<Plan> Navigator::planEscape(CellIndex from, CellIndex target) const {
  PlanningGrid grid = planner_->grid();
  const GridGraph graph(grid, config_.planner.cost);
  const int reach = static_cast<int>(std::floor(config_.escape_radius_m / grid.resolution() + 1e-9));
  constexpr std::uint8_t kDearestFree = grid::kNav2Inscribed - 1;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const CellIndex c{from.ix + dx, from.iy + dy};
      if (dx * dx + dy * dy > reach * reach || !grid.contains(c) || !graph.blocked(c)) continue;
      grid.setCost(c, kDearestFree);
    }
  }
  AStarPlanner escape(config_.planner.cost);
  escape.setGrid(std::move(grid));
  escape.setGoal(target);
  return escape.plan(from);
}

Result<ReplanSummary> Navigator::replan(double now_s) {
  auto fail = [this](std::string why) -> Result<ReplanSummary> {
    dropPath(why);
    return makeError(std::move(why));
  };
  if (!has_map_) return fail("no map received");
  if (Status s = poseStatus(now_s); !s) return fail(s.error().message);
  if (!goal_) return fail("no goal");
  if (reached_) return makeError("goal reached");
  if (grid_stale_) {
    if (Status s = refreshPlanningGrid(); !s) return fail(s.error().message);
  }

  const PlanningGrid& grid = planner_->grid();
  const Eigen::Vector2d robot_m(pose_->x_m, pose_->y_m);
  const auto robot_cell = grid.cellOf(robot_m);
  if (!robot_cell) return fail("robot at " + formatPoint(robot_m) + " is outside the costmap " + describeExtent(grid));
  const auto goal_cell = grid.cellOf(*goal_);
  if (!goal_cell) return fail("goal " + formatPoint(*goal_) + " is outside the costmap " + describeExtent(grid));
  const auto target = nearestPassable(*goal_cell, config_.goal_search_radius_m);
  if (!target) {
    return fail("goal cell " + std::to_string(goal_cell->ix) + "," + std::to_string(goal_cell->iy) +
                " is blocked (cost " + std::to_string(grid.cost(*goal_cell)) + ") with no passable cell within " +
                std::to_string(config_.goal_search_radius_m) + " m");
  }
  if (!goal_cell_ || !(*goal_cell_ == *target)) {
    planner_->setGoal(*target);
    goal_cell_ = target;
  }
  goal_moved_ = !(*target == *goal_cell);
  auto start = nearestPassable(*robot_cell, config_.start_search_radius_m);
  Result<Plan> plan = start ? planner_->plan(*start)
                            : Result<Plan>(makeError("robot at " + formatPoint(robot_m) +
                                                     " is in a blocked cell with no passable cell within " +
                                                     std::to_string(config_.start_search_radius_m) + " m"));
  bool escaped = false;
  if (!plan && config_.escape_radius_m > 0.0) {
    auto escape = planEscape(*robot_cell, *target);
    if (escape) {
      plan = std::move(escape);
      start = robot_cell;
      escaped = true;
    }
  }
  if (!plan) return fail(plan.error().message);

  ReplanSummary summary;
  summary.escaped = escaped;
  summary.optimum_cost = plan->cost;
  summary.cost = plan->cost;
  if (config_.keep_path_margin > 0.0 && !escaped) {
    std::vector<CellIndex> kept = followedPathFrom(*start, *target);
    const GridGraph graph(grid, config_.planner.cost);
    const Cost kept_units = kept.empty() ? kInfiniteCost : pathCost(graph, kept);
    if (kept_units != kInfiniteCost &&
        static_cast<double>(kept_units) <= (1.0 + config_.keep_path_margin) * static_cast<double>(plan->cost_units)) {
      plan->cells = std::move(kept);
      summary.cost = graph.toMetres(kept_units);
      summary.kept_path = true;
    }
  }
  summary.cells = plan->cells.size();
  summary.expansions = plan->expansions;
  summary.changed_cells = pending_changes_;
  summary.start_moved = !(*start == *robot_cell);
  summary.goal_moved = goal_moved_;
  pending_changes_ = 0;

  // Robot position, the cells after its own, and the exact goal in the goal cell.
  std::vector<Eigen::Vector2d> path{robot_m};
  for (std::size_t i = summary.start_moved ? 0 : 1; i < plan->cells.size(); ++i) {
    path.push_back(grid.cellCenter(plan->cells[i]));
  }
  // The exact goal in the goal cell; a stand-in's centre otherwise.
  const Eigen::Vector2d end = goal_moved_ ? grid.cellCenter(*target) : *goal_;
  if (path.size() > 1) path.back() = end;
  else path.push_back(end);
  for (std::size_t i = 1; i < path.size(); ++i) summary.length_m += (path[i] - path[i - 1]).norm();
  follower_.setPath(std::move(path));
  followed_cells_m_.clear();
  for (const CellIndex& c : plan->cells) followed_cells_m_.push_back(grid.cellCenter(c));
  return summary;
}

void Navigator::onBumperHit(double now_s) {
  if (config_.back_up.distance_m <= 0.0 || !pose_) return;
  backing_up_ = BackingUp{*pose_, now_s};
}

NavCommand Navigator::control(double now_s) {
  NavCommand out;
  if (!has_map_) {
    out.status = NavStatus::kNoMap;
    out.detail = "stopped: no costmap received";
    return out;
  }
  if (Status s = poseStatus(now_s); !s) {
    out.status = pose_ ? NavStatus::kPoseStale : NavStatus::kNoPose;
    out.detail = "stopped: " + s.error().message;
    return out;
  }
  if (!goal_) {
    out.status = NavStatus::kNoGoal;
    out.detail = "idle: no goal";
    return out;
  }
  if (reached_) {
    out.status = NavStatus::kGoalReached;
    out.follow = FollowState::kReached;
    out.detail = "goal " + formatPoint(*goal_) + " reached";
    return out;
  }
  if (backing_up_) {
    const double moved_m = std::hypot(pose_->x_m - backing_up_->from.x_m, pose_->y_m - backing_up_->from.y_m);
    if (moved_m < config_.back_up.distance_m && now_s - backing_up_->since_s < config_.back_up.timeout_s) {
      out.status = NavStatus::kBackingUp;
      out.cmd.linear_mps = -config_.back_up.speed_mps;
      out.detail = "backing up after a bumper hit";
      return out;
    }
    backing_up_.reset();
  }
  if (follower_.path().empty()) {
    out.status = NavStatus::kNoPath;
    out.detail = "stopped: no path (" + no_path_why_ + ")";
    return out;
  }
  const FollowOutput follow = follower_.update(*pose_);
  out.follow = follow.state;
  if (follow.state == FollowState::kReached && goal_moved_) {
    out.status = NavStatus::kNoPath;
    out.detail = "waiting near " + formatPoint(*goal_) + ": the goal's cell is blocked";
    return out;
  }
  if (follow.state == FollowState::kReached) {
    reached_ = true;
    out.status = NavStatus::kGoalReached;
    out.detail = "goal " + formatPoint(*goal_) + " reached";
    return out;
  }
  out.status = NavStatus::kDriving;
  out.cmd = follow.cmd;
  out.detail = "driving to " + formatPoint(*goal_);
  return out;
}

}  // namespace farsight::planner
