#pragma once
// N's offline-trained convolutional feature extractor (§IV-D, Table I, the
// chosen "CNN (3-layer) 15x15" row): a 15 x 15 RGB field of view, C0 = 16
// 6x6 convolution kernels (tanh), S0 = 2x2 subsampling (mean), C1 = 64 5x5
// kernels over all 16 maps (tanh), giving a 64-vector per window. (N's text
// also says "an output vector of 120", which those layers cannot produce;
// the layer list is followed and c1_maps is configurable.) The logistic unit
// on the C1 vector trained with it becomes the online classifier's default
// weights (N §V: "initialized with default trained weights").
//
// trainPyramidCnn() builds the weights offline from labelled windows
// (simulator data, see tools/), by minibatch SGD with momentum on the
// cross-entropy loss, seeded: the same samples and config give the same
// weights. Inference over a band convolves once along it and reads every
// window from the shared maps.
// Thread safety: PyramidCnn::computeBand is not thread safe (scratch buffers);
// trainPyramidCnn is reentrant.
#include <cstdint>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "services/appearance/core/pyramid/window_features.hpp"

namespace farsight::appearance::pyramid {

struct CnnArchitecture {
  int input_rows = 15;  // N Table I: 15 x 15 field of view
  int input_cols = 15;
  int c0_maps = 16;     // C0: 16 6x6 kernels
  int c0_kernel = 6;
  int s0_pool = 2;      // S0: 2x2 subsampling
  int c1_maps = 64;     // C1: 64 5x5 kernels
  int c1_kernel = 5;
  Status validate() const;  // "cnn.c1_kernel: C1 output must be 1x1 (input 15, c0 6, pool 2)"
  int c0Rows() const { return input_rows - c0_kernel + 1; }
  int c0Cols() const { return input_cols - c0_kernel + 1; }
  int featureDim() const { return c1_maps; }
  friend bool operator==(const CnnArchitecture&, const CnnArchitecture&) = default;
};

// Weight layouts follow copyWindow's (row, column, channel) order:
//   c0_weights[m][(r * k + c) * 3 + ch], c1_weights[m][(r * k1 + c) * c0_maps + j],
//   output_weights[0..dim) then the bias.
struct CnnWeights {
  CnnArchitecture arch;
  FeatureMatrix c0_weights;   // c0_maps x (3 k^2)
  Eigen::VectorXf c0_bias;    // c0_maps
  FeatureMatrix c1_weights;   // c1_maps x (c0_maps k1^2)
  Eigen::VectorXf c1_bias;    // c1_maps
  Eigen::VectorXf output_weights;  // featureDim + 1 (logistic unit, bias last)
  // Errors name the field with the wrong shape or a non-finite value.
  Status validate() const;
};

// Seeded Glorot-uniform initial weights.
CnnWeights initialCnnWeights(const CnnArchitecture& arch, std::uint32_t seed);

// Labelled windows: one per row, copyWindow layout (rows x cols x 3, values
// in [0, 1]); obstacle[i] = 1 for not traversable, 0 for traversable.
struct PatchDataset {
  int rows = 0;
  int cols = 0;
  FeatureMatrix patches;
  std::vector<std::uint8_t> obstacle;
  Eigen::Index size() const { return patches.rows(); }
};

struct CnnTrainingConfig {
  CnnArchitecture arch;
  int epochs = 10;
  int batch_size = 32;
  double learning_rate = 0.02;
  double momentum = 0.9;
  double weight_decay = 1e-4;
  double test_fraction = 0.1;  // held out (seeded split) for the Table I figure
  std::uint32_t seed = 7;
  Status validate() const;
};

struct CnnTrainingReport {
  std::int64_t train_samples = 0;
  std::int64_t test_samples = 0;
  double train_loss = 0.0;       // mean cross-entropy, last epoch
  double test_error = 0.0;       // misclassified share of the held-out windows
  double test_balanced_error = 0.0;  // mean of the two classes' error rates
};

struct CnnTrainingResult {
  CnnWeights weights;
  CnnTrainingReport report;
};

// Errors: bad config, patch size not the architecture's, fewer than 2
// samples of either class, non-finite patches.
Result<CnnTrainingResult> trainPyramidCnn(const PatchDataset& samples, const CnnTrainingConfig& config);

// Balanced and plain error of the logistic unit on a dataset (for reports).
struct CnnEvaluation {
  double error = 0.0;
  double balanced_error = 0.0;
};
CnnEvaluation evaluatePyramidCnn(const CnnWeights& weights, const PatchDataset& samples);

class PyramidCnn final : public WindowFeatureExtractor {
 public:
  static Result<PyramidCnn> create(CnnWeights weights);

  int dim() const override { return weights_.arch.featureDim(); }
  int windowCols() const override { return weights_.arch.input_cols; }
  int windowRows() const override { return weights_.arch.input_rows; }
  float minValue() const override { return -1.0f; }
  float maxValue() const override { return 1.0f; }
  // Windows must start at even columns (S0 alignment); odd starts are
  // computed window by window.
  void computeBand(const cv::Mat& band, int row0, const int* col0, int count, FeatureMatrix& out,
                   int first_row) override;
  // Features of patches given directly (one per row, copyWindow layout).
  void computePatches(const FeatureMatrix& patches, FeatureMatrix& out);

  const CnnWeights& weights() const { return weights_; }

 private:
  explicit PyramidCnn(CnnWeights weights) : weights_(std::move(weights)) {}
  CnnWeights weights_;
  // Scratch that only grows: per-band resizing would page-fault every frame.
  std::vector<float> im2col_, c0_, s0_, c1_in_, c1_out_;
};

}  // namespace farsight::appearance::pyramid
