#include "common/learn/mlp.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "common/grid/cost.hpp"
#include "common/learn/mlp_model.hpp"

namespace farsight::learn {
namespace {

double sigmoid(double a) { return 1.0 / (1.0 + std::exp(-a)); }

Mlp randomMlp(int inputs, int hidden, int outputs, std::uint32_t seed) {
  Mlp mlp = Mlp::create(inputs, hidden, outputs).value();
  mlp.initialise(seed);
  return mlp;
}

TEST(Mlp, CreateRejectsEmptyLayers) {
  EXPECT_FALSE(Mlp::create(0, 3, 2).ok());
  EXPECT_FALSE(Mlp::create(3, 0, 2).ok());
  EXPECT_FALSE(Mlp::create(3, 3, 0).ok());
  auto mlp = Mlp::create(8, 10, 4);
  ASSERT_TRUE(mlp.ok());
  EXPECT_EQ(mlp->weightCount(), 9 * 10 + 11 * 4);
  EXPECT_TRUE(mlp->weights().isZero());
}

TEST(Mlp, PackedWeightsFollowNetlabOrder) {
  Mlp mlp = Mlp::create(2, 3, 2).value();
  ASSERT_EQ(mlp.weightCount(), 17);
  Eigen::VectorXd w(17);
  for (int i = 0; i < 17; ++i) w(i) = i;
  ASSERT_TRUE(mlp.setWeights(w).ok());
  // W1 column-major, b1, W2 column-major, b2 (NETLAB mlppak).
  EXPECT_EQ(mlp.w1()(1, 0), 1.0);
  EXPECT_EQ(mlp.w1()(0, 2), 4.0);
  EXPECT_EQ(mlp.b1()(0), 6.0);
  EXPECT_EQ(mlp.w2()(2, 0), 11.0);
  EXPECT_EQ(mlp.w2()(0, 1), 12.0);
  EXPECT_EQ(mlp.b2()(1), 16.0);
  EXPECT_EQ(mlp.weights(), w);
  EXPECT_FALSE(mlp.setWeights(Eigen::VectorXd::Zero(16)).ok());
  w(3) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(mlp.setWeights(w).ok());
}

TEST(Mlp, ForwardMatchesHandComputation) {
  Mlp mlp = Mlp::create(1, 1, 1).value();
  Eigen::VectorXd w(4);
  w << 0.5, -0.25, 2.0, 0.1;  // W1, b1, W2, b2
  ASSERT_TRUE(mlp.setWeights(w).ok());
  const double expected = sigmoid(2.0 * std::tanh(0.5 * 1.0 - 0.25) + 0.1);
  EXPECT_NEAR(mlp.forward(Eigen::VectorXd(Eigen::VectorXd::Constant(1, 1.0)))(0), expected, 1e-15);

  Mlp wide = randomMlp(3, 5, 4, 11);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(6, 3);
  const Eigen::MatrixXd y = wide.forward(x);
  ASSERT_EQ(y.rows(), 6);
  ASSERT_EQ(y.cols(), 4);
  for (int n = 0; n < 6; ++n) {
    const Eigen::RowVectorXd z = ((x.row(n) * wide.w1() + wide.b1()).array().tanh()).matrix();
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(y(n, k), sigmoid(z.dot(wide.w2().col(k)) + wide.b2()(k)), 1e-14);
    }
    EXPECT_LT((wide.forward(Eigen::VectorXd(x.row(n).transpose())) - y.row(n).transpose()).norm(), 1e-14);
  }
  const Eigen::MatrixXf yf = wide.forward(Eigen::MatrixXf(x.cast<float>()));
  EXPECT_LT((yf.cast<double>() - y).cwiseAbs().maxCoeff(), 1e-5);  // float fast path
}

TEST(Mlp, InitialisationIsSeededWithNetlabScales) {
  const Mlp a = randomMlp(8, 200, 50, 3);
  const Mlp b = randomMlp(8, 200, 50, 3);
  const Mlp c = randomMlp(8, 200, 50, 4);
  EXPECT_EQ(a.weights(), b.weights());
  EXPECT_NE(a.weights(), c.weights());
  // First layer ~ N(0, 1/(8+1)), second ~ N(0, 1/(200+1)); 1800 and 10050 draws.
  const double var1 = (a.w1().array().square().sum() + a.b1().squaredNorm()) / (9.0 * 200.0);
  const double var2 = (a.w2().array().square().sum() + a.b2().squaredNorm()) / (201.0 * 50.0);
  EXPECT_NEAR(var1, 1.0 / 9.0, 0.1 / 9.0);
  EXPECT_NEAR(var2, 1.0 / 201.0, 0.1 / 201.0);
}

TEST(Mlp, ErrorOfZeroNetworkIsNKLn2) {
  // All outputs 0.5: each output's cross-entropy is ln 2 whatever the target.
  const Mlp mlp = Mlp::create(3, 4, 2).value();
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(5, 3);
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(5, 2);
  t.col(0).setOnes();
  EXPECT_NEAR(mlp.error(x, t, Eigen::VectorXd(), 0.0, nullptr), 5 * 2 * std::log(2.0), 1e-12);
  Eigen::VectorXd weights(5);
  weights << 1, 0, 2, 0, 1;
  EXPECT_NEAR(mlp.error(x, t, weights, 0.0, nullptr), 4 * 2 * std::log(2.0), 1e-12);
}

TEST(Mlp, ErrorIsStableForSaturatedOutputs) {
  Mlp mlp = Mlp::create(1, 1, 1).value();
  Eigen::VectorXd w(4);
  w << 0.0, 0.0, 0.0, 800.0;  // a = 800: y = 1 in double
  ASSERT_TRUE(mlp.setWeights(w).ok());
  const Eigen::MatrixXd x = Eigen::MatrixXd::Zero(1, 1);
  // Target 0: -ln(1 - y) = softplus(800) = 800 exactly, not inf.
  EXPECT_NEAR(mlp.error(x, Eigen::MatrixXd::Zero(1, 1), Eigen::VectorXd(), 0.0, nullptr), 800.0, 1e-9);
  EXPECT_NEAR(mlp.error(x, Eigen::MatrixXd::Ones(1, 1), Eigen::VectorXd(), 0.0, nullptr), 0.0, 1e-300);
}

TEST(Mlp, GradientMatchesCentralFiniteDifferences) {
  const Mlp mlp = randomMlp(3, 4, 3, 21);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(7, 3) * 2.0;
  Eigen::MatrixXd t(7, 3);
  for (int i = 0; i < t.size(); ++i) t(i) = u(rng);
  Eigen::VectorXd sample_weights(7);
  for (int i = 0; i < 7; ++i) sample_weights(i) = 0.5 + u(rng);
  const double decay = 0.3;

  Eigen::VectorXd gradient;
  mlp.error(x, t, sample_weights, decay, &gradient);
  const Eigen::VectorXd w0 = mlp.weights();
  Mlp probe = mlp;
  const double h = 1e-6;
  for (int i = 0; i < w0.size(); ++i) {
    Eigen::VectorXd w = w0;
    w(i) += h;
    ASSERT_TRUE(probe.setWeights(w).ok());
    const double ep = probe.error(x, t, sample_weights, decay, nullptr);
    w(i) -= 2 * h;
    ASSERT_TRUE(probe.setWeights(w).ok());
    const double em = probe.error(x, t, sample_weights, decay, nullptr);
    const double numeric = (ep - em) / (2 * h);
    EXPECT_NEAR(gradient(i), numeric, 1e-7 * std::max(1.0, std::abs(numeric))) << "weight " << i;
  }
}

TEST(MlpCost, WeightedMeanOfClassCosts) {
  const std::span<const double> s(grid::kClassCosts);
  EXPECT_DOUBLE_EQ(costFromActivations(Eigen::Vector4d(1, 0, 0, 0), s), 25.0);
  EXPECT_DOUBLE_EQ(costFromActivations(Eigen::Vector4d(0, 0, 0, 0.3), s), 255.0);
  EXPECT_DOUBLE_EQ(costFromActivations(Eigen::Vector4d(0.5, 0.5, 0.5, 0.5), s), (25.0 + 100 + 150 + 255) / 4);
  // H §II.A: sum a_i s_i / sum a_i.
  EXPECT_DOUBLE_EQ(costFromActivations(Eigen::Vector4d(0.2, 0.6, 0.1, 0.1), s),
                   (0.2 * 25 + 0.6 * 100 + 0.1 * 150 + 0.1 * 255) / 1.0);
  EXPECT_DOUBLE_EQ(costFromActivations(Eigen::Vector4d::Zero(), s), 132.5);  // underflow guard

  Eigen::MatrixXf a(2, 4);
  a << 0.9f, 0.1f, 0.0f, 0.0f,  //
      0.0f, 0.0f, 0.5f, 0.5f;
  const Eigen::VectorXf c = costsFromActivations(a, s);
  EXPECT_NEAR(c(0), (0.9 * 25 + 0.1 * 100) / 1.0, 1e-4);
  EXPECT_NEAR(c(1), 202.5, 1e-4);
}

}  // namespace
}  // namespace farsight::learn
