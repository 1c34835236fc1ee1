// Baselines on OpenCV ml (baseline_classifiers.hpp): normal Bayes, k-NN, SVM.
#include <cmath>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "common/learn/baseline_classifiers.hpp"

namespace farsight::learn {
namespace {

cv::Mat toSamples(const Eigen::MatrixXd& inputs) {
  cv::Mat m(static_cast<int>(inputs.rows()), static_cast<int>(inputs.cols()), CV_32F);
  for (int r = 0; r < m.rows; ++r) {
    auto* row = m.ptr<float>(r);
    for (int c = 0; c < m.cols; ++c) row[c] = static_cast<float>(inputs(r, c));
  }
  return m;
}

cv::Mat toResponses(const Eigen::VectorXi& labels) {
  cv::Mat m(static_cast<int>(labels.size()), 1, CV_32S);
  for (int r = 0; r < m.rows; ++r) m.at<int>(r) = labels(r);
  return m;
}

// OpenCV returns classes as CV_32F or CV_32S depending on the model.
Eigen::VectorXi fromResults(const cv::Mat& results, Eigen::Index rows) {
  cv::Mat as_int;
  results.convertTo(as_int, CV_32S);
  Eigen::VectorXi out(rows);
  for (int r = 0; r < static_cast<int>(rows); ++r) out(r) = as_int.at<int>(r);
  return out;
}

// OpenCV reports failures (singular data, bad parameters) by exception; the
// interface reports them as errors.
template <typename Fn>
Status guarded(Fn&& fn) {
  try {
    return fn();
  } catch (const cv::Exception& e) {
    return makeError(std::string("OpenCV: ") + e.what());
  }
}

class NormalBayes final : public Classifier {
 public:
  std::string name() const override { return "normal_bayes"; }

 protected:
  Status trainStandardised(const Eigen::MatrixXd& inputs, const Eigen::VectorXi& labels, int) override {
    return guarded([&] {
      model_ = cv::ml::NormalBayesClassifier::create();
      if (!model_->train(toSamples(inputs), cv::ml::ROW_SAMPLE, toResponses(labels))) {
        return Status(makeError("NormalBayesClassifier::train failed"));
      }
      return okStatus();
    });
  }
  Eigen::VectorXi predictStandardised(const Eigen::MatrixXd& inputs) const override {
    cv::Mat results;
    model_->predict(toSamples(inputs), results);
    return fromResults(results, inputs.rows());
  }

 private:
  cv::Ptr<cv::ml::NormalBayesClassifier> model_;
};

class Knn final : public Classifier {
 public:
  explicit Knn(const KnnConfig& config) : config_(config) {}
  std::string name() const override { return "knn"; }
  std::string summary() const override { return "k=" + std::to_string(config_.k); }

 protected:
  Status trainStandardised(const Eigen::MatrixXd& inputs, const Eigen::VectorXi& labels, int) override {
    if (inputs.rows() < config_.k) return makeError("fewer training samples than k");
    return guarded([&] {
      model_ = cv::ml::KNearest::create();
      model_->setAlgorithmType(cv::ml::KNearest::BRUTE_FORCE);
      model_->setIsClassifier(true);
      model_->setDefaultK(config_.k);
      if (!model_->train(toSamples(inputs), cv::ml::ROW_SAMPLE, toResponses(labels))) {
        return Status(makeError("KNearest::train failed"));
      }
      return okStatus();
    });
  }
  Eigen::VectorXi predictStandardised(const Eigen::MatrixXd& inputs) const override {
    cv::Mat results;
    model_->findNearest(toSamples(inputs), config_.k, results);
    return fromResults(results, inputs.rows());
  }

