// farsight-bench-histogram: the H learner's speed (issue #7: histogram update
// >= 20 M samples/s; H §II.B: "up to 600,000 samples a second") and its
// per-frame prediction at 320x240, on simulator frames whose near-range cells
// come from the geometry core (NearRangeGeometry), as `farsight eval
// appearance` feeds them.
//   farsight-bench-histogram [--scenario culdesac] [--frames 20] [--width 320]
//       [--samples 40000000] [--repeats 5]
// Single thread (cv::setNumThreads(0)); thread CPU time, median of
// --repeats; key=value lines:
//   h_update_samples_per_s        HistogramLearner::update() alone over the
//                                 frames' labelled pixels in image order
//   h_update_random_samples_per_s the same over uniformly random colours
//                                 (every access a cache miss: the worst case)
//   h_learn_samples_per_s         learn(frame): the scan of the image and its
//                                 labels included
//   h_predict_ms                  predict() of a 320x240 frame whose bins are
//                                 unchanged (per-pixel look-up)
//   h_cycle_ms                    learn() + predict() of the next frame (the
//                                 MLP on the bins that changed included)
// and the same for h-direct, the paper's figure beside them; last
//   superpixels_ms                smoothOverSuperpixels of one frame's h
//                                 prediction (superpixel_smoothing.hpp, a
//                                 learner's last step with superpixels: on)
#include <time.h>

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#pragma GCC diagnostic ignored "-Wnull-dereference"  // CLI11 false positive (GCC 12)
#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>

#include "common/learn/model_io.hpp"
#include "services/geometry/core/cell_classifier.hpp"
#include "services/appearance/core/histogram_learner.hpp"
#include "services/appearance/core/near_range_geometry.hpp"
#include "services/appearance/core/superpixel_smoothing.hpp"
#include "tools/train/training_frames.hpp"
#include "services/sim/core/scenario.hpp"

namespace {

using namespace farsight;
using namespace farsight::appearance;

double threadCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Labelled pixels of the frames as flat arrays: colour, 8 features, cost.
struct Samples {
  std::vector<std::uint8_t> bgr;
  std::vector<float> features;
  std::vector<std::uint8_t> cost;
  std::size_t size() const { return cost.size(); }
};

Samples collect(const std::vector<AppearanceFrame>& frames) {
  Samples s;
  for (const AppearanceFrame& f : frames) {
    for (int v = 0; v < f.image_bgr.rows; ++v) {
      const auto* px = f.image_bgr.ptr<cv::Vec3b>(v);
      const auto* lab = f.label_cost.ptr<std::uint8_t>(v);
      const float* feat = f.cell_features.ptr<float>(v);
      for (int u = 0; u < f.image_bgr.cols; ++u) {
        if (lab[u] == 0) continue;
        s.bgr.insert(s.bgr.end(), {px[u][0], px[u][1], px[u][2]});
        s.features.insert(s.features.end(), feat + 8 * u, feat + 8 * u + 8);
        s.cost.push_back(lab[u]);
      }
    }
  }
  return s;
}

// Seconds of thread CPU per update() over `total` samples cycled from `s`.
double timeUpdates(HistogramLearner& h, const Samples& s, std::size_t total) {
  const std::size_t n = s.size();
  const double t0 = threadCpuS();
  std::size_t accepted = 0;
  for (std::size_t done = 0; done < total;) {
    const std::size_t chunk = std::min(n, total - done);
    for (std::size_t i = 0; i < chunk; ++i) {
      accepted += h.update(s.bgr[3 * i], s.bgr[3 * i + 1], s.bgr[3 * i + 2], &s.features[8 * i], s.cost[i]) ? 1 : 0;
    }
    done += chunk;
  }
  const double dt = threadCpuS() - t0;
  if (accepted == 0) std::cerr << "no sample accepted\n";
  return dt;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"H histogram learner: update throughput and per-frame prediction (key=value)"};
  std::string scenario_name = "culdesac";
  int frames = 20, width = 320, repeats = 5;
  double near_range = 12.0;
  std::size_t total = 40'000'000;
  app.add_option("--scenario", scenario_name, "bundled scenario name or YAML path")->capture_default_str();
  app.add_option("--frames", frames, "simulator frames of a drive (10 Hz) to take samples from")->check(CLI::PositiveNumber);
  app.add_option("--width", width, "image width (height 3/4 of it)")->check(CLI::PositiveNumber);
  app.add_option("--near-range", near_range, "stereo range [m]")->capture_default_str();
  app.add_option("--samples", total, "updates per timing")->capture_default_str();
  app.add_option("--repeats", repeats, "timings per figure (median)")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(0);

