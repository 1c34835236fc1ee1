#pragma once
// A labelled data set of feature vectors (H §II.A: cells with 8 geometric
// features and one of four cost classes), the input of training,
// cross-validation and saliency. Plain value type; see model_io.hpp for the
// versioned Protobuf file.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"

namespace farsight::learn {

// H's four cost classes, in output order (costs in common/grid/cost.hpp).
inline constexpr std::array<std::string_view, 4> kCostClassNames{"low", "intermediate", "high", "lethal"};

// Where and when a sample was seen (a geometry cell captured from the bus).
struct SampleOrigin {
  double stamp_s = 0.0;  // the frame's stamp [s]
  double x_m = 0.0;      // the cell's centre in map [m]
  double y_m = 0.0;
};

struct LabelledSample {
  std::vector<double> features;  // one per LabelledSet::feature_names
  int label = 0;                 // index into LabelledSet::class_names
  double weight = 1.0;           // training weight, >= 0
  std::string source;            // origin tag, free form
  std::optional<SampleOrigin> origin;
};

struct LabelledSet {
  std::string name;
  std::vector<std::string> feature_names;
  std::vector<std::string> class_names;
  std::vector<LabelledSample> samples;

  int featureCount() const { return static_cast<int>(feature_names.size()); }
  int classCount() const { return static_cast<int>(class_names.size()); }
  int size() const { return static_cast<int>(samples.size()); }

  // Names present and unique; every sample has featureCount() finite
  // features, a label in [0, classCount()) and a finite weight >= 0. The
  // error names the first bad sample and field. An empty sample list is valid.
  Status validate() const;

  Eigen::MatrixXd featureMatrix() const;  // size() x featureCount()
  Eigen::VectorXi labels() const;
  Eigen::VectorXd weights() const;
  std::vector<int> classCounts() const;   // samples per class
  // The samples at `indices` (same names); indices must be in range.
  LabelledSet subset(const std::vector<int>& indices) const;
  // Appends `other`'s samples. Errors: different feature or class names
  // (named), so sets from different tools cannot be mixed by mistake.
  Status append(const LabelledSet& other);
};

// 1-of-K target matrix (rows = samples) for labels in [0, class_count).
Eigen::MatrixXd oneHot(const Eigen::VectorXi& labels, int class_count);

}  // namespace farsight::learn
