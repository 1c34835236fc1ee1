#include "common/learn/scg.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

namespace farsight::learn {
namespace {

TEST(Scg, MinimisesAnIllConditionedQuadratic) {
  // f = 0.5 x'Ax - b'x, minimum at A^-1 b; condition number ~100.
  Eigen::MatrixXd m = Eigen::MatrixXd::Random(6, 6);
  Eigen::MatrixXd a = m * m.transpose() + 0.05 * Eigen::MatrixXd::Identity(6, 6);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(6, -1.0, 2.0);
  const Eigen::VectorXd solution = a.ldlt().solve(b);
  const Objective f = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g != nullptr) *g = a * x - b;
    return 0.5 * x.dot(a * x) - b.dot(x);
  };
  ScgConfig config;
  config.max_iterations = 500;
  config.x_tolerance = 1e-10;
  config.f_tolerance = 1e-14;
  auto r = minimiseScg(f, Eigen::VectorXd::Zero(6), config);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_LT((r->x - solution).norm(), 1e-6 * std::max(1.0, solution.norm()));
  EXPECT_NEAR(r->value, -0.5 * b.dot(solution), 1e-9);
  EXPECT_NE(r->stop, ScgStop::kIterationLimit) << toString(r->stop);
}

TEST(Scg, MinimisesRosenbrockFromTheClassicStart) {
  const Objective rosenbrock = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    const double a = 1.0 - x(0), b = x(1) - x(0) * x(0);
    if (g != nullptr) {
      g->resize(2);
      (*g)(0) = -2.0 * a - 400.0 * x(0) * b;
      (*g)(1) = 200.0 * b;
    }
    return a * a + 100.0 * b * b;
  };
  ScgConfig config;
  config.max_iterations = 2000;
  config.x_tolerance = 1e-10;
  config.f_tolerance = 1e-16;
  auto r = minimiseScg(rosenbrock, Eigen::Vector2d(-1.2, 1.0), config);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_NEAR(r->x(0), 1.0, 1e-4);
  EXPECT_NEAR(r->x(1), 1.0, 1e-4);
  EXPECT_LT(r->value, 1e-8);
  EXPECT_LT(r->iterations, 2000);
}

TEST(Scg, ValueNeverIncreasesAndCallbackCanStop) {
  const Objective bowl = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g != nullptr) *g = 4.0 * x.array().cube().matrix() + x;
    return x.array().pow(4).sum() + 0.5 * x.squaredNorm();
  };
  double last = std::numeric_limits<double>::infinity();
  int calls = 0;
  ScgConfig config;
  config.max_iterations = 50;
  auto r = minimiseScg(bowl, Eigen::VectorXd::Constant(4, 3.0), config, [&](const ScgProgress& p) {
    EXPECT_LE(p.value, last);
    EXPECT_EQ(p.iteration, calls + 1);
    EXPECT_EQ(p.max_iterations, 50);
    last = p.value;
    return ++calls < 5;
  });
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->stop, ScgStop::kCallback);
  EXPECT_EQ(r->iterations, 5);
  EXPECT_EQ(calls, 5);
  EXPECT_EQ(r->value, last);
}

TEST(Scg, TreatsNonFiniteTrialValuesAsFailedSteps) {
  // Pseudo-Huber bowl around 1.5, undefined (NaN) beyond x = 1.6: its small
  // curvature far from the minimum makes SCG's growing steps overshoot into
  // the NaN region; those trials must be rejected, not stall the search.
  int nan_trials = 0;
  const Objective f = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (x(0) > 1.6) {
      ++nan_trials;
      return std::numeric_limits<double>::quiet_NaN();
    }
    const double r = x(0) - 1.5;
    const double s = std::sqrt(0.01 + r * r);
    if (g != nullptr) *g = Eigen::VectorXd::Constant(1, r / s);
    return s;
  };
  ScgConfig config;
  config.max_iterations = 300;
  config.x_tolerance = 1e-9;
  config.f_tolerance = 1e-12;
  auto r = minimiseScg(f, Eigen::VectorXd::Constant(1, -20.0), config);
  ASSERT_TRUE(r.ok());
  EXPECT_GT(nan_trials, 0);
  EXPECT_NEAR(r->x(0), 1.5, 1e-4);
  EXPECT_TRUE(std::isfinite(r->value));
}

TEST(Scg, RejectsBadSetup) {
  const Objective ok = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g != nullptr) *g = x;
    return 0.5 * x.squaredNorm();
  };
  ScgConfig config;
  config.max_iterations = 0;
  EXPECT_FALSE(minimiseScg(ok, Eigen::VectorXd::Ones(2), config).ok());
  EXPECT_FALSE(minimiseScg(ok, Eigen::VectorXd(), ScgConfig{}).ok());
  Eigen::VectorXd nan_start = Eigen::VectorXd::Ones(2);
  nan_start(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(minimiseScg(ok, nan_start, ScgConfig{}).ok());
  const Objective nan_value = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g != nullptr) *g = x;
    return std::numeric_limits<double>::quiet_NaN();
  };
  EXPECT_FALSE(minimiseScg(nan_value, Eigen::VectorXd::Ones(2), ScgConfig{}).ok());
}

TEST(Scg, StopsAtAnExactStationaryPoint) {
  const Objective ok = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g != nullptr) *g = x;
    return 0.5 * x.squaredNorm();
  };
  auto r = minimiseScg(ok, Eigen::VectorXd::Zero(3), ScgConfig{});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->stop, ScgStop::kZeroDirection);
  EXPECT_EQ(r->value, 0.0);
}

}  // namespace
}  // namespace farsight::learn
