#pragma once
// Obstacle labels that stereo's range error cannot explain away. Stereo
// measures disparity d, and depth z = f b / d errs by about z^2 sigma_d / (f b):
// at the simulator heads' 320x240 (f b = 28.7 px m) the near range's far edge
// (12 m) is 2.4 px of disparity, so a quarter-pixel error moves a point by
// more than a metre along its ray. Measured on culdesac's first frame, more
// than half of the ground pixels at 4-16 m have a disparity more than 10 %
// off (median 0.8-0.9 of the true one); on open_field half of the height
// rule's obstacle labels on true ground are ground more than 2 m farther than
// stereo put it, at 10-12 m, where it lands more than 0.3 m above the plane.
// Those labels are rare (0.3 % of the labelled ground) but the pyramid
// learner's balanced ring buffers give the obstacle class half of every
// epoch, so they turn its far ground to "not traversable" (docs/decisions.md,
// "Obstacle labels must survive stereo's range error").
//
// The rule: a pixel whose own point is more than obstacle_height_m above the
// ground plane keeps its obstacle label (label_cost >= 128) only if the point
// stays that high at both ends of its depth interval, the depths of
// disparities d + sigma_d and d - sigma_d (the point moved along its ray).
// Near obstacles pass (their interval is short); so do tall ones and
// anything above the horizon (a rising ray only gets higher with range); a
// low far one and ground misplaced by its range error lose the label (no
// label, not "traversable"). A pixel whose point is not elevated keeps the
// label a cell gave it (the geometry's costs label every pixel of a cell:
// the ground at an obstacle's foot): its label rests on other points. A
// pixel without a point loses an obstacle label: nothing says where it is.
// Traversable labels pass unchanged.
//
// Applies only to points from stereo: frame.stereo_baseline_m > 0. Depth from
// a lidar or a depth file (baseline 0) has no such error and passes unchanged,
// as does a frame without a valid ground plane.
//
// CertainLabelsLearner gives the rule to a learner of classes (the N learners,
// by the factory, alone or in a combination): it learns from the frame with
// the uncertain obstacle labels cleared. H's learners do not get it: they
// learn the geometry's features per colour, not a class, and with the rule
// h alone lost on two of five held-out courses.

#include <memory>

#include "common/config/config_reader.hpp"
#include "common/core/result.hpp"
#include "services/appearance/core/appearance_learner.hpp"
#include "services/appearance/core/near_range_labeler.hpp"

namespace farsight::appearance {

struct LabelCertaintyConfig {
  // Disparity uncertainty [px] the label must survive; 0 disables the rule.
  // Measured on held-out simulator courses at 320x240 (docs/decisions.md): 0.5 to 4 px
  // all lower the N learners' mean far error, 2 px most; but with 2 px the
  // live system's h+n-rbf marked culdesac's walls late (3 and 9.7 m in two
  // of three sim-test runs, with the rule's first form); with 1 px
  // at 13.4-19.3 m in ten, as without the rule.
  double disparity_sigma_px = 1.0;
  double obstacle_height_m = HeightRule{}.obstacle_height_m;  // the height rule's obstacle threshold
  Status validate() const;         // names the bad field
  // Keys disparity_sigma_px, obstacle_height_m; out-of-range values are recorded in the reader.
  void read(const config::ConfigReader& section);
};

// Clears frame.label_cost's uncertain obstacle labels (see above); returns
// how many. Stateless; thread safe.
int dropUncertainObstacleLabels(AppearanceFrame& frame, const LabelCertaintyConfig& config);

// The wrapped learner, taught only by certain labels (RelabellingLearner).
class CertainLabelsLearner final : public RelabellingLearner {
 public:
  CertainLabelsLearner(std::unique_ptr<AppearanceLearner> learner, const LabelCertaintyConfig& config);

  const LabelCertaintyConfig& config() const { return config_; }

 private:
  void relabel(AppearanceFrame& frame) const override;
  LabelCertaintyConfig config_;
};

}  // namespace farsight::appearance
