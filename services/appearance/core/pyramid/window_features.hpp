#pragma once
// Feature extractors over the windows of a pyramid band (N §IV-D, Table I):
// the RBF layer (rbf_features.hpp) and the small convolutional network
// (pyramid_cnn.hpp) share this interface so the online classifier, the ring
// buffers and the quad-tree do not care which one produced a vector.
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace farsight::appearance::pyramid {

using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class WindowFeatureExtractor {
 public:
  virtual ~WindowFeatureExtractor() = default;
  virtual int dim() const = 0;
  virtual int windowCols() const = 0;
  virtual int windowRows() const = 0;
  // Every feature lies in [minValue(), maxValue()] (used to quantise stored views).
  virtual float minValue() const = 0;
  virtual float maxValue() const = 0;
  // Features of the windows whose first columns are col0[0..count) of one band
  // (CV_32FC3, values in [0, 1]; window rows [row0, row0 + windowRows())),
  // written to out.row(first_row + i). out must have dim() columns.
  virtual void computeBand(const cv::Mat& band, int row0, const int* col0, int count, FeatureMatrix& out,
                           int first_row) = 0;
};

// Copies one window (rows x cols x 3, row-major, channel-interleaved) of a
// CV_32FC3 band to dst, optionally subtracting `offset` from every value.
inline void copyWindow(const cv::Mat& band, int row0, int col0, int rows, int cols, float* dst, float offset = 0.0f) {
  for (int r = 0; r < rows; ++r) {
    const float* src = band.ptr<float>(row0 + r) + 3 * col0;
    for (int i = 0; i < 3 * cols; ++i) *dst++ = src[i] - offset;
  }
}

}  // namespace farsight::appearance::pyramid
