#include "common/learn/saliency.hpp"

#include <random>

#include <gtest/gtest.h>

#include "common/learn/train.hpp"

namespace farsight::learn {
namespace {

Mlp randomMlp(int inputs, int hidden, int outputs, std::uint32_t seed) {
  Mlp mlp = Mlp::create(inputs, hidden, outputs).value();
  mlp.initialise(seed);
  // Larger weights than the initialisation so the tanh units bend.
  EXPECT_TRUE(mlp.setWeights(2.0 * mlp.weights()).ok());
  return mlp;
}

// d y_nk / d w for every weight by central differences: (N*K) x W.
Eigen::MatrixXd outputJacobian(const Mlp& mlp, const Eigen::MatrixXd& x) {
  const Eigen::VectorXd w0 = mlp.weights();
  const auto nk = x.rows() * mlp.outputCount();
  Eigen::MatrixXd j(nk, w0.size());
  Mlp probe = mlp;
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < w0.size(); ++i) {
    Eigen::VectorXd w = w0;
    w(i) += h;
    EXPECT_TRUE(probe.setWeights(w).ok());
    const Eigen::MatrixXd yp = probe.forward(x);
    w(i) -= 2 * h;
    EXPECT_TRUE(probe.setWeights(w).ok());
    const Eigen::MatrixXd ym = probe.forward(x);
    const Eigen::MatrixXd dy = (yp - ym) / (2 * h);
    j.col(i) = Eigen::Map<const Eigen::VectorXd>(dy.data(), nk);
  }
  return j;
}

TEST(DiagonalHessian, EqualsGaussNewtonDiagonalFromTheJacobian) {
  const Mlp mlp = randomMlp(3, 4, 2, 31);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(9, 3) * 1.5;
  const Eigen::MatrixXd j = outputJacobian(mlp, x);
  const Eigen::MatrixXd y = mlp.forward(x);
  const Eigen::VectorXd slope = Eigen::Map<const Eigen::VectorXd>(Eigen::MatrixXd(y.array() * (1.0 - y.array())).data(), y.size());
  // J = 0.5 |t - y|^2: GN Hessian J_y' J_y. Cross-entropy: J_a' diag(y(1-y)) J_a, J_a = J_y / (y(1-y)).
  const Eigen::VectorXd gn_sse = j.array().square().colwise().sum().transpose();
  const Eigen::VectorXd gn_ce = (j.array().square().colwise() / slope.array()).colwise().sum().transpose();
  const Eigen::VectorXd sse = diagonalHessian(mlp, x, SaliencyError::kSumSquared);
  const Eigen::VectorXd ce = diagonalHessian(mlp, x, SaliencyError::kCrossEntropy);
  ASSERT_EQ(sse.size(), mlp.weightCount());
  for (Eigen::Index i = 0; i < sse.size(); ++i) {
    EXPECT_NEAR(sse(i), gn_sse(i), 1e-7 * std::max(1.0, gn_sse(i))) << "weight " << i;
    EXPECT_NEAR(ce(i), gn_ce(i), 1e-7 * std::max(1.0, gn_ce(i))) << "weight " << i;
  }
}

TEST(DiagonalHessian, IsExactForOutputWeightsUnderCrossEntropy) {
  // The output pre-activations are linear in W2 and b2 and the cross-entropy's
  // curvature in them is y(1-y) with no residual term: Gauss-Newton is exact there.
  const Mlp mlp = randomMlp(2, 3, 2, 32);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(6, 2);
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(6, 2);
  t.col(1).head(3).setOnes();
  const Eigen::VectorXd ce = diagonalHessian(mlp, x, SaliencyError::kCrossEntropy);
  const Eigen::VectorXd w0 = mlp.weights();
  Mlp probe = mlp;
  const double h = 1e-4;
  const double e0 = mlp.error(x, t, Eigen::VectorXd(), 0.0, nullptr);
  const int first_output_weight = (2 + 1) * 3;
  for (int i = first_output_weight; i < mlp.weightCount(); ++i) {
    Eigen::VectorXd w = w0;
    w(i) += h;
    ASSERT_TRUE(probe.setWeights(w).ok());
    const double ep = probe.error(x, t, Eigen::VectorXd(), 0.0, nullptr);
    w(i) -= 2 * h;
    ASSERT_TRUE(probe.setWeights(w).ok());
    const double em = probe.error(x, t, Eigen::VectorXd(), 0.0, nullptr);
    EXPECT_NEAR(ce(i), (ep - 2 * e0 + em) / (h * h), 1e-5) << "weight " << i;
  }
}

// Label from thresholds on x0 + 0.35 x1 (independent inputs): x0 decides,
// x1 matters less, x2 is pure noise.
LabelledSet saliencySet(int n, std::uint32_t seed) {
  LabelledSet set;
  set.name = "saliency";
  set.feature_names = {"signal", "weak", "noise"};
  set.class_names = {"low", "intermediate", "high", "lethal"};
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    LabelledSample sample;
    sample.features = {normal(rng), normal(rng), normal(rng)};
    const double s = sample.features[0] + 0.35 * sample.features[1];
    sample.label = s < -0.7 ? 0 : (s < 0.0 ? 1 : (s < 0.7 ? 2 : 3));
    set.samples.push_back(sample);
  }
  return set;
}

