#include "services/appearance/core/ground_fit.hpp"

#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>

namespace farsight::appearance {

namespace {

struct PlaneEq {
  Eigen::Vector3d n;
  double d = 0.0;
};

// Orients n up (n.y < 0 in the optical frame) and checks the tilt and that
// the camera (the origin) is above the plane.
std::optional<PlaneEq> orient(Eigen::Vector3d n, double d, double min_up_cos) {
  const double norm = n.norm();
  if (!(norm > 1e-12) || !std::isfinite(norm)) return std::nullopt;
  n /= norm;
  d /= norm;
  if (n.y() > 0.0) {
    n = -n;
    d = -d;
  }
  if (-n.y() < min_up_cos || !(d > 0.0)) return std::nullopt;
  return PlaneEq{n, d};
}

std::optional<PlaneEq> leastSquares(const std::vector<Eigen::Vector3d>& pts, const std::vector<int>& idx,
                                    double min_up_cos) {
  if (idx.size() < 3) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : idx) mean += pts[static_cast<std::size_t>(i)];
  mean /= static_cast<double>(idx.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : idx) {
    const Eigen::Vector3d q = pts[static_cast<std::size_t>(i)] - mean;
    cov += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  if (eig.info() != Eigen::Success) return std::nullopt;
  const Eigen::Vector3d n = eig.eigenvectors().col(0);  // smallest eigenvalue: the normal
  return orient(n, -n.dot(mean), min_up_cos);
}

}  // namespace

Status GroundFitConfig::validate() const {
  if (!(min_depth_m >= 0.0)) return makeError("ground_fit.min_depth_m: must be >= 0");
  if (!(max_depth_m > min_depth_m)) return makeError("ground_fit.max_depth_m: must be > min_depth_m");
  if (max_points < 3) return makeError("ground_fit.max_points: must be >= 3");
  if (iterations < 1) return makeError("ground_fit.iterations: must be >= 1");
  if (!(inlier_threshold_m > 0.0)) return makeError("ground_fit.inlier_threshold_m: must be > 0");
  if (!(max_tilt_deg > 0.0 && max_tilt_deg < 90.0)) return makeError("ground_fit.max_tilt_deg: must be within (0, 90)");
  if (refine_iterations < 0) return makeError("ground_fit.refine_iterations: must be >= 0");
  if (min_inliers < 3) return makeError("ground_fit.min_inliers: must be >= 3");
  if (!(min_inlier_ratio >= 0.0 && min_inlier_ratio <= 1.0)) {
    return makeError("ground_fit.min_inlier_ratio: must be within [0, 1]");
  }
  return okStatus();
}

Result<GroundPlaneFitter> GroundPlaneFitter::create(const GroundFitConfig& config) {
  if (Status s = config.validate(); !s) return s.error();
  return GroundPlaneFitter(config);
}

GroundFit GroundPlaneFitter::fit(const cv::Mat& points_camera) const {
  GroundFit out;
  if (points_camera.empty() || points_camera.type() != CV_32FC3) return out;

  std::vector<Eigen::Vector3d> pts;
  for (int r = 0; r < points_camera.rows; ++r) {
    const auto* row = points_camera.ptr<cv::Vec3f>(r);
    for (int c = 0; c < points_camera.cols; ++c) {
      const cv::Vec3f& p = row[c];
      if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) continue;
      if (p[2] < config_.min_depth_m || p[2] > config_.max_depth_m) continue;
      pts.emplace_back(p[0], p[1], p[2]);
    }
  }
  std::mt19937 rng(config_.seed);
  if (pts.size() > static_cast<std::size_t>(config_.max_points)) {
    // Partial Fisher-Yates: the first max_points entries become a uniform sample.
    for (std::size_t i = 0; i < static_cast<std::size_t>(config_.max_points); ++i) {
      std::uniform_int_distribution<std::size_t> pick(i, pts.size() - 1);
      std::swap(pts[i], pts[pick(rng)]);
    }
    pts.resize(static_cast<std::size_t>(config_.max_points));
  }
  out.candidates = static_cast<int>(pts.size());
  if (pts.size() < 3) return out;

  const double min_up_cos = std::cos(config_.max_tilt_deg * std::numbers::pi / 180.0);
  const double thr = config_.inlier_threshold_m;
  auto inliersOf = [&](const PlaneEq& p, std::vector<int>* idx) {
    int count = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (std::abs(p.n.dot(pts[i]) + p.d) < thr) {
        ++count;
        if (idx) idx->push_back(static_cast<int>(i));
      }
    }
    return count;
  };

  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  std::optional<PlaneEq> best;
  int best_count = 0;
  for (int it = 0; it < config_.iterations; ++it) {
    const std::size_t a = pick(rng), b = pick(rng), c = pick(rng);
    if (a == b || b == c || a == c) continue;
    const Eigen::Vector3d n = (pts[b] - pts[a]).cross(pts[c] - pts[a]);
    const auto plane = orient(n, -n.dot(pts[a]), min_up_cos);
    if (!plane) continue;
    const int count = inliersOf(*plane, nullptr);
    if (count > best_count) {
      best_count = count;
      best = plane;
    }
  }
  if (!best) return out;

  for (int it = 0; it < config_.refine_iterations; ++it) {
    std::vector<int> idx;
    inliersOf(*best, &idx);
    const auto refined = leastSquares(pts, idx, min_up_cos);
    if (!refined) break;
    best = refined;
  }
  out.inliers = inliersOf(*best, nullptr);
  out.plane.normal = best->n;
  out.plane.offset_m = best->d;
  out.plane.valid = out.inliers >= config_.min_inliers &&
                    out.inliers >= config_.min_inlier_ratio * static_cast<double>(out.candidates);
  return out;
}

bool GroundPlaneFitter::fitIfMissing(AppearanceFrame& frame) const {
  if (frame.ground.valid) return true;
  frame.ground = fit(frame.points_camera).plane;
  return frame.ground.valid;
}

}  // namespace farsight::appearance
