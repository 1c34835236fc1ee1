// farsight-bench-sim-render [SCENARIO_NAME] [SECONDS_PER_RESOLUTION] [MIN_FRAMES] [WIDTH]
// Single-threaded render throughput of one stereo head (left + right image)
// at 320x240 and 640x480, printed as key=value lines. The robot drives
// forward between frames so the view changes as in a run.
#include <time.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "services/sim/core/simulator.hpp"

using farsight::sim::SimConfig;
using farsight::sim::Simulator;

int main(int argc, char** argv) {
  const std::string name = argc > 1 ? argv[1] : "forest_path";
  const double seconds = argc > 2 ? std::stod(argv[2]) : 3.0;
  const int min_frames = argc > 3 ? std::stoi(argv[3]) : 3;
  const int only_width = argc > 4 ? std::stoi(argv[4]) : 0;  // 0 = both resolutions
  auto scenario = farsight::sim::loadBundledScenario(name);
  if (!scenario.ok()) {
    std::fprintf(stderr, "error: %s\n", scenario.error().message.c_str());
    return 1;
  }
  std::printf("scenario=%s\nthreads=1\n", name.c_str());
  for (const auto& [w, h] : {std::pair{320, 240}, std::pair{640, 480}}) {
    if (only_width != 0 && only_width != w) continue;
    SimConfig cfg;
    cfg.cameras.width = w;
    cfg.cameras.height = h;
    auto sim = Simulator::create(*scenario, cfg);
    if (!sim.ok()) {
      std::fprintf(stderr, "error: %s\n", sim.error().message.c_str());
      return 1;
    }
    farsight::sim::StereoFrame frame;
    sim->renderHeadInto(0, frame);  // warm-up: allocations and ray table
    int frames = 0;
    // CPU time of this thread as well as wall time: the build machine is
    // shared, and the CPU figure is what one dedicated core would achieve.
    auto threadCpuS = [] {
      timespec ts{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
    };
    const double cpu0 = threadCpuS();
    const auto t0 = std::chrono::steady_clock::now();
    double elapsed = 0.0;
    while (elapsed < seconds || frames < min_frames) {
      sim->step(0.1, {0.8, 0.05});
      sim->renderHeadInto(frames % 2, frame);
      ++frames;
      elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    const double cpu = threadCpuS() - cpu0;
    std::printf("resolution=%dx%d frames=%d head_fps=%.2f head_fps_cpu=%.2f image_fps=%.2f ms_per_head=%.2f\n", w, h,
                frames, frames / elapsed, frames / cpu, 2.0 * frames / elapsed, 1000.0 * elapsed / frames);
  }
  return 0;
}
