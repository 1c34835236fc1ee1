// farsight-bench-sim-render [SCENARIO] [--benchmark_* flags]
// Render time of one stereo head (left + right image) at 320x240 and
// 640x480 on one thread (Google Benchmark; its CPU column is this thread's
// CPU time, what one dedicated core would take on a shared machine). The
// robot drives forward between frames so the view changes as in a run.
// Counters: head_fps (heads rendered per CPU second), image_fps (twice it).
//   farsight-bench-sim-render forest_path --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "services/sim/core/simulator.hpp"

namespace {

using farsight::sim::Scenario;
using farsight::sim::SimConfig;
using farsight::sim::Simulator;

// state.range(0) x state.range(1): the camera resolution [px].
void renderHead(benchmark::State& state, const Scenario& scenario) {
  SimConfig config;
  config.cameras.width = static_cast<int>(state.range(0));
  config.cameras.height = static_cast<int>(state.range(1));
  auto sim = Simulator::create(scenario, config);
  if (!sim.ok()) {
    state.SkipWithError(sim.error().message.c_str());
    return;
  }
  farsight::sim::StereoFrame frame;
  sim->renderHeadInto(0, frame);  // warm-up: allocations and ray table
  int head = 0;
  for (auto _ : state) {
    state.PauseTiming();
    sim->step(0.1, {0.8, 0.05});
    state.ResumeTiming();
    sim->renderHeadInto(head, frame);
    head = 1 - head;
    benchmark::DoNotOptimize(frame.left.data);
  }
  state.counters["head_fps"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["image_fps"] = benchmark::Counter(2.0, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);  // takes the --benchmark_* flags out of argv
  if (argc > 2 || (argc == 2 && argv[1][0] == '-')) {
    std::fprintf(stderr, "usage: farsight-bench-sim-render [SCENARIO] [--benchmark_* flags]\n");
    return 2;
  }
  const std::string name = argc == 2 ? argv[1] : "forest_path";
  auto scenario = farsight::sim::loadBundledScenario(name);
  if (!scenario.ok()) {
    std::fprintf(stderr, "error: %s\n", scenario.error().message.c_str());
    return 1;
  }
  benchmark::RegisterBenchmark(("render_head/" + name).c_str(), renderHead, *scenario)
      ->Args({320, 240})
      ->Args({640, 480})
      ->ArgNames({"width", "height"})
      ->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
