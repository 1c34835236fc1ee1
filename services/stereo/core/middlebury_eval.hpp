#pragma once
// Loading and scoring of the Middlebury stereo scenes in shared/data
// (shared/data/README.md): 2003 scenes (tsukuba, venus, teddy, cones) scored
// over their `nonocc` masks, and 2014 teddyH scored over every pixel with a
// finite ground truth (no occlusion mask ships with it, so occluded pixels
// count too: a stricter figure than nonocc). Stateless; thread safe.

#include <ostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/core/result.hpp"
#include "services/stereo/core/stereo_pipeline.hpp"

namespace farsight::stereo {

struct MiddleburyScene {
  std::string name;        // "tsukuba", ..., "teddyH"
  cv::Mat left, right;     // CV_8UC3
  cv::Mat gt_disparity_px;  // CV_32FC1, kInvalidDisparity where unknown
  cv::Mat eval_mask;       // CV_8UC1, 255 = scored
  std::string mask_kind;   // "nonocc" or "gt_valid"
  StereoCalibration calibration;  // only the disparity range is meaningful
};

struct DisparityScores {
  double bad1_pct = 0.0;  // share of scored pixels with |d - gt| > 1 px or no d
  double bad2_pct = 0.0;
  double bad4_pct = 0.0;
  double avg_abs_err_px = 0.0;  // over scored pixels that have a disparity
  double density_pct = 0.0;     // scored pixels that have a disparity
  int scored_pixels = 0;
};

// Default folder: $FARSIGHT_DATA_DIR, else shared/data beside the checkout.
std::string defaultDataDir();

// Loads <dir>/<name>/ of a 2003 scene (imL, imR, groundtruth + info.txt
// scale and max disparity, nonocc mask).
Result<MiddleburyScene> loadMiddlebury2003Scene(const std::string& scene_dir, const std::string& name);

// Loads a 2014 scene (im0, im1, disp0GT.pfm). Disparity range: ndisp from
// calib.txt when present, else 128 for a half-size (<= 1000 px wide) scene
// and 256 for full size (MiddEval3's teddy ndisp 256 at full resolution).
Result<MiddleburyScene> loadMiddlebury2014Scene(const std::string& scene_dir, const std::string& name);

// Every scene of the evaluation set under data_dir: middlebury2003/{tsukuba,
// venus, teddy, cones} and middlebury2014/teddyH. Errors name the missing file.
Result<std::vector<MiddleburyScene>> loadMiddleburyScenes(const std::string& data_dir);

// Scores `disparity_px` (CV_32FC1, non-finite = none) against the scene.
Result<DisparityScores> scoreDisparity(const cv::Mat& disparity_px, const MiddleburyScene& scene);

// One scene's figures for the pipeline and for the reference plain SGBM.
struct SceneEvaluation {
  std::string scene;
  std::string mask_kind;
  DisparityScores pipeline;
  DisparityScores sgbm;
  double pipeline_ms = 0.0;
  double sgbm_ms = 0.0;
};

struct MiddleburyEvaluation {
  std::vector<SceneEvaluation> scenes;
  double mean_bad2_pct_pipeline = 0.0;  // over the four 2003 scenes
  double mean_bad2_pct_sgbm = 0.0;
  bool pipeline_better_everywhere = false;  // lower bad-2 than plain SGBM on every scene
};

// Runs the pipeline built from `config` and the plain SGBM on every scene.
Result<MiddleburyEvaluation> evaluateMiddlebury(const std::vector<MiddleburyScene>& scenes,
                                                const StereoPipelineConfig& config);

// key=value lines: one per scene and method, then the means.
void printEvaluation(const MiddleburyEvaluation& evaluation, std::ostream& out);

}  // namespace farsight::stereo
