#pragma once
// The classifiers of H §III.B / Fig. 4 behind the Classifier interface:
// the MLP at several hidden sizes, naive Bayes, k-NN (k = 7), Parzen
// windows, Fisher's linear discriminant, and SVMs with cubic-polynomial and
// Gaussian kernels. All see standardised inputs (Classifier does it).
// Factories validate the config and return an error naming the bad field.
#include <cstdint>
#include <memory>
#include <vector>

#include "common/core/result.hpp"
#include "common/learn/classifier.hpp"

namespace farsight::learn {

// H §II.A network trained by SCG on 1-of-K targets, unweighted; class = most
// active output. Predicts on the float path the run-time service uses.
struct MlpClassifierConfig {
  int hidden_units = 10;
  double weight_decay = 0.01;
  int iterations = 300;
  std::uint32_t seed = 1;
  Status validate() const;
};
// name "mlp_h<hidden_units>"
Result<std::unique_ptr<Classifier>> makeMlpClassifier(const MlpClassifierConfig& config);

// Gaussian naive Bayes: independent normal inputs per class, class priors
// from counts. Variances are floored at min_variance (standardised units^2)
// so an input constant within one class does not veto that class on
// rounding noise. name "naive_bayes". Implemented on Eigen because
// cv::ml::NormalBayesClassifier is not naive: it fits a full covariance per
// class (offered separately as "normal_bayes").
struct NaiveBayesConfig {
  double min_variance = 1e-3;
  Status validate() const;
};
Result<std::unique_ptr<Classifier>> makeNaiveBayesClassifier(const NaiveBayesConfig& config);
// cv::ml::NormalBayesClassifier (full-covariance Gaussian per class). name "normal_bayes".
std::unique_ptr<Classifier> makeNormalBayesClassifier();

// cv::ml::KNearest, brute force, majority vote of the k nearest (Euclidean
// on standardised inputs). name "knn".
struct KnnConfig {
  int k = 7;  // H §III.B
  Status validate() const;
};
Result<std::unique_ptr<Classifier>> makeKnnClassifier(const KnnConfig& config);

// Parzen windows: per class, a Gaussian kernel density with an isotropic
// bandwidth h on standardised inputs; class = argmax prior x density, which
// is the class with the largest kernel sum. h is chosen at training time by
// leave-one-out classification error over bandwidth_factors x h_silverman,
// h_silverman = (4 / (d + 2))^(1/(d+4)) n^(-1/(d+4)) (Silverman's rule for
// unit variance); ties go to the larger h. The held-out samples are a seeded
// subset of at most max_selection_samples; the kernels use all of the
// training data. name "parzen".
struct ParzenConfig {
  std::vector<double> bandwidth_factors{0.25, 0.35, 0.5, 0.71, 1.0, 1.41, 2.0};
  int max_selection_samples = 1000;
  std::uint32_t seed = 1;
  Status validate() const;
};
Result<std::unique_ptr<Classifier>> makeParzenClassifier(const ParzenConfig& config);

// Fisher's linear discriminant: the (K-1)-dimensional projection maximising
// between- over within-class scatter, by the generalised symmetric
// eigenproblem Sb v = lambda (Sw + ridge I) v (eigenvectors normalised so
// the projected within-class covariance is the identity), then the nearest
// class mean in the projection plus the log prior (a Gaussian with pooled
// covariance there). Written on Eigen rather than cv::LDA: cv::LDA solves the
// unsymmetric Sw^-1 Sb without regularisation and silently returns zero
// eigenvalues when an input is constant. ridge is relative to trace(Sw)/d.
// name "lda".
struct LdaConfig {
  double ridge = 1e-6;
  Status validate() const;
};
Result<std::unique_ptr<Classifier>> makeLdaClassifier(const LdaConfig& config);

// cv::ml::SVM, C-SVC (one-vs-one for K > 2).
//  kRbf:        K(x, y) = exp(-gamma |x - y|^2)
//  kPolynomial: K(x, y) = (gamma x.y + coef0)^degree, degree 3 (H: "3rd degree")
// Fixed parameters by default, chosen for standardised inputs: gamma = 1/d
// (gamma <= 0 means 1/d), C = 10 (RBF) or 1 (polynomial, whose kernel grows
// fast with |x|). With tune = true, cv::ml::SVM::trainAuto picks C and gamma
// by tune_folds-fold cross-validation on the training data over log grids
// C in [0.1, 1000] (x10) and gamma in [0.01, 2] (x3); slow, for offline use.
// names "svm_rbf", "svm_poly".
struct SvmConfig {
  enum class Kernel { kRbf, kPolynomial };
  Kernel kernel = Kernel::kRbf;
  double c = 10.0;
  double gamma = 0.0;
  int degree = 3;
  double coef0 = 1.0;
  bool tune = false;
  int tune_folds = 3;
  int max_iterations = 100000;  // solver iteration cap
  double epsilon = 1e-3;        // solver tolerance (libsvm's default)
  Status validate() const;
  static SvmConfig rbf();
  static SvmConfig polynomial();
};
Result<std::unique_ptr<Classifier>> makeSvmClassifier(const SvmConfig& config);

}  // namespace farsight::learn
