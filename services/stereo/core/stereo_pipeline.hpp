#pragma once
// Dense disparity for one rectified stereo head: OpenCV semi-global block
// matching followed by switchable refinements (full left-right check,
// speckle removal, hole filling, median / image-guided weighted median).
//
// Conventions (shared/data/README.md): the left image is the reference,
// x_right = x_left - d. Output disparities are float pixels; a pixel without
// a disparity holds +inf (isValidDisparity() tests for it).

#include <limits>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "common/core/result.hpp"

namespace farsight::stereo {

inline constexpr float kInvalidDisparity = std::numeric_limits<float>::infinity();
inline bool isValidDisparity(float d_px) { return d_px < kInvalidDisparity && d_px == d_px; }

// Pinhole model of the rectified left camera plus the stereo geometry.
// depth_m = fx_px * baseline_m / (d_px + doffs_px).
struct StereoCalibration {
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
  double baseline_m = 0.0;
  double doffs_px = 0.0;     // cx_right - cx_left [px] (Middlebury "doffs"); 0 for parallel rigs
  int min_disparity_px = 0;  // search range [min, max]; SGBM gets a multiple of 16 covering it
  int max_disparity_px = 64;

  // Rejects NaN / non-positive focal lengths, baseline <= 0, empty ranges.
  Status validate() const;
};

enum class SgbmMode { kSgbm, kHh, kSgbm3Way, kHh4 };
enum class HoleFillMethod { kNone, kBackground, kDirectional, kWls };
enum class MedianMethod { kNone, kMedian, kWeighted, kSparseWeighted };

// Defaults are the measured accuracy/speed optimum on Middlebury (see
// tools/farsight/cmd_eval_stereo.cpp, `farsight eval stereo-middlebury`):
// grey 3-way SGBM with a 1x1 block on a left-padded pair (so the left border
// strip gets matched), half-occlusion + 8-direction hole fill, and an
// image-guided weighted median at filled pixels and disparity edges.
// Middlebury mean bad-2 (2003, nonocc) 1.67 % vs 9.89 % for plain SGBM.
struct StereoPipelineConfig {
  struct Sgbm {
    SgbmMode mode = SgbmMode::kSgbm3Way;
    // Pixel-wise matching cost (block 1, Birchfield-Tomasi as in the
    // original SGM) with mild smoothness penalties measured best: block 3
    // gave mean bad-2 2.12 %, block 1 with P1 10, P2 22 gives 1.67 %.
    int block_size = 1;             // odd, 1..11
    double p1_per_pixel = 10.0;     // P1 = p1_per_pixel * channels * block_size^2
    double p2_per_pixel = 22.0;     // P2 likewise; must exceed P1
    int uniqueness_ratio = 10;      // [%]
    int speckle_window_size = 100;  // [px]; 0 disables SGBM's own speckle filter
    int speckle_range = 2;          // [px] (OpenCV multiplies by 16 internally)
    int disp12_max_diff = 1;        // [px] SGBM's built-in cheap LR check, < 0 disables
    int pre_filter_cap = 63;
    // Colour matching sums the cost over channels; on Middlebury grey was
    // clearly better (mean bad-2 3.47 % vs 4.10 % in an otherwise equal run).
    bool use_colour = false;
    // Match the leftmost num_disparities columns too (OpenCV leaves them
    // empty) by padding the pair on the left; costs that much extra width.
    // On Middlebury: mean bad-2 2.70 % -> 2.22 %, cones 4.5 % -> 2.6 %
    // (before the fill rank went from 3 to 4).
    bool recover_left_border = true;
  } sgbm;
  // Full left-right consistency check with a second matcher on the flipped
  // pair (about twice the matching cost); stricter than disp12_max_diff.
  struct LrCheck {
    bool enabled = false;
    double max_diff_px = 1.0;
  } lr_check;
  // Extra speckle removal after the LR check (cv::filterSpeckles).
  struct Speckle {
    bool enabled = false;
    int max_size_px = 100;
    double max_diff_px = 2.0;
  } speckle;
  struct HoleFill {
    // kBackground: scanline, smaller of the two row neighbours.
    // kDirectional: rank-th smallest of the nearest valid values along 8 directions.
    // kWls: ximgproc DisparityWLSFilter guided by the left image (uses the full
    //       right disparity for confidence when lr_check is enabled).
    HoleFillMethod method = HoleFillMethod::kDirectional;
    int rank = 4;  // kDirectional, 0..7 (4 = upper median of 8)
    // kDirectional: a row hole between background L and foreground R no
    // wider than (R - L) + slack px is a half-occlusion and takes L; -1 off.
    int occlusion_slack_px = 4;
    double wls_lambda = 8000.0;
    double wls_sigma_color = 1.5;
  } hole_fill;
  struct Median {
    // kMedian: cv::medianBlur. kWeighted: ximgproc::weightedMedianFilter over
    // the whole image. kSparseWeighted: the same idea (own implementation)
    // only where it can change something; see the fields below.
    MedianMethod method = MedianMethod::kSparseWeighted;
    int radius_px = 4;          // kMedian: 1 or 2 (3x3, 5x5); weighted: window radius 1..20
    double sigma = 10.0;        // weighted: colour sigma of the exponential weight
    bool only_filled = false;   // kWeighted: change only pixels the hole fill wrote
    // kSparseWeighted: filter only filled pixels and pixels whose 3x3
    // disparity range exceeds edge_threshold_px, grown by dilate_px.
    double edge_threshold_px = 1.0;
    int dilate_px = 1;
    // kSparseWeighted: sample every n-th row/column of the window. 2 is about
    // 3x cheaper than 1 for mean bad-2 1.74 % vs 1.67 % on Middlebury, and
    // is what keeps the service within 1.5x of bare SGBM on simulator frames.
    int window_step_px = 2;
    double filled_weight = 1.0;  // kSparseWeighted: vote weight of hole-filled pixels, [0, 1]
  } median;

