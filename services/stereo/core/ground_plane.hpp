#pragma once
// Ground plane n . x + d = 0 in base_link from the stereo points, by one of
// the two methods of the papers behind DESIGN.md:
//  - kRansacWedge (H §II.A): RANSAC plane fit to the points lying between two
//    planes through the control point at +-15 deg from flat ground, refined
//    by least squares on the inliers.
//  - kHough (N §IV.B): Hough transform over (pitch, roll, height) for an
//    initial estimate, then least-squares refinement on the points within a
//    threshold of it.
// The estimator remembers the last valid plane and reports its age, so a
// consumer can keep using a recent plane through a bad frame.
// Not thread safe (holds the last plane and the RANSAC generator).

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"

namespace farsight::stereo {

// n . x + d = 0 with |n| = 1 and n.z() > 0 (pointing up); d [m].
struct Plane {
  Eigen::Vector3f normal_base = Eigen::Vector3f::UnitZ();
  float offset_m = 0.0f;

  float signedDistance(const Eigen::Vector3f& p_base) const { return normal_base.dot(p_base) + offset_m; }
  // Angle between the normal and base_link +z [rad].
  float tiltRad() const;
};

enum class GroundPlaneMethod { kRansacWedge, kHough };

struct GroundPlaneConfig {
  GroundPlaneMethod method = GroundPlaneMethod::kRansacWedge;
  // Points farther than this from the control point are ignored [m].
  double max_range_m = 12.0;
  // Points are subsampled deterministically to at most this many.
  int max_points = 20000;
  // Validity: at least this many inliers and this share of the (subsampled)
  // in-range points, and a normal within max_tilt_deg of vertical.
  int min_inliers = 200;
  double min_inlier_ratio = 0.15;
  double max_tilt_deg = 20.0;
  double inlier_threshold_m = 0.05;  // |distance| for inliers of the final plane

  struct Wedge {  // H §II.A
    Eigen::Vector3f control_point_base = Eigen::Vector3f::Zero();  // centre of the front wheels on the ground
    double half_angle_deg = 15.0;
    int iterations = 200;
    // Candidates are scored on an even subsample of the wedge points of at
    // most this size (the least-squares refinement uses them all).
    int max_score_points = 3000;
    std::uint32_t seed = 42;  // RANSAC generator, reseeded every frame
  } wedge;
  struct Hough {  // N §IV.B
    double max_angle_deg = 15.0;  // pitch and roll searched in [-max, max]
    double angle_step_deg = 1.0;
    double min_height_m = -2.0;   // height of the plane at the control point (x = y = 0)
    double max_height_m = 2.0;
    double height_step_m = 0.04;
    int refine_iterations = 3;
    int max_vote_points = 2000;  // voting cost is (angles^2) per point; refinement uses all points
  } hough;

  Status validate() const;
};

struct GroundPlaneResult {
  Plane plane;               // this frame's fit (meaningful when valid)
  bool valid = false;        // enough ground points and a plausible tilt
  int inlier_count = 0;
  double inlier_ratio = 0.0;  // inliers / in-range points considered
  int points_used = 0;
  // The last valid plane (this one when valid) and how old it is.
  std::optional<Plane> last_good_plane;
  double last_good_age_s = 0.0;
  int last_good_age_frames = 0;
};

// The plane a frame's consumers get: this frame's fit when valid, else the
// last good one carried forward (its age in last_good_age_s), else none
// (what farsight-stereo publishes as the head's ground plane).
inline std::optional<Plane> currentPlane(const GroundPlaneResult& result) {
  if (result.valid) return result.plane;
  return result.last_good_plane;
}

class GroundPlaneEstimator {
 public:
  virtual ~GroundPlaneEstimator() = default;

  // Builds the estimator the config's method names; errors name the field.
  static Result<std::unique_ptr<GroundPlaneEstimator>> create(const GroundPlaneConfig& config);

  // Fits the plane to points_base [m] seen at stamp_s [s] and updates the
  // last good plane. Never fails: too few points give valid = false.
  GroundPlaneResult estimate(const std::vector<Eigen::Vector3f>& points_base, double stamp_s);

  void reset();
  const GroundPlaneConfig& config() const { return config_; }

 protected:
  explicit GroundPlaneEstimator(const GroundPlaneConfig& config) : config_(config) {}
  // Initial plane from the method; nullopt when it finds none.
  virtual std::optional<Plane> fit(const std::vector<Eigen::Vector3f>& points_base) = 0;

  GroundPlaneConfig config_;

 private:
  std::optional<Plane> last_good_;
  double last_good_stamp_s_ = 0.0;
  int frames_since_good_ = 0;
};

// Total-least-squares plane through `points` (normal pointing up); nullopt
// for fewer than 3 points or a degenerate set.
std::optional<Plane> fitPlaneLeastSquares(const std::vector<Eigen::Vector3f>& points);

}  // namespace farsight::stereo
