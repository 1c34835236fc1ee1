#pragma once
// What the ground plane alone says of a pixel the camera sees above its
// horizon. A ray that rises against the ground plane meets, at any finite
// range, something higher above the ground than the camera itself (1.3 m on
// the simulator's robot, 2 m on ORFD's car), which is no traversable ground
// for any obstacle threshold below the camera's height; at infinite range it
// meets the sky, which is nothing the robot can drive on either. So in the
// per-pixel cost image every pixel above the horizon (by a margin, see
// HorizonPriorConfig) is "not traversable" (kAboveHorizonCost), whatever
// its colour says: H's histograms, taught by
// the near range's grass, call a sunlit canopy of the same green traversable
// (ORFD 20-45 m: 37 % of the obstacle pixels are above the horizon; figures
// in docs/results.md, why 1°: docs/decisions.md, "The horizon prior").
//
// The prior is for the image (the service's cost image, the evaluation's
// per-pixel scores, `farsight predict appearance`), not for the map: the
// placement (placement.hpp) takes the learner's own costs, since a pixel
// above the horizon never lies on the ground and the ground is what the map
// holds. Its one false alarm: ground rising ahead above the camera's height
// over the near range's plane (a hill), which the image calls not
// traversable.

#include <cstdint>

#include "common/config/config_reader.hpp"
#include "common/core/result.hpp"
#include "services/appearance/core/appearance_learner.hpp"

namespace farsight::appearance {

inline constexpr std::uint8_t kAboveHorizonCost = 255;

struct HorizonPriorConfig {
  bool enabled = true;
  // A ray counts only when it rises at least this far above the plane's
  // horizon [deg]. The near range's fitted plane is off by a degree or so
  // over far ground (its pitch error, the ground's gentle undulation): with
  // 0, tall_grass's 12-40 m ground just above the fitted horizon (1.9-3.7
  // deg below the true one for a 1.3 m camera) was called not traversable.
  // Why 1°: docs/decisions.md, "The horizon prior, at 1°, in the cost image only".
  double min_elevation_deg = 1.0;

  Status validate() const;  // names the bad field
  // Keys enabled, min_elevation_deg; out-of-range values are recorded in the reader.
  void read(const config::ConfigReader& section);
};

// Sets `cost` (CV_8U, the frame's size) to kAboveHorizonCost at every pixel
// whose ray rises at least config.min_elevation_deg above frame.ground's
// horizon; returns how many. A frame without a valid plane or camera, a
// cost of another size or type, or a disabled prior leaves it alone (0).
// Stateless; thread safe.
int markAboveHorizon(const AppearanceFrame& frame, cv::Mat& cost, const HorizonPriorConfig& config = {});

// A learner's prediction with the prior: a copy with markAboveHorizon
// applied, once the learner predicts anything. A prediction of nothing (not
// enough labels yet) stays nothing, so "no prediction" keeps meaning "not
// learned yet".
cv::Mat withHorizonPrior(const AppearanceFrame& frame, const cv::Mat& cost, const HorizonPriorConfig& config = {});

}  // namespace farsight::appearance
