// farsight-bench-pyramid: the N learner's label -> train -> classify cycle on
// simulator frames, per stage and in total, for n-rbf and n-cnn side by side
// (N §V reports 3-4 frames/s), and their accuracy against the simulator's
// ground truth per range band (balanced error = mean of the two classes'
// error rates; coverage = predicted share of pixels with ground truth).
//   farsight-bench-pyramid [--scenario forest_path] [--frames 60] [--model FILE]
//       [--learners n-rbf,n-cnn] [--near-range 12] [--width 320] [--set key=value]...
// Times are single-threaded (cv::setNumThreads(0)); key=value lines.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#pragma GCC diagnostic ignored "-Wnull-dereference"  // CLI11 false positive (GCC 12)
#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "services/appearance/core/pyramid/pyramid_learner.hpp"
#include "services/appearance/core/pyramid/sim/sim_frames.hpp"
#include "services/appearance/core/pyramid/tools/tool_options.hpp"

namespace {

using namespace farsight;
using namespace farsight::appearance;

// Costs as colours over a dimmed image: green traversable ... red not; grey none.
cv::Mat overlay(const cv::Mat& image_bgr, const cv::Mat& cost) {
  cv::Mat out = image_bgr * 0.5;
  for (int r = 0; r < cost.rows; ++r) {
    for (int c = 0; c < cost.cols; ++c) {
      const int v = cost.at<std::uint8_t>(r, c);
      if (v == 0) continue;
      const double t = (v - 1) / 254.0;
      cv::Vec3b& px = out.at<cv::Vec3b>(r, c);
      px = cv::Vec3b(0, static_cast<std::uint8_t>(255 * (1 - t)), static_cast<std::uint8_t>(255 * t)) * 0.6 + px * 0.4;
    }
  }
  return out;
}
using namespace farsight::appearance;
using namespace farsight::appearance::pyramid;
using Clock = std::chrono::steady_clock;

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

struct BandScore {
  double lo, hi;
  std::int64_t obst = 0, trav = 0, obst_wrong = 0, trav_wrong = 0, covered = 0;
  void add(std::uint8_t truth, std::uint8_t predicted) {
    const bool o = truth >= kTraversableBelow;
    (o ? obst : trav)++;
    if (predicted == kNoPrediction) return;
    ++covered;
    const bool said = predicted >= kTraversableBelow;
    if (o && !said) ++obst_wrong;
    if (!o && said) ++trav_wrong;
  }
  // Error rates among predicted pixels of each class.
  double balancedError() const {
    const std::int64_t po = obst, pt = trav;
    if (po == 0 || pt == 0) return -1.0;
    return 0.5 * (static_cast<double>(obst_wrong) / po + static_cast<double>(trav_wrong) / pt);
  }
  double coverage() const { return obst + trav ? static_cast<double>(covered) / (obst + trav) : 0.0; }
};

std::string bandName(double lo, double hi) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g_%gm", lo, hi);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"N pyramid learner: cycle time per stage and accuracy on simulator frames"};
  std::string scenario_name = "forest_path";
  int frames = 60;
  std::string model_path;
  std::string learners = "n-rbf,n-cnn";
  double near_range = 12.0;
  int width = 320;
  int warmup = 5;
  double speed = 1.0, rate = 10.0;
  std::vector<std::string> overrides;
  std::string dump_dir;
  app.add_option("--dump", dump_dir, "write the last frame's image, truth and each learner's cost as PNG here");
  app.add_option("--scenario", scenario_name, "bundled scenario name or YAML path");
  app.add_option("--frames", frames, "frames of the drive (at --rate Hz)")->check(CLI::PositiveNumber);
  app.add_option("--model", model_path, "pyramid model file (needed by n-cnn)");
  app.add_option("--learners", learners, "comma-separated: n-rbf, n-cnn");
  app.add_option("--near-range", near_range, "stereo range: labels only this close [m]");
  app.add_option("--width", width, "image width (height 3/4 of it)");
  app.add_option("--warmup", warmup, "frames before accuracy is scored");
  app.add_option("--speed", speed, "drive speed [m/s]");
  app.add_option("--rate", rate, "frame rate [Hz]");
  app.add_option("--set", overrides, "learner config override, e.g. --set pyramid.band_height_m=1.5");
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(0);