  auto scenario = sim::loadScenarioByNameOrPath(scenario_name);
  if (!scenario) {
    std::cerr << scenario.error().message << "\n";
    return 2;
  }
  train::TrainingFrameConfig fc;
  fc.near_range_m = near_range;
  fc.width = width;
  fc.height = width * 3 / 4;
  auto source = train::TrainingFrameRenderer::create(*scenario, fc);
  if (!source) {
    std::cerr << source.error().message << "\n";
    return 2;
  }
  NearRangeGeometryConfig gc;
  gc.near_range_m = near_range;
  auto geometry = NearRangeGeometry::create(gc);
  if (!geometry) {
    std::cerr << geometry.error().message << "\n";
    return 2;
  }
  std::vector<AppearanceFrame> seq;
  for (const auto& pose : train::planDrive(source->world(), 1.0, 10.0, frames)) {
    AppearanceFrame f = source->render(pose.x_m, pose.y_m, pose.yaw_rad, pose.stamp_s);
    geometry->apply(f);
    seq.push_back(std::move(f));
  }
  const Samples samples = collect(seq);
  if (samples.size() == 0) {
    std::cerr << "no labelled pixels in the frames\n";
    return 2;
  }
  // The same number of samples with uniformly random colours (and the frames' features).
  Samples random = samples;
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> byte(1, 255);
  for (auto& c : random.bgr) c = static_cast<std::uint8_t>(byte(rng));

  std::cout << "scenario=" << scenario->name << "\nframes=" << seq.size() << "\nwidth=" << fc.width
            << "\nheight=" << fc.height << "\nlabelled_px_per_frame=" << samples.size() / seq.size()
            << "\nh_paper_samples_per_s=600000\nh_update_target_samples_per_s=20000000\n";

  auto model = learn::loadMlpModel(geometry::defaultGeometryModelPath());
  if (!model) {
    std::cerr << model.error().message << "\n";
    return 2;
  }
  const auto shared = std::make_shared<const learn::MlpModel>(std::move(*model));
  for (const auto mode : {HistogramLearner::Mode::kPredictedGeometry, HistogramLearner::Mode::kDirectCost}) {
    auto made = HistogramLearner::create(HistogramLearnerConfig{}, mode, shared);
    if (!made) {
      std::cerr << made.error().message << "\n";
      return 2;
    }
    HistogramLearner& h = **made;
    const std::string key = mode == HistogramLearner::Mode::kDirectCost ? "h_direct" : "h";
    std::vector<double> update, update_random, learn, predict, cycle;
    for (int r = 0; r < repeats; ++r) {
      h.reset();
      update.push_back(static_cast<double>(total) / timeUpdates(h, samples, total));
      h.reset();
      update_random.push_back(static_cast<double>(total) / timeUpdates(h, random, total));

      // learn() over the frames, as the service calls it.
      h.reset();
      double t0 = threadCpuS();
      for (const AppearanceFrame& f : seq) h.learn(f);
      learn.push_back(static_cast<double>(samples.size()) / (threadCpuS() - t0));

      // Steady prediction (no bin changed), then learn + predict frame by frame.
      (void)h.predict(seq.front());
      t0 = threadCpuS();
      for (const AppearanceFrame& f : seq) (void)h.predict(f);
      predict.push_back(1e3 * (threadCpuS() - t0) / static_cast<double>(seq.size()));
      h.reset();
      t0 = threadCpuS();
      for (const AppearanceFrame& f : seq) {
        h.learn(f);
        (void)h.predict(f);
      }
      cycle.push_back(1e3 * (threadCpuS() - t0) / static_cast<double>(seq.size()));
    }
    std::cout << key << "_update_samples_per_s=" << median(update) << "\n"
              << key << "_update_random_samples_per_s=" << median(update_random) << "\n"
              << key << "_learn_samples_per_s=" << median(learn) << "\n"
              << key << "_predict_ms=" << median(predict) << "\n"
              << key << "_cycle_ms=" << median(cycle) << "\n"
              << key << "_populated_bins=" << h.populatedBins() << "\n";
    if (mode == HistogramLearner::Mode::kPredictedGeometry) {
      std::cout << "h_update_target_met=" << (median(update) >= 2e7 ? "true" : "false") << "\n";
      std::vector<cv::Mat> costs;
      for (const AppearanceFrame& f : seq) costs.push_back(h.predict(f));
      std::vector<double> smoothing;
      for (int r = 0; r < repeats; ++r) {
        const double t0 = threadCpuS();
        for (std::size_t i = 0; i < seq.size(); ++i) (void)smoothOverSuperpixels(seq[i].image_bgr, costs[i], SuperpixelSmoothingConfig{true});
        smoothing.push_back(1e3 * (threadCpuS() - t0) / static_cast<double>(seq.size()));
      }
      std::cout << "superpixels_ms=" << median(smoothing) << "\n";
    }
  }
  return 0;
}
