// farsight sim-test: the LAGR-style test harness. N closed-loop runs of the
// whole system on one scenario (runs differ by the simulator's noise seed),
// one line per run, then totals as key=value. --layers stereo is the
// geometry-only baseline the full system is compared against (H §III.E,
// N Table II); --layers oracle puts a perfect far field in the appearance
// service's place (far_field_oracle.hpp), the most any learner could add.


#include <cstdio>
#include <memory>
#include <numeric>

#include "services/sim/core/scenario.hpp"
#include "services/sim/core/world.hpp"
#include "tools/farsight/closed_loop.hpp"
#include "tools/farsight/local_system.hpp"
#include "tools/farsight/pixel_score.hpp"
#include "tools/farsight/commands.hpp"
#include "tools/farsight/cli_options.hpp"
#include "tools/farsight/truth_route.hpp"

namespace farsight::cli {

// Issue #6: the cul-de-sac is fully marked at >= 15 m (H §III.E).
constexpr double kCuldesacMarkedTargetM = 15.0;

void addSimTestCommand(CLI::App& app) {
  struct Args {
    ClosedLoopConfig config;
    int runs = 1;
    int first_run = 0;
    std::string layers = "all";
    std::string oracle_surfaces = "all";
    std::optional<int> domain;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("sim-test", "Closed-loop runs of the whole system on a scenario, with figures");
  cmd->add_option("--scenario", args->config.scenario, "Bundled scenario name or scenario YAML file")
      ->capture_default_str();
  cmd->add_option("--runs", args->runs, "Runs (noise seeds 0..N-1)")->capture_default_str()->check(CLI::Range(1, 1000));
  cmd->add_option("--first-run", args->first_run,
                  "Start at this run (seeds K..K+N-1): one run of a series again, e.g. with --service-log-level debug")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--layers", args->layers,
                  "stereo (geometry only), all, or oracle (a perfect far field instead of farsight-appearance)")
      ->capture_default_str()
      ->check(CLI::IsMember({"stereo", "all", "oracle"}));
  cmd->add_option("--oracle-disparity-noise", args->config.oracle_disparity_noise_px,
                  "With --layers oracle: a stereo-like range error, disparity sigma [px] (0: exact range)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--oracle-max-range", args->config.oracle_max_range_m,
                  "With --layers oracle: its cells reach this far from the camera [m] (the service's max_range_m is 40)")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 100.0));
  cmd->add_option("--oracle-surfaces", args->oracle_surfaces,
                  "With --layers oracle: which hits become cells: all, obstacles (solids, lethal ground) or ground")
      ->capture_default_str()
      ->check(CLI::IsMember({"all", "obstacles", "ground"}));
  cmd->add_option("--max-time", args->config.max_sim_s, "Sim seconds per run at most")->capture_default_str();
  cmd->add_option("--out", args->config.out_dir, "Folder for configs and logs")->capture_default_str();
  cmd->add_option("--model", args->config.model_path, "Geometry model file (default: the shipped one)");
  cmd->add_option("--learner", args->config.appearance_learner, "Appearance learner (default: the service's)");
  cmd->add_option("--geometry-yaml", args->config.geometry_yaml,
                  "More farsight-geometry config as YAML, e.g. 'core: {negative_obstacle: {enabled: false}}'");
  cmd->add_option("--appearance-yaml", args->config.appearance_yaml,
                  "More farsight-appearance config as YAML, e.g. 'placement: {aggregate: mean}'");
  cmd->add_option("--map-yaml", args->config.map_yaml,
                  "More farsight-map config as YAML, e.g. 'snapshots: {interval_s: 5}'");
  cmd->add_option("--planner-yaml", args->config.planner_yaml,
                  "More farsight-planner config as YAML, e.g. 'cost: {weight: 10}'");
  cmd->add_option("--service-log-level", args->config.service_log_level,
                  "Every service's --log-level (debug: the planner logs each plan, kept or escaped)")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  cmd->add_option("-d,--domain", args->domain, kDomainHelp)->check(CLI::Range(0, 232));
  cmd->callback([args] {
    ClosedLoopConfig config = args->config;
    config.layers = args->layers == "stereo" ? LayerSet::kStereo : args->layers == "oracle" ? LayerSet::kOracle : LayerSet::kAll;
    using Surfaces = FarFieldOracleConfig::Surfaces;
    config.oracle_surfaces = args->oracle_surfaces == "obstacles" ? Surfaces::kObstacles
                             : args->oracle_surfaces == "ground"  ? Surfaces::kGround
                                                                   : Surfaces::kAll;
    auto domain = chooseDomain(args->domain);
    if (!domain) fail("sim-test: " + domain.error().message);
    config.domain = domain->id;
    int reached = 0, bumps = 0, entered = 0, late = 0, marked_runs = 0, marked_far_runs = 0, lethal_ground_runs = 0;
    double time_sum = 0, length_sum = 0, wall_sum = 0, marked_sum_m = 0;
    std::optional<double> first_marked;
    std::vector<LayerScore::Band> stereo_score, appearance_score;
    std::vector<appearance::BandStats> appearance_pixels;
    const auto accumulate = [](std::vector<LayerScore::Band>& total, const std::vector<LayerScore::Band>& run) {
      if (total.empty()) total = run;
      else for (std::size_t i = 0; i < total.size() && i < run.size(); ++i) total[i] += run[i];
    };
    const std::string base_out = config.out_dir;
    for (int run = args->first_run; run < args->first_run + args->runs; ++run) {
      config.run_seed = static_cast<std::uint64_t>(run);
      config.out_dir = base_out + "/run" + std::to_string(run);
      auto r = runClosedLoop(config);
      if (!r) fail("sim-test: run " + std::to_string(run) + ": " + r.error().message);
      std::printf("run=%d reached=%d outcome=\"%s\" time_s=%.1f path_length_m=%.1f bumper_hits=%d lethal_ground_s=%.1f "
                  "entered_trap=%d trap_marked_m=%.1f frames=%d late_frames=%d wall_s=%.1f\n",
                  run, r->reached ? 1 : 0, r->outcome.c_str(), r->time_to_goal_s, r->path_length_m, r->bumper_hits,
                  r->lethal_ground_frames / config.camera_rate_hz, r->entered_trap ? 1 : 0,
                  r->trap_marked_range_m.value_or(-1.0), r->frames, r->late_frames, r->wall_s);
      std::fflush(stdout);
      reached += r->reached;
      bumps += r->bumper_hits;
      lethal_ground_runs += r->lethal_ground_frames > 0 ? 1 : 0;
      entered += r->entered_trap;
      late += r->late_frames;
      time_sum += r->time_to_goal_s;
      length_sum += r->path_length_m;
      wall_sum += r->wall_s;
      accumulate(stereo_score, r->stereo_score);
      accumulate(appearance_score, r->appearance_score);
      if (appearance_pixels.empty()) appearance_pixels = r->appearance_pixel_score;
      else for (std::size_t i = 0; i < appearance_pixels.size() && i < r->appearance_pixel_score.size(); ++i) appearance_pixels[i].add(r->appearance_pixel_score[i]);
      marked_runs += r->trap_marked_range_m ? 1 : 0;
      if (r->trap_marked_range_m) {
        marked_sum_m += *r->trap_marked_range_m;
        marked_far_runs += *r->trap_marked_range_m >= kCuldesacMarkedTargetM ? 1 : 0;
      }
      if (r->trap_marked_range_m && (!first_marked || *r->trap_marked_range_m < *first_marked)) {
        first_marked = r->trap_marked_range_m;  // the worst (shortest) range over the runs
      }
    }
    const double n = args->runs;
    // The reference for path_length_m: what a robot that knew the world
    // would drive, with the planner's default costs.
    double truth_route_m = -1.0;
    if (auto scenario = sim::loadScenarioByNameOrPath(config.scenario)) {
      if (auto world = sim::World::build(*scenario)) {
        if (auto route = planTruthRoute(*scenario, **world, planner::NavigatorConfig{})) truth_route_m = route->length_m;
      }
    }
    std::printf("truth_route_m=%.1f\n", truth_route_m);
    std::printf("scenario=%s\nlayers=%s\nruns=%d\nreached=%d\ntime_to_goal_s=%.1f\npath_length_m=%.1f\n"
                "bumper_hits=%d\nbumper_hits_per_run=%.2f\nlethal_ground_runs=%d\nlate_frames=%d\nwall_s=%.1f\n",
                config.scenario.c_str(), args->layers.c_str(), args->runs, reached, time_sum / n, length_sum / n,
                bumps, bumps / n, lethal_ground_runs, late, wall_sum / n);
    std::printf("%s", bandKeyValues("stereo", stereo_score).c_str());
    if (config.layers != LayerSet::kStereo) std::printf("%s", bandKeyValues("appearance", appearance_score).c_str());
    if (config.layers == LayerSet::kAll) {
      std::printf("%s", pixelBandKeyValues("appearance_pixels", appearance_pixels).c_str());
    }
    if (config.scenario == "culdesac") {
      std::printf("entered_culdesac=%d\nculdesac_detected_runs=%d\nculdesac_detected_m=%.1f\n", entered, marked_runs,
                  first_marked.value_or(-1.0));
      // The mean over the runs that marked it, and how many did so at the 15 m or more.
      std::printf("culdesac_detected_mean_m=%.1f\nculdesac_detected_15m_runs=%d\n",
                  marked_runs > 0 ? marked_sum_m / marked_runs : -1.0, marked_far_runs);
    }
  });
}

}  // namespace farsight::cli