 private:
  KnnConfig config_;
  cv::Ptr<cv::ml::KNearest> model_;
};

class Svm final : public Classifier {
 public:
  explicit Svm(const SvmConfig& config) : config_(config) {}
  std::string name() const override { return config_.kernel == SvmConfig::Kernel::kRbf ? "svm_rbf" : "svm_poly"; }
  std::string summary() const override {
    if (!model_) return {};
    std::ostringstream s;
    s << "support_vectors=" << model_->getSupportVectors().rows << " C=" << model_->getC()
      << " gamma=" << model_->getGamma();
    if (config_.kernel == SvmConfig::Kernel::kPolynomial) s << " degree=" << model_->getDegree();
    return s.str();
  }

 protected:
  Status trainStandardised(const Eigen::MatrixXd& inputs, const Eigen::VectorXi& labels, int) override {
    return guarded([&] {
      model_ = cv::ml::SVM::create();
      model_->setType(cv::ml::SVM::C_SVC);
      model_->setC(config_.c);
      model_->setGamma(config_.gamma > 0.0 ? config_.gamma : 1.0 / static_cast<double>(inputs.cols()));
      if (config_.kernel == SvmConfig::Kernel::kRbf) {
        model_->setKernel(cv::ml::SVM::RBF);
      } else {
        model_->setKernel(cv::ml::SVM::POLY);
        model_->setDegree(config_.degree);
        model_->setCoef0(config_.coef0);
      }
      model_->setTermCriteria(
          cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, config_.max_iterations, config_.epsilon));
      auto data = cv::ml::TrainData::create(toSamples(inputs), cv::ml::ROW_SAMPLE, toResponses(labels));
      bool ok = false;
      if (config_.tune) {
        // Only C and gamma are searched: a grid with log step <= 1 is not searched.
        const cv::ml::ParamGrid fixed(1, 1, 0);
        ok = model_->trainAuto(data, config_.tune_folds, cv::ml::ParamGrid(0.1, 1000.0, 10.0),
                               cv::ml::ParamGrid(0.01, 2.0, 3.0), fixed, fixed, fixed, fixed);
      } else {
        ok = model_->train(data);
      }
      if (!ok) return Status(makeError("SVM::train failed"));
      return okStatus();
    });
  }
  Eigen::VectorXi predictStandardised(const Eigen::MatrixXd& inputs) const override {
    cv::Mat results;
    model_->predict(toSamples(inputs), results);
    return fromResults(results, inputs.rows());
  }

 private:
  SvmConfig config_;
  cv::Ptr<cv::ml::SVM> model_;
};

}  // namespace

Status KnnConfig::validate() const {
  if (k < 1) return makeError("knn.k: must be >= 1");
  return okStatus();
}

Status SvmConfig::validate() const {
  if (!(c > 0.0)) return makeError("svm.c: must be > 0");
  if (!std::isfinite(gamma)) return makeError("svm.gamma: must be finite (<= 0 means 1/inputs)");
  if (degree < 1) return makeError("svm.degree: must be >= 1");
  if (!std::isfinite(coef0)) return makeError("svm.coef0: must be finite");
  if (tune_folds < 2) return makeError("svm.tune_folds: must be >= 2");
  if (max_iterations < 1) return makeError("svm.max_iterations: must be >= 1");
  if (!(epsilon > 0.0)) return makeError("svm.epsilon: must be > 0");
  return okStatus();
}

SvmConfig SvmConfig::rbf() { return SvmConfig{}; }

SvmConfig SvmConfig::polynomial() {
  SvmConfig c;
  c.kernel = Kernel::kPolynomial;
  c.c = 1.0;
  return c;
}

std::unique_ptr<Classifier> makeNormalBayesClassifier() { return std::make_unique<NormalBayes>(); }

Result<std::unique_ptr<Classifier>> makeKnnClassifier(const KnnConfig& config) {
  if (auto st = config.validate(); !st) return st.error();
  return std::unique_ptr<Classifier>(std::make_unique<Knn>(config));
}

Result<std::unique_ptr<Classifier>> makeSvmClassifier(const SvmConfig& config) {
  if (auto st = config.validate(); !st) return st.error();
  return std::unique_ptr<Classifier>(std::make_unique<Svm>(config));
}

}  // namespace farsight::learn
