#pragma once
// The distance-normalised pyramid of one frame (N §IV-B): each band cropped
// around its footline, horizon-levelled and resampled to band_rows rows
// (one affine warp per band, from the Gaussian image pyramid level that keeps
// the residual subsampling within 2x so small bands do not alias), and the
// overlapping windows along each band with the ground point each one's
// footline centre sees. With PyramidConfig::ground_mean_target the frame's
// channels are first scaled to that mean below the horizon. Not thread safe
// (reuses its buffers).
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "common/core/result.hpp"
#include "services/appearance/core/pyramid/pyramid_geometry.hpp"

namespace farsight::appearance::pyramid {

// Windows are `cols` wide, every `stride` band columns, rows
// [footline_row - (rows - 1) / 2, ... + rows) of the band.
struct WindowLayout {
  int cols = 15;
  int rows = 15;
  int stride = 4;
};

struct PyramidWindow {
  int band = 0;                      // index into Pyramid::bands
  int col0 = 0;                      // first band column
  bool valid = false;                // footline centre inside the image, below the horizon
  Eigen::Vector2f pixel = Eigen::Vector2f::Zero();  // footline centre in the image [px]
  Eigen::Vector3f ground_camera = Eigen::Vector3f::Zero();  // ground point it sees [m, camera frame]
};

struct Pyramid {
  std::vector<BandGeometry> bands;
  std::vector<cv::Mat> images;          // per band: CV_32FC3, band_rows x width, values in [0, 1] (BGR)
  std::vector<PyramidWindow> windows;   // band by band, left to right
  std::vector<int> band_window_begin;   // windows of band b: [begin[b], begin[b + 1])
  int row0 = 0;                         // first band row of every window
  int valid_windows = 0;
  // Index of the band of scale k, -1 if that scale is not in this frame.
  std::vector<int> band_of_scale;
};

class PyramidBuilder {
 public:
  // Errors: image not CV_8UC3 or not the camera's size, a window taller than
  // the band.
  Status build(const cv::Mat& image_bgr, const PyramidGeometry& geometry, const PyramidConfig& config,
               const WindowLayout& layout, Pyramid& out);

 private:
  std::vector<cv::Mat> levels_;  // Gaussian pyramid of the frame (level 0 = the frame)
  cv::Mat warped_;
  cv::Mat normalised_;
};

}  // namespace farsight::appearance::pyramid
