#include "services/appearance/core/placement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>

namespace farsight::appearance {

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kDegToRad = std::numbers::pi / 180.0;

bool finite(const cv::Vec3f& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }
}  // namespace

Status PlacementConfig::validate() const {
  if (!(max_range_m > 0.0 && max_range_m <= 100.0)) return makeError("placement.max_range_m: must be within (0, 100]");
  if (!(cell_size_m > 0.0 && cell_size_m <= 10.0)) return makeError("placement.cell_size_m: must be within (0, 10]");
  if (!(max_point_range_m >= 0.0)) return makeError("placement.max_point_range_m: must be >= 0");
  if (!(obstacle_depth_m >= 0.0 && obstacle_depth_m <= 10.0)) return makeError("placement.obstacle_depth_m: must be within [0, 10]");
  if (!(max_face_spread_m >= 0.0)) return makeError("placement.max_face_spread_m: must be >= 0");
  if (face_window_px < 0) return makeError("placement.face_window_px: must be >= 0");
  if (!(max_foot_beyond_points_px >= 0.0 && max_foot_beyond_points_px <= 100.0)) {
    return makeError("placement.max_foot_beyond_points_px: must be within [0, 100]");
  }
  if (foot_margin_px < 0) return makeError("placement.foot_margin_px: must be >= 0");
  if (!(overhead_clearance_m >= 0.0)) return makeError("placement.overhead_clearance_m: must be >= 0");
  if (!(min_depression_deg >= 0.0 && min_depression_deg < 90.0)) {
    return makeError("placement.min_depression_deg: must be within [0, 90)");
  }
  if (high_cost == 0) return makeError("placement.high_cost: must be within 1..255");
  if (max_gap_px < 0) return makeError("placement.max_gap_px: must be >= 0");
  return okStatus();
}

void PlacementConfig::read(const config::ConfigReader& p) {
  p.readInRange("max_range_m", max_range_m, 1.0, 100.0);
  p.readInRange("cell_size_m", cell_size_m, 0.01, 10.0);
  p.read("trim_shadows", trim_shadows);
  p.read("upright_obstacles", upright_obstacles);
  p.readInRange("max_point_range_m", max_point_range_m, 0.0, 1000.0);
  p.readInRange("obstacle_depth_m", obstacle_depth_m, 0.0, 10.0);
  p.readInRange("max_face_spread_m", max_face_spread_m, 0.0, 1000.0);
  p.readInRange("face_window_px", face_window_px, 0, 100);
  p.readInRange("max_foot_beyond_points_px", max_foot_beyond_points_px, 0.0, 100.0);
  p.readInRange("foot_margin_px", foot_margin_px, 0, 100);
  p.readInRange("overhead_clearance_m", overhead_clearance_m, 0.0, 100.0);
  p.readInRange("max_gap_px", max_gap_px, 0, 100);
  p.readChoice("aggregate", aggregate, {{"max", Aggregate::kMax}, {"mean", Aggregate::kMean}});
}

std::optional<Eigen::Vector3d> intersectGround(const PinholeCamera& camera, const CameraGroundPlane& ground, double u,
                                               double v, double min_depression_deg) {
  if (!ground.valid || !(ground.offset_m > 0.0) || !(camera.fx > 0.0) || !(camera.fy > 0.0)) return std::nullopt;
  const Eigen::Vector3d ray = camera.ray(u, v);
  // sin(depression) = -sin(elevation); at or above the horizon there is no intersection.
  if (!(-ground.sinElevation(ray) > std::sin(min_depression_deg * kDegToRad))) return std::nullopt;
  const double t = -ground.offset_m / ground.normal.dot(ray);  // n . (t ray) + d = 0
  return Eigen::Vector3d(t * ray);
}

