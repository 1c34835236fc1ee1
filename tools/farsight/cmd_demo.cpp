// farsight demo: the system as it exists today, end to end on the simulator.
// Starts farsight-sim (lock-step) and one farsight-stereo per head as
// processes on a private DDS domain over loopback, drives the robot towards
// the scenario's goal, accumulates both heads' stereo clouds into a top-down
// map, and writes a report folder. Map fusion, the learners and the planner
// are not built yet: the robot heads straight for the goal (no obstacle
// avoidance) and the run ends at the goal, at the first bumper hit, or after
// --duration sim seconds. The report says so.

#include <spdlog/spdlog.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <thread>
#include <unistd.h>

#include "common/bus/participant.hpp"
#include "common/bus/reader.hpp"
#include "common/bus/topics.hpp"
#include "common/bus/writer.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/convert/pose.hpp"
#include "common/runtime/clock.hpp"
#include "services/sim/core/scenario.hpp"
#include "services/sim/core/snapshot.hpp"
#include "tools/farsight/commands.hpp"
#include "tools/farsight/local_system.hpp"

namespace farsight::cli {
namespace {

struct DemoArgs {
  std::string scenario = "open_field";
  double duration_s = 90.0;
  std::string out = "demo-report";
  std::optional<int> domain;
};

// Top-down map of what stereo saw: mean colour per cell, cells with points
// well above the robot's ground (> 0.3 m) marked as obstacles.
class StereoMap {
 public:
  StereoMap(const Eigen::Vector2d& min_map, const Eigen::Vector2d& max_map, double resolution_m)
      : min_(min_map), res_(resolution_m),
        cols_(static_cast<int>(std::ceil((max_map.x() - min_map.x()) / res_))),
        rows_(static_cast<int>(std::ceil((max_map.y() - min_map.y()) / res_))),
        sum_(rows_, cols_, CV_32FC3, cv::Scalar::all(0)), count_(rows_, cols_, CV_32S, cv::Scalar(0)),
        high_(rows_, cols_, CV_32S, cv::Scalar(0)) {}

  void add(const std::vector<convert::ColoredPoint>& points_base, const Eigen::Isometry3d& T_map_base) {
    for (const auto& p : points_base) {
      const Eigen::Vector3d m = T_map_base * p.position.cast<double>();
      const int c = static_cast<int>((m.x() - min_.x()) / res_);
      const int r = rows_ - 1 - static_cast<int>((m.y() - min_.y()) / res_);  // north up
      if (r < 0 || r >= rows_ || c < 0 || c >= cols_) continue;
      sum_.at<cv::Vec3f>(r, c) += cv::Vec3f(p.b, p.g, p.r);
      ++count_.at<int>(r, c);
      if (p.position.z() > 0.3F) ++high_.at<int>(r, c);
      ++points_;
    }
  }
  cv::Point pixel(const Eigen::Vector2d& xy) const {
    return {static_cast<int>((xy.x() - min_.x()) / res_), rows_ - 1 - static_cast<int>((xy.y() - min_.y()) / res_)};
  }
  cv::Mat render(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& goal) const {
    cv::Mat image(rows_, cols_, CV_8UC3, cv::Scalar(60, 60, 60));
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        const int n = count_.at<int>(r, c);
        if (n == 0) continue;
        const cv::Vec3f mean = sum_.at<cv::Vec3f>(r, c) / static_cast<float>(n);
        image.at<cv::Vec3b>(r, c) = high_.at<int>(r, c) * 3 > n ? cv::Vec3b(40, 40, 230)
                                                                : cv::Vec3b(cv::saturate_cast<std::uint8_t>(mean[0]),
                                                                            cv::saturate_cast<std::uint8_t>(mean[1]),
                                                                            cv::saturate_cast<std::uint8_t>(mean[2]));
      }
    }
    cv::Mat big;
    cv::resize(image, big, cv::Size(), 4, 4, cv::INTER_NEAREST);
    for (std::size_t i = 1; i < path.size(); ++i) {
      cv::line(big, pixel(path[i - 1]) * 4, pixel(path[i]) * 4, cv::Scalar(255, 120, 0), 2);
    }
    cv::circle(big, pixel(goal) * 4, 10, cv::Scalar(255, 0, 255), 2);
    // Crop to what was seen, the path and the goal, with a margin.
    cv::Mat seen;
    cv::compare(count_, 0, seen, cv::CMP_GT);
    cv::Rect box = cv::boundingRect(seen);
    box |= cv::Rect(pixel(goal), cv::Size(1, 1));
    for (const auto& p : path) box |= cv::Rect(pixel(p), cv::Size(1, 1));
    box = cv::Rect(box.x * 4 - 40, box.y * 4 - 40, box.width * 4 + 80, box.height * 4 + 80) & cv::Rect(0, 0, big.cols, big.rows);
    return big(box).clone();
  }
  std::size_t points() const { return points_; }

