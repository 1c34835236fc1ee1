// farsight-bench-histogram: the H learner's speed (issue #7: histogram update
// >= 20 M samples/s; H §II.B: "up to 600,000 samples a second") and its
// per-frame prediction at 320x240, on simulator frames whose near-range cells
// come from the geometry core (NearRangeGeometry), as `farsight eval
// appearance` feeds them. Google Benchmark, one thread (cv::setNumThreads(0));
// its CPU column is this thread's CPU time.
//   farsight-bench-histogram [--scenario culdesac] [--frames 20] [--width 320]
//       [--near-range 12] [--benchmark_* flags]
// For h (predicted geometry) and h_direct (the paper's direct cost):
//   <h>/update         HistogramLearner::update() alone over the frames'
//                      labelled pixels in image order (items_per_second =
//                      samples/s, against the 20 M target and H's 600 k)
//   <h>/update_random  the same over uniformly random colours (every access
//                      a cache miss: the worst case)
//   <h>/learn          learn() over the frames: the scan of the image and its
//                      labels included (items_per_second = samples/s)
//   <h>/predict        predict() of one frame whose bins are unchanged
//                      (per-pixel look-up)
//   <h>/cycle          learn() + predict() of the next frame (the MLP on the
//                      bins that changed included)
// and superpixels: smoothOverSuperpixels of one frame's h prediction
// (superpixel_smoothing.hpp, a learner's last step with superpixels: on).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <functional>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "common/core/cli11.hpp"
#include <opencv2/core/utility.hpp>

#include "common/learn/model_io.hpp"
#include "services/geometry/core/cell_classifier.hpp"
#include "services/appearance/core/histogram_learner.hpp"
#include "tools/offline/near_range_geometry.hpp"
#include "services/appearance/core/superpixel_smoothing.hpp"
#include "services/sim/core/scenario.hpp"
#include "tools/train/training_frames.hpp"

namespace {

using namespace farsight;
using namespace farsight::appearance;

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

// What every benchmark runs on, built once in main().
struct Inputs {
  std::vector<AppearanceFrame> frames;
  Samples samples, random;  // the frames' labelled pixels; the same with random colours
  std::shared_ptr<const learn::MlpModel> model;
};

std::unique_ptr<HistogramLearner> makeLearner(benchmark::State& state, const Inputs& in, HistogramLearner::Mode mode) {
  auto made = HistogramLearner::create(HistogramLearnerConfig{}, mode, in.model);
  if (!made) {
    state.SkipWithError(made.error().message.c_str());
    return nullptr;
  }
  return std::move(*made);
}

// One iteration: every sample of `s` through update().
void benchUpdate(benchmark::State& state, const Inputs& in, HistogramLearner::Mode mode, const Samples& s) {
  auto h = makeLearner(state, in, mode);
  if (!h) return;
  std::size_t accepted = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      accepted += h->update(s.bgr[3 * i], s.bgr[3 * i + 1], s.bgr[3 * i + 2], &s.features[8 * i], s.cost[i]) ? 1 : 0;
    }
  }
  if (accepted == 0) state.SkipWithError("no sample accepted");
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(s.size()));
  state.counters["populated_bins"] = static_cast<double>(h->populatedBins());
}

// One iteration: learn() over all frames into an empty learner.
void benchLearn(benchmark::State& state, const Inputs& in, HistogramLearner::Mode mode) {
  auto h = makeLearner(state, in, mode);
  if (!h) return;
  for (auto _ : state) {
    state.PauseTiming();
    h->reset();
    state.ResumeTiming();
    for (const AppearanceFrame& f : in.frames) h->learn(f);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(in.samples.size()));
}

// One iteration: predict() of the next frame, the bins learnt from all frames.
void benchPredict(benchmark::State& state, const Inputs& in, HistogramLearner::Mode mode) {
  auto h = makeLearner(state, in, mode);
  if (!h) return;
  for (const AppearanceFrame& f : in.frames) h->learn(f);
  benchmark::DoNotOptimize(h->predict(in.frames.front()));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(h->predict(in.frames[i++ % in.frames.size()]));
}

// One iteration: learn() then predict() of the next frame of the drive,
// starting again from an empty learner after the last frame.
void benchCycle(benchmark::State& state, const Inputs& in, HistogramLearner::Mode mode) {
  auto h = makeLearner(state, in, mode);
  if (!h) return;
  std::size_t i = 0;
  for (auto _ : state) {
    if (i % in.frames.size() == 0) {
      state.PauseTiming();
      h->reset();
      state.ResumeTiming();
    }
    const AppearanceFrame& f = in.frames[i++ % in.frames.size()];
    h->learn(f);
    benchmark::DoNotOptimize(h->predict(f));
  }
}