TEST(OcdSaliency, RanksTheInformativeInputFirstAndNoiseLast) {
  const LabelledSet set = saliencySet(400, 33);
  TrainConfig config;
  config.hidden_units = 6;
  config.iterations = 200;
  config.weight_decay = 0.1;
  const auto model = train(set, config).value().model;
  for (auto error : {SaliencyError::kSumSquared, SaliencyError::kCrossEntropy}) {
    auto s = ocdSaliency(model, set, error);
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_DOUBLE_EQ(s->normalised(0), 1.0);
    EXPECT_LT(s->normalised(1), 0.6);
    EXPECT_LT(5.0 * s->normalised(2), s->normalised(1));
    EXPECT_GE(s->normalised.minCoeff(), 0.0);
    EXPECT_NE(s->keyValues().find("signal=1.000"), std::string::npos) << s->keyValues();
  }
}

TEST(OcdSaliency, MatchesEquationsNineAndEleven) {
  // An input whose outgoing weights are zero has zero saliency; the others
  // follow 0.5 * sum_j H_jj w_j^2 over their fan-out.
  const LabelledSet set = saliencySet(50, 34);
  TrainConfig config;
  config.iterations = 20;
  MlpModel model = train(set, config).value().model;
  Eigen::VectorXd w = model.mlp.weights();
  const int d = 3;
  for (int j = 0; j < model.mlp.hiddenCount(); ++j) w(j * d + 2) = 0.0;  // W1(2, j)
  ASSERT_TRUE(model.mlp.setWeights(w).ok());
  const auto s = ocdSaliency(model, set).value();
  EXPECT_EQ(s.raw(2), 0.0);
  const Eigen::MatrixXd x = model.standardizer.apply(set.featureMatrix()).value();
  const Eigen::VectorXd h = diagonalHessian(model.mlp, x, SaliencyError::kSumSquared);
  double expected0 = 0.0;
  for (int j = 0; j < model.mlp.hiddenCount(); ++j) expected0 += 0.5 * h(j * d) * w(j * d) * w(j * d);
  EXPECT_NEAR(s.raw(0), expected0, 1e-12 * std::max(1.0, expected0));
  EXPECT_DOUBLE_EQ(s.normalised.maxCoeff(), 1.0);
}

TEST(OcdSaliency, RejectsMismatchedData) {
  const LabelledSet set = saliencySet(30, 35);
  TrainConfig config;
  config.iterations = 5;
  const auto model = train(set, config).value().model;
  LabelledSet renamed = set;
  renamed.feature_names[2] = "other";
  EXPECT_FALSE(ocdSaliency(model, renamed).ok());
  LabelledSet empty = set;
  empty.samples.clear();
  EXPECT_FALSE(ocdSaliency(model, empty).ok());
}

}  // namespace
}  // namespace farsight::learn
