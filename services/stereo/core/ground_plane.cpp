#include "services/stereo/core/ground_plane.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>

namespace farsight::stereo {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

std::optional<Plane> planeThrough(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  Eigen::Vector3f n = (b - a).cross(c - a);
  const float norm = n.norm();
  if (norm < 1e-9f) return std::nullopt;
  n /= norm;
  if (n.z() < 0.0f) n = -n;
  return Plane{n, -n.dot(a)};
}

std::vector<Eigen::Vector3f> inliersOf(const Plane& plane, const std::vector<Eigen::Vector3f>& points,
                                       float threshold_m) {
  std::vector<Eigen::Vector3f> inliers;
  inliers.reserve(points.size());
  for (const auto& p : points) {
    if (std::abs(plane.signedDistance(p)) <= threshold_m) inliers.push_back(p);
  }
  return inliers;
}

// H §II.A: RANSAC restricted to the wedge between the planes through the
// control point at +-half_angle from flat ground.
class RansacWedgeEstimator final : public GroundPlaneEstimator {
 public:
  explicit RansacWedgeEstimator(const GroundPlaneConfig& config)
      : GroundPlaneEstimator(config), rng_(config.wedge.seed) {}

 protected:
  std::optional<Plane> fit(const std::vector<Eigen::Vector3f>& points_base) override {
    const auto& w = config_.wedge;
    const auto tan_half = static_cast<float>(std::tan(w.half_angle_deg * kDegToRad));
    std::vector<Eigen::Vector3f> wedge;
    wedge.reserve(points_base.size());
    for (const auto& p : points_base) {
      const Eigen::Vector3f rel = p - w.control_point_base;
      // Ahead of the control point and between the two tilted planes.
      if (rel.x() > 0.0f && std::abs(rel.z()) <= tan_half * rel.x()) wedge.push_back(p);
    }
    if (wedge.size() < 3) return std::nullopt;
    const auto threshold = static_cast<float>(config_.inlier_threshold_m);
    const auto cos_max_tilt = static_cast<float>(std::cos(config_.max_tilt_deg * kDegToRad));
    // Reseeded per frame: a frame's plane depends on its points only, not on
    // how many frames came before (replays and tests reproduce it exactly).
    rng_.seed(w.seed);
    std::uniform_int_distribution<std::size_t> pick(0, wedge.size() - 1);
    // MSAC scoring (Torr & Zisserman): each point costs its squared distance,
    // truncated at the threshold. Unlike counting inliers it prefers the
    // candidate that fits the ground best among those that reach as many
    // points, which keeps the plane from tilting to graze obstacle bases.
    const float threshold_sq = threshold * threshold;
    const std::size_t score_stride =
        wedge.size() / static_cast<std::size_t>(std::max(1, w.max_score_points)) + 1;
    std::optional<Plane> best;
    double best_cost = std::numeric_limits<double>::infinity();
    for (int it = 0; it < w.iterations; ++it) {
      auto candidate = planeThrough(wedge[pick(rng_)], wedge[pick(rng_)], wedge[pick(rng_)]);
      if (!candidate || candidate->normal_base.z() < cos_max_tilt) continue;
      double cost = 0.0;
      for (std::size_t i = 0; i < wedge.size(); i += score_stride) {
        const float d = candidate->signedDistance(wedge[i]);
        cost += std::min(d * d, threshold_sq);
      }
      if (cost < best_cost) {
        best_cost = cost;
        best = candidate;
      }
    }
    return best;
  }

 private:
  std::mt19937 rng_;
};

// N §IV.B: Hough votes over (pitch, roll, height at the origin), z = h + x tan(pitch) + y tan(roll)
// style parametrisation; the peak is the initial estimate.
class HoughEstimator final : public GroundPlaneEstimator {
 public:
  explicit HoughEstimator(const GroundPlaneConfig& config) : GroundPlaneEstimator(config) {
    const auto& h = config_.hough;
    const int n_angles = 2 * static_cast<int>(std::lround(h.max_angle_deg / h.angle_step_deg)) + 1;
    for (int i = 0; i < n_angles; ++i) {
      slopes_.push_back(static_cast<float>(std::tan((-h.max_angle_deg + i * h.angle_step_deg) * kDegToRad)));
    }
    n_heights_ = static_cast<int>(std::ceil((h.max_height_m - h.min_height_m) / h.height_step_m)) + 1;
    votes_.assign(slopes_.size() * slopes_.size() * static_cast<std::size_t>(n_heights_), 0);
  }

