#include "common/learn/train.hpp"

#include <gtest/gtest.h>

#include "common/learn/synthetic.hpp"

namespace farsight::learn {
namespace {

// Fraction of `set` the model misclassifies [%].
double errorPct(const MlpModel& model, const LabelledSet& set) {
  const Eigen::VectorXi predicted = model.classes(Eigen::MatrixXf(set.featureMatrix().cast<float>())).value();
  return 100.0 * (predicted.array() != set.labels().array()).cast<double>().mean();
}

TEST(Train, MlpLearnsFourConcentricRings) {
  // Rings of radius 1..4 with radial noise 0.1: classes are 10 sigma apart,
  // so a good fit errs on well under 1% (not linearly separable: a linear
  // model is at chance, see classifiers_test).
  const LabelledSet training = makeRingsSet(150, 1, 0.1, 1);
  const LabelledSet held_out = makeRingsSet(150, 1, 0.1, 2);
  TrainConfig config;
  config.hidden_units = 12;
  config.iterations = 400;
  int progress_calls = 0;
  auto trained = train(training, config, [&](const TrainProgress& p) {
    EXPECT_EQ(p.max_iterations, 400);
    ++progress_calls;
    return true;
  });
  ASSERT_TRUE(trained.ok()) << trained.error().message;
  const auto& report = trained->report;
  EXPECT_EQ(progress_calls, report.iterations);
  EXPECT_LT(report.training_error_pct, 2.0) << report.text(training.class_names);
  EXPECT_LT(errorPct(trained->model, held_out), 3.0);
  EXPECT_EQ(report.confusion.sum(), training.size());
  EXPECT_NEAR(report.training_error_pct, 100.0 * (1.0 - report.confusion.trace() / 600.0), 1e-9);

  const auto& info = trained->model.training;
  EXPECT_EQ(info.data_set, training.name);
  EXPECT_EQ(info.sample_count, 600);
  EXPECT_EQ(info.hidden_units, 12);
  EXPECT_EQ(info.seed, 1u);
  EXPECT_EQ(trained->model.class_costs, (std::vector<double>{25, 100, 150, 255}));
  EXPECT_EQ(trained->model.input_names, training.feature_names);
  // Costs: the inner ring is cheap, the outer one lethal.
  Eigen::MatrixXf probe(2, 3);
  probe << 1.0f, 0.0f, 0.0f,  //
      0.0f, -4.0f, 0.0f;
  const Eigen::VectorXf costs = trained->model.costs(probe).value();
  EXPECT_LT(costs(0), 40.0f);
  EXPECT_GT(costs(1), 230.0f);
}

TEST(Train, IsDeterministicInTheSeed) {
  const LabelledSet set = makeRingsSet(30, 0, 0.2, 3);
  TrainConfig config;
  config.hidden_units = 4;
  config.iterations = 30;
  const auto a = train(set, config).value();
  const auto b = train(set, config).value();
  EXPECT_EQ(a.model.mlp.weights(), b.model.mlp.weights());
  config.seed = 2;
  const auto c = train(set, config).value();
  EXPECT_NE(a.model.mlp.weights(), c.model.mlp.weights());
}

TEST(Train, CallbackStopsEarlyAndKeepsTheModel) {
  const LabelledSet set = makeRingsSet(30, 0, 0.2, 3);
  TrainConfig config;
  config.iterations = 100;
  auto trained = train(set, config, [](const TrainProgress& p) { return p.iteration < 3; });
  ASSERT_TRUE(trained.ok());
  EXPECT_EQ(trained->report.iterations, 3);
  EXPECT_EQ(trained->report.stop, ScgStop::kCallback);
  EXPECT_TRUE(trained->model.validate().ok());
}

TEST(Train, ZeroWeightSamplesAreIgnored) {
  const LabelledSet clean = makeRingsSet(20, 0, 0.2, 4);
  LabelledSet noisy = clean;
  for (int i = 0; i < 10; ++i) {
    LabelledSample s;
    s.features = {0.0, 0.0};
    s.label = 3;  // contradicts the inner ring
    s.weight = 0.0;
    noisy.samples.push_back(s);
  }
  TrainConfig config;
  config.hidden_units = 5;
  config.iterations = 40;
  const auto a = train(clean, config).value();
  const auto b = train(noisy, config).value();
  // Summation order may differ in the last bit, so compare outputs, not weights.
  Eigen::MatrixXf probe = clean.featureMatrix().cast<float>();
  EXPECT_EQ(a.model.classes(probe).value(), b.model.classes(probe).value());
  config.use_sample_weights = false;
  const auto c = train(noisy, config).value();
  EXPECT_GT(c.report.error, b.report.error);  // the contradicting points now count
}

TEST(Train, RejectsBadConfigAndData) {
  const LabelledSet set = makeRingsSet(5, 0, 0.2, 5);
  TrainConfig config;
  config.hidden_units = 0;
  auto r = train(set, config);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("train.hidden_units"), std::string::npos);
  config = TrainConfig{};
  config.weight_decay = -1.0;
  EXPECT_FALSE(train(set, config).ok());
  config = TrainConfig{};
  config.class_costs = {1.0, 2.0};  // 4 classes
  r = train(set, config);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("train.class_costs"), std::string::npos);

  LabelledSet three = set;
  three.class_names.pop_back();
  for (auto& s : three.samples) s.label = s.label % 3;
  EXPECT_FALSE(train(three, TrainConfig{}).ok());  // default costs need 4 classes
  config = TrainConfig{};
  config.class_costs = {25, 100, 255};
  EXPECT_TRUE(train(three, config).ok());

  LabelledSet bad = set;
  bad.samples[3].features[1] = std::numeric_limits<double>::infinity();
  r = train(bad, TrainConfig{});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("samples[3]"), std::string::npos) << r.error().message;
  bad = set;
  bad.samples.resize(1);
  EXPECT_FALSE(train(bad, TrainConfig{}).ok());
}

TEST(Train, ReportTextNamesClasses) {
  TrainReport report;
  report.confusion = Eigen::MatrixXi::Identity(2, 2);
  const std::string text = report.text({"low", "lethal"});
  EXPECT_NE(text.find("lethal"), std::string::npos);
  EXPECT_NE(text.find("training_error_pct"), std::string::npos);
}

TEST(MlpModel, RejectsBadFeatures) {
  const LabelledSet set = makeRingsSet(10, 0, 0.2, 6);
  TrainConfig config;
  config.iterations = 5;
  const auto model = train(set, config).value().model;
  EXPECT_FALSE(model.costs(Eigen::MatrixXf::Zero(3, 3)).ok());
  Eigen::MatrixXf nan = Eigen::MatrixXf::Zero(3, 2);
  nan(2, 1) = std::numeric_limits<float>::quiet_NaN();
  auto r = model.costs(nan);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("row 2 column 1"), std::string::npos) << r.error().message;
  EXPECT_FALSE(model.cost(Eigen::VectorXd::Zero(5)).ok());
  // Single-sample double path agrees with the float batch path.
  const Eigen::VectorXd x = Eigen::Vector2d(1.5, -0.5);
  EXPECT_NEAR(model.cost(x).value(), model.costs(Eigen::MatrixXf(x.transpose().cast<float>())).value()(0), 1e-3);
}

}  // namespace
}  // namespace farsight::learn
