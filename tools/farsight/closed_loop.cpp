#include "tools/farsight/closed_loop.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <pthread.h>
#include <signal.h>

#include "common/bus/participant.hpp"
#include "common/bus/reader.hpp"
#include "common/bus/topics.hpp"
#include "common/bus/writer.hpp"
#include "common/config/overlay.hpp"
#include "common/convert/image.hpp"
#include "common/convert/pose.hpp"
#include "common/grid/cost.hpp"
#include "common/runtime/clock.hpp"
#include "services/sim/core/noise.hpp"
#include "services/sim/core/scenario.hpp"
#include "services/sim/core/simulator.hpp"
#include "services/sim/core/snapshot.hpp"
#include "tools/farsight/far_field_oracle.hpp"
#include "tools/farsight/local_system.hpp"
#include "tools/farsight/pixel_score.hpp"
#include "tools/farsight/trap_watch.hpp"
#include "tools/farsight/truth_route.hpp"

namespace farsight::cli {
namespace {

using Clock = std::chrono::steady_clock;

std::string path(const std::string& dir, const std::string& file) { return (std::filesystem::path(dir) / file).string(); }

// SIGINT and SIGTERM held pending while a run lasts and polled by the
// harness, so that `kill` or Ctrl-C ends the run through the destructors,
// which stop every service it started; by default the signal would kill the
// harness alone and leave the services running.
class StopSignals {
 public:
  StopSignals() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, &previous_);
  }
  ~StopSignals() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  // The signal that arrived (taken), or 0.
  int take() {
    const timespec now{0, 0};
    const int sig = sigtimedwait(&set_, nullptr, &now);
    return sig > 0 ? sig : 0;
  }

 private:
  sigset_t set_{}, previous_{};
};

// The simulator stamps each pose with its own physics step's time, which
// may fall a step either side of a frame's; a pose this close is the frame's.
constexpr double kPoseMatchS = 0.02;

// The pose nearest stamp_s within kPoseMatchS, once one at or after it (to
// rounding) has arrived: an earlier one may still be followed by a nearer one.
std::optional<Eigen::Isometry3d> poseAt(const std::map<double, Eigen::Isometry3d>& poses, double stamp_s) {
  constexpr double kRoundingS = 1e-6;
  const auto after = poses.lower_bound(stamp_s - kRoundingS);
  if (after == poses.end()) return std::nullopt;
  auto best = after;
  if (after != poses.begin() && stamp_s - std::prev(after)->first < after->first - stamp_s) best = std::prev(after);
  if (std::abs(best->first - stamp_s) > kPoseMatchS) return std::nullopt;
  return best->second;
}

}  // namespace

