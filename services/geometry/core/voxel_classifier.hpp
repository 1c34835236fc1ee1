#pragma once
// J §3's traversability classifier on the five voxel-column features
// (rho*, rho**, h*, h**, passes of rho*): an RBF-kernel SVM trained offline
// (cv::ml::SVM) on labelled cells, compiled into a look-up table over the
// quantised feature space so that classifying a cell costs a few dozen
// memory reads instead of one kernel evaluation per support vector (J:
// 1381 of them).
//
// Both work on features scaled into [0, 1] by VoxelFeatureScale (densities
// as they are, heights / max_height_m, passes as log(1 + passes) /
// log(1 + max_passes); values beyond the range are clamped), so one RBF
// width suits every axis and the table's nodes are evenly spaced.
// Output is the SVM's decision value, signed so that > 0 means
// non-traversable (J turns the margin into a cost for the planner).
// Both classes are immutable after construction; their const methods are
// thread safe.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "common/core/result.hpp"
#include "services/geometry/core/cell_record.hpp"

namespace farsight::geometry {

struct VoxelFeatureScale {
  double max_height_m = 2.0;   // h*, h**: VoxelGridConfig::above_ground_m
  double max_passes = 2000.0;  // passes of rho*
  Status validate() const;
  // The features in [0, 1]; non-finite values map to 0.
  std::array<float, kVoxelFeatureCount> scale(const VoxelFeatures& features) const;
};

struct VoxelSvmConfig {
  // J: "b = 10, C = 1" chosen by cross-validation. Read here as the RBF
  // gamma (K = exp(-gamma |x - y|^2)) on features scaled to [0, 1], the
  // usual libsvm practice (svm-scale, then -g).
  double c = 1.0;
  double gamma = 10.0;
  int max_iterations = 100000;
  double epsilon = 1e-5;
  VoxelFeatureScale scale;
  Status validate() const;
};

class VoxelSvm {
 public:
  // features[i] with non_traversable[i] (0 or 1). Errors: sizes differ,
  // a class with no sample, a non-finite feature, a bad config, or OpenCV
  // failing to train (its message).
  static Result<VoxelSvm> train(std::span<const VoxelFeatures> features, std::span<const std::uint8_t> non_traversable,
                                const VoxelSvmConfig& config = {});

  // Decision value: > 0 non-traversable. Slow (one kernel per support vector).
  float margin(const VoxelFeatures& features) const;
  // Decision values of points already in [0, 1]^5 (rows of CV_32F, 5 columns).
  void marginsScaled(const cv::Mat& scaled_rows, std::vector<float>& margins) const;
  int supportVectorCount() const;
  const VoxelSvmConfig& config() const { return config_; }

 private:
  VoxelSvm(cv::Ptr<cv::ml::SVM> svm, const VoxelSvmConfig& config, float sign);
  cv::Ptr<cv::ml::SVM> svm_;
  VoxelSvmConfig config_;
  float sign_ = 1.0f;  // OpenCV's decision value is positive for the first class
};

struct VoxelLutConfig {
  // Table nodes along each scaled axis (rho*, rho**, h*, h**, passes),
  // evenly spaced over [0, 1] including both ends.
  std::array<int, kVoxelFeatureCount> nodes{12, 12, 12, 12, 8};
  Status validate() const;
};

class VoxelLut {
 public:
  // Evaluates the SVM at every node. Errors: a bad config.
  static Result<VoxelLut> compile(const VoxelSvm& svm, const VoxelLutConfig& config = {});

  // The SVM's decision value, multilinearly interpolated between the 32
  // nodes around the scaled features: > 0 non-traversable.
  float margin(const VoxelFeatures& features) const;
  bool nonTraversable(const VoxelFeatures& features) const { return margin(features) > 0.0f; }
  std::size_t size() const { return table_.size(); }

  // cv::FileStorage file (.yml, .yml.gz, .xml); the table alone, no SVM.
  // Errors: the file cannot be written / read, or holds no valid table.
  Status save(const std::string& path) const;
  static Result<VoxelLut> load(const std::string& path);

 private:
  VoxelLut(const VoxelFeatureScale& scale, const std::array<int, kVoxelFeatureCount>& nodes, std::vector<float> table);
  VoxelFeatureScale scale_;
  std::array<int, kVoxelFeatureCount> nodes_{};
  std::array<std::size_t, kVoxelFeatureCount> stride_{};
  std::vector<float> table_;
};

}  // namespace farsight::geometry
