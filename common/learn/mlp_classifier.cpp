// The H §II.A MLP as a Classifier (baseline_classifiers.hpp).
#include <sstream>

#include "common/learn/baseline_classifiers.hpp"
#include "common/learn/labelled_set.hpp"
#include "common/learn/mlp_model.hpp"
#include "common/learn/train.hpp"

namespace farsight::learn {
namespace {

class MlpClassifier final : public Classifier {
 public:
  explicit MlpClassifier(const MlpClassifierConfig& config) : config_(config) {}

  std::string name() const override { return "mlp_h" + std::to_string(config_.hidden_units); }
  std::string summary() const override {
    std::ostringstream s;
    s << "hidden=" << config_.hidden_units << " iterations=" << iterations_ << " stop=" << toString(stop_);
    return s.str();
  }

 protected:
  Status trainStandardised(const Eigen::MatrixXd& inputs, const Eigen::VectorXi& labels, int class_count) override {
    auto mlp = Mlp::create(static_cast<int>(inputs.cols()), config_.hidden_units, class_count);
    if (!mlp) return mlp.error();
    ScgConfig scg;
    scg.max_iterations = config_.iterations;
    scg.x_tolerance = 1e-7;
    scg.f_tolerance = 1e-7;
    auto fit = fitMlp(*mlp, inputs, oneHot(labels, class_count), Eigen::VectorXd(), config_.weight_decay,
                      config_.seed, scg);
    if (!fit) return fit.error();
    mlp_ = std::move(*mlp);
    iterations_ = fit->iterations;
    stop_ = fit->stop;
    return okStatus();
  }

  Eigen::VectorXi predictStandardised(const Eigen::MatrixXd& inputs) const override {
    return argmaxRows(mlp_.forward(Eigen::MatrixXf(inputs.cast<float>())));
  }

 private:
  MlpClassifierConfig config_;
  Mlp mlp_;
  int iterations_ = 0;
  ScgStop stop_ = ScgStop::kIterationLimit;
};

}  // namespace

Status MlpClassifierConfig::validate() const {
  if (hidden_units < 1) return makeError("mlp.hidden_units: must be >= 1");
  if (!(weight_decay >= 0.0)) return makeError("mlp.weight_decay: must be >= 0");
  if (iterations < 1) return makeError("mlp.iterations: must be >= 1");
  return okStatus();
}

Result<std::unique_ptr<Classifier>> makeMlpClassifier(const MlpClassifierConfig& config) {
  if (auto st = config.validate(); !st) return st.error();
  return std::unique_ptr<Classifier>(std::make_unique<MlpClassifier>(config));
}

}  // namespace farsight::learn
