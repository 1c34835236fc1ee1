#pragma once
// Stratified k-fold cross-validation of the H §III.B classifier comparison
// (Fig. 4: 4-fold error of the MLP at several hidden sizes against naive
// Bayes, k-NN, Parzen windows, Fisher LDA and two SVMs), with each
// classifier's time to classify one frame. A "frame" is frame_cells samples
// (default 1500, about the cells of one stereo snapshot of both heads)
// classified in one predict() call; its time is the median over
// timing_repetitions calls in every fold, after one warm-up call.
//
// Error = misclassified test samples over all folds / samples [%]; sample
// weights are ignored (every classifier sees the same unweighted data).
// `farsight cv geometry` calls crossValidate() and prints table() and
// keyValues(). Deterministic for a seed, except the times. Sets OpenCV's
// thread count for the duration of the call (timing_threads), so it should
// not run concurrently with other OpenCV work.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"
#include "common/learn/baseline_classifiers.hpp"
#include "common/learn/classifier.hpp"
#include "common/learn/labelled_set.hpp"

namespace farsight::learn {

struct CrossValidationConfig {
  int folds = 4;               // H §III.B
  std::uint32_t seed = 1;      // fold assignment
  int frame_cells = 1500;
  int timing_repetitions = 5;
  int timing_threads = 1;      // cv::setNumThreads while running; 0 keeps OpenCV's setting
  // The comparison set (makeComparisonClassifiers):
  std::vector<int> mlp_hidden_units{5, 10, 20};
  MlpClassifierConfig mlp;     // hidden_units is replaced by each entry above
  NaiveBayesConfig naive_bayes;
  bool include_normal_bayes = true;  // also OpenCV's full-covariance Bayes
  KnnConfig knn;
  ParzenConfig parzen;
  LdaConfig lda;
  SvmConfig svm_rbf = SvmConfig::rbf();
  SvmConfig svm_poly = SvmConfig::polynomial();
  Status validate() const;  // errors name the field ("cv.folds: ...")
};

struct ClassifierScore {
  std::string name;
  double error_pct = 0.0;           // pooled over folds
  double fold_error_min_pct = 0.0;
  double fold_error_max_pct = 0.0;
  double ms_per_frame = 0.0;
  int errors = 0;
  int tested = 0;
  std::string summary;              // the last fold's Classifier::summary()
};

struct CrossValidationReport {
  int sample_count = 0;
  int feature_count = 0;
  int class_count = 0;
  int folds = 0;
  int frame_cells = 0;
  std::vector<ClassifierScore> scores;  // in classifier order

  const ClassifierScore* find(std::string_view name) const;
  // The MLP row ("mlp_h*") with the lowest error, or null.
  const ClassifierScore* bestMlp() const;
  // Aligned text table, one row per classifier.
  std::string table() const;
  // key=value lines: sample_count, folds, frame_cells; <name>_error_pct and
  // <name>_ms_per_frame per classifier; mlp_error_pct, mlp_ms_per_frame and
  // mlp_best for the best MLP; svm_rbf_over_mlp_time when both exist.
  std::string keyValues() const;
};

struct CrossValidationProgress {
  std::string classifier;
  int fold = 0;   // 0-based, of `folds`
  int folds = 0;
};
using CrossValidationCallback = std::function<void(const CrossValidationProgress&)>;

// Test indices of each fold: every class's samples shuffled with `seed` and
// dealt round-robin, so folds differ in size by at most one and keep the
// class proportions. Requires folds >= 1.
std::vector<std::vector<int>> stratifiedFolds(const Eigen::VectorXi& labels, int folds, std::uint32_t seed);

// The H §III.B set: mlp_h<n> for each hidden size, naive_bayes,
// [normal_bayes], knn, parzen, lda, svm_poly, svm_rbf.
Result<std::vector<std::unique_ptr<Classifier>>> makeComparisonClassifiers(const CrossValidationConfig& config);

// Runs the comparison set on `set`. Errors: invalid config or set, fewer
// samples than folds or fewer than 2 classes present, or a classifier failing
// to train (names it and the fold).
Result<CrossValidationReport> crossValidate(const LabelledSet& set, const CrossValidationConfig& config,
                                            const CrossValidationCallback& callback = {});
// The same for any classifiers (config's comparison fields are ignored).
Result<CrossValidationReport> crossValidate(const LabelledSet& set, std::vector<std::unique_ptr<Classifier>>& classifiers,
                                            const CrossValidationConfig& config,
                                            const CrossValidationCallback& callback = {});

}  // namespace farsight::learn