 protected:
  std::optional<Plane> fit(const std::vector<Eigen::Vector3f>& points_base) override {
    const auto& h = config_.hough;
    std::fill(votes_.begin(), votes_.end(), 0);
    const auto n_slopes = static_cast<int>(slopes_.size());
    const auto inv_step = static_cast<float>(1.0 / h.height_step_m);
    const auto h_min = static_cast<float>(h.min_height_m);
    // Each point votes for the height it implies under every (slope_x, slope_y)
    // and, to soften the binning, also for the neighbouring height bin.
    const std::size_t stride = std::max<std::size_t>(
        1, points_base.size() / static_cast<std::size_t>(std::max(1, h.max_vote_points)) + 1);
    for (std::size_t i = 0; i < points_base.size(); i += stride) {
      const Eigen::Vector3f& p = points_base[i];
      for (int ix = 0; ix < n_slopes; ++ix) {
        const float zx = p.z() - slopes_[static_cast<std::size_t>(ix)] * p.x();
        for (int iy = 0; iy < n_slopes; ++iy) {
          const float height = zx - slopes_[static_cast<std::size_t>(iy)] * p.y();
          const float bin_f = (height - h_min) * inv_step;
          const int bin = static_cast<int>(std::floor(bin_f + 0.5f));
          if (bin < 0 || bin >= n_heights_) continue;
          ++votes_[(static_cast<std::size_t>(ix) * static_cast<std::size_t>(n_slopes) + static_cast<std::size_t>(iy)) *
                       static_cast<std::size_t>(n_heights_) +
                   static_cast<std::size_t>(bin)];
        }
      }
    }
    const auto peak = std::max_element(votes_.begin(), votes_.end());
    if (peak == votes_.end() || *peak < 3) return std::nullopt;
    const auto index = static_cast<std::size_t>(peak - votes_.begin());
    const auto bin = static_cast<int>(index % static_cast<std::size_t>(n_heights_));
    const auto iy = static_cast<int>((index / static_cast<std::size_t>(n_heights_)) % slopes_.size());
    const auto ix = static_cast<int>(index / (static_cast<std::size_t>(n_heights_) * slopes_.size()));
    const float sx = slopes_[static_cast<std::size_t>(ix)];
    const float sy = slopes_[static_cast<std::size_t>(iy)];
    const float height = h_min + static_cast<float>(bin) * static_cast<float>(h.height_step_m);
    // z = height + sx x + sy y  <=>  (-sx, -sy, 1) . p - height = 0
    Eigen::Vector3f n(-sx, -sy, 1.0f);
    const float norm = n.norm();
    Plane plane{n / norm, -height / norm};
    // Least-squares refinement on points near the estimate, with a threshold
    // shrinking from the Hough bin size to the inlier threshold.
    const float coarse = std::max(static_cast<float>(2.0 * h.height_step_m), static_cast<float>(config_.inlier_threshold_m));
    for (int it = 0; it < h.refine_iterations; ++it) {
      const float t = h.refine_iterations > 1
                          ? coarse + (static_cast<float>(config_.inlier_threshold_m) - coarse) * static_cast<float>(it) /
                                         static_cast<float>(h.refine_iterations - 1)
                          : static_cast<float>(config_.inlier_threshold_m);
      auto refined = fitPlaneLeastSquares(inliersOf(plane, points_base, t));
      if (!refined) break;
      plane = *refined;
    }
    return plane;
  }

 private:
  std::vector<float> slopes_;
  int n_heights_ = 0;
  std::vector<int> votes_;
};

}  // namespace

float Plane::tiltRad() const { return std::acos(std::clamp(normal_base.z(), -1.0f, 1.0f)); }

Status GroundPlaneConfig::validate() const {
  if (!(max_range_m > 0.0)) return makeError("ground_plane.max_range_m: must be > 0");
  if (max_points < 10) return makeError("ground_plane.max_points: must be >= 10");
  if (min_inliers < 3) return makeError("ground_plane.min_inliers: must be >= 3");
  if (!(min_inlier_ratio >= 0.0 && min_inlier_ratio <= 1.0)) return makeError("ground_plane.min_inlier_ratio: must be in [0, 1]");
  if (!(max_tilt_deg > 0.0 && max_tilt_deg < 90.0)) return makeError("ground_plane.max_tilt_deg: must be in (0, 90)");
  if (!(inlier_threshold_m > 0.0)) return makeError("ground_plane.inlier_threshold_m: must be > 0");
  if (!wedge.control_point_base.allFinite()) return makeError("ground_plane.wedge.control_point: must be finite");
  if (!(wedge.half_angle_deg > 0.0 && wedge.half_angle_deg < 90.0)) {
    return makeError("ground_plane.wedge.half_angle_deg: must be in (0, 90)");
  }
  if (wedge.iterations < 1) return makeError("ground_plane.wedge.iterations: must be >= 1");
  if (wedge.max_score_points < 3) return makeError("ground_plane.wedge.max_score_points: must be >= 3");
  if (!(hough.max_angle_deg > 0.0 && hough.max_angle_deg < 60.0)) {
    return makeError("ground_plane.hough.max_angle_deg: must be in (0, 60)");
  }
  if (!(hough.angle_step_deg > 0.0) || hough.angle_step_deg > hough.max_angle_deg) {
    return makeError("ground_plane.hough.angle_step_deg: must be in (0, max_angle_deg]");
  }
  if (!(hough.max_height_m > hough.min_height_m)) return makeError("ground_plane.hough.max_height_m: must exceed min_height_m");
  if (!(hough.height_step_m > 0.0)) return makeError("ground_plane.hough.height_step_m: must be > 0");
  if ((hough.max_height_m - hough.min_height_m) / hough.height_step_m > 10000.0) {
    return makeError("ground_plane.hough.height_step_m: too many height bins");
  }
  if (hough.max_vote_points < 10) return makeError("ground_plane.hough.max_vote_points: must be >= 10");
  if (hough.refine_iterations < 1) return makeError("ground_plane.hough.refine_iterations: must be >= 1");
  return okStatus();
}

