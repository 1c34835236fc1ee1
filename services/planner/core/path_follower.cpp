#include "services/planner/core/path_follower.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace farsight::planner {
namespace {

double wrapAngle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

bool positiveFinite(double v) { return v > 0.0 && std::isfinite(v); }

}  // namespace

Status FollowerConfig::validate() const {
  if (!positiveFinite(lookahead_m)) return makeError("lookahead_m: must be > 0");
  if (!positiveFinite(max_linear_mps)) return makeError("max_linear_mps: must be > 0");
  if (!(min_linear_mps >= 0.0) || min_linear_mps > max_linear_mps) {
    return makeError("min_linear_mps: must be within 0..max_linear_mps");
  }
  if (!positiveFinite(max_angular_rps)) return makeError("max_angular_rps: must be > 0");
  if (!(turn_in_place_rad > 0.0) || turn_in_place_rad > std::numbers::pi) {
    return makeError("turn_in_place_rad: must be within (0, pi]");
  }
  if (!positiveFinite(turn_gain)) return makeError("turn_gain: must be > 0");
  if (!(slow_down_m >= 0.0) || !std::isfinite(slow_down_m)) return makeError("slow_down_m: must be >= 0");
  if (!positiveFinite(goal_tolerance_m)) return makeError("goal_tolerance_m: must be > 0");
  return okStatus();
}

const char* toString(FollowState state) {
  switch (state) {
    case FollowState::kNoPath: return "no path";
    case FollowState::kTurningInPlace: return "turning in place";
    case FollowState::kTracking: return "tracking";
    case FollowState::kReached: return "reached";
  }
  return "unknown";
}

void PathFollower::setPath(std::vector<Eigen::Vector2d> path_m) {
  path_.clear();
  arc_m_.clear();
  for (const Eigen::Vector2d& p : path_m) {
    if (!p.allFinite()) continue;
    if (!path_.empty() && (p - path_.back()).norm() < 1e-9) continue;
    arc_m_.push_back(path_.empty() ? 0.0 : arc_m_.back() + (p - path_.back()).norm());
    path_.push_back(p);
  }
  progress_m_ = 0.0;
  reached_ = false;
  turning_ = false;
}

Eigen::Vector2d PathFollower::pointAt(double s_m) const {
  if (s_m <= 0.0) return path_.front();
  if (s_m >= arc_m_.back()) return path_.back();
  const auto it = std::upper_bound(arc_m_.begin(), arc_m_.end(), s_m);
  const std::size_t i = static_cast<std::size_t>(it - arc_m_.begin());  // arc_m_[i-1] <= s < arc_m_[i]
  const double t = (s_m - arc_m_[i - 1]) / (arc_m_[i] - arc_m_[i - 1]);
  return path_[i - 1] + t * (path_[i] - path_[i - 1]);
}

FollowOutput PathFollower::update(const Pose2D& pose) {
  FollowOutput out;
  if (path_.empty()) return out;  // kNoPath, zero command
  const Eigen::Vector2d p(pose.x_m, pose.y_m);
  const double total = arc_m_.back();
  if (reached_ || (p - path_.back()).norm() <= config_.goal_tolerance_m) {
    reached_ = true;
    out.state = FollowState::kReached;
    return out;
  }

  // 1. Progress: the closest point on the segments within the window ahead.
  if (path_.size() > 1) {
    const double window_end = progress_m_ + 2.0 * config_.lookahead_m;
    double best_d2 = std::numeric_limits<double>::infinity(), best_s = progress_m_;
    for (std::size_t i = 1; i < path_.size(); ++i) {
      if (arc_m_[i] < progress_m_) continue;
      if (arc_m_[i - 1] > window_end) break;
      const Eigen::Vector2d a = path_[i - 1], ab = path_[i] - path_[i - 1];
      const double len = arc_m_[i] - arc_m_[i - 1];
      double t = std::clamp((p - a).dot(ab) / (len * len), 0.0, 1.0);
      double s = arc_m_[i - 1] + t * len;
      if (s < progress_m_) {  // never move backwards along the path
        s = progress_m_;
        t = (s - arc_m_[i - 1]) / len;
      }
      const double d2 = (a + t * ab - p).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best_s = s;
      }
    }
    progress_m_ = std::min(best_s, window_end);
  }
  out.distance_to_goal_m = total - progress_m_;

  // 2.-3. The carrot and its bearing in the robot frame.
  const Eigen::Vector2d carrot = pointAt(progress_m_ + config_.lookahead_m);
  const Eigen::Vector2d d = carrot - p;
  const double L = d.norm();
  const double alpha = wrapAngle(std::atan2(d.y(), d.x()) - pose.yaw_rad);
  out.heading_error_rad = alpha;

  const double threshold = turning_ ? 0.5 * config_.turn_in_place_rad : config_.turn_in_place_rad;
  turning_ = std::abs(alpha) > threshold;
  if (turning_) {
    out.state = FollowState::kTurningInPlace;
    out.cmd.angular_rps = std::clamp(config_.turn_gain * alpha, -config_.max_angular_rps, config_.max_angular_rps);
    return out;
  }
  out.state = FollowState::kTracking;
  const double kappa = L > 1e-9 ? 2.0 * std::sin(alpha) / L : 0.0;
  double v = config_.max_linear_mps;
  if (config_.slow_down_m > 0.0) {
    v = std::max(config_.min_linear_mps, v * std::min(1.0, out.distance_to_goal_m / config_.slow_down_m));
  }
  if (std::abs(kappa) * v > config_.max_angular_rps) v = config_.max_angular_rps / std::abs(kappa);
  out.cmd.linear_mps = v;
  out.cmd.angular_rps = v * kappa;
  return out;
}

}  // namespace farsight::planner
