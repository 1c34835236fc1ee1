#pragma once
// N's RBF feature layer (§IV-D): D = [exp(-b_1 |X - K_1|^2) ... exp(-b_n |X - K_n|^2)]
// over n = 120 centres K_i learned with K-means on raw RGB windows (12 x 3
// in N's best row of Table I). N calls b_i "the variance of centre K_i"; a
// Gaussian of the cluster's spread needs its inverse, so b_i = 1 / s_i^2
// with s_i^2 the mean squared distance of the centre's members to it.
// Thread safety: computeBand is not thread safe (scratch buffers).
#include <cstdint>
#include <vector>

#include "common/core/result.hpp"
#include "services/appearance/core/pyramid/window_features.hpp"

namespace farsight::appearance::pyramid {

struct RbfConfig {
  int centre_count = 120;  // N §IV-D
  int window_cols = 12;    // N Table I: 12 x 3 window
  int window_rows = 3;
  int kmeans_iterations = 20;
  int max_training_patches = 6000;  // K-means input is subsampled to this many
  std::uint32_t seed = 1;
  Status validate() const;  // "rbf.centre_count: must be within 2..4096"
};

class RbfFeatures final : public WindowFeatureExtractor {
 public:
  // centres: centre_count x (rows * cols * 3); betas: one per centre (> 0).
  // Errors name the mismatch.
  static Result<RbfFeatures> create(int window_rows, int window_cols, FeatureMatrix centres,
                                    std::vector<float> betas);
  // K-means++ seeding and Lloyd iterations (seeded, deterministic) over
  // patches (one window per row, copyWindow layout, values in [0, 1]).
  // Errors: fewer patches than centres, wrong width, non-finite values.
  static Result<RbfFeatures> train(const FeatureMatrix& patches, const RbfConfig& config);

  int dim() const override { return static_cast<int>(centres_.rows()); }
  int windowCols() const override { return cols_; }
  int windowRows() const override { return rows_; }
  float minValue() const override { return 0.0f; }
  float maxValue() const override { return 1.0f; }
  void computeBand(const cv::Mat& band, int row0, const int* col0, int count, FeatureMatrix& out,
                   int first_row) override;
  // Features of patches given directly (one per row, copyWindow layout).
  void computePatches(const FeatureMatrix& patches, FeatureMatrix& out) const;

  const FeatureMatrix& centres() const { return centres_; }
  const std::vector<float>& betas() const { return betas_; }

 private:
  RbfFeatures() = default;
  int rows_ = 0, cols_ = 0;
  FeatureMatrix centres_;
  Eigen::VectorXf centre_sq_;
  Eigen::VectorXf betas_vec_;
  std::vector<float> betas_;
  FeatureMatrix scratch_;
};

}  // namespace farsight::appearance::pyramid
