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

// Places one frame's predicted pixels column by column (placePixels' steps).
class ColumnPlacer {
 public:
  ColumnPlacer(const AppearanceFrame& frame, const cv::Mat& cost, const cv::Mat& ranged, const PlacementConfig& config,
               cv::Mat& placed)
      : frame_(frame),
        cost_(cost),
        ranged_(ranged),
        config_(config),
        placed_(placed),
        pts_(frame.points_camera),
        has_points_(ranged.size() == cost.size()),
        // A pixel placed higher above the ground than the robot needs to pass is
        // overhead (a canopy over a track): nothing the robot meets, so no cell.
        clip_overhead_(frame.ground.valid && config.overhead_clearance_m > 0.0),
        bound_feet_(config.max_foot_beyond_points_px > 0.0 && pts_.size() == cost.size() && pts_.type() == CV_32FC3),
        focal_baseline_(frame.camera.fx * frame.stereo_baseline_m) {}

  void placeColumn(int c) {
    findHighGroups(c);
    for (HighGroup& g : groups_) locate(c, g);
    placePixelsOf(c);
  }

 private:
  // Distance from the camera parallel to the ground plane.
  double horizontal(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d& up = frame_.ground.normal;
    return (p - up.dot(p) * up).norm();
  }
  Eigen::Vector3d pointOf(int r, int c) const {
    const cv::Vec3f q = pts_.at<cv::Vec3f>(r, c);
    return Eigen::Vector3d(q[0], q[1], q[2]);
  }
  bool isHigh(std::uint8_t k) const { return k != kNoPrediction && k >= config_.high_cost; }
  void put(int r, int c, const Eigen::Vector3d& p) {
    if (clip_overhead_ && frame_.ground.heightOf(p) > config_.overhead_clearance_m) return;
    placed_.at<cv::Vec3f>(r, c) = cv::Vec3f(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  // A foot farther than the group's own stereo points allow is not its foot
  // (PlacementConfig::max_foot_beyond_points_px): the allowance is the
  // points' range error for that many pixels of disparity, at least
  // max_face_spread_m (the spread of points on one face).
  double footMargin(double points_m) const {
    const double range_error_m =
        focal_baseline_ > 0.0 ? points_m * points_m * config_.max_foot_beyond_points_px / focal_baseline_ : 0.0;
    return std::max(config_.max_face_spread_m, range_error_m);
  }

  // Pass 1a, bottom-up as the trimming scans: the column's groups of high
  // costs (gaps of at most max_gap_px other pixels).
  void findHighGroups(int c) {
    groups_.clear();
    int gap = 0;
    bool in_group = false;
    for (int r = cost_.rows - 1; r >= 0; --r) {
      if (isHigh(cost_.at<std::uint8_t>(r, c))) {
        if (!in_group) groups_.push_back({r, r, -1.0});
        in_group = true;
        gap = 0;
        groups_.back().last_row = r;
      } else if (in_group && ++gap > config_.max_gap_px) {
        in_group = false;
      }
    }
  }

  // Pass 1b: where a group stands: the median horizontal distance of the
  // ranged high pixels in its rows within face_window_px columns either side
  // (an edge column alone may hold only the ground's depths), else the
  // ground intersection of its lowest pixel that meets the ground (its foot),
  // unless that foot lies beyond what its unranged points allow.
  void locate(int c, HighGroup& g) {
    distances_.clear();
    far_distances_.clear();
    double foot_m = -1.0;
    for (int r = g.first_row; r >= g.last_row; --r) {
      for (int cc = std::max(0, c - config_.face_window_px); cc <= std::min(cost_.cols - 1, c + config_.face_window_px); ++cc) {
        if (!isHigh(cost_.at<std::uint8_t>(r, cc))) continue;
        if (has_points_ && ranged_.at<std::uint8_t>(r, cc) != 0) {
          distances_.push_back(horizontal(pointOf(r, cc)));
          continue;
        }
        if (bound_feet_ && finite(pts_.at<cv::Vec3f>(r, cc))) far_distances_.push_back(horizontal(pointOf(r, cc)));
        if (foot_m < 0.0 && cc == c) {
          if (auto p = intersectGround(frame_.camera, frame_.ground, c, r, config_.min_depression_deg)) foot_m = horizontal(*p);
        }
      }
    }
    if (!distances_.empty()) {
      g.distance_m = median(distances_);
      return;
    }
    g.distance_m = foot_m;
    if (foot_m >= 0.0 && !far_distances_.empty()) {
      const double points_m = median(far_distances_);
      if (foot_m > points_m + footMargin(points_m)) g.distance_m = points_m;
    }
  }

  // Pass 2: every predicted pixel's position.
  void placePixelsOf(int c) {
    std::size_t next_group = 0;
    for (int r = cost_.rows - 1; r >= 0; --r) {
      const std::uint8_t k = cost_.at<std::uint8_t>(r, c);
      if (k == kNoPrediction) continue;
      while (next_group < groups_.size() && groups_[next_group].last_row > r) ++next_group;
      const bool high = k >= config_.high_cost;
      // Rows just below a group: the verdict there is blurred (foot_margin_px).
      if (!high && next_group < groups_.size() && groups_[next_group].first_row < r &&
          r - groups_[next_group].first_row <= config_.foot_margin_px) {
        continue;
      }
      const HighGroup* group =
          high && next_group < groups_.size() && groups_[next_group].first_row >= r ? &groups_[next_group] : nullptr;
      placePixel(r, c, group);
    }
  }

  void placePixel(int r, int c, const HighGroup* group) {
    const bool has_point = has_points_ && ranged_.at<std::uint8_t>(r, c) != 0;
    const bool upright = config_.upright_obstacles && group != nullptr && group->distance_m >= 0.0;
    if (has_point) {
      const Eigen::Vector3d q = pointOf(r, c);
      // A high pixel's point far from where its group stands is not on the
      // obstacle's face: stereo gives an obstacle's edge pixels the depth
      // of the ground beside or behind it, which would smear the obstacle
      // along the ray.
      if (!upright || std::abs(horizontal(q) - group->distance_m) <= config_.max_face_spread_m) {
        put(r, c, q);
        return;
      }
    }
    if (upright) {
      const Eigen::Vector3d ray = frame_.camera.ray(c, r);
      const double h = horizontal(ray);
      if (h > 0.0) put(r, c, ray * (group->distance_m / h));
    } else if (auto p = intersectGround(frame_.camera, frame_.ground, c, r, config_.min_depression_deg)) {
      put(r, c, *p);
    }
  }

  const AppearanceFrame& frame_;
  const cv::Mat& cost_;
  const cv::Mat& ranged_;
  const PlacementConfig& config_;
  cv::Mat& placed_;
  const cv::Mat& pts_;
  const bool has_points_, clip_overhead_, bound_feet_;
  const double focal_baseline_;
  std::vector<HighGroup> groups_;
  std::vector<double> distances_, far_distances_;
};

// placePixels with the frame's rangeMask already made (rasteriseCosts needs it for the trimming too).
cv::Mat placeWithRangeMask(const AppearanceFrame& frame, const cv::Mat& cost, const cv::Mat& ranged,
                           const PlacementConfig& config) {
  cv::Mat placed(cost.size(), CV_32FC3, cv::Scalar(kNaN, kNaN, kNaN));
  if (cost.type() != CV_8UC1) return placed;
  ColumnPlacer placer(frame, cost, ranged, config, placed);
  for (int c = 0; c < cost.cols; ++c) placer.placeColumn(c);
  return placed;
}

}  // namespace

cv::Mat placePixels(const AppearanceFrame& frame, const cv::Mat& cost, const PlacementConfig& config) {
  return placeWithRangeMask(frame, cost, rangeMask(frame, config.max_point_range_m), config);
}

Result<std::vector<RasterCell>> rasteriseCosts(const AppearanceFrame& frame, const cv::Mat& cost,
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
  std::vector<RasterCell> out;
  out.reserve(cells.size());
  for (const auto& [index, a] : cells) {
    const double value = config.aggregate == PlacementConfig::Aggregate::kMax ? a.max : std::round(a.sum / a.count);
    out.push_back({index, static_cast<std::uint8_t>(std::clamp(value, 1.0, 255.0)), a.count});
  }
  std::sort(out.begin(), out.end(), [](const RasterCell& a, const RasterCell& b) {
    return grid::rowMajorLess(a.index, b.index);
  });
  return out;
}

}  // namespace farsight::appearance