// One iteration: superpixel smoothing of the next frame's h prediction
// (the bins learnt from all frames, so the prediction is not empty).
void benchSuperpixels(benchmark::State& state, const Inputs& in) {
  auto h = makeLearner(state, in, HistogramLearner::Mode::kPredictedGeometry);
  if (!h) return;
  for (const AppearanceFrame& f : in.frames) h->learn(f);
  std::vector<cv::Mat> costs;
  for (const AppearanceFrame& f : in.frames) costs.push_back(h->predict(f));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % in.frames.size();
    benchmark::DoNotOptimize(smoothOverSuperpixels(in.frames[k].image_bgr, costs[k], SuperpixelSmoothingConfig{true}));
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);  // takes the --benchmark_* flags out of argv
  CLI::App app{"H histogram learner: update throughput and per-frame prediction (Google Benchmark)"};
  std::string scenario_name = "culdesac";
  int frames = 20, width = 320;
  double near_range = 12.0;
  app.add_option("--scenario", scenario_name, "bundled scenario name or YAML path")->capture_default_str();
  app.add_option("--frames", frames, "simulator frames of a drive (10 Hz) to take samples from")->check(CLI::PositiveNumber);
  app.add_option("--width", width, "image width (height 3/4 of it)")->check(CLI::PositiveNumber);
  app.add_option("--near-range", near_range, "stereo range [m]")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(0);

  auto source = train::TrainingFrameRenderer::create(scenario_name, near_range, width);
  if (!source) {
    std::cerr << source.error().message << "\n";
    return 2;
  }
  offline::NearRangeGeometryConfig gc;
  gc.near_range_m = near_range;
  auto geometry = offline::NearRangeGeometry::create(gc);
  if (!geometry) {
    std::cerr << geometry.error().message << "\n";
    return 2;
  }
  Inputs in;
  for (const auto& pose : train::planDrive(source->world(), 1.0, 10.0, frames)) {
    AppearanceFrame f = source->render(pose.x_m, pose.y_m, pose.yaw_rad, pose.stamp_s);
    geometry->apply(f);
    in.frames.push_back(std::move(f));
  }
  in.samples = collect(in.frames);
  if (in.samples.size() == 0) {
    std::cerr << "no labelled pixels in the frames\n";
    return 2;
  }
  // The same number of samples with uniformly random colours (and the frames' features).
  in.random = in.samples;
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> byte(1, 255);
  for (auto& c : in.random.bgr) c = static_cast<std::uint8_t>(byte(rng));
  auto model = learn::loadMlpModel(geometry::defaultGeometryModelPath());
  if (!model) {
    std::cerr << model.error().message << "\n";
    return 2;
  }
  in.model = std::make_shared<const learn::MlpModel>(std::move(*model));

  benchmark::AddCustomContext("scenario", scenario_name);
  benchmark::AddCustomContext("frames", std::to_string(in.frames.size()));
  benchmark::AddCustomContext("size", std::to_string(source->camera().width) + "x" + std::to_string(source->camera().height));
  benchmark::AddCustomContext("labelled_px_per_frame", std::to_string(in.samples.size() / in.frames.size()));
  benchmark::AddCustomContext("h_update_target_samples_per_s", "20000000 (issue #7)");
  benchmark::AddCustomContext("h_paper_samples_per_s", "600000 (H II.B)");
  for (const auto mode : {HistogramLearner::Mode::kPredictedGeometry, HistogramLearner::Mode::kDirectCost}) {
    const std::string key = mode == HistogramLearner::Mode::kDirectCost ? "h_direct" : "h";
    benchmark::RegisterBenchmark((key + "/update").c_str(), benchUpdate, std::cref(in), mode, std::cref(in.samples))
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((key + "/update_random").c_str(), benchUpdate, std::cref(in), mode, std::cref(in.random))
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((key + "/learn").c_str(), benchLearn, std::cref(in), mode)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((key + "/predict").c_str(), benchPredict, std::cref(in), mode)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((key + "/cycle").c_str(), benchCycle, std::cref(in), mode)->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("superpixels", benchSuperpixels, std::cref(in))->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
