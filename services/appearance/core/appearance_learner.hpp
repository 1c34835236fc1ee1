#pragma once
// The one interface behind which FarSight's near-to-far appearance learners
// live (issue #7, DESIGN.md "farsight-appearance"):
//   H  - colour-predicted geometry histograms (Happold et al. §II.B)
//   J  - Lf3D K-means clustering and the two-class MoG discriminant
//   N  - distance-normalised pyramid + spatial label propagation (Hadsell et al.)
// A learner sees a stream of frames in time order. learn() takes the
// near-range supervision of one frame; predict() returns a cost for every
// pixel it can judge, near or far. Both are called once per frame, learn()
// first. Learners are deterministic (seeded) and not thread safe.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "common/core/result.hpp"

namespace farsight::appearance {

// Pinhole model of an undistorted (rectified) image [px].
struct PinholeCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  // The optical-frame ray through pixel (u, v), scaled to depth z = 1.
  Eigen::Vector3d ray(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }
};

// Ground plane in the camera optical frame (x right, y down, z forward):
// n . X + d is a point's height above the ground [m], n the unit normal
// pointing up (so n.y() < 0 for a level camera).
struct CameraGroundPlane {
  Eigen::Vector3d normal = -Eigen::Vector3d::UnitY();
  double offset_m = 0.0;
  bool valid = false;
  double heightOf(const Eigen::Vector3d& p_camera) const { return normal.dot(p_camera) + offset_m; }
  // sin of the angle by which a ray from the camera rises above the plane's
  // horizon: > 0 above it, < 0 below (where the ray meets the ground).
  double sinElevation(const Eigen::Vector3d& ray) const { return normal.dot(ray) / ray.norm(); }
};

// Per-pixel supervision and geometry of one frame. Every Mat is height x
// width of `image`; empty Mats mean "not available this frame".
struct AppearanceFrame {
  double stamp_s = 0.0;
  cv::Mat image_bgr;                 // CV_8UC3
  PinholeCamera camera;
  CameraGroundPlane ground;          // may be invalid (no plane yet)
  Eigen::Isometry3d T_odom_camera = Eigen::Isometry3d::Identity();  // camera pose in odom
  // Baseline [m] of the stereo pair points_camera was triangulated from; 0
  // when the depth is not from stereo (a lidar, a depth file). Sizes the
  // range error that LabelCertaintyConfig allows for.
  double stereo_baseline_m = 0.0;

  // 3-D position of each pixel in the camera frame [m] where range is known
  // (stereo or depth), NaN elsewhere. CV_32FC3.
  cv::Mat points_camera;
  // Near-range supervision per pixel, CV_8U: 0 = no label, else the cost on
  // H's scale (1-255; >= 128 means not traversable) that geometry gave the
  // pixel's cell. Only pixels inside the near range carry labels.
  cv::Mat label_cost;
  // The 8 H geometric features of each labelled pixel's cell (CV_32FC(8),
  // order as in Cell_.features), NaN where none. Used by the H learner.
  cv::Mat cell_features;
};

// Output of predict(): CV_8U cost per pixel, 0 = no prediction, 1-255 = cost
// on H's scale, >= 128 not traversable.
inline constexpr std::uint8_t kNoPrediction = 0;
inline constexpr std::uint8_t kTraversableBelow = 128;

class AppearanceLearner {
 public:
  virtual ~AppearanceLearner() = default;
  // Short stable name used in config and reports ("h", "j-kmeans", "j-mog", "n-rbf", "n-cnn").
  virtual std::string_view name() const = 0;
  // Updates the model from the frame's labelled pixels. A frame without
  // labels, without a ground plane, or of one colour is a no-op, not an error.
  virtual void learn(const AppearanceFrame& frame) = 0;
  // Per-pixel cost for the frame (see kNoPrediction). Before the learner has
  // seen enough labels it returns all kNoPrediction.
  virtual cv::Mat predict(const AppearanceFrame& frame) = 0;
  // Forget everything learned online (back to defaults).
  virtual void reset() = 0;
};

// A learner taught other labels than the frame carries: the wrapped learner
// learns from a copy of the frame whose label_cost relabel() has rewritten
// (the caller's frame, which other learners may learn from, keeps its own);
// name, predictions and reset are the wrapped learner's. The base of
// CertainLabelsLearner (label_certainty.hpp) and StereoLabelsLearner
// (near_range_labeler.hpp). Not thread safe (as the learners).
class RelabellingLearner : public AppearanceLearner {
 public:
  std::string_view name() const override { return learner_->name(); }
  void learn(const AppearanceFrame& frame) final {
    AppearanceFrame relabelled = frame;  // shares every Mat: relabel() must not edit label_cost in place
    relabel(relabelled);
    learner_->learn(relabelled);
  }
  cv::Mat predict(const AppearanceFrame& frame) override { return learner_->predict(frame); }
  void reset() override { learner_->reset(); }

 protected:
  explicit RelabellingLearner(std::unique_ptr<AppearanceLearner> learner) : learner_(std::move(learner)) {}
  // Sets frame.label_cost to the labels the wrapped learner is to learn.
  virtual void relabel(AppearanceFrame& frame) const = 0;

 private:
  std::unique_ptr<AppearanceLearner> learner_;
};

}  // namespace farsight::appearance