cv::Mat trimCostShadows(const cv::Mat& cost, const cv::Mat& has_range, std::uint8_t high_cost, int max_gap_px) {
  cv::Mat out = cost.clone();
  if (cost.type() != CV_8UC1) return out;
  const bool ranged = !has_range.empty() && has_range.type() == CV_8UC1 && has_range.size() == cost.size();
  enum class State { kBefore, kInGroup, kAfter };
  for (int c = 0; c < cost.cols; ++c) {
    State state = State::kBefore;
    int gap = 0;
    for (int r = cost.rows - 1; r >= 0; --r) {
      const std::uint8_t value = cost.at<std::uint8_t>(r, c);
      const bool high = value != kNoPrediction && value >= high_cost;
      switch (state) {
        case State::kBefore:
          if (high) state = State::kInGroup;
          break;
        case State::kInGroup:
          if (high) {
            gap = 0;
          } else if (++gap > max_gap_px) {
            state = State::kAfter;
          }
          break;
        case State::kAfter:
          // A pixel with its own point is placed where it is, so it casts no shadow.
          if (high && !(ranged && has_range.at<std::uint8_t>(r, c) != 0)) out.at<std::uint8_t>(r, c) = kNoPrediction;
          break;
      }
    }
  }
  return out;
}

cv::Mat rangeMask(const AppearanceFrame& frame, double max_point_range_m) {
  cv::Mat mask(frame.image_bgr.size(), CV_8UC1, cv::Scalar(0));
  const cv::Mat& pts = frame.points_camera;
  // max_point_range_m 0 (the default) admits no point: no need to scan the frame.
  if (!(max_point_range_m > 0.0) || pts.empty() || pts.type() != CV_32FC3 || pts.size() != mask.size()) return mask;
  const double max_sq = max_point_range_m * max_point_range_m;
  for (int r = 0; r < pts.rows; ++r) {
    const auto* p = pts.ptr<cv::Vec3f>(r);
    auto* m = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < pts.cols; ++c) m[c] = finite(p[c]) && p[c].dot(p[c]) <= max_sq ? 255 : 0;
  }
  return mask;
}