  // Presets (YAML `preset:`, read by readPipelineConfig in stereo_config.hpp). accurate: the weighted median samples every
  // row/column of its window (mean bad-2 1.67 % vs 1.74 %, about 3x the
  // median's cost). quality: ximgproc weighted median over every pixel
  // (radius 4, sigma 25): several times slower and, on Middlebury, no more
  // accurate than default.
  static StereoPipelineConfig accurate();
  static StereoPipelineConfig quality();

  // Error names the field, e.g. "sgbm.block_size: must be odd and in [1, 11]".
  Status validate() const;
};

// Per-stage wall time of the last compute() call [ms].
struct StereoStageTimings {
  double prepare_ms = 0.0;
  double sgbm_ms = 0.0;
  double lr_check_ms = 0.0;
  double speckle_ms = 0.0;
  double hole_fill_ms = 0.0;
  double median_ms = 0.0;
  double total_ms = 0.0;
};

struct DisparityImage {
  cv::Mat disparity_px;  // CV_32FC1, left reference, kInvalidDisparity where none
  // CV_8UC1, 255 where the matcher itself found a disparity that passed the
  // checks, 0 where the value comes from hole filling (or there is none).
  // Pass it to disparityToPointClouds to build clouds from measurements only.
  cv::Mat measured_mask;
  StereoStageTimings timings;
};

// Not thread safe: one instance per thread (it caches the OpenCV matchers).
class StereoPipeline {
 public:
  static Result<StereoPipeline> create(const StereoPipelineConfig& config);

  // left/right: rectified, equal size, CV_8UC1, CV_8UC3 or CV_8UC4 (alpha
  // dropped). Errors: empty or mismatched images, unsupported types, invalid
  // calibration, an image narrower than the disparity range.
  Result<DisparityImage> compute(const cv::Mat& left, const cv::Mat& right,
                                 const StereoCalibration& calibration);

  const StereoPipelineConfig& config() const { return config_; }

  StereoPipeline(StereoPipeline&&) noexcept;
  StereoPipeline& operator=(StereoPipeline&&) noexcept;
  ~StereoPipeline();

 private:
  struct Impl;
  explicit StereoPipeline(const StereoPipelineConfig& config);
  StereoPipelineConfig config_;
  std::unique_ptr<Impl> impl_;
};

// The reference matcher of shared/data/README.md: MODE_SGBM_3WAY, blockSize 5,
// P1 8*3*25, P2 32*3*25, uniqueness 10, speckle 100/2, disp12MaxDiff 1, no
// post-processing. Same input rules and output convention as the pipeline.
Result<cv::Mat> computePlainSgbm(const cv::Mat& left, const cv::Mat& right,
                                 const StereoCalibration& calibration);

// Number of SGBM disparity levels covering [min, max]: rounded up to 16.
int sgbmNumDisparities(const StereoCalibration& calibration);

}  // namespace farsight::stereo
