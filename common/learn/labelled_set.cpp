#include "common/learn/labelled_set.hpp"

#include <cmath>
#include <set>

namespace farsight::learn {
namespace {

Status checkNames(const std::vector<std::string>& names, const char* field) {
  if (names.empty()) return makeError(std::string("labelled_set.") + field + ": empty");
  std::set<std::string> seen;
  for (const auto& n : names) {
    if (n.empty()) return makeError(std::string("labelled_set.") + field + ": empty name");
    if (!seen.insert(n).second) return makeError(std::string("labelled_set.") + field + ": duplicate name '" + n + "'");
  }
  return okStatus();
}

}  // namespace

Status LabelledSet::validate() const {
  if (auto st = checkNames(feature_names, "feature_names"); !st) return st;
  if (auto st = checkNames(class_names, "class_names"); !st) return st;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    const std::string where = "labelled_set.samples[" + std::to_string(i) + "]";
    if (static_cast<int>(s.features.size()) != featureCount()) {
      return makeError(where + ".features: " + std::to_string(s.features.size()) + " values, expected " +
                       std::to_string(featureCount()));
    }
    for (std::size_t f = 0; f < s.features.size(); ++f) {
      if (!std::isfinite(s.features[f])) {
        return makeError(where + ".features[" + std::to_string(f) + "] (" + feature_names[f] + "): not finite");
      }
    }
    if (s.label < 0 || s.label >= classCount()) {
      return makeError(where + ".label: " + std::to_string(s.label) + " not in [0, " + std::to_string(classCount()) + ")");
    }
    if (!std::isfinite(s.weight) || s.weight < 0.0) return makeError(where + ".weight: must be finite and >= 0");
  }
  return okStatus();
}

Status LabelledSet::append(const LabelledSet& other) {
  if (other.feature_names != feature_names) {
    return makeError("data set '" + other.name + "' has other features than '" + name + "'");
  }
  if (other.class_names != class_names) return makeError("data set '" + other.name + "' has other classes than '" + name + "'");
  samples.insert(samples.end(), other.samples.begin(), other.samples.end());
  return okStatus();
}

Eigen::MatrixXd LabelledSet::featureMatrix() const {
  Eigen::MatrixXd x(size(), featureCount());
  for (int r = 0; r < size(); ++r) {
    const auto& f = samples[r].features;
    for (int c = 0; c < featureCount() && c < static_cast<int>(f.size()); ++c) x(r, c) = f[c];
  }
  return x;
}

Eigen::VectorXi LabelledSet::labels() const {
  Eigen::VectorXi y(size());
  for (int r = 0; r < size(); ++r) y(r) = samples[r].label;
  return y;
}

Eigen::VectorXd LabelledSet::weights() const {
  Eigen::VectorXd w(size());
  for (int r = 0; r < size(); ++r) w(r) = samples[r].weight;
  return w;
}

std::vector<int> LabelledSet::classCounts() const {
  std::vector<int> counts(class_names.size(), 0);
  for (const auto& s : samples) {
    if (s.label >= 0 && s.label < classCount()) ++counts[s.label];
  }
  return counts;
}

LabelledSet LabelledSet::subset(const std::vector<int>& indices) const {
  LabelledSet out{name, feature_names, class_names, {}};
  out.samples.reserve(indices.size());
  for (int i : indices) out.samples.push_back(samples.at(static_cast<std::size_t>(i)));
  return out;
}

Eigen::MatrixXd oneHot(const Eigen::VectorXi& labels, int class_count) {
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(labels.size(), class_count);
  for (Eigen::Index i = 0; i < labels.size(); ++i) {
    if (labels(i) >= 0 && labels(i) < class_count) t(i, labels(i)) = 1.0;
  }
  return t;
}

}  // namespace farsight::learn
