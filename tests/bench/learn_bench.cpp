// farsight-bench-learn: time to classify one frame (1500 cells) and two
// frames (both stereo heads) with the H §II.A MLP, next to the Gaussian-kernel
// SVM that H §III.B rejected for its run time (2 ms vs 100 ms in H), on the
// same data and inputs.
//   MLP: MlpModel::costs on float features (the run-time path: standardise,
//        forward, cost) and MlpModel::classes.
//   SVM: cv::ml::SVM (C-SVC, RBF) behind the Classifier interface.
// Data: a LabelledSet file (--data) or, by default, a seeded synthetic set
// with 8 inputs (2 informative rings + 6 noise) and 4000 samples, like H's.
// Output: key=value lines; times are medians over --reps calls [ms],
// single-threaded by default (--threads).
//   farsight-bench-learn [--data FILE] [--hidden 10] [--reps 50] [--threads 1] [--frame 1500]

#include "common/core/cli11.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <iomanip>
#include <iostream>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "common/learn/baseline_classifiers.hpp"
#include "common/learn/model_io.hpp"
#include "common/learn/synthetic.hpp"
#include "common/learn/train.hpp"

namespace {

using namespace farsight::learn;
using Clock = std::chrono::steady_clock;

double medianMs(int reps, const std::function<void()>& fn) {
  fn();  // warm-up
  std::vector<double> t;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = Clock::now();
    fn();
    t.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// `cells` rows taken cyclically from the data set.
Eigen::MatrixXd frameOf(const Eigen::MatrixXd& x, int cells) {
  Eigen::MatrixXd f(cells, x.cols());
  for (int r = 0; r < cells; ++r) f.row(r) = x.row(r % x.rows());
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"MLP vs RBF-SVM classification time per frame"};
  std::string data_path;
  int hidden = 10;
  int reps = 50;
  int threads = 1;
  int frame_cells = 1500;
  app.add_option("--data", data_path, "LabelledSet file (default: synthetic rings, 4000 samples)");
  app.add_option("--hidden", hidden, "MLP hidden units")->check(CLI::PositiveNumber);
  app.add_option("--reps", reps, "timed calls per figure")->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "OpenCV threads (SVM, 0 = OpenCV default)")->check(CLI::NonNegativeNumber);
  app.add_option("--frame", frame_cells, "cells per frame")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  if (threads > 0) cv::setNumThreads(threads);

  LabelledSet set;
  if (data_path.empty()) {
    set = makeRingsSet(1000, 6, 0.3, 7);
  } else {
    auto loaded = loadLabelledSet(data_path);
    if (!loaded) {
      std::cerr << "error: " << loaded.error().message << "\n";
      return 1;
    }
    set = std::move(*loaded);
  }

  TrainConfig train_config;
  train_config.hidden_units = hidden;
  if (set.classCount() != 4) train_config.class_costs.assign(static_cast<std::size_t>(set.classCount()), 1.0);
  const auto t_train = Clock::now();
  auto trained = train(set, train_config);
  if (!trained) {
    std::cerr << "error: " << trained.error().message << "\n";
    return 1;
  }
  const double mlp_train_s = std::chrono::duration<double>(Clock::now() - t_train).count();
  const auto& model = trained->model;

  auto svm = makeSvmClassifier(SvmConfig::rbf());
  const Eigen::MatrixXd x = set.featureMatrix();
  const auto t_svm = Clock::now();
  if (auto st = (*svm)->train(x, set.labels()); !st) {
    std::cerr << "error: " << st.error().message << "\n";
    return 1;
  }
  const double svm_train_s = std::chrono::duration<double>(Clock::now() - t_svm).count();

  std::cout << std::fixed << std::setprecision(4);
  std::cout << "samples=" << set.size() << "\ninputs=" << set.featureCount() << "\nhidden=" << hidden
            << "\nthreads=" << threads << "\nreps=" << reps << "\nmlp_train_s=" << mlp_train_s
            << "\nmlp_training_error_pct=" << trained->report.training_error_pct << "\nsvm_rbf_train_s=" << svm_train_s
            << "\nsvm_rbf_model=\"" << (*svm)->summary() << "\"\n";
  for (int frames : {1, 2}) {
    const int cells = frames * frame_cells;
    const Eigen::MatrixXd frame = frameOf(x, cells);
    const Eigen::MatrixXf frame_f = frame.cast<float>();
    const double mlp_cost_ms = medianMs(reps, [&] { (void)model.costs(frame_f); });
    const double mlp_class_ms = medianMs(reps, [&] { (void)model.classes(frame_f); });
    const double svm_ms = medianMs(std::max(1, reps / 10), [&] { (void)(*svm)->predict(frame); });
    std::cout << "mlp_cost_ms_" << cells << "=" << mlp_cost_ms << "\nmlp_class_ms_" << cells << "=" << mlp_class_ms
              << "\nsvm_rbf_ms_" << cells << "=" << svm_ms << "\nsvm_rbf_over_mlp_" << cells << "="
              << std::setprecision(1) << svm_ms / mlp_cost_ms << std::setprecision(4) << "\n";
  }
  return 0;
}
