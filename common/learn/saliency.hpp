#pragma once
// Optimal Cell Damage saliency of each network input (H §III.C, Table I;
// Cibas et al. 1994, after LeCun et al.'s Optimal Brain Damage):
//   S(w) = 0.5 * H_ww * w^2                       (H eq. 9)
//   S(i) = sum over the weights w leaving input i  (H eq. 11)
// where H_ww is the diagonal of the Hessian of the error summed over the
// data set, normalised by the largest S(i).
//
// The diagonal Hessian is the Gauss-Newton (Levenberg-Marquardt)
// approximation OBD uses: the terms with second derivatives of the
// activation functions are dropped, which keeps it non-negative. For this
// network, with a first-layer weight w_ji (input i -> hidden j),
//   H_ww = sum_n x_ni^2 (1 - z_nj^2)^2 sum_k W2_jk^2 h_nk
// with the output curvature h_nk = d2E/da_nk^2 under that approximation:
//   kSumSquared  (H eq. 10, J = 0.5 sum (t - y)^2):  h = (y (1 - y))^2
//   kCrossEntropy (the training error of Mlp):       h = y (1 - y)  (exact)
// The outputs are independent, so this is the exact Gauss-Newton diagonal
// (no cross-output terms are dropped). Weight decay is not included: the
// saliency measures the data error. Thread safe.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/core/result.hpp"
#include "common/learn/labelled_set.hpp"
#include "common/learn/mlp.hpp"
#include "common/learn/mlp_model.hpp"

namespace farsight::learn {

enum class SaliencyError { kSumSquared, kCrossEntropy };

struct Saliency {
  std::vector<std::string> input_names;
  Eigen::VectorXd raw;         // S(i), units of the error
  Eigen::VectorXd normalised;  // S(i) / max S; all 0 if max is 0
  // "name=value" lines of the normalised saliencies, in input order.
  std::string keyValues() const;
};

// Gauss-Newton diagonal of the Hessian of the chosen error over `inputs`
// (standardised, N x inputs), in Mlp::weights() packed order.
Eigen::VectorXd diagonalHessian(const Mlp& mlp, const Eigen::MatrixXd& inputs, SaliencyError error);

// OCD saliency of each input of `model` over `set` (raw features; the set's
// feature names must match the model's input names). Errors: invalid set or
// model, no samples, mismatched names.
Result<Saliency> ocdSaliency(const MlpModel& model, const LabelledSet& set,
                             SaliencyError error = SaliencyError::kSumSquared);

}  // namespace farsight::learn
