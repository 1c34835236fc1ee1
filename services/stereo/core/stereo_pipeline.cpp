#include "services/stereo/core/stereo_pipeline.hpp"

#include <algorithm>
#include <array>
#include <vector>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>

namespace farsight::stereo {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

bool finite(double v) { return std::isfinite(v); }

// OpenCV marks "no disparity" in CV_16S output as (minDisparity - 1) * 16.
constexpr std::int16_t kInvalid16 = std::numeric_limits<std::int16_t>::min();

int cvMode(SgbmMode mode) {
  switch (mode) {
    case SgbmMode::kSgbm: return cv::StereoSGBM::MODE_SGBM;
    case SgbmMode::kHh: return cv::StereoSGBM::MODE_HH;
    case SgbmMode::kSgbm3Way: return cv::StereoSGBM::MODE_SGBM_3WAY;
    case SgbmMode::kHh4: return cv::StereoSGBM::MODE_HH4;
  }
  return cv::StereoSGBM::MODE_SGBM;
}

// Checks the pair and converts it to the matcher's input (colour or grey) and
// a 3-channel guide for the edge-aware filters.
Status prepareImages(const cv::Mat& left, const cv::Mat& right, bool use_colour, cv::Mat& match_left,
                     cv::Mat& match_right, cv::Mat& guide_left, cv::Mat& guide_right) {
  if (left.empty() || right.empty()) return makeError("stereo input: empty image");
  if (left.size() != right.size()) {
    return makeError("stereo input: left " + std::to_string(left.cols) + "x" + std::to_string(left.rows) +
                     " and right " + std::to_string(right.cols) + "x" + std::to_string(right.rows) +
                     " differ in size");
  }
  if (left.type() != right.type()) return makeError("stereo input: left and right differ in pixel type");
  const int type = left.type();
  if (type != CV_8UC1 && type != CV_8UC3 && type != CV_8UC4) {
    return makeError("stereo input: unsupported pixel type " + cv::typeToString(type) +
                     " (want CV_8UC1, CV_8UC3 or CV_8UC4)");
  }
  auto toColour = [](const cv::Mat& in, cv::Mat& out) {
    if (in.channels() == 3) {
      out = in;
    } else if (in.channels() == 4) {
      cv::cvtColor(in, out, cv::COLOR_BGRA2BGR);
    } else {
      cv::cvtColor(in, out, cv::COLOR_GRAY2BGR);
    }
  };
  toColour(left, guide_left);
  toColour(right, guide_right);
  if (use_colour && left.channels() != 1) {
    match_left = guide_left;
    match_right = guide_right;
  } else if (left.channels() == 1) {
    match_left = left;
    match_right = right;
  } else {
    cv::cvtColor(guide_left, match_left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(guide_right, match_right, cv::COLOR_BGR2GRAY);
  }
  return okStatus();
}

// Hole filling along scanlines with the background (smaller) of the two
// nearest valid neighbours: holes left by the LR check are mostly occlusions,
// which belong to the farther surface.
void fillBackground(cv::Mat& disp16, std::int16_t invalid_below) {
  for (int y = 0; y < disp16.rows; ++y) {
    auto* row = disp16.ptr<std::int16_t>(y);
    int x = 0;
    const int width = disp16.cols;
    while (x < width) {
      if (row[x] >= invalid_below) {
        ++x;
        continue;
      }
      const int start = x;
      while (x < width && row[x] < invalid_below) ++x;
      const bool has_left = start > 0;
      const bool has_right = x < width;
      if (!has_left && !has_right) break;  // an empty row stays empty
      std::int16_t fill = 0;
      if (has_left && has_right) {
        fill = std::min(row[start - 1], row[x]);
      } else {
        fill = has_left ? row[start - 1] : row[x];
      }
      std::fill(row + start, row + x, fill);
    }
  }
}

// Hole filling from the nearest valid disparity along 8 image directions, in
// the spirit of Hirschmueller's SGM post-processing (PAMI 2008, §3.5). Row
// holes shaped like half-occlusions take the background neighbour; every
// other hole (a mismatch) takes the candidate of rank `rank` (0 = smallest)
// among the directions that reach a valid pixel. Rank 4 of 8, about the
// median, measured best on Middlebury once occlusions are handled apart.
void fillDirectional(cv::Mat& disp16, std::int16_t invalid_below, int rank, int occ_slack,
                     std::array<cv::Mat, 8>& nearest) {
  constexpr int kDirs = 8;
  static constexpr int kDx[kDirs] = {1, -1, 0, 0, 1, -1, 1, -1};
  static constexpr int kDy[kDirs] = {0, 0, 1, -1, 1, 1, -1, -1};
  const int rows = disp16.rows;
  const int cols = disp16.cols;
  // nearest[k](y, x): the last valid value met walking to (y, x) along direction k.
  for (int k = 0; k < kDirs; ++k) {
    nearest[k].create(rows, cols, CV_16S);
    const int dx = kDx[k];
    const int dy = kDy[k];
    const int y0 = dy >= 0 ? 0 : rows - 1;
    const int y_end = dy >= 0 ? rows : -1;
    const int y_step = dy >= 0 ? 1 : -1;
    const int x0 = dx >= 0 ? 0 : cols - 1;
    const int x_end = dx >= 0 ? cols : -1;
    const int x_step = dx >= 0 ? 1 : -1;
    for (int y = y0; y != y_end; y += y_step) {
      const auto* d = disp16.ptr<std::int16_t>(y);
      auto* n = nearest[k].ptr<std::int16_t>(y);
      const int py = y - dy;
      const std::int16_t* prev = (py >= 0 && py < rows) ? nearest[k].ptr<std::int16_t>(py) : nullptr;
      for (int x = x0; x != x_end; x += x_step) {
        if (d[x] >= invalid_below) {
          n[x] = d[x];
          continue;
        }
        const int px = x - dx;
        if (px < 0 || px >= cols) {
          n[x] = kInvalid16;
        } else if (dy == 0) {
          n[x] = n[px];
        } else {
          n[x] = prev != nullptr ? prev[px] : kInvalid16;
        }
      }
    }
  }
  std::array<std::int16_t, kDirs> candidates{};
  for (int y = 0; y < rows; ++y) {
    auto* d = disp16.ptr<std::int16_t>(y);
    if (occ_slack >= 0) {
      // Half-occlusions (first, before the 8-direction pass): in the left
      // view they sit just left of a nearer surface, a hole about R - L px
      // wide between background L and foreground R. They belong to the
      // background, so take L; other holes are mismatches.
      int x = 0;
      while (x < cols) {
        if (d[x] >= invalid_below) { ++x; continue; }
        const int start = x;
        while (x < cols && d[x] < invalid_below) ++x;
        if (start == 0 || x == cols) continue;
        const int left_v = d[start - 1];
        const int right_v = d[x];
        const int width = x - start;
        const int jump = (right_v - left_v) / 16;
        if (jump >= 1 && width <= jump + occ_slack) std::fill(d + start, d + x, static_cast<std::int16_t>(left_v));
      }
    }
    for (int x = 0; x < cols; ++x) {
      if (d[x] >= invalid_below) continue;
      int count = 0;
      for (int k = 0; k < kDirs; ++k) {
        const std::int16_t v = nearest[k].ptr<std::int16_t>(y)[x];
        if (v >= invalid_below) candidates[static_cast<size_t>(count++)] = v;
      }
      if (count == 0) continue;
      const auto nth = candidates.begin() + std::min(rank, count - 1);
      std::nth_element(candidates.begin(), nth, candidates.begin() + count);
      d[x] = *nth;
    }
  }
}

// Image-guided weighted median (the post-processing of Ma et al., "Constant
// time weighted median filtering for stereo matching", ICCV 2013), evaluated
// only at `where` pixels: hole-filled pixels and disparity edges are where
// the raw matcher is wrong (fattening, filled background); elsewhere the
// disparity is locally flat and a median would not change it. Disparities are
// histogrammed per integer pixel; the output keeps sub-pixel precision by
// averaging the samples of the median bin.
void sparseWeightedMedian(cv::Mat& disp16, const cv::Mat& guide, const cv::Mat& where, int radius, int step,
                          double sigma, int num_bins, int min_disparity, const cv::Mat& filled, float filled_weight,
                          cv::Mat& src, cv::Mat& bins) {
  std::array<float, 3 * 255 + 1> weight_lut{};
  for (std::size_t i = 0; i < weight_lut.size(); ++i) {
    weight_lut[i] = static_cast<float>(std::exp(-static_cast<double>(i) / (3.0 * sigma)));
  }
  disp16.copyTo(src);
  const int rows = disp16.rows;
  const int cols = disp16.cols;
  const int base16 = min_disparity * 16;
  // Bin of every pixel (-1 = no disparity), computed once instead of per window.
  bins.create(rows, cols, CV_16S);
  for (int y = 0; y < rows; ++y) {
    const auto* s_row = src.ptr<std::int16_t>(y);
    auto* b_row = bins.ptr<std::int16_t>(y);
    for (int x = 0; x < cols; ++x) {
      b_row[x] = s_row[x] < base16 ? std::int16_t{-1}
                                   : static_cast<std::int16_t>(std::min(num_bins - 1, (s_row[x] - base16) >> 4));
    }
  }
  std::vector<float> hist(static_cast<std::size_t>(num_bins), 0.0f);
  std::vector<float> sum16(static_cast<std::size_t>(num_bins), 0.0f);
  int bin_lo = num_bins;
  int bin_hi = -1;
  for (int y = 0; y < rows; ++y) {
    const auto* w_row = where.ptr<std::uint8_t>(y);
    const auto* g_row = guide.ptr<cv::Vec3b>(y);
    auto* out_row = disp16.ptr<std::int16_t>(y);
    for (int x = 0; x < cols; ++x) {
      if (w_row[x] == 0) continue;
      const cv::Vec3b c0 = g_row[x];
      float total = 0.0f;
      for (int yy = std::max(0, y - radius); yy <= std::min(rows - 1, y + radius); yy += step) {
        const auto* s_row = src.ptr<std::int16_t>(yy);
        const auto* b_row = bins.ptr<std::int16_t>(yy);
        const auto* gg = guide.ptr<cv::Vec3b>(yy);
        const auto* f_row = filled.ptr<std::uint8_t>(yy);
        for (int xx = std::max(0, x - radius); xx <= std::min(cols - 1, x + radius); xx += step) {
          const int bin = b_row[xx];
          if (bin < 0) continue;
          const cv::Vec3b c = gg[xx];
          const int diff = std::abs(c[0] - c0[0]) + std::abs(c[1] - c0[1]) + std::abs(c[2] - c0[2]);
          // Filled values are guesses: let measured neighbours outvote them.
          const float w = weight_lut[static_cast<std::size_t>(diff)] * (f_row[xx] != 0 ? filled_weight : 1.0f);
          hist[static_cast<std::size_t>(bin)] += w;
          sum16[static_cast<std::size_t>(bin)] += w * static_cast<float>(s_row[xx]);
          total += w;
          bin_lo = std::min(bin_lo, bin);
          bin_hi = std::max(bin_hi, bin);
        }
      }
      if (total > 0.0f) {
        float acc = 0.0f;
        for (int bin = bin_lo; bin <= bin_hi; ++bin) {
          const float h = hist[static_cast<std::size_t>(bin)];
          acc += h;
          if (h > 0.0f && acc >= 0.5f * total) {
            out_row[x] = static_cast<std::int16_t>(std::lround(sum16[static_cast<std::size_t>(bin)] / h));
            break;
          }
        }
        std::fill(hist.begin() + bin_lo, hist.begin() + bin_hi + 1, 0.0f);
        std::fill(sum16.begin() + bin_lo, sum16.begin() + bin_hi + 1, 0.0f);
      }
      bin_lo = num_bins;
      bin_hi = -1;
    }
  }
}

}  // namespace

// ---------------------------------------------------------------- validation

Status StereoCalibration::validate() const {
  if (!finite(fx_px) || fx_px <= 0.0) return makeError("calibration.fx: must be finite and > 0");
  if (!finite(fy_px) || fy_px <= 0.0) return makeError("calibration.fy: must be finite and > 0");
  if (!finite(cx_px)) return makeError("calibration.cx: must be finite");
  if (!finite(cy_px)) return makeError("calibration.cy: must be finite");
  if (!finite(baseline_m) || baseline_m <= 0.0) return makeError("calibration.baseline: must be finite and > 0 [m]");
  if (!finite(doffs_px)) return makeError("calibration.doffs: must be finite");
  if (max_disparity_px <= min_disparity_px) {
    return makeError("calibration.max_disparity: must exceed min_disparity");
  }
  if (max_disparity_px - min_disparity_px > 1024) {
    return makeError("calibration.max_disparity: range above 1024 px is not supported");
  }
  return okStatus();
}

StereoPipelineConfig StereoPipelineConfig::accurate() {
  StereoPipelineConfig c;
  c.median.window_step_px = 1;
  return c;
}

StereoPipelineConfig StereoPipelineConfig::quality() {
  StereoPipelineConfig c;
  c.median.method = MedianMethod::kWeighted;
  c.median.radius_px = 4;
  c.median.sigma = 25.0;
  return c;
}

Status StereoPipelineConfig::validate() const {
  if (sgbm.block_size < 1 || sgbm.block_size > 11 || sgbm.block_size % 2 == 0) {
    return makeError("sgbm.block_size: must be odd and in [1, 11]");
  }
  if (!finite(sgbm.p1_per_pixel) || sgbm.p1_per_pixel <= 0.0) return makeError("sgbm.p1_per_pixel: must be > 0");
  if (!finite(sgbm.p2_per_pixel) || sgbm.p2_per_pixel <= sgbm.p1_per_pixel) {
    return makeError("sgbm.p2_per_pixel: must exceed sgbm.p1_per_pixel");
  }
  if (sgbm.uniqueness_ratio < 0 || sgbm.uniqueness_ratio > 100) {
    return makeError("sgbm.uniqueness_ratio: must be in [0, 100]");
  }
  if (sgbm.speckle_window_size < 0) return makeError("sgbm.speckle_window_size: must be >= 0");
  if (sgbm.speckle_range < 0) return makeError("sgbm.speckle_range: must be >= 0");
  if (sgbm.pre_filter_cap < 1 || sgbm.pre_filter_cap > 63) return makeError("sgbm.pre_filter_cap: must be in [1, 63]");
  if (!finite(lr_check.max_diff_px) || lr_check.max_diff_px < 0.0) {
    return makeError("lr_check.max_diff_px: must be >= 0");
  }
  if (speckle.max_size_px < 1) return makeError("speckle.max_size_px: must be >= 1");
  if (!finite(speckle.max_diff_px) || speckle.max_diff_px < 0.0) return makeError("speckle.max_diff_px: must be >= 0");
  if (hole_fill.rank < 0 || hole_fill.rank > 7) return makeError("hole_fill.rank: must be in [0, 7]");
  if (hole_fill.occlusion_slack_px < -1 || hole_fill.occlusion_slack_px > 64) {
    return makeError("hole_fill.occlusion_slack_px: must be in [-1, 64]");
  }
  if (!finite(hole_fill.wls_lambda) || hole_fill.wls_lambda <= 0.0) return makeError("hole_fill.wls_lambda: must be > 0");
  if (!finite(hole_fill.wls_sigma_color) || hole_fill.wls_sigma_color <= 0.0) {
    return makeError("hole_fill.wls_sigma_color: must be > 0");
  }
  if (median.method == MedianMethod::kMedian && (median.radius_px < 1 || median.radius_px > 2)) {
    return makeError("median.radius_px: must be 1 or 2 for method median (3x3 or 5x5)");
  }
  if ((median.method == MedianMethod::kWeighted || median.method == MedianMethod::kSparseWeighted) &&
      (median.radius_px < 1 || median.radius_px > 20)) {
    return makeError("median.radius_px: must be in [1, 20] for the weighted methods");
  }
  if (!finite(median.edge_threshold_px) || median.edge_threshold_px < 0.0) {
    return makeError("median.edge_threshold_px: must be >= 0");
  }
  if (median.dilate_px < 0 || median.dilate_px > 10) return makeError("median.dilate_px: must be in [0, 10]");
  if (!finite(median.filled_weight) || median.filled_weight < 0.0 || median.filled_weight > 1.0) {
    return makeError("median.filled_weight: must be in [0, 1]");
  }
  if (median.window_step_px < 1 || median.window_step_px > median.radius_px + 1) {
    return makeError("median.window_step_px: must be in [1, radius_px + 1]");
  }
  if (!finite(median.sigma) || median.sigma <= 0.0) return makeError("median.sigma: must be > 0");
  return okStatus();
}

// ---------------------------------------------------------------- pipeline

int sgbmNumDisparities(const StereoCalibration& calibration) {
  const int range = calibration.max_disparity_px - calibration.min_disparity_px + 1;
  return (range + 15) / 16 * 16;
}

struct StereoPipeline::Impl {
  cv::Ptr<cv::StereoSGBM> left_matcher;
  cv::Ptr<cv::StereoMatcher> right_matcher;
  cv::Ptr<cv::ximgproc::DisparityWLSFilter> wls;
  int min_disparity = 0;
  int num_disparities = 0;
  int channels = 0;
  // Per-frame buffers kept across calls: a fresh multi-100 kB buffer per
  // stage costs more in page faults than some stages themselves.
  cv::Mat match_left, match_right, guide_left, guide_right;
  cv::Mat padded_left, padded_right, padded_disp16;
  cv::Mat disp16, right16, filled_mask, where, hi, lo, range16, scratch16, wm_src, wm_bins;
  std::array<cv::Mat, 8> nearest;

