#include "common/learn/standardizer.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace farsight::learn {
namespace {

TEST(Standardizer, FitsPopulationMomentsAndMapsToZeroMeanUnitVariance) {
  Eigen::MatrixXd x(4, 2);
  x << 1, 10,  //
      2, 20,   //
      3, 30,   //
      4, 40;
  auto s = Standardizer::fit(x);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_DOUBLE_EQ(s->mean()(0), 2.5);
  EXPECT_DOUBLE_EQ(s->mean()(1), 25.0);
  EXPECT_DOUBLE_EQ(s->stddev()(0), std::sqrt(1.25));  // population: sum of squares 5 / 4
  EXPECT_DOUBLE_EQ(s->stddev()(1), std::sqrt(125.0));
  const Eigen::MatrixXd z = s->apply(x).value();
  for (int c = 0; c < 2; ++c) {
    EXPECT_NEAR(z.col(c).mean(), 0.0, 1e-12);
    EXPECT_NEAR(z.col(c).squaredNorm() / 4.0, 1.0, 1e-12);
  }
  EXPECT_NEAR(z(0, 0), -1.5 / std::sqrt(1.25), 1e-12);
  EXPECT_TRUE(s->constantInputs().empty());
}

TEST(Standardizer, ConstantInputMapsToZeroEverywhere) {
  Eigen::MatrixXd x(3, 2);
  x << 1, 7,  //
      2, 7,   //
      3, 7;
  auto s = Standardizer::fit(x);
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s->constantInputs(), std::vector<int>{1});
  Eigen::MatrixXd probe(2, 2);
  probe << 0, 7,  //
      0, 1000;
  const Eigen::MatrixXd z = s->apply(probe).value();
  EXPECT_EQ(z(0, 1), 0.0);
  EXPECT_EQ(z(1, 1), 0.0);  // never a division by ~0
  EXPECT_TRUE(z.allFinite());
}

TEST(Standardizer, FloatPathMatchesDouble) {
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(50, 3) * 5.0;
  x.col(1).array() += 100.0;
  auto s = Standardizer::fit(x);
  ASSERT_TRUE(s.ok());
  const Eigen::MatrixXd zd = s->apply(x).value();
  const Eigen::MatrixXf zf = s->apply(Eigen::MatrixXf(x.cast<float>())).value();
  EXPECT_LT((zd - zf.cast<double>()).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(Standardizer, RejectsBadInput) {
  EXPECT_FALSE(Standardizer::fit(Eigen::MatrixXd(0, 3)).ok());
  EXPECT_FALSE(Standardizer::fit(Eigen::MatrixXd(3, 0)).ok());
  Eigen::MatrixXd x = Eigen::MatrixXd::Ones(3, 2);
  x(2, 1) = std::numeric_limits<double>::quiet_NaN();
  auto bad = Standardizer::fit(x);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("sample 2 input 1"), std::string::npos) << bad.error().message;

  auto s = Standardizer::fit(Eigen::MatrixXd::Random(5, 2));
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s->apply(Eigen::MatrixXd(Eigen::MatrixXd::Zero(5, 3))).ok());
  EXPECT_FALSE(s->apply(Eigen::MatrixXf(Eigen::MatrixXf::Zero(5, 1))).ok());

  EXPECT_FALSE(Standardizer::fromMoments(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(3)).ok());
  EXPECT_FALSE(Standardizer::fromMoments(Eigen::VectorXd::Zero(2), -Eigen::VectorXd::Ones(2)).ok());
  EXPECT_FALSE(Standardizer::fromMoments(Eigen::VectorXd(), Eigen::VectorXd()).ok());
}

TEST(Standardizer, FromMomentsReproducesFit) {
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(20, 3);
  auto fitted = Standardizer::fit(x).value();
  auto restored = Standardizer::fromMoments(fitted.mean(), fitted.stddev()).value();
  EXPECT_EQ(fitted.apply(x).value(), restored.apply(x).value());
}

}  // namespace
}  // namespace farsight::learn