 private:
  Eigen::Vector2d min_;
  double res_;
  int cols_, rows_;
  cv::Mat sum_, count_, high_;
  std::size_t points_ = 0;
};

int runDemo(const DemoArgs& args) {
  auto scenario = sim::loadScenarioByNameOrPath(args.scenario);
  if (!scenario) {
    std::fprintf(stderr, "farsight demo: %s\n", scenario.error().message.c_str());
    return 1;
  }
  std::filesystem::create_directories(args.out);
  if (Status s = sim::writeSnapshot(*scenario, args.out); !s) spdlog::warn("snapshot: {}", s.error().message);

  // A private domain per run, so two demos (or a demo and the tests) on one machine do not mix.
  const int domain = args.domain.value_or(200 + static_cast<int>(getpid() % 30));
  LocalSystem system(domain, args.out + "/logs");
  const std::string sim_config = args.out + "/sim.yaml";
  std::ofstream(sim_config) << "scenario: " << args.scenario << "\nground_truth_rate_hz: 0\n";
  system.start("sim", "farsight-sim", {"--stepped", "--config", sim_config});
  system.start("stereo-left", "farsight-stereo", {"--head", "left"});
  system.start("stereo-right", "farsight-stereo", {"--head", "right"});

  bus::Participant participant(bus::ParticipantOptions{static_cast<dds_domainid_t>(domain), "farsight-demo"});
  const bus::QosOptions event{bus::QosProfile::kEvent};
  const bus::ReaderOptions clouds{bus::QosOptions{bus::QosProfile::kSensor, 8}};
  bus::Reader<msg::SimStep> tick(participant, topics::kSimTick, bus::ReaderOptions{event});
  bus::Writer<msg::SimStep> step(participant, topics::kSimStep, event);
  bus::Reader<msg::PoseStamped> pose(participant, topics::kPose, bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kSensor, 64}});
  bus::Reader<msg::BumperEvent> bumper(participant, topics::kBumper, bus::ReaderOptions{event});
  bus::Reader<msg::PointCloud2> left_points(participant, topics::stereoPoints("left"), clouds);
  bus::Reader<msg::PointCloud2> right_points(participant, topics::stereoPoints("right"), clouds);
  if (!step.waitForReaders(1, std::chrono::seconds(30)) || !left_points.waitForWriters(1, std::chrono::seconds(30)) ||
      !right_points.waitForWriters(1, std::chrono::seconds(30))) {
    std::fprintf(stderr, "farsight demo: the services did not come up within 30 s; see %s\n", system.logDir().c_str());
    return 1;
  }

  StereoMap map(scenario->bounds_min_map, scenario->bounds_max_map, 0.2);
  std::vector<Eigen::Vector2d> path;
  Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();
  int bumper_hits = 0, frames = 0;
  double sim_time = 0, path_length = 0;
  std::string outcome = "time limit";
  const auto wall_start = std::chrono::steady_clock::now();
  while (true) {
    std::optional<msg::SimStep> last;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!last && std::chrono::steady_clock::now() < deadline) {
      tick.take([&](const msg::SimStep& s) { last = s; });
      if (!last) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (!last) {
      outcome = "simulator stopped answering";
      break;
    }
    sim_time = last->sim_time_s;
    pose.take([&](const msg::PoseStamped& p) {
      if (auto T = convert::fromMsg(p.pose)) T_map_base = *T;
    });
    bumper.take([&](const msg::BumperEvent&) { ++bumper_hits; });
    // Both heads' clouds of this frame (lock-step with perception too).
    int heads = 0;
    const auto cloud_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (heads < 2 && std::chrono::steady_clock::now() < cloud_deadline) {
      auto add = [&](const msg::PointCloud2& m) {
        if (std::abs(runtime::toSeconds(m.header.stamp) - sim_time) > 1e-3) return;
        if (auto points = convert::readCloud(m)) map.add(*points, T_map_base);
        ++heads;
      };
      left_points.take(add);
      right_points.take(add);
      if (heads < 2) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    const Eigen::Vector2d xy = T_map_base.translation().head<2>();
    if (!path.empty()) path_length += (xy - path.back()).norm();
    path.push_back(xy);
    ++frames;

    const Eigen::Vector2d to_goal = scenario->goal_map - xy;
    if (to_goal.norm() < 1.5) { outcome = "reached the goal"; break; }
    if (bumper_hits > 0) { outcome = "stopped by a bumper hit (no obstacle avoidance yet)"; break; }
    if (sim_time >= args.duration_s) break;
    // Head for the goal: turn towards it, slow down while the heading is off.
    const double yaw = std::atan2(T_map_base.linear()(1, 0), T_map_base.linear()(0, 0));
    const double error = std::remainder(std::atan2(to_goal.y(), to_goal.x()) - yaw, 2 * M_PI);
    msg::SimStep reply{};
    reply.step = last->step;
    reply.cmd_vel.angular.z = std::clamp(1.5 * error, -1.0, 1.0);
    reply.cmd_vel.linear.x = 1.3 * std::max(0.0, std::cos(error));  // LAGR top speed
    (void)step.write(reply);
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  system.stopAll();

  cv::imwrite(args.out + "/stereo_map.png", map.render(path, scenario->goal_map));
  const bool reached = outcome == "reached the goal";
  std::ofstream report(args.out + "/report.md");
  report << "# FarSight demo: " << scenario->name << "\n\n"
         << "Outcome: **" << outcome << "** after " << sim_time << " s of sim time (" << frames << " frames, "
         << wall_s << " s wall).\n\n"
         << "What ran: farsight-sim (lock-step), farsight-stereo for the left and right heads, on DDS domain "
         << domain << " over loopback. Map fusion, the appearance learner and the planner are not built yet, so "
            "the robot drives straight at the goal and cannot avoid obstacles.\n\n"
         << "| file | what |\n|---|---|\n"
         << "| `" << scenario->name << "_left.png` | the left camera at the start |\n"
         << "| `" << scenario->name << "_ground_truth.png` | the world's true traversability, start and goal |\n"
         << "| `stereo_map.png` | what both heads' stereo saw (mean colour; red = points > 0.3 m above the "
            "robot's ground), the path driven (blue) and the goal |\n"
         << "| `logs/` | each service's log |\n";
  std::printf("scenario=%s\nreached=%d\noutcome=%s\nsim_time_s=%.1f\nframes=%d\npath_length_m=%.1f\nbumper_hits=%d\n"
              "stereo_points=%zu\nwall_time_s=%.1f\nreport=%s/report.md\n",
              scenario->name.c_str(), reached ? 1 : 0, outcome.c_str(), sim_time, frames, path_length, bumper_hits,
              map.points(), wall_s, args.out.c_str());
  return 0;
}

}  // namespace

void addDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  auto* cmd = app.add_subcommand("demo", "Run the system on the simulator and write a report folder");
  cmd->add_option("--scenario", args->scenario, "Bundled scenario name or scenario YAML file")->capture_default_str();
  cmd->add_option("--duration", args->duration_s, "Sim seconds at most")->capture_default_str()->check(CLI::Range(1.0, 3600.0));
  cmd->add_option("--out", args->out, "Report folder")->capture_default_str();
  cmd->add_option("-d,--domain", args->domain, "DDS domain id (default: a free one in 200..229)")->check(CLI::Range(0, 232));
  cmd->callback([args] { throw CLI::RuntimeError(runDemo(*args)); });
}

}  // namespace farsight::cli
