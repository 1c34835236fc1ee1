#include "common/learn/mlp.hpp"

#include <cassert>
#include <cmath>
#include <random>
#include <string>

namespace farsight::learn {
namespace {

template <typename Derived>
Eigen::Array<typename Derived::Scalar, Eigen::Dynamic, Eigen::Dynamic> sigmoid(const Eigen::ArrayBase<Derived>& a) {
  using Scalar = typename Derived::Scalar;
  return (Scalar(1) + (-a).exp()).inverse();
}

// tanh(a) = 1 - 2 / (exp(2a) + 1): Eigen vectorises exp for double but not
// tanh, so this is ~4x faster than std::tanh, within 4e-16 of it, and
// saturates to +-1 (exp overflows to inf or underflows to 0).
template <typename Derived>
Eigen::Array<typename Derived::Scalar, Eigen::Dynamic, Eigen::Dynamic> tanhViaExp(const Eigen::ArrayBase<Derived>& a) {
  using Scalar = typename Derived::Scalar;
  return Scalar(1) - Scalar(2) / ((Scalar(2) * a).exp() + Scalar(1));
}

// Copies `count` values from packed[offset...] into m (column-major) and advances offset.
template <typename Matrix>
void unpack(const Eigen::VectorXd& packed, Eigen::Index& offset, Matrix& m) {
  m = Eigen::Map<const Matrix>(packed.data() + offset, m.rows(), m.cols());
  offset += m.size();
}

template <typename Matrix>
void pack(const Matrix& m, Eigen::Index& offset, Eigen::VectorXd& packed) {
  Eigen::Map<Matrix>(packed.data() + offset, m.rows(), m.cols()) = m;
  offset += m.size();
}

}  // namespace

Result<Mlp> Mlp::create(int input_count, int hidden_count, int output_count) {
  if (input_count < 1) return makeError("mlp: input_count must be >= 1");
  if (hidden_count < 1) return makeError("mlp: hidden_count must be >= 1");
  if (output_count < 1) return makeError("mlp: output_count must be >= 1");
  Mlp mlp;
  mlp.w1_ = Eigen::MatrixXd::Zero(input_count, hidden_count);
  mlp.b1_ = Eigen::RowVectorXd::Zero(hidden_count);
  mlp.w2_ = Eigen::MatrixXd::Zero(hidden_count, output_count);
  mlp.b2_ = Eigen::RowVectorXd::Zero(output_count);
  mlp.refreshFloatCopy();
  return mlp;
}

void Mlp::initialise(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double s1 = 1.0 / std::sqrt(inputCount() + 1.0);
  const double s2 = 1.0 / std::sqrt(hiddenCount() + 1.0);
  // Fixed fill order (W1, b1, W2, b2, column-major) so a seed names one network.
  for (Eigen::Index c = 0; c < w1_.cols(); ++c)
    for (Eigen::Index r = 0; r < w1_.rows(); ++r) w1_(r, c) = s1 * normal(rng);
  for (Eigen::Index i = 0; i < b1_.size(); ++i) b1_(i) = s1 * normal(rng);
  for (Eigen::Index c = 0; c < w2_.cols(); ++c)
    for (Eigen::Index r = 0; r < w2_.rows(); ++r) w2_(r, c) = s2 * normal(rng);
  for (Eigen::Index i = 0; i < b2_.size(); ++i) b2_(i) = s2 * normal(rng);
  refreshFloatCopy();
}

Eigen::VectorXd Mlp::weights() const {
  Eigen::VectorXd packed(weightCount());
  Eigen::Index offset = 0;
  pack(w1_, offset, packed);
  pack(b1_, offset, packed);
  pack(w2_, offset, packed);
  pack(b2_, offset, packed);
  return packed;
}

Status Mlp::setWeights(const Eigen::VectorXd& packed) {
  if (packed.size() != weightCount()) {
    return makeError("mlp: " + std::to_string(packed.size()) + " weights given, the network has " +
                     std::to_string(weightCount()));
  }
  if (!packed.allFinite()) return makeError("mlp: weights are not all finite");
  Eigen::Index offset = 0;
  unpack(packed, offset, w1_);
  unpack(packed, offset, b1_);
  unpack(packed, offset, w2_);
  unpack(packed, offset, b2_);
  refreshFloatCopy();
  return okStatus();
}

void Mlp::refreshFloatCopy() {
  w1_f_ = w1_.cast<float>();
  b1_f_ = b1_.cast<float>();
  w2_f_ = w2_.cast<float>();
  b2_f_ = b2_.cast<float>();
}

Eigen::VectorXd Mlp::forward(const Eigen::VectorXd& input) const {
  assert(input.size() == inputCount());
  const Eigen::RowVectorXd z = tanhViaExp((input.transpose() * w1_ + b1_).array()).matrix();
  return sigmoid((z * w2_ + b2_).array()).matrix().transpose();
}

Eigen::MatrixXd Mlp::forward(const Eigen::MatrixXd& inputs) const {
  Eigen::MatrixXd hidden, outputs;
  forward(inputs, hidden, outputs);
  return outputs;
}

void Mlp::forward(const Eigen::MatrixXd& inputs, Eigen::MatrixXd& hidden, Eigen::MatrixXd& outputs) const {
  assert(inputs.cols() == inputCount());
  hidden = tanhViaExp(((inputs * w1_).rowwise() + b1_).array()).matrix();
  outputs = sigmoid(((hidden * w2_).rowwise() + b2_).array()).matrix();
}

Eigen::MatrixXf Mlp::forward(const Eigen::MatrixXf& inputs) const {
  assert(inputs.cols() == inputCount());
  const Eigen::MatrixXf hidden = ((inputs * w1_f_).rowwise() + b1_f_).array().tanh().matrix();
  return sigmoid(((hidden * w2_f_).rowwise() + b2_f_).array()).matrix();
}

double Mlp::error(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                  const Eigen::VectorXd& sample_weights, double weight_decay, Eigen::VectorXd* gradient) const {
  assert(inputs.cols() == inputCount());
  assert(targets.rows() == inputs.rows() && targets.cols() == outputCount());
  assert(sample_weights.size() == 0 || sample_weights.size() == inputs.rows());
  const bool weighted = sample_weights.size() != 0;

  const Eigen::MatrixXd hidden = tanhViaExp(((inputs * w1_).rowwise() + b1_).array()).matrix();
  const Eigen::ArrayXXd a = ((hidden * w2_).rowwise() + b2_).array();
  const Eigen::ArrayXXd& t = targets.array();
  // -[t ln y + (1-t) ln(1-y)] with y = sigmoid(a) is softplus(a) - t a;
  // softplus(a) = max(a, 0) + ln(1 + exp(-|a|)) never overflows.
  Eigen::ArrayXXd per_output = a.max(0.0) + (-a.abs()).exp().log1p() - t * a;
  if (weighted) per_output.colwise() *= sample_weights.array();
  const Eigen::VectorXd w = weights();
  const double e = per_output.sum() + 0.5 * weight_decay * w.squaredNorm();
  if (gradient == nullptr) return e;

  // NETLAB mlpbkp: output deltas y - t (logistic + cross-entropy), back
  // through W2 and tanh' = 1 - z^2.
  Eigen::MatrixXd delta_out = (sigmoid(a) - t).matrix();
  if (weighted) delta_out.array().colwise() *= sample_weights.array();
  // The product is evaluated on its own: nested in the coefficient-wise
  // expression Eigen would compute it lazily, ~30x slower.
  Eigen::MatrixXd delta_hidden = delta_out * w2_.transpose();
  delta_hidden.array() *= 1.0 - hidden.array().square();

  gradient->resize(weightCount());
  Eigen::Index offset = 0;
  pack(Eigen::MatrixXd(inputs.transpose() * delta_hidden), offset, *gradient);
  pack(Eigen::RowVectorXd(delta_hidden.colwise().sum()), offset, *gradient);
  pack(Eigen::MatrixXd(hidden.transpose() * delta_out), offset, *gradient);
  pack(Eigen::RowVectorXd(delta_out.colwise().sum()), offset, *gradient);
  *gradient += weight_decay * w;
  return e;
}

}  // namespace farsight::learn
