#include "common/learn/scg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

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

namespace {

// Constants of NETLAB scg.m / Møller 1993.
constexpr double kSigma0 = 1.0e-4;  // finite-difference step scale
constexpr double kBetaMin = 1.0e-15;
constexpr double kBetaMax = 1.0e100;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// One minimisation's state, named as in scg.m; each method is one step of
// its main loop, in the order minimiseScg calls them.
struct ScgState {
  ScgState(const Objective& objective_in, ScgResult& result) : objective(objective_in), r(result) {}

  const Objective& objective;
  ScgResult& r;
  double f_old = 0.0, f_now = 0.0;
  Eigen::VectorXd grad_new, grad_old;
  Eigen::VectorXd d;  // search direction
  Eigen::VectorXd grad_plus, x_plus, x_new;
  bool success = true;  // forces the directional derivatives on the first pass
  int successes = 0;    // since the last restart
  double beta = 1.0;
  double mu = 0.0, kappa = 0.0, theta = 0.0;

  // First and second directional derivatives along d; the second by a
  // finite difference of gradients at distance sigma.
  std::optional<ScgStop> directionalDerivatives() {
    mu = d.dot(grad_new);
    if (mu >= 0.0) {  // not a descent direction: restart along -g
      d = -grad_new;
      mu = d.dot(grad_new);
    }
    kappa = d.squaredNorm();
    if (kappa < kEps) return ScgStop::kZeroDirection;
    const double sigma = kSigma0 / std::sqrt(kappa);
    x_plus = r.x + sigma * d;
    objective(x_plus, &grad_plus);
    ++r.gradient_evaluations;
    if (!grad_plus.allFinite()) return ScgStop::kNonFiniteGradient;
    theta = d.dot(grad_plus - grad_new) / sigma;
    return std::nullopt;
  }

  // The step length along d, with the curvature scaled so the quadratic
  // model is positive definite.
  double stepLength() {
    double delta = theta + beta * kappa;
    if (delta <= 0.0) {
      delta = beta * kappa;
      beta = beta - theta / kappa;
    }
    return -mu / delta;
  }

  // Tries x + alpha d: accepted when the comparison ratio (actual over
  // predicted reduction) is >= 0. Returns the ratio; f_new: the value there.
  double tryStep(double alpha, double& f_new) {
    x_new = r.x + alpha * d;
    f_new = objective(x_new, nullptr);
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
    return ratio;
  }

  // After an accepted step: the tolerance test, then the gradient there.
  std::optional<ScgStop> afterSuccess(double alpha, double f_new, const ScgConfig& config) {
    if ((alpha * d).cwiseAbs().maxCoeff() < config.x_tolerance && std::abs(f_new - f_old) < config.f_tolerance) {
      return ScgStop::kTolerance;
    }
    f_old = f_new;
    grad_old = grad_new;
    objective(r.x, &grad_new);
    ++r.gradient_evaluations;
    if (!grad_new.allFinite()) return ScgStop::kNonFiniteGradient;
    if (grad_new.squaredNorm() == 0.0) return ScgStop::kZeroGradient;
    return std::nullopt;
  }

  // Trust-region style adaptation of beta.
  void adaptBeta(double ratio) {
    if (ratio < 0.25) beta = std::min(4.0 * beta, kBetaMax);
    if (ratio > 0.75) beta = std::max(0.5 * beta, kBetaMin);
  }

  // Restart along -g every n_params successes, else conjugate.
  void nextDirection(int n_params) {
    if (successes == n_params) {
      d = -grad_new;
      successes = 0;
    } else if (success) {
      const double gamma = (grad_old - grad_new).dot(grad_new) / mu;  // Polak-Ribiere, as scg.m
      d = gamma * d - grad_new;
    }
  }
};

}  // namespace

Result<ScgResult> minimiseScg(const Objective& objective, const Eigen::VectorXd& x0, const ScgConfig& config,
                              const ScgCallback& callback) {
  if (auto st = config.validate(); !st) return st.error();
  if (x0.size() == 0) return makeError("scg: empty starting point");
  if (!x0.allFinite()) return makeError("scg: starting point is not finite");

  ScgResult r;
  r.x = x0;
  ScgState s(objective, r);
  s.f_old = objective(r.x, &s.grad_new);
  ++r.gradient_evaluations;
  if (!std::isfinite(s.f_old) || !s.grad_new.allFinite() || s.grad_new.size() != x0.size()) {
    return makeError("scg: objective or gradient not finite (or wrong size) at the starting point");
  }
  s.f_now = s.f_old;
  s.grad_old = s.grad_new;
  s.d = -s.grad_new;
  const auto n_params = static_cast<int>(x0.size());

  auto finish = [&](ScgStop stop) {
    r.value = s.f_now;
    r.stop = stop;
    return r;
  };

  for (int j = 1; j <= config.max_iterations; ++j) {
    r.iterations = j;
    if (s.success) {
      if (const auto stop = s.directionalDerivatives()) return finish(*stop);
    }
    const double alpha = s.stepLength();
    double f_new = 0.0;
    const double ratio = s.tryStep(alpha, f_new);
    if (callback && !callback(ScgProgress{j, config.max_iterations, s.f_now, s.beta, s.success})) {
      return finish(ScgStop::kCallback);
    }
    if (s.success) {
      if (const auto stop = s.afterSuccess(alpha, f_new, config)) return finish(*stop);
    }
    s.adaptBeta(ratio);
    s.nextDirection(n_params);
  }
  return finish(ScgStop::kIterationLimit);
}

}  // namespace farsight::learn
