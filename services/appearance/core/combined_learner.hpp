#pragma once
// Several appearance learners judging one image together (issue #7: "the
// default learner (or combination)"). Every member learns from every frame;
// a pixel's cost combines the members that predict it:
//   min  - the lowest cost: a pixel is not traversable only when every
//          member that judges it says so. Each learner's false alarms come
//          from different causes (H's colour bins, N's windows and
//          propagated labels), so agreement removes most of them, and what
//          one member cannot judge the others still do;
//   mean - the rounded mean cost;
//   refine - the first member is the fine one (H: a verdict per pixel), the
//          others the coarse ones (N: a verdict per window), combined by
//          min. The coarse verdict stands, except that the fine member's
//          traversable verdict is kept within refine_radius_fraction of the
//          image width of a coarse traversable pixel that joins the ground
//          in front of the robot (connected in the image to some column's
//          lowest coarse prediction): a window straddling a boundary (grass
//          at a tree line's foot) is judged by its pixels there, while the
//          fine member's scattered low costs inside the coarse obstacles
//          (H's speckle in canopy) are not taken, nor those around a stray
//          coarse traversable island there (N's windows in ORFD's orchard
//          canopy). Where the coarse members are silent (a hole between N's
//          windows) the fine member's obstacle verdict stands, and its
//          traversable verdict only within the same radius of such a pixel
//          (on ORFD such holes lie in the orchard, whose leaves H takes for
//          the near range's grass).
// A pixel no member predicts stays kNoPrediction (under refine, so does one
// only the fine member judges, traversable, far from any coarse traversable
// pixel that joins the ground). Built by
// makeAppearanceLearner("h+n-rbf") (learner_factory.hpp). Not thread safe.

#include <memory>
#include <string>
#include <vector>

#include "services/appearance/core/appearance_learner.hpp"

namespace farsight::appearance {

class CombinedLearner final : public AppearanceLearner {
 public:
  enum class Rule { kMin, kMean, kRefine };
  static constexpr double kDefaultRefineRadiusFraction = 0.04;
  static constexpr bool isValidRefineRadiusFraction(double f) { return f > 0.0 && f <= 0.25; }
  // Two or more members; name is their names joined by '+'.
  // refine_radius_fraction (kRefine only) must lie in (0, 0.25].
  CombinedLearner(std::vector<std::unique_ptr<AppearanceLearner>> members, Rule rule,
                  double refine_radius_fraction = kDefaultRefineRadiusFraction);

  std::string_view name() const override { return name_; }
  void learn(const AppearanceFrame& frame) override;
  cv::Mat predict(const AppearanceFrame& frame) override;
  void reset() override;

  const std::vector<std::unique_ptr<AppearanceLearner>>& members() const { return members_; }
  Rule rule() const { return rule_; }
  double refineRadiusFraction() const { return refine_radius_fraction_; }

 private:
  std::vector<std::unique_ptr<AppearanceLearner>> members_;
  Rule rule_;
  double refine_radius_fraction_;
  std::string name_;
};

}  // namespace farsight::appearance