namespace {
double median(std::vector<double>& values) {
  auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// One column's group of high costs, bottom-up (rows first_row >= r >= last_row).
struct HighGroup {
  int first_row = 0, last_row = 0;
  double distance_m = -1.0;  // where the group stands (horizontal distance), < 0: unknown
};

// placePixels with the frame's rangeMask already made (rasteriseCosts needs it for the trimming too).
cv::Mat placeWithRangeMask(const AppearanceFrame& frame, const cv::Mat& cost, const cv::Mat& ranged,
                           const PlacementConfig& config) {
  cv::Mat placed(cost.size(), CV_32FC3, cv::Scalar(kNaN, kNaN, kNaN));
  if (cost.type() != CV_8UC1) return placed;
  const cv::Mat& pts = frame.points_camera;
  const bool has_points = ranged.size() == cost.size();
  const Eigen::Vector3d& up = frame.ground.normal;
  // Distance from the camera parallel to the ground plane.
  const auto horizontal = [&up](const Eigen::Vector3d& p) { return (p - up.dot(p) * up).norm(); };
  const auto point_of = [&pts](int r, int c) {
    const cv::Vec3f q = pts.at<cv::Vec3f>(r, c);
    return Eigen::Vector3d(q[0], q[1], q[2]);
  };
  // A pixel placed higher above the ground than the robot needs to pass is
  // overhead (a canopy over a track): nothing the robot meets, so no cell.
  const bool clip_overhead = frame.ground.valid && config.overhead_clearance_m > 0.0;
  const auto put = [&](int r, int c, const Eigen::Vector3d& p) {
    if (clip_overhead && frame.ground.heightOf(p) > config.overhead_clearance_m) return;
    placed.at<cv::Vec3f>(r, c) = cv::Vec3f(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  };
  // A foot farther than the group's own stereo points allow is not its foot
  // (PlacementConfig::max_foot_beyond_points_px): the allowance is the
  // points' range error for that many pixels of disparity, at least
  // max_face_spread_m (the spread of points on one face).
  const bool bound_feet = config.max_foot_beyond_points_px > 0.0 && pts.size() == cost.size() && pts.type() == CV_32FC3;
  const double focal_baseline = frame.camera.fx * frame.stereo_baseline_m;
  const auto footMargin = [&](double points_m) {
    const double range_error_m =
        focal_baseline > 0.0 ? points_m * points_m * config.max_foot_beyond_points_px / focal_baseline : 0.0;
    return std::max(config.max_face_spread_m, range_error_m);
  };
  std::vector<HighGroup> groups;
  std::vector<double> distances, far_distances;
  for (int c = 0; c < cost.cols; ++c) {
    // Pass 1, bottom-up as the trimming scans: the column's groups of high
    // costs (gaps of at most max_gap_px other pixels) and where each stands:
    // the median horizontal distance of the ranged high pixels in its rows
    // within face_window_px columns either side (an edge column alone may
    // hold only the ground's depths), else the ground intersection of its
    // lowest pixel that meets the ground (its foot).
    groups.clear();
    int gap = 0;
    bool in_group = false;
    for (int r = cost.rows - 1; r >= 0; --r) {
      const std::uint8_t k = cost.at<std::uint8_t>(r, c);
      const bool high = k != kNoPrediction && k >= config.high_cost;
      if (high) {
        if (!in_group) groups.push_back({r, r, -1.0});
        in_group = true;
        gap = 0;
        groups.back().last_row = r;
      } else if (in_group && ++gap > config.max_gap_px) {
        in_group = false;
      }
    }
    for (HighGroup& g : groups) {
      distances.clear();
      far_distances.clear();
      double foot_m = -1.0;
      for (int r = g.first_row; r >= g.last_row; --r) {
        for (int cc = std::max(0, c - config.face_window_px); cc <= std::min(cost.cols - 1, c + config.face_window_px); ++cc) {
          const std::uint8_t k = cost.at<std::uint8_t>(r, cc);
          if (k == kNoPrediction || k < config.high_cost) continue;
          if (has_points && ranged.at<std::uint8_t>(r, cc) != 0) {
            distances.push_back(horizontal(point_of(r, cc)));
            continue;
          }
          if (bound_feet && finite(pts.at<cv::Vec3f>(r, cc))) far_distances.push_back(horizontal(point_of(r, cc)));
          if (foot_m < 0.0 && cc == c) {
            if (auto p = intersectGround(frame.camera, frame.ground, c, r, config.min_depression_deg)) foot_m = horizontal(*p);
          }
        }
      }
      if (!distances.empty()) {
        g.distance_m = median(distances);
      } else {
        g.distance_m = foot_m;
        if (foot_m >= 0.0 && !far_distances.empty()) {
          const double points_m = median(far_distances);
          if (foot_m > points_m + footMargin(points_m)) g.distance_m = points_m;
        }
      }
    }
    // Pass 2: every predicted pixel's position.
    std::size_t next_group = 0;
    for (int r = cost.rows - 1; r >= 0; --r) {
      const std::uint8_t k = cost.at<std::uint8_t>(r, c);
      if (k == kNoPrediction) continue;
      while (next_group < groups.size() && groups[next_group].last_row > r) ++next_group;
      const bool high = k >= config.high_cost;
      // Rows just below a group: the verdict there is blurred (foot_margin_px).
      if (!high && next_group < groups.size() && groups[next_group].first_row < r &&
          r - groups[next_group].first_row <= config.foot_margin_px) {
        continue;
      }
      const HighGroup* group =
          high && next_group < groups.size() && groups[next_group].first_row >= r ? &groups[next_group] : nullptr;
      const bool has_point = has_points && ranged.at<std::uint8_t>(r, c) != 0;
      const bool upright = config.upright_obstacles && group != nullptr && group->distance_m >= 0.0;
      if (has_point) {
        const Eigen::Vector3d q = point_of(r, c);
        // A high pixel's point far from where its group stands is not on the
        // obstacle's face: stereo gives an obstacle's edge pixels the depth
        // of the ground beside or behind it, which would smear the obstacle
        // along the ray.
        if (!upright || std::abs(horizontal(q) - group->distance_m) <= config.max_face_spread_m) {
          put(r, c, q);
          continue;
        }
      }
      if (upright) {
        const Eigen::Vector3d ray = frame.camera.ray(c, r);
        const double h = horizontal(ray);
        if (h > 0.0) put(r, c, ray * (group->distance_m / h));
      } else if (auto p = intersectGround(frame.camera, frame.ground, c, r, config.min_depression_deg)) {
        put(r, c, *p);
      }
    }
  }
  return placed;
}

}  // namespace

cv::Mat placePixels(const AppearanceFrame& frame, const cv::Mat& cost, const PlacementConfig& config) {
  return placeWithRangeMask(frame, cost, rangeMask(frame, config.max_point_range_m), config);
}

Result<std::vector<CostCell>> rasteriseCosts(const AppearanceFrame& frame, const cv::Mat& cost,
                                             const PlacementConfig& config) {
  if (Status s = config.validate(); !s) return s.error();
  if (cost.type() != CV_8UC1 || cost.size() != frame.image_bgr.size()) {
    return makeError("rasteriseCosts: cost must be CV_8U of the frame's image size");
  }
  const cv::Mat ranged = rangeMask(frame, config.max_point_range_m);
  const cv::Mat trimmed = config.trim_shadows ? trimCostShadows(cost, ranged, config.high_cost, config.max_gap_px) : cost;
  const cv::Mat placed = placeWithRangeMask(frame, trimmed, ranged, config);

  struct Acc {
    double sum = 0.0;
    int max = 0;
    int count = 0;
  };
  std::unordered_map<grid::CellIndex, Acc, grid::CellIndexHash> cells;
  const Eigen::Vector3d camera_odom = frame.T_odom_camera.translation();
  const double max_range_sq = config.max_range_m * config.max_range_m;
  for (int r = 0; r < placed.rows; ++r) {
    const auto* p = placed.ptr<cv::Vec3f>(r);
    const auto* k = trimmed.ptr<std::uint8_t>(r);
    for (int c = 0; c < placed.cols; ++c) {
      if (!finite(p[c])) continue;
      const Eigen::Vector3d q = frame.T_odom_camera * Eigen::Vector3d(p[c][0], p[c][1], p[c][2]);
      const Eigen::Vector2d d = q.head<2>() - camera_odom.head<2>();
      if (!q.allFinite() || d.squaredNorm() > max_range_sq) continue;
      const auto add = [&](double x, double y) {
        Acc& a = cells[grid::cellOf(x, y, config.cell_size_m)];
        a.sum += k[c];
        a.max = std::max<int>(a.max, k[c]);
        ++a.count;
      };
      add(q.x(), q.y());
      const double dn = d.norm();
      if (k[c] < config.high_cost || config.obstacle_depth_m <= 0.0 || !(dn > 0.0)) continue;
      // Behind the face, in half-cell steps (no cell skipped on a diagonal),
      // within max_range_m; each cell once per pixel, so a mean is not skewed.
      const Eigen::Vector2d away = d / dn;
      const double step = config.cell_size_m / 2.0;
      grid::CellIndex last = grid::cellOf(q.x(), q.y(), config.cell_size_m);
      for (double s = step; s <= config.obstacle_depth_m + 1e-9 && (dn + s) * (dn + s) <= max_range_sq; s += step) {
        const double x = q.x() + s * away.x(), y = q.y() + s * away.y();
        const grid::CellIndex cell = grid::cellOf(x, y, config.cell_size_m);
        if (cell == last) continue;
        last = cell;
        add(x, y);
      }
    }
  }
  std::vector<CostCell> out;
  out.reserve(cells.size());
  for (const auto& [index, a] : cells) {
    const double value = config.aggregate == PlacementConfig::Aggregate::kMax ? a.max : std::round(a.sum / a.count);
    out.push_back({index, static_cast<std::uint8_t>(std::clamp(value, 1.0, 255.0)), a.count});
  }
  std::sort(out.begin(), out.end(), [](const CostCell& a, const CostCell& b) {
    return grid::rowMajorLess(a.index, b.index);
  });
  return out;
}

}  // namespace farsight::appearance