  // compute()'s steps after prepareImages, in order. They work in place on
  // disp16 (OpenCV's 1/16 px fixed point, kInvalid16 where there is none).
  // (Re)creates the matchers and the WLS filter when the search range or the
  // channel count changed.
  void ensureMatchers(const StereoPipelineConfig& config, int min_disparity, int num_disparities);
  void matchLeft(const StereoPipelineConfig& config, int min_disparity, int num_disparities);
  // Invalidates left disparities the right view's match does not confirm.
  void checkLeftRight(const StereoPipelineConfig& config, std::int16_t invalid_below);
  void fillHoles(const StereoPipelineConfig& config, int min_disparity, std::int16_t invalid_below);
  // want_filled_mask: filled_mask holds the pixels the hole fill wrote.
  void filterMedian(const StereoPipelineConfig& config, int min_disparity, int num_disparities, bool want_filled_mask);
};

StereoPipeline::StereoPipeline(const StereoPipelineConfig& config)
    : config_(config), impl_(std::make_unique<Impl>()) {}
StereoPipeline::StereoPipeline(StereoPipeline&&) noexcept = default;
StereoPipeline& StereoPipeline::operator=(StereoPipeline&&) noexcept = default;
StereoPipeline::~StereoPipeline() = default;

Result<StereoPipeline> StereoPipeline::create(const StereoPipelineConfig& config) {
  if (auto st = config.validate(); !st) return st.error();
  return StereoPipeline(config);
}

namespace {

cv::Ptr<cv::StereoSGBM> makeSgbm(const StereoPipelineConfig::Sgbm& s, int min_disparity, int num_disparities,
                                 int channels) {
  const double area = static_cast<double>(channels * s.block_size * s.block_size);
  return cv::StereoSGBM::create(min_disparity, num_disparities, s.block_size,
                                static_cast<int>(std::lround(s.p1_per_pixel * area)),
                                static_cast<int>(std::lround(s.p2_per_pixel * area)), s.disp12_max_diff,
                                s.pre_filter_cap, s.uniqueness_ratio, s.speckle_window_size, s.speckle_range,
                                cvMode(s.mode));
}

// Converts OpenCV's fixed point (1/16 px) disparity to float pixels with
// kInvalidDisparity for every value below the search range.
cv::Mat toFloatDisparity(const cv::Mat& disp16, int min_disparity) {
  cv::Mat out(disp16.size(), CV_32FC1);  // handed to the caller, so not a scratch buffer
  const int invalid_below = min_disparity * 16;
  for (int y = 0; y < disp16.rows; ++y) {
    const auto* in = disp16.ptr<std::int16_t>(y);
    auto* o = out.ptr<float>(y);
    for (int x = 0; x < disp16.cols; ++x) {
      o[x] = in[x] < invalid_below ? kInvalidDisparity : static_cast<float>(in[x]) * (1.0f / 16.0f);
    }
  }
  return out;
}

}  // namespace

void StereoPipeline::Impl::ensureMatchers(const StereoPipelineConfig& config, int min_disparity_px,
                                          int num_disparities_px) {
  if (left_matcher && min_disparity == min_disparity_px && num_disparities == num_disparities_px &&
      channels == match_left.channels()) {
    return;
  }
  left_matcher = makeSgbm(config.sgbm, min_disparity_px, num_disparities_px, match_left.channels());
  right_matcher = cv::ximgproc::createRightMatcher(left_matcher);
  // Not createDisparityWLSFilter(matcher): it silently turns off the
  // matcher's speckle filter and disp12 check, changing the raw output.
  wls = cv::ximgproc::createDisparityWLSFilterGeneric(config.lr_check.enabled);
  wls->setDepthDiscontinuityRadius(static_cast<int>(std::ceil(0.33 * config.sgbm.block_size)));
  wls->setLRCthresh(24);
  wls->setLambda(config.hole_fill.wls_lambda);
  wls->setSigmaColor(config.hole_fill.wls_sigma_color);
  min_disparity = min_disparity_px;
  num_disparities = num_disparities_px;
  channels = match_left.channels();
}

void StereoPipeline::Impl::matchLeft(const StereoPipelineConfig& config, int min_disparity_px, int num_disparities_px) {
  if (!config.sgbm.recover_left_border) {
    left_matcher->compute(match_left, match_right, disp16);
    return;
  }
  // OpenCV's SGBM leaves the leftmost max-disparity columns empty, though
  // most of them do have a match (x - d >= 0 for small d). Padding both
  // images on the left by that width (edge replicated) lets the matcher
  // reach them; the padding's own columns are cropped off again.
  const int pad = num_disparities_px + std::max(0, min_disparity_px);
  cv::copyMakeBorder(match_left, padded_left, 0, 0, pad, 0, cv::BORDER_REPLICATE);
  cv::copyMakeBorder(match_right, padded_right, 0, 0, pad, 0, cv::BORDER_REPLICATE);
  left_matcher->compute(padded_left, padded_right, padded_disp16);
  padded_disp16(cv::Rect(pad, 0, match_left.cols, match_left.rows)).copyTo(disp16);
}

void StereoPipeline::Impl::checkLeftRight(const StereoPipelineConfig& config, std::int16_t invalid_below) {
  // The right matcher returns negated disparities of the right view.
  right_matcher->compute(match_right, match_left, right16);
  const int max_diff16 = static_cast<int>(std::lround(config.lr_check.max_diff_px * 16.0));
  for (int y = 0; y < disp16.rows; ++y) {
    auto* dl = disp16.ptr<std::int16_t>(y);
    const auto* dr = right16.ptr<std::int16_t>(y);
    for (int x = 0; x < disp16.cols; ++x) {
      if (dl[x] < invalid_below) continue;
      const int xr = x - (dl[x] + 8) / 16;
      const int d_right = xr >= 0 ? -dr[xr] : std::numeric_limits<int>::min() / 2;
      if (xr < 0 || d_right < invalid_below || std::abs(d_right - dl[x]) > max_diff16) dl[x] = kInvalid16;
    }
  }
}

void StereoPipeline::Impl::fillHoles(const StereoPipelineConfig& config, int min_disparity_px,
                                     std::int16_t invalid_below) {
  switch (config.hole_fill.method) {
    case HoleFillMethod::kNone:
      break;
    case HoleFillMethod::kBackground:
      fillBackground(disp16, invalid_below);
      break;
    case HoleFillMethod::kDirectional:
      fillDirectional(disp16, invalid_below, config.hole_fill.rank, config.hole_fill.occlusion_slack_px, nearest);
      break;
    case HoleFillMethod::kWls: {
      cv::Mat filtered;
      cv::Mat masked = disp16.clone();
      masked.setTo(static_cast<std::int16_t>((min_disparity_px - 1) * 16), disp16 < invalid_below);
      if (config.lr_check.enabled) {
        wls->filter(masked, guide_left, filtered, right16, cv::Rect(), guide_right);
      } else {
        wls->filter(masked, guide_left, filtered);
      }
      disp16 = filtered;
      break;
    }
  }
}

void StereoPipeline::Impl::filterMedian(const StereoPipelineConfig& config, int min_disparity_px,
                                        int num_disparities_px, bool want_filled_mask) {
  const auto& m = config.median;
  switch (m.method) {
    case MedianMethod::kNone:
      break;
    case MedianMethod::kMedian: {
      cv::medianBlur(disp16, scratch16, 2 * m.radius_px + 1);
      std::swap(disp16, scratch16);
      break;
    }
    case MedianMethod::kSparseWeighted: {
      // Only where the disparity jumps (or was filled), widened by dilate_px.
      const cv::Mat kernel = cv::Mat::ones(3, 3, CV_8U);
      cv::dilate(disp16, hi, kernel);
      cv::erode(disp16, lo, kernel);
      cv::subtract(hi, lo, range16, cv::noArray(), CV_32S);
      cv::compare(range16, 16.0 * m.edge_threshold_px, where, cv::CMP_GT);
      cv::bitwise_or(where, filled_mask, where);
      if (m.dilate_px > 0) {
        const int k = 2 * m.dilate_px + 1;
        cv::dilate(where, scratch16, cv::Mat::ones(k, k, CV_8U));
        std::swap(where, scratch16);
      }
      sparseWeightedMedian(disp16, guide_left, where, m.radius_px, m.window_step_px, m.sigma, num_disparities_px,
                           min_disparity_px, filled_mask, static_cast<float>(m.filled_weight), wm_src, wm_bins);
      break;
    }
    case MedianMethod::kWeighted: {
      cv::Mat src32, out32;
      disp16.convertTo(src32, CV_32F);
      cv::ximgproc::weightedMedianFilter(guide_left, src32, out32, m.radius_px, m.sigma, cv::ximgproc::WMF_EXP);
      cv::Mat out16;
      out32.convertTo(out16, CV_16S);
      if (want_filled_mask) {
        out16.copyTo(disp16, filled_mask);
      } else {
        disp16 = out16;
      }
      break;
    }
  }
}

Result<DisparityImage> StereoPipeline::compute(const cv::Mat& left, const cv::Mat& right,
                                               const StereoCalibration& calibration) {
  const auto t_start = Clock::now();
  DisparityImage result;
  if (auto st = calibration.validate(); !st) return st.error();
  Impl& impl = *impl_;
  if (auto st = prepareImages(left, right, config_.sgbm.use_colour, impl.match_left, impl.match_right,
                              impl.guide_left, impl.guide_right);
      !st) {
    return st.error();
  }
  const int num_disparities = sgbmNumDisparities(calibration);
  if (left.cols <= num_disparities) {
    return makeError("stereo input: image width " + std::to_string(left.cols) + " px must exceed the " +
                     std::to_string(num_disparities) + " disparity levels searched");
  }
  const int min_disparity = calibration.min_disparity_px;
  impl.ensureMatchers(config_, min_disparity, num_disparities);
  result.timings.prepare_ms = msSince(t_start);

  auto t = Clock::now();
  impl.matchLeft(config_, min_disparity, num_disparities);
  result.timings.sgbm_ms = msSince(t);
  const auto invalid_below = static_cast<std::int16_t>(min_disparity * 16);

  if (config_.lr_check.enabled) {
    t = Clock::now();
    impl.checkLeftRight(config_, invalid_below);
    result.timings.lr_check_ms = msSince(t);
  }

  if (config_.speckle.enabled) {
    t = Clock::now();
    cv::filterSpeckles(impl.disp16, kInvalid16, config_.speckle.max_size_px, config_.speckle.max_diff_px * 16.0);
    result.timings.speckle_ms = msSince(t);
  }

  // filled_mask: the pixels the hole fill will write.
  const bool want_filled_mask = (config_.median.method == MedianMethod::kWeighted && config_.median.only_filled) ||
                                config_.median.method == MedianMethod::kSparseWeighted;
  cv::compare(impl.disp16, invalid_below, result.measured_mask, cv::CMP_GE);
  if (want_filled_mask) cv::bitwise_not(result.measured_mask, impl.filled_mask);
  t = Clock::now();
  impl.fillHoles(config_, min_disparity, invalid_below);
  result.timings.hole_fill_ms = msSince(t);

  t = Clock::now();
  impl.filterMedian(config_, min_disparity, num_disparities, want_filled_mask);
  result.timings.median_ms = msSince(t);

  result.disparity_px = toFloatDisparity(impl.disp16, min_disparity);
  result.timings.total_ms = msSince(t_start);
  return result;
}

Result<cv::Mat> computePlainSgbm(const cv::Mat& left, const cv::Mat& right, const StereoCalibration& calibration) {
  if (auto st = calibration.validate(); !st) return st.error();
  cv::Mat match_left, match_right, guide_left, guide_right;
  if (auto st = prepareImages(left, right, true, match_left, match_right, guide_left, guide_right); !st) {
    return st.error();
  }
  const int num_disparities = sgbmNumDisparities(calibration);
  if (left.cols <= num_disparities) return makeError("stereo input: image narrower than the disparity range");
  const int cn = match_left.channels();
  auto sgbm = cv::StereoSGBM::create(calibration.min_disparity_px, num_disparities, 5, 8 * cn * 25, 32 * cn * 25, 1, 63,
                                     10, 100, 2, cv::StereoSGBM::MODE_SGBM_3WAY);
  cv::Mat disp16;
  sgbm->compute(match_left, match_right, disp16);
  return toFloatDisparity(disp16, calibration.min_disparity_px);
}

}  // namespace farsight::stereo
