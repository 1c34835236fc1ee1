#include "common/learn/cross_validation.hpp"

#include <set>

#include <gtest/gtest.h>

#include "common/learn/synthetic.hpp"

namespace farsight::learn {
namespace {

TEST(StratifiedFolds, PartitionKeepsClassProportions) {
  Eigen::VectorXi labels(103);
  for (int i = 0; i < 103; ++i) labels(i) = i < 60 ? 0 : (i < 90 ? 1 : 2);  // 60 / 30 / 13
  const auto folds = stratifiedFolds(labels, 4, 7);
  ASSERT_EQ(folds.size(), 4u);
  std::set<int> seen;
  std::size_t smallest = 1000, largest = 0;
  for (const auto& f : folds) {
    smallest = std::min(smallest, f.size());
    largest = std::max(largest, f.size());
    int counts[3] = {0, 0, 0};
    for (int i : f) {
      EXPECT_TRUE(seen.insert(i).second) << "sample " << i << " in two folds";
      ++counts[labels(i)];
    }
    EXPECT_EQ(counts[0], 15);  // 60 / 4
    EXPECT_TRUE(counts[1] == 7 || counts[1] == 8);
    EXPECT_TRUE(counts[2] == 3 || counts[2] == 4);
  }
  EXPECT_EQ(seen.size(), 103u);
  EXPECT_LE(largest - smallest, 1u);
  EXPECT_EQ(stratifiedFolds(labels, 4, 7), folds);
  EXPECT_NE(stratifiedFolds(labels, 4, 8), folds);
}

CrossValidationConfig quickConfig() {
  CrossValidationConfig config;
  config.mlp_hidden_units = {6, 12};
  config.mlp.iterations = 200;
  config.frame_cells = 200;
  config.timing_repetitions = 2;
  return config;
}

TEST(CrossValidation, ComparesTheHClassifiersOnRings) {
  const LabelledSet set = makeRingsSet(100, 0, 0.1, 21);
  std::vector<std::string> progress;
  auto report = crossValidate(set, quickConfig(), [&](const CrossValidationProgress& p) {
    EXPECT_EQ(p.folds, 4);
    if (p.fold == 0) progress.push_back(p.classifier);
  });
  ASSERT_TRUE(report.ok()) << report.error().message;
  const std::vector<std::string> expected{"mlp_h6", "mlp_h12", "naive_bayes", "normal_bayes", "knn",
                                          "parzen", "lda",    "svm_poly",     "svm_rbf"};
  EXPECT_EQ(progress, expected);
  ASSERT_EQ(report->scores.size(), expected.size());
  for (const auto& s : report->scores) {
    EXPECT_EQ(s.tested, 400) << s.name;
    EXPECT_GE(s.error_pct, s.fold_error_min_pct);
    EXPECT_LE(s.error_pct, s.fold_error_max_pct);
    EXPECT_GT(s.ms_per_frame, 0.0);
  }
  const auto* best = report->bestMlp();
  ASSERT_NE(best, nullptr);
  EXPECT_LT(best->error_pct, 8.0);
  EXPECT_GT(report->find("lda")->error_pct, 50.0);  // linear on rings: chance
  EXPECT_EQ(report->find("nope"), nullptr);

  const std::string kv = report->keyValues();
  for (const char* key : {"mlp_error_pct=", "svm_rbf_error_pct=", "svm_poly_error_pct=", "knn_error_pct=",
                          "naive_bayes_error_pct=", "parzen_error_pct=", "lda_error_pct=", "mlp_ms_per_frame=",
                          "svm_rbf_ms_per_frame=", "mlp_h6_error_pct=", "mlp_best=", "svm_rbf_over_mlp_time=",
                          "sample_count=400", "folds=4", "frame_cells=200"}) {
    EXPECT_NE(kv.find(key), std::string::npos) << key << "\n" << kv;
  }
  const std::string table = report->table();
  EXPECT_NE(table.find("parzen"), std::string::npos);
  EXPECT_NE(table.find("4-fold"), std::string::npos);
}

TEST(CrossValidation, ErrorsAreDeterministic) {
  const LabelledSet set = makeBlobsSet(20, 4, 2.0, 22);
  auto config = quickConfig();
  config.mlp_hidden_units = {3};
  std::vector<std::unique_ptr<Classifier>> a, b;
  a.push_back(std::move(makeKnnClassifier({}).value()));
  a.push_back(std::move(makeMlpClassifier({.hidden_units = 3, .iterations = 50}).value()));
  b.push_back(std::move(makeKnnClassifier({}).value()));
  b.push_back(std::move(makeMlpClassifier({.hidden_units = 3, .iterations = 50}).value()));
  const auto ra = crossValidate(set, a, config).value();
  const auto rb = crossValidate(set, b, config).value();
  for (std::size_t i = 0; i < ra.scores.size(); ++i) EXPECT_EQ(ra.scores[i].errors, rb.scores[i].errors);
}

TEST(CrossValidation, RejectsBadInput) {
  auto config = quickConfig();
  config.folds = 1;
  auto r = crossValidate(makeRingsSet(10, 0, 0.2, 1), config);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("cv.folds"), std::string::npos);
  config = quickConfig();
  config.mlp_hidden_units = {4, 4};
  EXPECT_FALSE(crossValidate(makeRingsSet(10, 0, 0.2, 1), config).ok());
  config = quickConfig();
  config.svm_rbf.c = -1.0;
  r = crossValidate(makeRingsSet(10, 0, 0.2, 1), config);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("cv.svm_rbf.c"), std::string::npos) << r.error().message;

  EXPECT_FALSE(crossValidate(makeRingsSet(0, 0, 0.2, 1), quickConfig()).ok());  // 0 samples < 4 folds
  LabelledSet one_class = makeRingsSet(10, 0, 0.2, 1);
  for (auto& s : one_class.samples) s.label = 2;
  r = crossValidate(one_class, quickConfig());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("fewer than 2 classes"), std::string::npos);
}

}  // namespace
}  // namespace farsight::learn