Result<std::unique_ptr<GroundPlaneEstimator>> GroundPlaneEstimator::create(const GroundPlaneConfig& config) {
  if (auto st = config.validate(); !st) return st.error();
  std::unique_ptr<GroundPlaneEstimator> estimator;
  switch (config.method) {
    case GroundPlaneMethod::kRansacWedge:
      estimator = std::make_unique<RansacWedgeEstimator>(config);
      break;
    case GroundPlaneMethod::kHough:
      estimator = std::make_unique<HoughEstimator>(config);
      break;
  }
  return estimator;
}

void GroundPlaneEstimator::reset() {
  last_good_.reset();
  frames_since_good_ = 0;
  last_good_stamp_s_ = 0.0;
}

GroundPlaneResult GroundPlaneEstimator::estimate(const std::vector<Eigen::Vector3f>& points_base, double stamp_s) {
  GroundPlaneResult result;
  // Range filter relative to the control point, then a deterministic stride
  // subsample so the cost is bounded whatever the image size.
  const Eigen::Vector3f cp = config_.wedge.control_point_base;
  const auto max_range_sq = static_cast<float>(config_.max_range_m * config_.max_range_m);
  std::size_t in_range = 0;
  for (const auto& p : points_base) in_range += p.allFinite() && (p - cp).squaredNorm() <= max_range_sq;
  const std::size_t stride =
      std::max<std::size_t>(1, (in_range + static_cast<std::size_t>(config_.max_points) - 1) /
                                   static_cast<std::size_t>(config_.max_points));
  std::vector<Eigen::Vector3f> points;
  points.reserve(in_range / stride + 1);
  std::size_t k = 0;
  for (const auto& p : points_base) {
    if (!p.allFinite() || (p - cp).squaredNorm() > max_range_sq) continue;
    if (k++ % stride == 0) points.push_back(p);
  }
  result.points_used = static_cast<int>(points.size());

  if (points.size() >= 3) {
    if (auto initial = fit(points)) {
      // Final least-squares refinement on the inliers of the initial plane
      // (H: robust fit; N: "least-squares fit refinement").
      Plane plane = *initial;
      const auto threshold = static_cast<float>(config_.inlier_threshold_m);
      for (int it = 0; it < 2; ++it) {
        auto refined = fitPlaneLeastSquares(inliersOf(plane, points, threshold));
        if (!refined) break;
        plane = *refined;
      }
      std::size_t count = 0;
      for (const auto& p : points) count += std::abs(plane.signedDistance(p)) <= threshold;
      result.plane = plane;
      result.inlier_count = static_cast<int>(count);
      result.inlier_ratio = static_cast<double>(count) / static_cast<double>(points.size());
      result.valid = result.inlier_count >= config_.min_inliers && result.inlier_ratio >= config_.min_inlier_ratio &&
                     plane.tiltRad() <= config_.max_tilt_deg * kDegToRad;
    }
  }

  if (result.valid) {
    last_good_ = result.plane;
    last_good_stamp_s_ = stamp_s;
    frames_since_good_ = 0;
  } else if (last_good_) {
    ++frames_since_good_;
  }
  result.last_good_plane = last_good_;
  result.last_good_age_s = last_good_ ? stamp_s - last_good_stamp_s_ : 0.0;
  result.last_good_age_frames = frames_since_good_;
  return result;
}

std::optional<Plane> fitPlaneLeastSquares(const std::vector<Eigen::Vector3f>& points) {
  if (points.size() < 3) return std::nullopt;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p.cast<double>();
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d q = p.cast<double>() - centroid;
    cov += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  if (solver.info() != Eigen::Success) return std::nullopt;
  const Eigen::Vector3d ev = solver.eigenvalues();
  if (ev(1) <= 1e-12) return std::nullopt;  // points on a line: no unique plane
  Eigen::Vector3d n = solver.eigenvectors().col(0);  // smallest eigenvalue
  if (n.z() < 0.0) n = -n;
  return Plane{n.cast<float>(), static_cast<float>(-n.dot(centroid))};
}

}  // namespace farsight::stereo
