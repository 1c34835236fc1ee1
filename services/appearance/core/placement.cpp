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
  p.readInRange("max_gap_px", max_gap_px, 0, 100);
  p.readChoice("aggregate", aggregate, {{"max", Aggregate::kMax}, {"mean", Aggregate::kMean}});
}

std::optional<Eigen::Vector3d> intersectGround(const PinholeCamera& camera, const CameraGroundPlane& ground, double u,
                                               double v, double min_depression_deg) {
  if (!ground.valid || !(ground.offset_m > 0.0) || !(camera.fx > 0.0) || !(camera.fy > 0.0)) return std::nullopt;
  const Eigen::Vector3d ray((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
  const double down = ground.normal.dot(ray);  // < 0: the ray descends towards the ground
  // sin(depression) = -n . ray / |ray|; at or above the horizon there is no intersection.
  if (!(-down > std::sin(min_depression_deg * kDegToRad) * ray.norm()) || !(down < 0.0)) return std::nullopt;
  const double t = -ground.offset_m / down;  // n . (t ray) + d = 0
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
  if (pts.empty() || pts.type() != CV_32FC3 || pts.size() != mask.size()) return mask;
  const double max_sq = max_point_range_m * max_point_range_m;
  for (int r = 0; r < pts.rows; ++r) {
    const auto* p = pts.ptr<cv::Vec3f>(r);
    auto* m = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < pts.cols; ++c) m[c] = finite(p[c]) && p[c].dot(p[c]) <= max_sq ? 255 : 0;
  }
  return mask;
}

namespace {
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
  for (int c = 0; c < cost.cols; ++c) {
    // Bottom-up, as the trimming scans: a group of high costs starts at its
    // foot and tolerates gaps of at most max_gap_px other pixels.
    double foot_distance = -1.0;  // >= 0 while inside a group whose foot was placed (plain double: gcc 12 misreads optional here)
    bool in_group = false;
    int gap = 0;
    for (int r = cost.rows - 1; r >= 0; --r) {
      const std::uint8_t k = cost.at<std::uint8_t>(r, c);
      const bool high = k != kNoPrediction && k >= config.high_cost;
      if (high) {
        gap = 0;
      } else if (in_group && ++gap > config.max_gap_px) {
        in_group = false;
        foot_distance = -1.0;
      }
      if (k == kNoPrediction) continue;
      if (has_points && ranged.at<std::uint8_t>(r, c) != 0) {
        const cv::Vec3f q = pts.at<cv::Vec3f>(r, c);
        placed.at<cv::Vec3f>(r, c) = q;
        if (high && foot_distance < 0.0) foot_distance = horizontal(Eigen::Vector3d(q[0], q[1], q[2]));
        in_group = in_group || high;
        continue;
      }
      std::optional<Eigen::Vector3d> p;
      if (high && config.upright_obstacles && foot_distance >= 0.0) {
        const Eigen::Vector3d ray((c - frame.camera.cx) / frame.camera.fx, (r - frame.camera.cy) / frame.camera.fy, 1.0);
        const double h = horizontal(ray);
        if (h > 0.0) p = ray * (foot_distance / h);
      } else {
        p = intersectGround(frame.camera, frame.ground, c, r, config.min_depression_deg);
        if (high && foot_distance < 0.0 && p) foot_distance = horizontal(*p);
        in_group = in_group || high;
      }
      if (p) placed.at<cv::Vec3f>(r, c) = cv::Vec3f(static_cast<float>(p->x()), static_cast<float>(p->y()), static_cast<float>(p->z()));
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
    return a.index.iy != b.index.iy ? a.index.iy < b.index.iy : a.index.ix < b.index.ix;
  });
  return out;
}

}  // namespace farsight::appearance
