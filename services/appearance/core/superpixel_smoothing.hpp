#pragma once
// A learner's costs averaged over the image's superpixels. The learners judge
// a pixel by its own colour (H, J) or by the window around it (N): H's
// verdicts speckle wherever one colour bin holds both classes (a sunlit
// canopy beside the near range's grass), N's come in blocks of its windows
// that cross an object's outline (a tree line's blocks reaching into the
// grass before it). Superpixels (SLIC, Achanta et al. 2012: compact regions
// of one colour that follow the image's edges) are what an object's surface
// is made of at this scale, so one cost per superpixel, the mean of its
// pixels' costs, removes the speckle and puts the blocks' edges on the
// image's. Figures in docs/results.md, "Appearance (far field)".
//
// A pixel the learner does not predict takes its superpixel's mean when
// another pixel of it is predicted, and stays kNoPrediction when none is: a
// learner that predicts nothing yet still predicts nothing.

#include <memory>
#include <string_view>

#include <opencv2/core.hpp>

#include "common/config/config_reader.hpp"
#include "common/core/result.hpp"
#include "services/appearance/core/appearance_learner.hpp"

namespace farsight::appearance {

struct SuperpixelSmoothingConfig {
  // Off by default: the closed loop drives slower with it (docs/decisions.md,
  // "Superpixel smoothing is an option, off by default"), though the pixels' error is lower.
  bool enabled = false;
  // SLIC's region size as a share of the image width, so that one setting
  // means the same at 320x240 and at 1280x720 (0.03: 10 px at 320 wide).
  double size_fraction = 0.03;
  // SLIC's compactness ("ruler"): higher keeps regions square, lower lets
  // them follow colour.
  double ruler = 10.0;
  int iterations = 4;

  Status validate() const;  // names the bad field
  // Keys enabled, size_fraction, ruler, iterations; type errors are recorded in the reader.
  void read(const config::ConfigReader& section);
  // SLIC's region size [px] for an image this wide (at least 4).
  int regionSizePx(int image_width) const;
};

// `cost` (CV_8U, image_bgr's size) averaged over image_bgr's superpixels, as
// above; a cost of another size or type, an empty image, one a pixel high
// or wide, or a cost with no prediction comes back unchanged. Deterministic
// (SLIC seeds on a grid).
cv::Mat smoothOverSuperpixels(const cv::Mat& image_bgr, const cv::Mat& cost, const SuperpixelSmoothingConfig& config);

// A learner whose predictions are smoothOverSuperpixels of the wrapped
// learner's over the frame's image; learning and reset are the wrapped
// learner's. Built by makeAppearanceLearner for a section with
// `superpixels: {enabled: true}`. Not thread safe (as the learners).
class SuperpixelSmoothedLearner final : public AppearanceLearner {
 public:
  SuperpixelSmoothedLearner(std::unique_ptr<AppearanceLearner> learner, const SuperpixelSmoothingConfig& config);

  std::string_view name() const override { return learner_->name(); }
  void learn(const AppearanceFrame& frame) override { learner_->learn(frame); }
  cv::Mat predict(const AppearanceFrame& frame) override;
  void reset() override { learner_->reset(); }

  const AppearanceLearner& wrapped() const { return *learner_; }

 private:
  std::unique_ptr<AppearanceLearner> learner_;
  SuperpixelSmoothingConfig config_;
};

// The learner a SuperpixelSmoothedLearner wraps, else `learner` itself: for
// callers that ask what kind of learner they hold (an H learner, a
// combination).
const AppearanceLearner& unsmoothed(const AppearanceLearner& learner);

}  // namespace farsight::appearance
