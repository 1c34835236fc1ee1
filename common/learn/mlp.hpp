#pragma once
// Two-layer perceptron as in H §II.A and NETLAB's mlp(nin, nhidden, nout,
// 'logistic'): one tanh hidden layer, K independent logistic outputs,
//   z = tanh(x W1 + b1),  y = 1 / (1 + exp(-(z W2 + b2))).
// Inputs are expected standardised (see Standardizer). Samples are rows.
//
// Training error (NETLAB mlperr, 'logistic'): the cross-entropy of
// independent Bernoulli outputs against 0/1 targets, optionally weighted per
// sample, plus weight decay 0.5 * alpha * |w|^2 over all weights and biases
// (NETLAB's scalar-alpha prior):
//   E = sum_n s_n sum_k -[t_nk ln y_nk + (1 - t_nk) ln(1 - y_nk)] + 0.5 alpha w.w
// It is evaluated as softplus(a) - t a on the output pre-activation a, which
// equals the expression above without NETLAB's clipping of a.
//
// Two forward paths: double (training, analysis, exact) and float (run-time
// classification; Eigen vectorises float tanh/exp, ~10x faster than double).
// Const methods are thread safe; setWeights/initialise are not.
#include <cstdint>

#include <Eigen/Core>

#include "common/core/result.hpp"

namespace farsight::learn {

class Mlp {
 public:
  Mlp() = default;  // empty (0 inputs); use create()

  // All weights zero. Errors: a size < 1.
  static Result<Mlp> create(int input_count, int hidden_count, int output_count);

  // NETLAB mlp.m initialisation, deterministic in `seed`: each first-layer
  // weight and bias ~ N(0, 1/(inputs+1)), each second-layer one ~ N(0, 1/(hidden+1)).
  void initialise(std::uint32_t seed);

  int inputCount() const { return static_cast<int>(w1_.rows()); }
  int hiddenCount() const { return static_cast<int>(w1_.cols()); }
  int outputCount() const { return static_cast<int>(w2_.cols()); }
  int weightCount() const { return weightCount(inputCount(), hiddenCount(), outputCount()); }
  static int weightCount(int inputs, int hidden, int outputs) { return (inputs + 1) * hidden + (hidden + 1) * outputs; }

  // Packed weights in NETLAB mlppak order: W1 (column-major), b1, W2 (column-major), b2.
  Eigen::VectorXd weights() const;
  // Error when the length is not weightCount() or a value is not finite.
  Status setWeights(const Eigen::VectorXd& packed);

  const Eigen::MatrixXd& w1() const { return w1_; }     // inputs x hidden
  const Eigen::RowVectorXd& b1() const { return b1_; }  // hidden
  const Eigen::MatrixXd& w2() const { return w2_; }     // hidden x outputs
  const Eigen::RowVectorXd& b2() const { return b2_; }  // outputs

  // Output activations in (0, 1). `inputs` must have inputCount() columns
  // (asserted: callers validate; MlpModel does).
  Eigen::VectorXd forward(const Eigen::VectorXd& input) const;   // one sample
  Eigen::MatrixXd forward(const Eigen::MatrixXd& inputs) const;  // N x outputs
  Eigen::MatrixXf forward(const Eigen::MatrixXf& inputs) const;  // float fast path
  // Hidden activations z as well (double path), for back-propagation and saliency.
  void forward(const Eigen::MatrixXd& inputs, Eigen::MatrixXd& hidden, Eigen::MatrixXd& outputs) const;

  // E above for inputs (N x inputs) and targets (N x outputs, in [0, 1]).
  // sample_weights: empty for all ones, else N values >= 0. When gradient is
  // not null it receives dE/dw in packed order (NETLAB mlpgrad). Sizes are
  // asserted.
  double error(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets, const Eigen::VectorXd& sample_weights,
               double weight_decay, Eigen::VectorXd* gradient) const;

 private:
  void refreshFloatCopy();

  Eigen::MatrixXd w1_;
  Eigen::RowVectorXd b1_;
  Eigen::MatrixXd w2_;
  Eigen::RowVectorXd b2_;
  Eigen::MatrixXf w1_f_;
  Eigen::RowVectorXf b1_f_;
  Eigen::MatrixXf w2_f_;
  Eigen::RowVectorXf b2_f_;
};

}  // namespace farsight::learn