Result<ClosedLoopResult> runClosedLoop(const ClosedLoopConfig& config) {
  // Before any process or DDS thread: every thread inherits the mask.
  StopSignals stop_signals;
  auto scenario = sim::loadScenarioByNameOrPath(config.scenario);
  if (!scenario) return scenario.error();
  auto world_sim = sim::Simulator::create(*scenario);  // truth for the trap's walls
  if (!world_sim) return world_sim.error();
  std::filesystem::create_directories(config.out_dir);
  // A run starts from nothing: farsight-map restores the newest snapshot in
  // its folder and farsight-geometry its learnt state, so what an earlier
  // run into the same folder left would carry its map and lethality over
  // (a stereo-only culdesac run that restored the cul-de-sac it had
  // entered went round it instead).
  std::error_code cleared;
  std::filesystem::remove_all(path(config.out_dir, kMapSnapshotsDir), cleared);
  if (cleared) return makeError("cannot clear " + path(config.out_dir, kMapSnapshotsDir) + ": " + cleared.message());
  std::filesystem::remove(path(config.out_dir, kGeometryStateFile), cleared);
  if (cleared) return makeError("cannot clear " + path(config.out_dir, kGeometryStateFile) + ": " + cleared.message());
  // The far field comes from farsight-appearance (all) or the oracle; the
  // map is configured the same for both, the oracle's grids named as the
  // service's heads.
  const bool all = config.layers == LayerSet::kAll;
  const bool oracle = config.layers == LayerSet::kOracle;
  const bool far_field = all || oracle;

  // Every service's configuration, written where the user can read it.
  const std::string sim_yaml = path(config.out_dir, "sim.yaml");
  std::ofstream(sim_yaml) << "scenario: " << config.scenario << "\nstepped: true\nground_truth_rate_hz: 0\n"
                          << "camera_rate_hz: " << config.camera_rate_hz << "\nwidth: " << config.width
                          << "\nheight: " << config.height << "\nnoise_seed: " << config.run_seed << "\n";
  // The harness's settings with the user's --*-yaml laid over them.
  const auto write_config = [&config](const std::string& file, const std::string& base, const std::string& extra,
                                      const std::string& option) -> Result<std::string> {
    auto text = farsight::config::overlayYaml(base, extra, option);
    if (!text) return text.error();
    const std::string file_path = path(config.out_dir, file);
    std::ofstream(file_path) << *text;
    return file_path;
  };
  std::ostringstream geometry_base;
  geometry_base << "heads: [left, right]\n";
  if (!config.model_path.empty()) geometry_base << "model_path: " << config.model_path << "\n";
  geometry_base << "state_path: " << path(config.out_dir, kGeometryStateFile) << "\n";
  auto geometry_yaml = write_config("geometry.yaml", geometry_base.str(), config.geometry_yaml, "--geometry-yaml");
  if (!geometry_yaml) return geometry_yaml.error();
  std::string appearance_base = "{}";
  if (!config.appearance_learner.empty()) appearance_base = "learner: " + config.appearance_learner;
  auto appearance_yaml = write_config("appearance.yaml", appearance_base, config.appearance_yaml, "--appearance-yaml");
  if (!appearance_yaml) return appearance_yaml.error();
  std::ostringstream map_base;
  // The bumper's hits count in both: the stereo-only baseline is geometry
  // without appearance, not a robot that forgets what it ran into.
  map_base << "layers_enabled: " << (far_field ? "[stereo, appearance, bumper]" : "[stereo, bumper]") << "\n"
           << "frame_sources: "
           << (far_field ? "[geometry:left, geometry:right, appearance:left, appearance:right]" : "[geometry:left, geometry:right]")
           << "\nsnapshots: {directory: " << path(config.out_dir, kMapSnapshotsDir) << "}\n";
  auto map_yaml = write_config("map.yaml", map_base.str(), config.map_yaml, "--map-yaml");
  if (!map_yaml) return map_yaml.error();
  std::ostringstream planner_base;
  planner_base << "goal: [" << scenario->goal_map.x() << ", " << scenario->goal_map.y() << "]\n"
               // The planner aims closer than the harness's tolerance: it steers by the
               // pose estimate, the harness judges by the truth.
               << "goal_tolerance_m: " << config.goal_tolerance_m / 2.0 << "\nplan_on: map_update\n";
  auto planner_yaml = write_config("planner.yaml", planner_base.str(), config.planner_yaml, "--planner-yaml");
  if (!planner_yaml) return planner_yaml.error();

  LocalSystem system(config.domain, path(config.out_dir, "logs"), config.service_log_level);
  system.start("sim", "farsight-sim", {"--config", sim_yaml});
  system.start("stereo-left", "farsight-stereo", {"--head", "left"});
  system.start("stereo-right", "farsight-stereo", {"--head", "right"});
  system.start("geometry", "farsight-geometry", {"--config", *geometry_yaml});
  if (all) system.start("appearance", "farsight-appearance", {"--config", *appearance_yaml});
  system.start("map", "farsight-map", {"--config", *map_yaml});
  system.start("planner", "farsight-planner", {"--config", *planner_yaml});

  bus::Participant participant(bus::ParticipantOptions{static_cast<dds_domainid_t>(config.domain), "farsight-sim-test"});
  const bus::QosOptions event{bus::QosProfile::kEvent};
  const bus::ReaderOptions deep{bus::QosOptions{bus::QosProfile::kSensor, 64}};
  bus::Reader<msg::SimStep> tick(participant, topics::kSimTick, bus::ReaderOptions{event});
  bus::Reader<msg::PoseStamped> truth(participant, topics::kGroundTruthPose, deep);
  bus::Reader<msg::PoseStamped> estimate(participant, topics::kPose, deep);
  bus::Reader<msg::BumperEvent> bumper(participant, topics::kBumper, bus::ReaderOptions{event});
  bus::Reader<msg::Path> plan(participant, topics::kPlan, deep);
  bus::Reader<msg::Twist> cmd_vel(participant, topics::kCmdVel, deep);
  bus::Reader<msg::Costmap> costmap(participant, topics::kGlobalCostmap,
                                    bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kState}});
  // Deep enough for every grid of a frame (two heads) between the harness's polls.
  const bus::ReaderOptions grids{bus::QosOptions{bus::QosProfile::kSensor, 16}};
  bus::Reader<msg::CostGrid> stereo_grid(participant, topics::kGeometryLocalCostmap, grids);
  bus::Reader<msg::CostGrid> appearance_grid(participant, topics::kAppearanceGrid, grids);
  // The simulator's heads, in its default head order and names.
  const std::vector<std::string> head_names{"left", "right"};
  std::unique_ptr<bus::Writer<msg::CostGrid>> oracle_grid;
  if (oracle) {
    oracle_grid = std::make_unique<bus::Writer<msg::CostGrid>>(participant, topics::kAppearanceGrid,
                                                               bus::QosOptions{bus::QosProfile::kSensor, 8});
  }
  std::vector<std::unique_ptr<bus::Reader<msg::Image>>> cost_images;
  if (all) {
    for (const auto& head : head_names) {
      cost_images.push_back(std::make_unique<bus::Reader<msg::Image>>(participant, topics::appearanceCostImage(head),
                                                                      bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kSensor, 8}}));
    }
  }
  // The simulator holds its first frame until the step writer below exists.
  // Create it only once every service is up, so that frame 0 reaches them
  // all (a frame lost while they were still starting was answered late, and
  // the run took another course): each service's writer has matched the
  // harness, and a moment more lets them discover one another.
  const auto up = [](auto& reader) { return reader.waitForWriters(1, std::chrono::seconds(60)); };
  if (!up(tick) || !up(plan) || !up(cmd_vel) || !up(costmap) || !up(stereo_grid) || (all && !up(appearance_grid)) ||
      (oracle && !oracle_grid->waitForReaders(2, std::chrono::seconds(60)))) {
    return makeError("the services did not come up within 60 s; see " + system.logDir());
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  bus::Writer<msg::SimStep> step(participant, topics::kSimStep, event);
  if (!step.waitForReaders(1, std::chrono::seconds(60))) {
    return makeError("the simulator did not subscribe to " + std::string(topics::kSimStep) + " within 60 s; see " +
                     system.logDir());
  }

  ClosedLoopResult result;
  const TrapWatch trap(*scenario, world_sim->world(), 0.2);
  LayerScore stereo_score(world_sim->world(), kScoreBandsM), appearance_score(world_sim->world(), kScoreBandsM);
  std::vector<appearance::RangeBand> pixel_bands;
  for (std::size_t i = 1; i < kScoreBandsM.size(); ++i) pixel_bands.push_back({kScoreBandsM[i - 1], kScoreBandsM[i]});
  sim::CameraRigConfig rig;
  rig.width = config.width;
  rig.height = config.height;
  const std::vector<sim::CameraModel> heads = sim::makeHeadModels(rig);
  PixelScore pixel_score(world_sim->world(), heads, pixel_bands, kPixelScoreStride);
  // The true and estimated poses by stamp, the last few seconds (the
  // oracle places each frame by them; the true path is integrated in order).
  std::map<double, Eigen::Isometry3d> truth_at, estimate_at;
  double last_truth_s = -1.0;
  const auto take_into = [](bus::Reader<msg::PoseStamped>& reader, std::map<double, Eigen::Isometry3d>& poses) {
    reader.take([&](const msg::PoseStamped& p) {
      if (auto T = convert::fromMsg(p.pose)) poses[runtime::toSeconds(p.header.stamp)] = *T;
    });
  };
  const auto take_truth = [&] { take_into(truth, truth_at); };
  const auto take_estimate = [&] { take_into(estimate, estimate_at); };
  const auto forget_before = [&](double stamp_s) {
    truth_at.erase(truth_at.begin(), truth_at.lower_bound(std::min(stamp_s, last_truth_s)));
    estimate_at.erase(estimate_at.begin(), estimate_at.lower_bound(stamp_s));
  };
  convert::CostGridStorage oracle_storage;
  Eigen::Vector2d xy = scenario->start_map;
  msg::Twist last_cmd{};
  const auto wall_start = Clock::now();
  std::uint64_t plans_seen = 0, cmds_seen = 0;
  result.outcome = "time limit";
  struct TrapRow {
    double t_s, distance_m;
    TrapWatch::Marking marking;
  };
  std::vector<TrapRow> trap_rows;  // per costmap received, for trap.csv
  while (true) {
    std::optional<msg::SimStep> frame;
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    int signal = 0;
    while (!frame && Clock::now() < deadline && (signal = stop_signals.take()) == 0) {
      tick.take([&](const msg::SimStep& s) { frame = s; });
      if (!frame) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (signal != 0) return makeError(std::string("interrupted by ") + strsignal(signal) + "; the services were stopped");
    if (!frame) {
      result.outcome = "simulator stopped answering";
      break;
    }
    if (const auto gone = system.exited(); !gone.empty()) {
      result.outcome = "service " + gone.begin()->first + " exited (code " + std::to_string(gone.begin()->second) + ")";
      break;
    }
    const double t = frame->sim_time_s;
    if (oracle) {
      // Its grids are this frame's appearance input: the map waits for them.
      // The simulator wrote the frame's poses before its tick; wait until
      // both are here, then answer for each head.
      const auto poses_deadline = Clock::now() + std::chrono::seconds(10);
      std::optional<Eigen::Isometry3d> T_truth, T_estimate;
      while (true) {
        take_truth();
        take_estimate();
        T_truth = poseAt(truth_at, t);
        T_estimate = poseAt(estimate_at, t);
        if ((T_truth && T_estimate) || Clock::now() >= poses_deadline) break;
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      if (!T_truth || !T_estimate) {
        return makeError("oracle: no true and estimated pose within " + std::to_string(kPoseMatchS) +
                         " s of the frame's stamp " + std::to_string(t) + " s (newest: true " +
                         (truth_at.empty() ? std::string("none") : std::to_string(truth_at.rbegin()->first)) + ", estimated " +
                         (estimate_at.empty() ? std::string("none") : std::to_string(estimate_at.rbegin()->first)) + ")");
      }
      for (std::size_t head = 0; head < heads.size(); ++head) {
        FarFieldOracleConfig oracle_config;
        oracle_config.disparity_noise_px = config.oracle_disparity_noise_px;
        oracle_config.max_range_m = config.oracle_max_range_m;
        oracle_config.surfaces = config.oracle_surfaces;
        oracle_config.noise_seed = sim::hashCombine(sim::hashCombine(config.run_seed, frame->step), head);
        const auto cells = farFieldOracleCells(world_sim->world(), heads[head], *T_truth, *T_estimate, oracle_config);
        oracle_grid->publish(convert::toCostGridMsg(cells, oracle_config.cell_size_m, runtime::toTime(t), "map",
                                                        "appearance", "appearance:" + head_names[head], false,
                                                        oracle_storage));
      }
    }
    take_truth();
    for (auto it = truth_at.upper_bound(last_truth_s); it != truth_at.end(); ++it) {
      last_truth_s = it->first;
      pixel_score.addTruthPose(it->first, it->second);
      const Eigen::Vector2d next = it->second.translation().head<2>();
      result.path_length_m += (next - xy).norm();
      xy = next;
    }
    forget_before(t - 5.0);
    bumper.take([&](const msg::BumperEvent&) { ++result.bumper_hits; });
    stereo_grid.take([&](const msg::CostGrid& g) { stereo_score.add(g, xy); });
    appearance_grid.take([&](const msg::CostGrid& g) { appearance_score.add(g, xy); });
    for (std::size_t head = 0; head < cost_images.size(); ++head) {
      cost_images[head]->take([&](const msg::Image& m) {
        if (auto view = convert::imageView(m)) pixel_score.add(static_cast<int>(head), runtime::toSeconds(m.header.stamp), *view);
      });
    }
    result.path_map.push_back(xy);
    ++result.frames;
    if (world_sim->world().groundTruth(xy.x(), xy.y()).cost >= grid::kCostLethal) ++result.lethal_ground_frames;
    if (trap.contains(xy)) result.entered_trap = true;
    if (trap.active()) {
      costmap.take([&](const msg::Costmap& m) {
        TrapWatch::Marking marked = trap.marking(m);
        if (!result.trap_marked_range_m && marked.fully) result.trap_marked_range_m = trap.distance(xy);
        trap_rows.push_back({t, trap.distance(xy), std::move(marked)});
      });
    }
    if ((scenario->goal_map - xy).norm() < config.goal_tolerance_m) {
      result.reached = true;
      result.outcome = "reached the goal";
      result.time_to_goal_s = t;
      break;
    }
    if (t >= config.max_sim_s) {
      result.time_to_goal_s = t;
      break;
    }
    // The planner's answer to this frame: a plan stamped with its time, and
    // the cmd_vel published with it (one per plan, counted, since the two
    // topics' samples may arrive in either order).
    bool answered = false;
    const auto frame_deadline = Clock::now() + std::chrono::duration<double>(config.frame_timeout_s);
    while (Clock::now() < frame_deadline) {
      plan.take([&](const msg::Path& p) {
        ++plans_seen;
        if (std::abs(runtime::toSeconds(p.header.stamp) - t) < 1e-6) answered = true;
      });
      cmd_vel.take([&](const msg::Twist& c) {
        ++cmds_seen;
        last_cmd = c;
      });
      if (answered && cmds_seen >= plans_seen) break;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (!answered) ++result.late_frames;
    msg::SimStep reply{};
    reply.step = frame->step;
    reply.cmd_vel = last_cmd;
    step.publish(reply);
    result.time_to_goal_s = t;
  }
  result.wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  {
    std::ofstream csv(path(config.out_dir, "path.csv"));  // the true path, one row per frame
    csv << "frame,x_m,y_m\n";
    for (std::size_t i = 0; i < result.path_map.size(); ++i) {
      csv << i << ',' << result.path_map[i].x() << ',' << result.path_map[i].y() << '\n';
    }
  }
  if (trap.active()) {
    // How the trap's walls were marked as the robot came: where "fully marked" came from.
    std::ofstream csv(path(config.out_dir, "trap.csv"));
    csv << "t_s,distance_m,marked_share,widest_gap_sectors,sectors\n";
    for (const TrapRow& r : trap_rows) {
      csv << r.t_s << ',' << r.distance_m << ',' << r.marking.share << ',' << r.marking.widest_gap_sectors << ','
          << r.marking.sectors << '\n';
    }
  }
  // The true path beside the truth route, on the world's truth.
  {
    auto route = planTruthRoute(*scenario, world_sim->world(), planner::NavigatorConfig{});
    (void)sim::writeGroundTruthMap(world_sim->world(), path(config.out_dir, "path.png"),
                                   route ? route->points_map : std::vector<Eigen::Vector2d>{}, result.path_map);
  }
  // Where each layer was right and wrong, for the user to look at (a layer that scored nothing writes none).
  (void)stereo_score.writeVerdictPng(path(config.out_dir, "stereo-verdicts.png"));
  if (far_field) (void)appearance_score.writeVerdictPng(path(config.out_dir, "appearance-verdicts.png"));
  result.stereo_score = stereo_score.bands();
  result.appearance_score = appearance_score.bands();
  result.appearance_pixel_score = pixel_score.bands();
  system.stopAll();
  return result;
}

}  // namespace farsight::cli
