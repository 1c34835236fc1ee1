#include "common/learn/saliency.hpp"

#include <iomanip>
#include <sstream>

namespace farsight::learn {

Eigen::VectorXd diagonalHessian(const Mlp& mlp, const Eigen::MatrixXd& inputs, SaliencyError error) {
  Eigen::MatrixXd hidden, outputs;
  mlp.forward(inputs, hidden, outputs);
  const Eigen::ArrayXXd slope = outputs.array() * (1.0 - outputs.array());  // dy/da of the logistic
  const Eigen::MatrixXd h_out = (error == SaliencyError::kSumSquared ? slope.square() : slope).matrix();  // N x K
  // Output layer: a_k = sum_j z_j W2_jk + b2_k, so d2/dW2_jk^2 = sum_n z_nj^2 h_nk.
  const Eigen::MatrixXd h_w2 = hidden.array().square().matrix().transpose() * h_out;  // H x K
  const Eigen::RowVectorXd h_b2 = h_out.colwise().sum();
  // Hidden pre-activation curvature (LeCun OBD back-propagation, Gauss-Newton):
  // g_nj = (1 - z_nj^2)^2 sum_k W2_jk^2 h_nk.
  Eigen::MatrixXd g = h_out * mlp.w2().array().square().matrix().transpose();  // N x H
  g.array() *= (1.0 - hidden.array().square()).square();
  const Eigen::MatrixXd h_w1 = inputs.array().square().matrix().transpose() * g;  // D x H
  const Eigen::RowVectorXd h_b1 = g.colwise().sum();

  // Packed in Mlp::weights() order: W1, b1, W2, b2 (matrices column-major).
  Eigen::VectorXd packed(mlp.weightCount());
  packed << Eigen::Map<const Eigen::VectorXd>(h_w1.data(), h_w1.size()), h_b1.transpose(),
      Eigen::Map<const Eigen::VectorXd>(h_w2.data(), h_w2.size()), h_b2.transpose();
  return packed;
}

Result<Saliency> ocdSaliency(const MlpModel& model, const LabelledSet& set, SaliencyError error) {
  if (auto st = model.validate(); !st) return st.error();
  if (auto st = set.validate(); !st) return st.error();
  if (set.size() == 0) return makeError("saliency: the labelled set '" + set.name + "' has no samples");
  if (set.feature_names != model.input_names) {
    return makeError("saliency: the set's feature names differ from the model's input names");
  }
  auto inputs = model.standardizer.apply(set.featureMatrix());
  if (!inputs) return inputs.error();
  const Eigen::VectorXd h = diagonalHessian(model.mlp, *inputs, error);
  const auto d = model.mlp.inputCount();
  const auto hidden = model.mlp.hiddenCount();
  // First-layer block of the packed order: W1 column-major, (i, j) at j * d + i.
  const Eigen::Map<const Eigen::MatrixXd> h_w1(h.data(), d, hidden);
  Saliency s;
  s.input_names = model.input_names;
  s.raw = 0.5 * (h_w1.array() * model.mlp.w1().array().square()).rowwise().sum().matrix();  // H eq. 9, 11
  const double max = s.raw.maxCoeff();
  s.normalised = max > 0.0 ? Eigen::VectorXd(s.raw / max) : Eigen::VectorXd::Zero(d);
  return s;
}

std::string Saliency::keyValues() const {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3);
  for (Eigen::Index i = 0; i < normalised.size(); ++i) {
    out << (i < static_cast<Eigen::Index>(input_names.size()) ? input_names[static_cast<std::size_t>(i)] : "input" + std::to_string(i))
        << "=" << normalised(i) << "\n";
  }
  return out.str();
}

}  // namespace farsight::learn