  auto scenario = sim::loadScenarioByNameOrPath(scenario_name);
  if (!scenario) {
    std::cerr << scenario.error().message << "\n";
    return 2;
  }
  sim_frames::SimFrameConfig fc;
  fc.near_range_m = near_range;
  fc.width = width;
  fc.height = width * 3 / 4;
  auto source = sim_frames::SimFrameSource::create(*scenario, fc);
  if (!source) {
    std::cerr << source.error().message << "\n";
    return 2;
  }
  const auto poses = sim_frames::planDrive(source->world(), speed, rate, frames);
  std::vector<AppearanceFrame> seq;
  std::vector<sim_frames::SimTruth> truths(poses.size());
  const auto t_render = Clock::now();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    seq.push_back(source->render(poses[i].x_m, poses[i].y_m, poses[i].yaw_rad, poses[i].stamp_s, &truths[i]));
  }
  std::cout << "scenario=" << scenario->name << "\nframes=" << seq.size() << "\nwidth=" << fc.width
            << "\nheight=" << fc.height << "\nnear_range_m=" << near_range << "\ndrive_m="
            << std::hypot(poses.back().x_m - poses.front().x_m, poses.back().y_m - poses.front().y_m)
            << "\nrender_ms_per_frame="
            << std::chrono::duration<double, std::milli>(Clock::now() - t_render).count() / seq.size()
            << "\nn_paper_hz=3-4\n";

  if (!dump_dir.empty() && !seq.empty()) {
    cv::imwrite(dump_dir + "/image.png", seq.back().image_bgr);
    cv::imwrite(dump_dir + "/truth.png", overlay(seq.back().image_bgr, truths.back().cost));
    cv::imwrite(dump_dir + "/labels.png", overlay(seq.back().image_bgr, seq.back().label_cost));
  }
  for (const std::string& name : tools::splitList(learners)) {
    PyramidLearnerConfig config;
    if (name == "n-cnn") {
      config.features = PyramidFeatureKind::kCnn;
    } else if (name == "n-rbf") {
      config.features = PyramidFeatureKind::kRbf;
    } else {
      std::cerr << "--learners: unknown learner " << name << "\n";
      return 2;
    }
    config.model_path = model_path;
    if (Status s = tools::applyOverrides(overrides, config); !s) {
      std::cerr << s.error().message << "\n";
      return 2;
    }
    if (name == "n-cnn" && config.model_path.empty()) {
      std::cout << name << ".skipped=no model (--model FILE)\n";
      continue;
    }
    auto learner = PyramidLearner::create(config);
    if (!learner) {
      std::cout << name << ".skipped=" << learner.error().message << "\n";
      continue;
    }
    std::map<std::string, std::vector<double>> stage;
    std::vector<BandScore> scores{{0, 12}, {12, 25}, {25, 40}, {40, 70}, {12, 40}};
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const double cpu0 = threadCpuMs();
      const auto t0 = Clock::now();
      (*learner)->learn(seq[i]);
      const cv::Mat cost = (*learner)->predict(seq[i]);
      const double wall = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      const double cpu = threadCpuMs() - cpu0;
      const PyramidLearnerStats& st = (*learner)->stats();
      if (i > 0) {  // the first frame pays one-off allocations (and online K-means)
        stage["cycle_ms"].push_back(wall);
        stage["cycle_cpu_ms"].push_back(cpu);
        stage["pyramid_ms"].push_back(st.ms_pyramid);
        stage["features_ms"].push_back(st.ms_features);
        stage["label_ms"].push_back(st.ms_label);
        stage["propagate_ms"].push_back(st.ms_propagate);
        stage["train_ms"].push_back(st.ms_train);
        stage["classify_ms"].push_back(st.ms_classify);
        stage["paint_ms"].push_back(st.ms_paint);
        stage["windows"].push_back(st.windows);
        stage["bands"].push_back(st.bands);
      }
      if (static_cast<int>(i) < warmup) continue;
      const sim_frames::SimTruth& t = truths[i];
      for (int r = 0; r < cost.rows; ++r) {
        for (int c = 0; c < cost.cols; ++c) {
          const std::uint8_t truth = t.cost.at<std::uint8_t>(r, c);
          // Canopies overhang the ground they are scored by: no truth of their own.
          if (truth == 0 || t.cls.at<std::uint8_t>(r, c) == static_cast<std::uint8_t>(sim::SemanticClass::Canopy)) continue;
          const float range = t.range_m.at<float>(r, c);
          for (BandScore& b : scores) {
            if (range >= b.lo && range < b.hi) b.add(truth, cost.at<std::uint8_t>(r, c));
          }
        }
      }
    }
    if (!dump_dir.empty() && !seq.empty()) {
      const cv::Mat cost = (*learner)->predict(seq.back());
      cv::imwrite(dump_dir + "/" + name + "_cost.png", overlay(seq.back().image_bgr, cost));
    }
    for (const auto& [key, v] : stage) std::cout << name << "." << key << "=" << median(v) << "\n";
    std::cout << name << ".cycle_ms_p90=" << percentile(stage["cycle_ms"], 0.9) << "\n";
    std::cout << name << ".hz=" << 1000.0 / std::max(1e-9, median(stage["cycle_ms"])) << "\n";
    std::cout << name << ".hz_cpu=" << 1000.0 / std::max(1e-9, median(stage["cycle_cpu_ms"])) << "\n";
    const PyramidLearnerStats& st = (*learner)->stats();
    std::cout << name << ".labelled_windows=" << st.labelled_windows << "\n"
              << name << ".propagated_samples=" << st.propagated_samples << "\n"
              << name << ".stored_views=" << st.stored_views << "\n"
              << name << ".dropped_views=" << st.dropped_views << "\n"
              << name << ".last_loss=" << st.last_loss << "\n";
    for (const BandScore& b : scores) {
      const std::string band = bandName(b.lo, b.hi);
      std::cout << name << ".balanced_error_" << band << "=" << b.balancedError() << "\n"
                << name << ".coverage_" << band << "=" << b.coverage() << "\n"
                << name << ".obstacle_error_" << band << "=" << (b.obst ? static_cast<double>(b.obst_wrong) / b.obst : 0.0) << "\n"
                << name << ".traversable_error_" << band << "=" << (b.trav ? static_cast<double>(b.trav_wrong) / b.trav : 0.0) << "\n"
                << name << ".labelled_pixels_" << band << "=" << b.obst + b.trav << "\n"
                << name << ".obstacle_share_" << band << "="
                << (b.obst + b.trav ? static_cast<double>(b.obst) / (b.obst + b.trav) : 0.0) << "\n";
    }
  }
  return 0;
}
