#pragma once
// Near-range supervision from depth alone: the stand-in for the geometry
// classifier's per-cell costs in the offline tools (`farsight predict/eval
// appearance`). In the live service the geometry classifier's costs replace it,
// unless a learner is given these labels itself (StereoLabelsLearner, below:
// N's supervision, stereo points against the ground plane).
//
// The rule, per pixel with a 3-D point at depth below near_range_m, on the
// point's height h above the frame's ground plane (the same rule the
// evaluation's depth-derived labels use, issue #7):
//   h >  obstacle_height_m (0.3 m)    -> kCostLethal (255): not traversable
//   |h| <= ground_tolerance_m (0.1 m) -> kCostLow (25):     traversable
//   otherwise (between, or below the ground by more than the tolerance)
//                                     -> 0: no label (ambiguous geometry)
// Pixels are labelled one by one (not per map cell) so that the ground at the
// foot of an obstacle keeps its own (traversable) label: the appearance
// learners associate a pixel's colour with its own geometry.
// Stateless; thread safe.

#include <cstdint>

#include <opencv2/core.hpp>

#include <memory>

#include "common/config/config_reader.hpp"
#include "common/core/result.hpp"
#include "services/appearance/core/appearance_learner.hpp"

namespace farsight::appearance {

enum class HeightClass : std::uint8_t { kNone = 0, kTraversable = 1, kObstacle = 2 };

struct HeightRule {
  double obstacle_height_m = 0.3;
  double ground_tolerance_m = 0.1;

  HeightClass classify(double height_m) const {
    if (!(height_m == height_m)) return HeightClass::kNone;  // NaN
    if (height_m > obstacle_height_m) return HeightClass::kObstacle;
    if (height_m >= -ground_tolerance_m && height_m <= ground_tolerance_m) return HeightClass::kTraversable;
    return HeightClass::kNone;
  }
  Status validate() const;  // 0 < ground_tolerance_m <= obstacle_height_m
};

// Per-pixel HeightClass (CV_8U holding the enum values) of every pixel with a
// point whose depth z is within [min_depth_m, max_depth_m); kNone elsewhere
// and everywhere when the plane is invalid or the points are missing/mistyped.
cv::Mat classifyHeights(const cv::Mat& points_camera, const CameraGroundPlane& ground, const HeightRule& rule,
                        double min_depth_m, double max_depth_m);

struct NearRangeLabelerConfig {
  double near_range_m = 12.0;  // depth [m] below which points act as stereo range
  HeightRule rule;
  Status validate() const;
  // Keys near_range_m, obstacle_height_m, ground_tolerance_m; out-of-range values are recorded in the reader.
  void read(const config::ConfigReader& section);
};

class NearRangeLabeler {
 public:
  // Errors: an invalid config (named by field).
  static Result<NearRangeLabeler> create(const NearRangeLabelerConfig& config);

  // label_cost for the frame (CV_8U, see AppearanceFrame::label_cost); all
  // zeros without a valid ground plane or points.
  cv::Mat label(const AppearanceFrame& frame) const;
  // frame.label_cost = label(frame); returns the number of labelled pixels.
  int apply(AppearanceFrame& frame) const;

  const NearRangeLabelerConfig& config() const { return config_; }

 private:
  explicit NearRangeLabeler(const NearRangeLabelerConfig& config) : config_(config) {}
  NearRangeLabelerConfig config_;
};

// The wrapped learner, taught by the height rule on the frame's own points
// (label(frame)) instead of the frame's label_cost (RelabellingLearner): N's
// supervision (N §III: stereo points against the fitted ground plane, out to
// the stereo range), where the live service's label_cost is the geometry
// classifier's cells, which end where its grid does (5.5 m by default).
// Built by the factory for every N learner unless its section says
// `supervision: cells` (learner_factory.cpp).
class StereoLabelsLearner final : public RelabellingLearner {
 public:
  StereoLabelsLearner(std::unique_ptr<AppearanceLearner> learner, NearRangeLabeler labeler);

  const NearRangeLabeler& labeler() const { return labeler_; }

 private:
  void relabel(AppearanceFrame& frame) const override { labeler_.apply(frame); }
  NearRangeLabeler labeler_;
};

}  // namespace farsight::appearance
