#pragma once
// Ground plane of one frame fitted in the camera optical frame from its
// near-range points, for frames whose source gives no plane (a depth PNG
// without `ground_plane` in its calibration). RANSAC over point triples whose
// plane is within max_tilt_deg of the expected "up" (-y of the optical frame,
// i.e. a camera that is roughly level or pitched down), then total least
// squares on the inliers, repeated refine_iterations times (as the stereo
// core's fit, H §II.A / N §IV.B, but in the camera frame without a robot).
// Deterministic: the generator is reseeded from `seed` on every call.
// Stateless between calls; thread safe on distinct instances.

#include <cstdint>

#include <opencv2/core.hpp>

#include "common/core/result.hpp"
#include "services/appearance/core/appearance_learner.hpp"

namespace farsight::appearance {

struct GroundFitConfig {
  double min_depth_m = 0.5;   // points nearer than this are ignored
  double max_depth_m = 20.0;  // and farther (the near range)
  int max_points = 20000;     // uniform seeded subsample of the candidates
  int iterations = 300;
  double inlier_threshold_m = 0.08;  // |height| of inliers
  double max_tilt_deg = 35.0;        // normal vs the optical frame's -y
  int refine_iterations = 3;
  int min_inliers = 200;
  double min_inlier_ratio = 0.10;  // inliers / candidates
  std::uint32_t seed = 42;

  Status validate() const;  // names the bad field
};

struct GroundFit {
  CameraGroundPlane plane;  // valid = a plane passing every check
  int candidates = 0;       // points considered (after range and subsampling)
  int inliers = 0;
};

class GroundPlaneFitter {
 public:
  // Errors: an invalid config (named by field).
  static Result<GroundPlaneFitter> create(const GroundFitConfig& config);

  // points_camera: CV_32FC3 (NaN = none). Never fails: too few or
  // inconsistent points give plane.valid = false. The fitted plane has the
  // camera above it (offset_m > 0) and its normal pointing up.
  GroundFit fit(const cv::Mat& points_camera) const;

  // Sets frame.ground from fit(frame.points_camera) unless it is already
  // valid; returns whether the frame now has a valid plane.
  bool fitIfMissing(AppearanceFrame& frame) const;

  const GroundFitConfig& config() const { return config_; }

 private:
  explicit GroundPlaneFitter(const GroundFitConfig& config) : config_(config) {}
  GroundFitConfig config_;
};

}  // namespace farsight::appearance
