#include "common/learn/scg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace farsight::learn {

Status ScgConfig::validate() const {
  if (max_iterations < 1) return makeError("scg.max_iterations: must be >= 1");
  if (!(x_tolerance >= 0.0)) return makeError("scg.x_tolerance: must be >= 0");
  if (!(f_tolerance >= 0.0)) return makeError("scg.f_tolerance: must be >= 0");
  return okStatus();
}

std::string_view toString(ScgStop stop) {
  switch (stop) {
    case ScgStop::kTolerance: return "tolerance";
    case ScgStop::kZeroGradient: return "zero_gradient";
    case ScgStop::kZeroDirection: return "zero_direction";
    case ScgStop::kIterationLimit: return "iteration_limit";
    case ScgStop::kCallback: return "callback";
    case ScgStop::kNonFiniteGradient: return "non_finite_gradient";
  }
  return "unknown";
}

Result<ScgResult> minimiseScg(const Objective& objective, const Eigen::VectorXd& x0, const ScgConfig& config,
                              const ScgCallback& callback) {
  if (auto st = config.validate(); !st) return st.error();
  if (x0.size() == 0) return makeError("scg: empty starting point");
  if (!x0.allFinite()) return makeError("scg: starting point is not finite");

  // Constants of NETLAB scg.m / Møller 1993.
  constexpr double kSigma0 = 1.0e-4;  // finite-difference step scale
  constexpr double kBetaMin = 1.0e-15;
  constexpr double kBetaMax = 1.0e100;
  constexpr double kEps = std::numeric_limits<double>::epsilon();

  ScgResult r;
  r.x = x0;
  Eigen::VectorXd grad_new;
  double f_old = objective(r.x, &grad_new);
  ++r.gradient_evaluations;
  if (!std::isfinite(f_old) || !grad_new.allFinite() || grad_new.size() != x0.size()) {
    return makeError("scg: objective or gradient not finite (or wrong size) at the starting point");
  }
  double f_now = f_old;
  Eigen::VectorXd grad_old = grad_new;
  Eigen::VectorXd d = -grad_new;  // search direction
  Eigen::VectorXd grad_plus, x_plus, x_new;
  bool success = true;  // forces the directional derivatives on the first pass
  int successes = 0;    // since the last restart
  double beta = 1.0;
  double mu = 0.0, kappa = 0.0, theta = 0.0;
  const auto n_params = static_cast<int>(x0.size());

  auto finish = [&](ScgStop stop) {
    r.value = f_now;
    r.stop = stop;
    return r;
  };

  for (int j = 1; j <= config.max_iterations; ++j) {
    r.iterations = j;
    if (success) {
      // First and second directional derivatives along d; the second by a
      // finite difference of gradients at distance sigma.
      mu = d.dot(grad_new);
      if (mu >= 0.0) {  // not a descent direction: restart along -g
        d = -grad_new;
        mu = d.dot(grad_new);
      }
      kappa = d.squaredNorm();
      if (kappa < kEps) return finish(ScgStop::kZeroDirection);
      const double sigma = kSigma0 / std::sqrt(kappa);
      x_plus = r.x + sigma * d;
      objective(x_plus, &grad_plus);
      ++r.gradient_evaluations;
      if (!grad_plus.allFinite()) return finish(ScgStop::kNonFiniteGradient);
      theta = d.dot(grad_plus - grad_new) / sigma;
    }

    // Scale the curvature so the quadratic model is positive definite.
    double delta = theta + beta * kappa;
    if (delta <= 0.0) {
      delta = beta * kappa;
      beta = beta - theta / kappa;
    }
    const double alpha = -mu / delta;

    // Comparison ratio: actual over predicted reduction.
    x_new = r.x + alpha * d;
    const double f_new = objective(x_new, nullptr);
    ++r.function_evaluations;
    const double ratio = std::isfinite(f_new) ? 2.0 * (f_new - f_old) / (alpha * mu)
                                              : -std::numeric_limits<double>::infinity();
    if (ratio >= 0.0) {
      success = true;
      ++successes;
      r.x = x_new;
      f_now = f_new;
    } else {
      success = false;
      f_now = f_old;
    }

    if (callback && !callback(ScgProgress{j, config.max_iterations, f_now, beta, success})) {
      return finish(ScgStop::kCallback);
    }

    if (success) {
      if ((alpha * d).cwiseAbs().maxCoeff() < config.x_tolerance && std::abs(f_new - f_old) < config.f_tolerance) {
        return finish(ScgStop::kTolerance);
      }
      f_old = f_new;
      grad_old = grad_new;
      objective(r.x, &grad_new);
      ++r.gradient_evaluations;
      if (!grad_new.allFinite()) return finish(ScgStop::kNonFiniteGradient);
      if (grad_new.squaredNorm() == 0.0) return finish(ScgStop::kZeroGradient);
    }

    // Trust-region style adaptation of beta.
    if (ratio < 0.25) beta = std::min(4.0 * beta, kBetaMax);
    if (ratio > 0.75) beta = std::max(0.5 * beta, kBetaMin);

    if (successes == n_params) {
      d = -grad_new;
      successes = 0;
    } else if (success) {
      const double gamma = (grad_old - grad_new).dot(grad_new) / mu;  // Polak-Ribiere, as scg.m
      d = gamma * d - grad_new;
    }
  }
  return finish(ScgStop::kIterationLimit);
}

}  // namespace farsight::learn
