#pragma once
// A short history of stamped poses (odom -> base_link from nav_msgs/Odometry,
// say) to look up the pose at a sensor frame's stamp: the frame was taken
// between two odometry samples, so the pose is interpolated (translation
// linearly, rotation by slerp). Services keep one per pose stream.
// Not thread safe.
#include <algorithm>
#include <cmath>
#include <deque>
#include <iterator>
#include <optional>

#include <Eigen/Geometry>

namespace farsight::spatial {

class PoseHistory {
 public:
  // keep_s: how far back poses are kept [s]; max_gap_s: a lookup needs
  // samples within this of the stamp on both sides (or exactly at it).
  explicit PoseHistory(double keep_s = 10.0, double max_gap_s = 0.25) : keep_s_(keep_s), max_gap_s_(max_gap_s) {}

  // Poses must come in stamp order; an older one than the newest is ignored
  // (returns false), as is a non-finite one.
  bool add(double stamp_s, const Eigen::Isometry3d& pose) {
    if (!pose.matrix().allFinite() || !std::isfinite(stamp_s)) return false;
    if (!poses_.empty() && stamp_s < poses_.back().stamp_s) return false;
    poses_.push_back({stamp_s, pose});
    while (!poses_.empty() && poses_.front().stamp_s < stamp_s - keep_s_) poses_.pop_front();
    return true;
  }

  // The pose at stamp_s, or nothing if the history does not cover it.
  std::optional<Eigen::Isometry3d> at(double stamp_s) const {
    if (poses_.empty()) return std::nullopt;
    if (stamp_s >= poses_.back().stamp_s) {  // at or just after the newest sample: hold it
      if (stamp_s - poses_.back().stamp_s <= max_gap_s_) return poses_.back().pose;
      return std::nullopt;
    }
    if (stamp_s < poses_.front().stamp_s) return std::nullopt;
    auto hi = std::lower_bound(poses_.begin(), poses_.end(), stamp_s,
                               [](const Stamped& p, double t) { return p.stamp_s < t; });
    if (hi->stamp_s == stamp_s) return hi->pose;
    const auto lo = std::prev(hi);
    if (hi->stamp_s - lo->stamp_s > 2.0 * max_gap_s_) return std::nullopt;
    const double a = (stamp_s - lo->stamp_s) / (hi->stamp_s - lo->stamp_s);
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.translation() = (1.0 - a) * lo->pose.translation() + a * hi->pose.translation();
    out.linear() = Eigen::Quaterniond(lo->pose.linear()).slerp(a, Eigen::Quaterniond(hi->pose.linear())).toRotationMatrix();
    return out;
  }

  std::optional<Eigen::Isometry3d> latest() const {
    if (poses_.empty()) return std::nullopt;
    return poses_.back().pose;
  }
  bool empty() const { return poses_.empty(); }

 private:
  struct Stamped {
    double stamp_s;
    Eigen::Isometry3d pose;
  };
  double keep_s_;
  double max_gap_s_;
  std::deque<Stamped> poses_;
};

}  // namespace farsight::spatial
