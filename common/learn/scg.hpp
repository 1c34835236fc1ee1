#pragma once
// Scaled conjugate gradient minimisation (Møller, "A scaled conjugate
// gradient algorithm for fast supervised learning", Neural Networks 6, 1993),
// following NETLAB's scg.m step for step: the second-order information comes
// from a finite difference of gradients along the search direction, a
// Levenberg-Marquardt scale beta keeps the local quadratic model positive
// definite and is adapted by the comparison ratio, directions are
// Polak-Ribiere conjugate with a restart every n successful steps.
//
// H §II.A trains its MLP with NETLAB's conjugate gradient; Mlp + this solver
// reproduce that. Generic over any smooth objective. Not thread safe per
// call only in the sense that the objective is called from the calling
// thread; the function keeps no state.
#include <functional>
#include <string_view>

#include <Eigen/Core>

#include "common/core/result.hpp"

namespace farsight::learn {

// Value at x; when gradient is not null it also receives the gradient at x.
using Objective = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* gradient)>;

struct ScgConfig {
  int max_iterations = 100;   // NETLAB options(14); failed steps count too
  // Converged when, after a successful step, every component of the step is
  // below x_tolerance AND the change in value is below f_tolerance
  // (NETLAB options(2) and options(3)).
  double x_tolerance = 1e-4;
  double f_tolerance = 1e-4;
  Status validate() const;  // errors name the field ("scg.max_iterations: ...")
};

struct ScgProgress {
  int iteration = 0;          // 1-based
  int max_iterations = 0;
  double value = 0.0;         // objective at the current point
  double beta = 0.0;          // current scale parameter
  bool step_accepted = false; // this iteration moved the point
};
// Called after every iteration; return false to stop (ScgStop::kCallback).
using ScgCallback = std::function<bool(const ScgProgress&)>;

enum class ScgStop {
  kTolerance,       // step and value change below the tolerances
  kZeroGradient,    // exact stationary point
  kZeroDirection,   // search direction vanished (|d|^2 < machine epsilon)
  kIterationLimit,
  kCallback,
  kNonFiniteGradient,  // gradient became NaN/inf; the last finite point is returned
};
std::string_view toString(ScgStop stop);

struct ScgResult {
  Eigen::VectorXd x;   // best point (the last accepted one)
  double value = 0.0;  // objective at x
  int iterations = 0;
  int function_evaluations = 0;  // value-only calls
  int gradient_evaluations = 0;  // calls with a gradient
  ScgStop stop = ScgStop::kIterationLimit;
};

// Minimises `objective` from x0. Errors: invalid config, empty x0, or a
// non-finite value or gradient at x0. A trial point with a non-finite value
// is treated as a failed step (beta grows), unlike NETLAB which would stall.
Result<ScgResult> minimiseScg(const Objective& objective, const Eigen::VectorXd& x0, const ScgConfig& config,
                              const ScgCallback& callback = {});

}  // namespace farsight::learn
