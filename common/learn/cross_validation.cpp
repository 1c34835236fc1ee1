#include "common/learn/cross_validation.hpp"

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <random>
#include <set>
#include <sstream>

#include <opencv2/core/utility.hpp>

namespace farsight::learn {
namespace {

using Clock = std::chrono::steady_clock;

// Restores OpenCV's thread count on scope exit.
class OpenCvThreads {
 public:
  explicit OpenCvThreads(int threads) : saved_(cv::getNumThreads()), active_(threads > 0) {
    if (active_) cv::setNumThreads(threads);
  }
  ~OpenCvThreads() {
    if (active_) cv::setNumThreads(saved_);
  }
  OpenCvThreads(const OpenCvThreads&) = delete;
  OpenCvThreads& operator=(const OpenCvThreads&) = delete;

 private:
  int saved_;
  bool active_;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

Eigen::MatrixXd rowsOf(const Eigen::MatrixXd& x, const std::vector<int>& indices) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(indices.size()), x.cols());
  for (std::size_t i = 0; i < indices.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = x.row(indices[i]);
  return out;
}

Eigen::VectorXi entriesOf(const Eigen::VectorXi& y, const std::vector<int>& indices) {
  Eigen::VectorXi out(static_cast<Eigen::Index>(indices.size()));
  for (std::size_t i = 0; i < indices.size(); ++i) out(static_cast<Eigen::Index>(i)) = y(indices[i]);
  return out;
}

}  // namespace

Status CrossValidationConfig::validate() const {
  if (folds < 2) return makeError("cv.folds: must be >= 2");
  if (frame_cells < 1) return makeError("cv.frame_cells: must be >= 1");
  if (timing_repetitions < 1) return makeError("cv.timing_repetitions: must be >= 1");
  if (timing_threads < 0) return makeError("cv.timing_threads: must be >= 0");
  for (int h : mlp_hidden_units) {
    if (h < 1) return makeError("cv.mlp_hidden_units: every size must be >= 1");
  }
  if (std::set<int>(mlp_hidden_units.begin(), mlp_hidden_units.end()).size() != mlp_hidden_units.size()) {
    return makeError("cv.mlp_hidden_units: duplicate size");
  }
  if (auto st = mlp.validate(); !st) return makeError("cv." + st.error().message);
  if (auto st = naive_bayes.validate(); !st) return makeError("cv." + st.error().message);
  if (auto st = knn.validate(); !st) return makeError("cv." + st.error().message);
  if (auto st = parzen.validate(); !st) return makeError("cv." + st.error().message);
  if (auto st = lda.validate(); !st) return makeError("cv." + st.error().message);
  if (auto st = svm_rbf.validate(); !st) return makeError("cv.svm_rbf." + st.error().message.substr(4));
  if (auto st = svm_poly.validate(); !st) return makeError("cv.svm_poly." + st.error().message.substr(4));
  return okStatus();
}

std::vector<std::vector<int>> stratifiedFolds(const Eigen::VectorXi& labels, int folds, std::uint32_t seed) {
  std::vector<std::vector<int>> out(static_cast<std::size_t>(std::max(folds, 1)));
  if (labels.size() == 0) return out;
  std::mt19937 rng(seed);
  const int classes = labels.maxCoeff() + 1;
  std::size_t next = 0;  // continues across classes so fold sizes stay balanced
  for (int c = 0; c < classes; ++c) {
    std::vector<int> members;
    for (Eigen::Index i = 0; i < labels.size(); ++i) {
      if (labels(i) == c) members.push_back(static_cast<int>(i));
    }
    std::shuffle(members.begin(), members.end(), rng);
    for (int i : members) out[next++ % out.size()].push_back(i);
  }
  for (auto& f : out) std::sort(f.begin(), f.end());
  return out;
}

Result<std::vector<std::unique_ptr<Classifier>>> makeComparisonClassifiers(const CrossValidationConfig& config) {
  if (auto st = config.validate(); !st) return st.error();
  std::vector<std::unique_ptr<Classifier>> out;
  for (int h : config.mlp_hidden_units) {
    auto mlp = config.mlp;
    mlp.hidden_units = h;
    out.push_back(std::move(makeMlpClassifier(mlp).value()));
  }
  out.push_back(std::move(makeNaiveBayesClassifier(config.naive_bayes).value()));
  if (config.include_normal_bayes) out.push_back(makeNormalBayesClassifier());
  out.push_back(std::move(makeKnnClassifier(config.knn).value()));
  out.push_back(std::move(makeParzenClassifier(config.parzen).value()));
  out.push_back(std::move(makeLdaClassifier(config.lda).value()));
  out.push_back(std::move(makeSvmClassifier(config.svm_poly).value()));
  out.push_back(std::move(makeSvmClassifier(config.svm_rbf).value()));
  return out;
}

Result<CrossValidationReport> crossValidate(const LabelledSet& set, const CrossValidationConfig& config,
                                            const CrossValidationCallback& callback) {
  auto classifiers = makeComparisonClassifiers(config);
  if (!classifiers) return classifiers.error();
  return crossValidate(set, *classifiers, config, callback);
}

Result<CrossValidationReport> crossValidate(const LabelledSet& set, std::vector<std::unique_ptr<Classifier>>& classifiers,
                                            const CrossValidationConfig& config,
                                            const CrossValidationCallback& callback) {
  if (auto st = config.validate(); !st) return st.error();
  if (auto st = set.validate(); !st) return st.error();
  if (set.size() < config.folds) {
    return makeError("cv: " + std::to_string(set.size()) + " samples for " + std::to_string(config.folds) + " folds");
  }
  const auto counts = set.classCounts();
  if (std::count_if(counts.begin(), counts.end(), [](int c) { return c > 0; }) < 2) {
    return makeError("cv: the labelled set has fewer than 2 classes with samples");
  }
  if (classifiers.empty()) return makeError("cv: no classifiers");

  const OpenCvThreads threads(config.timing_threads);
  const Eigen::MatrixXd x = set.featureMatrix();
  const Eigen::VectorXi y = set.labels();
  const auto folds = stratifiedFolds(y, config.folds, config.seed);

  CrossValidationReport report;
  report.sample_count = set.size();
  report.feature_count = set.featureCount();
  report.class_count = set.classCount();
  report.folds = config.folds;
  report.frame_cells = config.frame_cells;

  for (auto& classifier : classifiers) {
    ClassifierScore score;
    score.name = classifier->name();
    score.fold_error_min_pct = 100.0;
    std::vector<double> times_ms;
    for (int f = 0; f < config.folds; ++f) {
      if (callback) callback(CrossValidationProgress{score.name, f, config.folds});
      const auto& test = folds[static_cast<std::size_t>(f)];
      std::vector<int> training;
      training.reserve(static_cast<std::size_t>(set.size()) - test.size());
      for (int g = 0; g < config.folds; ++g) {
        if (g != f) training.insert(training.end(), folds[static_cast<std::size_t>(g)].begin(), folds[static_cast<std::size_t>(g)].end());
      }
      if (auto st = classifier->train(rowsOf(x, training), entriesOf(y, training)); !st) {
        return makeError("cv fold " + std::to_string(f) + ": " + st.error().message);
      }
      const Eigen::MatrixXd test_x = rowsOf(x, test);
      auto predicted = classifier->predict(test_x);
      if (!predicted) return makeError("cv fold " + std::to_string(f) + ": " + predicted.error().message);
      int wrong = 0;
      for (std::size_t i = 0; i < test.size(); ++i) wrong += (*predicted)(static_cast<Eigen::Index>(i)) != y(test[i]);
      score.errors += wrong;
      score.tested += static_cast<int>(test.size());
      const double fold_pct = test.empty() ? 0.0 : 100.0 * wrong / static_cast<double>(test.size());
      score.fold_error_min_pct = std::min(score.fold_error_min_pct, fold_pct);
      score.fold_error_max_pct = std::max(score.fold_error_max_pct, fold_pct);

      // One frame: the test samples repeated to frame_cells rows.
      Eigen::MatrixXd frame(config.frame_cells, x.cols());
      for (int r = 0; r < config.frame_cells; ++r) frame.row(r) = test_x.row(r % test_x.rows());
      (void)classifier->predict(frame);  // warm-up: caches, lazy allocations
      for (int rep = 0; rep < config.timing_repetitions; ++rep) {
        const auto t0 = Clock::now();
        auto classes = classifier->predict(frame);
        times_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (!classes) return makeError("cv fold " + std::to_string(f) + ": " + classes.error().message);
      }
      score.summary = classifier->summary();
    }
    score.error_pct = score.tested > 0 ? 100.0 * score.errors / score.tested : 0.0;
    score.ms_per_frame = median(times_ms);
    report.scores.push_back(std::move(score));
  }
  return report;
}

const ClassifierScore* CrossValidationReport::find(std::string_view name) const {
  for (const auto& s : scores) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

const ClassifierScore* CrossValidationReport::bestMlp() const {
  const ClassifierScore* best = nullptr;
  for (const auto& s : scores) {
    if (s.name.rfind("mlp_h", 0) == 0 && (best == nullptr || s.error_pct < best->error_pct)) best = &s;
  }
  return best;
}

std::string CrossValidationReport::table() const {
  std::ostringstream out;
  out << folds << "-fold cross-validation, " << sample_count << " samples, " << feature_count << " features, "
      << class_count << " classes; frame = " << frame_cells << " samples\n";
  out << std::left << std::setw(14) << "classifier" << std::right << std::setw(9) << "error_%" << std::setw(10)
      << "fold_min" << std::setw(10) << "fold_max" << std::setw(12) << "ms/frame" << "  model\n";
  out << std::fixed;
  for (const auto& s : scores) {
    out << std::left << std::setw(14) << s.name << std::right << std::setprecision(2) << std::setw(9) << s.error_pct
        << std::setw(10) << s.fold_error_min_pct << std::setw(10) << s.fold_error_max_pct << std::setprecision(3)
        << std::setw(12) << s.ms_per_frame << "  " << s.summary << "\n";
  }
  return out.str();
}

std::string CrossValidationReport::keyValues() const {
  std::ostringstream out;
  out << std::fixed << "sample_count=" << sample_count << "\nfolds=" << folds << "\nframe_cells=" << frame_cells
      << "\n";
  for (const auto& s : scores) {
    out << std::setprecision(2) << s.name << "_error_pct=" << s.error_pct << "\n"
        << std::setprecision(4) << s.name << "_ms_per_frame=" << s.ms_per_frame << "\n";
  }
  const auto* mlp = bestMlp();
  if (mlp != nullptr) {
    out << std::setprecision(2) << "mlp_error_pct=" << mlp->error_pct << "\n"
        << std::setprecision(4) << "mlp_ms_per_frame=" << mlp->ms_per_frame << "\nmlp_best=" << mlp->name << "\n";
    const auto* svm = find("svm_rbf");
    if (svm != nullptr && mlp->ms_per_frame > 0.0) {
      out << std::setprecision(1) << "svm_rbf_over_mlp_time=" << svm->ms_per_frame / mlp->ms_per_frame << "\n";
    }
  }
  return out.str();
}

}  // namespace farsight::learn
