#include "services/appearance/core/pyramid/distance_pyramid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

namespace farsight::appearance::pyramid {

namespace {
constexpr int kMaxPyramidLevels = 6;

// Grey-world gains that bring the mean colour of the ground (below the
// horizon, 2 px margin) to `target`; false when no pixel is ground.
bool groundGains(const cv::Mat& image_bgr, const PyramidGeometry& geometry, double target, cv::Scalar& gain) {
  const PinholeCamera& cam = geometry.camera();
  const double horizon = geometry.horizonLevelledRow() + 2.0;
  const Eigen::Vector2d& m = geometry.downNormal();
  double sum[3] = {0, 0, 0};
  std::int64_t n = 0;
  for (int r = 0; r < image_bgr.rows; ++r) {
    const cv::Vec3b* row = image_bgr.ptr<cv::Vec3b>(r);
    for (int c = 0; c < image_bgr.cols; ++c) {
      if (m.x() * (c - cam.cx) + m.y() * (r - cam.cy) <= horizon) continue;
      for (int ch = 0; ch < 3; ++ch) sum[ch] += row[c][ch];
      ++n;
    }
  }
  if (n == 0) return false;
  for (int ch = 0; ch < 3; ++ch) {
    gain[ch] = std::clamp(target * static_cast<double>(n) / std::max(1.0, sum[ch]), 0.25, 4.0);
  }
  return true;
}

// Band b's windows, every layout.stride columns; valid where the footline
// point lies in the image and on the ground.
void addBandWindows(const BandGeometry& band, int b, const PyramidGeometry& geometry, const PyramidConfig& config,
                    const WindowLayout& layout, double pad, Pyramid& out) {
  const PinholeCamera& cam = geometry.camera();
  const double u_max = cam.width - 0.5;
  const double v_max = cam.height - 0.5;
  for (int col0 = 0; col0 + layout.cols <= band.width; col0 += layout.stride) {
    PyramidWindow w;
    w.band = b;
    w.col0 = col0;
    const Eigen::Vector2d p = band.imagePoint(col0 + pad, config.footline_row);
    w.pixel = p.cast<float>();
    Eigen::Vector3d ground;
    if (p.x() >= -0.5 && p.x() < u_max && p.y() >= -0.5 && p.y() < v_max && geometry.groundPointOfPixel(p, ground)) {
      w.valid = true;
      w.ground_camera = ground.cast<float>();
      ++out.valid_windows;
    }
    out.windows.push_back(w);
  }
  out.band_window_begin.push_back(static_cast<int>(out.windows.size()));
}

}  // namespace

Status PyramidBuilder::build(const cv::Mat& image_bgr, const PyramidGeometry& geometry, const PyramidConfig& config,
                             const WindowLayout& layout, Pyramid& out) {
  const PinholeCamera& cam = geometry.camera();
  if (image_bgr.empty() || image_bgr.type() != CV_8UC3) return makeError("image: must be a non-empty CV_8UC3");
  if (image_bgr.cols != cam.width || image_bgr.rows != cam.height) {
    return makeError("image: size differs from the camera's");
  }
  const int row0 = config.footline_row - (layout.rows - 1) / 2;
  if (layout.cols < 1 || layout.stride < 1 || row0 < 0 || row0 + layout.rows > config.band_rows) {
    return makeError("window layout: window does not fit the band");
  }
  const double pad = 0.5 * (layout.cols - 1);
  out.bands = layoutBands(geometry, config, pad);
  out.images.resize(out.bands.size());
  out.windows.clear();
  out.band_window_begin.assign(1, 0);
  out.row0 = row0;
  out.valid_windows = 0;
  out.band_of_scale.assign(static_cast<std::size_t>(config.scale_count), -1);

  const double detail_scale =
      config.detail_distance_m > 0.0
          ? config.band_rows * geometry.depthOfDistance(config.detail_distance_m) / (geometry.focalPx() * config.band_height_m)
          : 0.0;
  // Levels above 0 keep their buffers between frames (pyrDown reuses them).
  if (levels_.empty()) levels_.resize(1);
  levels_[0] = image_bgr;
  cv::Scalar gain;
  if (config.ground_mean_target > 0.0 && groundGains(image_bgr, geometry, config.ground_mean_target, gain)) {
    cv::multiply(image_bgr, gain, normalised_);
    levels_[0] = normalised_;
  }
  int built = 0;
  for (std::size_t b = 0; b < out.bands.size(); ++b) {
    const BandGeometry& band = out.bands[b];
    out.band_of_scale[static_cast<std::size_t>(band.index)] = static_cast<int>(b);
    // Sample from the pyramid level where the band subsamples by at most 2x.
    int level = 0;
    while (level < kMaxPyramidLevels && band.scale * (1 << (level + 1)) <= 1.0) ++level;
    if (static_cast<int>(levels_.size()) <= level) levels_.resize(static_cast<std::size_t>(level) + 1);
    for (; built < level; ++built) {
      cv::pyrDown(levels_[static_cast<std::size_t>(built)], levels_[static_cast<std::size_t>(built) + 1]);
    }
    // pyrDown keeps level-L pixel i at level-0 pixel 2^L i.
    cv::Matx23d A;
    const double inv_level = 1.0 / (1 << level);
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 3; ++c) A(r, c) = band.band_to_image(r, c) * inv_level;
    }
    cv::warpAffine(levels_[static_cast<std::size_t>(level)], warped_, cv::Mat(A), cv::Size(band.width, config.band_rows),
                   cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
    warped_.convertTo(out.images[b], CV_32FC3, 1.0 / 255.0);
    if (detail_scale > 0.0) {
      // A band pixel already averages max(1, scale) band pixels' worth of
      // image; blur up to the footprint of an image pixel at detail_distance_m.
      const double have = std::max(1.0, band.scale);
      if (detail_scale > have) {
        const double sigma = 0.5 * std::sqrt(detail_scale * detail_scale - have * have);
        cv::GaussianBlur(out.images[b], out.images[b], cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
      }
    }
    addBandWindows(band, static_cast<int>(b), geometry, config, layout, pad, out);
  }
  return okStatus();
}

}  // namespace farsight::appearance::pyramid
