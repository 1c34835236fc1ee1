#include "common/learn/baseline_classifiers.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/learn/synthetic.hpp"

namespace farsight::learn {
namespace {

double errorPct(const Classifier& c, const LabelledSet& test) {
  auto predicted = c.predict(test.featureMatrix());
  EXPECT_TRUE(predicted.ok()) << predicted.error().message;
  if (!predicted) return 100.0;
  return 100.0 * (predicted->array() != test.labels().array()).cast<double>().mean();
}

std::vector<std::unique_ptr<Classifier>> allClassifiers() {
  std::vector<std::unique_ptr<Classifier>> out;
  MlpClassifierConfig mlp;
  mlp.hidden_units = 12;  // 8 units often settle in a poor local minimum on 4 rings
  mlp.iterations = 200;
  out.push_back(std::move(makeMlpClassifier(mlp).value()));
  out.push_back(std::move(makeNaiveBayesClassifier({}).value()));
  out.push_back(makeNormalBayesClassifier());
  out.push_back(std::move(makeKnnClassifier({}).value()));
  out.push_back(std::move(makeParzenClassifier({}).value()));
  out.push_back(std::move(makeLdaClassifier({}).value()));
  out.push_back(std::move(makeSvmClassifier(SvmConfig::rbf()).value()));
  out.push_back(std::move(makeSvmClassifier(SvmConfig::polynomial()).value()));
  return out;
}

TEST(Classifiers, NamesAreStable) {
  std::vector<std::string> names;
  for (const auto& c : allClassifiers()) names.push_back(c->name());
  EXPECT_EQ(names, (std::vector<std::string>{"mlp_h12", "naive_bayes", "normal_bayes", "knn", "parzen", "lda",
                                             "svm_rbf", "svm_poly"}));
}

TEST(Classifiers, AllSeparateGaussianBlobs) {
  // Means 3 sqrt(2) apart: a pair's Bayes error is Phi(-3/sqrt(2)) = 1.7 %,
  // the 4-class Bayes error about 5 %; every method should be near it.
  const LabelledSet training = makeBlobsSet(100, 5, 3.0, 11);
  const LabelledSet test = makeBlobsSet(100, 5, 3.0, 12);
  for (auto& c : allClassifiers()) {
    ASSERT_TRUE(c->train(training.featureMatrix(), training.labels()).ok()) << c->name();
    EXPECT_LT(errorPct(*c, test), 10.0) << c->name() << " " << c->summary();
  }
}

TEST(Classifiers, NonlinearMethodsSeparateRingsLinearOneCannot) {
  // Concentric rings 1 apart with radial noise 0.1 (Bayes error ~0): the
  // nonlinear methods err rarely. The class means coincide, so Fisher's
  // discriminant is at chance (75 %); one Gaussian per class turns into
  // radius thresholds that are not midway between the rings, so the Bayes
  // models are only better than chance; a cubic boundary only approximates
  // a circle.
  const LabelledSet training = makeRingsSet(100, 0, 0.1, 13);
  const LabelledSet test = makeRingsSet(100, 0, 0.1, 14);
  for (auto& c : allClassifiers()) {
    ASSERT_TRUE(c->train(training.featureMatrix(), training.labels()).ok()) << c->name();
    const double error = errorPct(*c, test);
    if (c->name() == "lda") {
      EXPECT_GT(error, 50.0);
    } else if (c->name() == "naive_bayes" || c->name() == "normal_bayes") {
      EXPECT_LT(error, 50.0) << c->name();
    } else if (c->name() == "svm_poly") {
      EXPECT_LT(error, 15.0) << c->summary();
    } else {
      EXPECT_LT(error, 5.0) << c->name() << " " << c->summary();
    }
  }
}

TEST(Classifiers, ConstantInputDoesNotBreakAnyMethod) {
  LabelledSet training = makeBlobsSet(40, 4, 3.0, 15);
  for (auto& s : training.samples) s.features.push_back(1.0);
  training.feature_names.push_back("constant");
  LabelledSet test = makeBlobsSet(40, 4, 3.0, 16);
  for (auto& s : test.samples) s.features.push_back(1.0);
  test.feature_names.push_back("constant");
  for (auto& c : allClassifiers()) {
    ASSERT_TRUE(c->train(training.featureMatrix(), training.labels()).ok()) << c->name();
    EXPECT_LT(errorPct(*c, test), 12.0) << c->name();
  }
}

TEST(Classifiers, ReportSummaries) {
  const LabelledSet set = makeRingsSet(40, 0, 0.2, 17);
  auto svm = makeSvmClassifier(SvmConfig::rbf()).value();
  ASSERT_TRUE(svm->train(set.featureMatrix(), set.labels()).ok());
  EXPECT_NE(svm->summary().find("support_vectors="), std::string::npos);
  auto parzen = makeParzenClassifier({}).value();
  ASSERT_TRUE(parzen->train(set.featureMatrix(), set.labels()).ok());
  EXPECT_NE(parzen->summary().find("bandwidth="), std::string::npos);
}

TEST(Classifiers, SvmTuningPicksParametersFromTheGrid) {
  const LabelledSet set = makeRingsSet(25, 0, 0.15, 18);
  SvmConfig config = SvmConfig::rbf();
  config.tune = true;
  auto svm = makeSvmClassifier(config).value();
  ASSERT_TRUE(svm->train(set.featureMatrix(), set.labels()).ok());
  EXPECT_LT(errorPct(*svm, set), 10.0) << svm->summary();
}

TEST(Classifiers, RejectBadUse) {
  auto knn = makeKnnClassifier({}).value();
  EXPECT_FALSE(knn->predict(Eigen::MatrixXd::Zero(2, 2)).ok());  // not trained
  const LabelledSet set = makeRingsSet(10, 0, 0.2, 19);
  ASSERT_TRUE(knn->train(set.featureMatrix(), set.labels()).ok());
  EXPECT_FALSE(knn->predict(Eigen::MatrixXd::Zero(2, 3)).ok());
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(2, 2);
  nan(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(knn->predict(nan).ok());
  EXPECT_TRUE(knn->predict(Eigen::MatrixXd(0, 2)).ok());
  EXPECT_FALSE(knn->train(set.featureMatrix(), Eigen::VectorXi::Zero(3)).ok());
  EXPECT_FALSE(knn->trained());  // a failed train leaves it untrained
  Eigen::VectorXi negative = set.labels();
  negative(0) = -1;
  EXPECT_FALSE(knn->train(set.featureMatrix(), negative).ok());

  EXPECT_FALSE(makeKnnClassifier({0}).ok());
  EXPECT_FALSE(makeMlpClassifier({.hidden_units = 0}).ok());
  EXPECT_FALSE(makeParzenClassifier({.bandwidth_factors = {}}).ok());
  EXPECT_FALSE(makeLdaClassifier({.ridge = 0.0}).ok());
  EXPECT_FALSE(makeNaiveBayesClassifier({.min_variance = -1.0}).ok());
  SvmConfig svm;
  svm.c = 0.0;
  auto bad = makeSvmClassifier(svm);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("svm.c"), std::string::npos);
}

}  // namespace
}  // namespace farsight::learn
