#include "services/sim/dds/sim_service.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "common/bus/sequence.hpp"
#include "common/bus/topics.hpp"
#include "common/convert/image.hpp"
#include "common/convert/pose.hpp"
#include "common/runtime/clock.hpp"

namespace farsight::sim {
namespace {

double wallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr double kEps = 1e-9;

}  // namespace

void SimServiceConfig::read(const runtime::ConfigReader& c) {
  c.read("scenario", scenario);
  c.read("stepped", stepped);
  c.readInRange("rate", rate, 0.0, 1000.0);
  c.readInRange("duration_s", duration_s, 0.0, 1e7);
  c.readInRange("physics_dt_s", physics_dt_s, 1e-4, 0.05);
  c.readInRange("camera_rate_hz", camera_rate_hz, 0.1, 100.0);
  c.readInRange("odom_rate_hz", odom_rate_hz, 0.1, 1000.0);
  c.readInRange("imu_rate_hz", imu_rate_hz, 0.1, 1000.0);
  c.readInRange("ground_truth_rate_hz", ground_truth_rate_hz, 0.0, 100.0);
  c.readInRange("ground_truth_extent_m", ground_truth_extent_m, 1.0, 500.0);
  c.readInRange("ground_truth_resolution_m", ground_truth_resolution_m, 0.05, 5.0);
  c.readInRange("cmd_timeout_s", cmd_timeout_s, 0.01, 60.0);
  c.readInRange("width", width, 16, 4096);
  c.readInRange("height", height, 16, 4096);
  c.read("head_names", head_names);
  c.read("noise_seed", noise_seed);
  if (scenario.empty()) c.fail("scenario", "must name a bundled scenario or a YAML file");
  if (head_names.size() != 2 || head_names[0].empty() || head_names[1].empty() || head_names[0] == head_names[1]) {
    c.fail("head_names", "must be two different names (the robot has two stereo heads)");
  }
}

void SimService::addOptions(CLI::App& app) {
  app.add_option("--scenario", scenario_override_, "Bundled scenario name or scenario YAML file");
  app.add_option("--rate", rate_override_, "Sim seconds per wall second; 0 = as fast as possible")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--duration", duration_override_, "Stop after this many sim seconds (0 = run until signalled)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_flag("--stepped", stepped_flag_, "Lock-step with one consumer over farsight/sim/tick and farsight/sim/step");
}

void SimService::configure(const runtime::ConfigReader& config) {
  config_.read(config);
  if (scenario_override_) config_.scenario = *scenario_override_;
  if (rate_override_) config_.rate = *rate_override_;
  if (duration_override_) config_.duration_s = *duration_override_;
  if (stepped_flag_) config_.stepped = true;
}

Status SimService::activate(runtime::ServiceContext& context) {
  context_ = &context;
  Result<Scenario> scenario = loadScenarioByNameOrPath(config_.scenario);
  if (!scenario) return scenario.error();
  SimConfig sim_config;
  sim_config.cameras.width = config_.width;
  sim_config.cameras.height = config_.height;
  sim_config.noise_seed = config_.noise_seed;
  Result<Simulator> sim = Simulator::create(*scenario, sim_config);
  if (!sim) return sim.error();
  sim_ = std::make_unique<Simulator>(std::move(*sim));
  spdlog::info("scenario '{}' (seed {}), {}x{} per camera, {} heads, {}", sim_->scenario().name,
               sim_->scenario().seed, config_.width, config_.height, sim_->headCount(),
               config_.stepped ? std::string("stepped") :
               config_.rate == 0.0 ? std::string("as fast as possible") : "rate " + std::to_string(config_.rate));

  auto& p = context.participant();
  const bus::QosOptions sensor{bus::QosProfile::kSensor};
  const bus::QosOptions state{bus::QosProfile::kState};
  const bus::QosOptions event{bus::QosProfile::kEvent};
  for (int i = 0; i < sim_->headCount(); ++i) {
    HeadWriters head;
    head.name = config_.head_names.at(static_cast<std::size_t>(i));
    head.left_image = std::make_unique<bus::Writer<msg::Image>>(p, topics::stereoImage(head.name, "left"), sensor);
    head.right_image = std::make_unique<bus::Writer<msg::Image>>(p, topics::stereoImage(head.name, "right"), sensor);
    head.left_info = std::make_unique<bus::Writer<msg::CameraInfo>>(p, topics::stereoCameraInfo(head.name, "left"), sensor);
    head.right_info = std::make_unique<bus::Writer<msg::CameraInfo>>(p, topics::stereoCameraInfo(head.name, "right"), sensor);
    heads_.push_back(std::move(head));
  }
  odom_writer_ = std::make_unique<bus::Writer<msg::Odometry>>(p, topics::kOdom, sensor);
  imu_writer_ = std::make_unique<bus::Writer<msg::Imu>>(p, topics::kImu, bus::QosOptions{bus::QosProfile::kSensor, 16});
  pose_writer_ = std::make_unique<bus::Writer<msg::PoseStamped>>(p, topics::kPose, sensor);
  truth_writer_ = std::make_unique<bus::Writer<msg::PoseStamped>>(p, topics::kGroundTruthPose, sensor);
  bumper_writer_ = std::make_unique<bus::Writer<msg::BumperEvent>>(p, topics::kBumper, event);
  ground_truth_writer_ = std::make_unique<bus::Writer<msg::CostGrid>>(p, topics::kSimGroundTruth, state);
  tf_static_writer_ = std::make_unique<bus::Writer<msg::TFMessage>>(p, topics::kTfStatic, state);
  tick_writer_ = std::make_unique<bus::Writer<msg::SimStep>>(p, topics::kSimTick, event);

  cmd_reader_ = std::make_unique<bus::Reader<msg::Twist>>(p, topics::kCmdVel, bus::ReaderOptions{event});
  step_reader_ = std::make_unique<bus::Reader<msg::SimStep>>(p, topics::kSimStep, bus::ReaderOptions{event});
  context.dispatcher().subscribe(*cmd_reader_, [this](const msg::Twist& twist) {
    cmd_ = fromMsg(twist);
    last_cmd_time_s_ = sim_->simTime();
  });
  context.dispatcher().subscribe(*step_reader_, [this](const msg::SimStep& step) {
    if (!config_.stepped) throw std::runtime_error("not in stepped mode");
    if (frame_step_ == 0 || step.step != frame_step_ - 1) {
      throw std::runtime_error("step " + std::to_string(step.step) + " does not answer the last tick " +
                               std::to_string(frame_step_ == 0 ? 0 : frame_step_ - 1));
    }
    cmd_ = fromMsg(step.cmd_vel);
    last_cmd_time_s_ = sim_->simTime();
    step_granted_ = true;
  });
  publishTfStatic();
  // Real time needs a fine timer to keep pace; the other modes do a frame's
  // work per call and return, so commands are handled between frames.
  context.dispatcher().every(std::chrono::milliseconds(config_.rate > 0 && !config_.stepped ? 5 : 1), "sim",
                             [this] { tick(); });
  return okStatus();
}

void SimService::tick() {
  if (finished_) return;
  const double frame_interval = 1.0 / config_.camera_rate_hz;
  // Lock-step needs its consumer: hold the first frame until one is there.
  if (config_.stepped && frame_step_ == 0 && step_reader_->matchedWriters() == 0) return;
  if (config_.stepped || config_.rate == 0.0) {
    advanceTo(sim_->simTime() + frame_interval);
    return;
  }
  const double now = wallSeconds();
  if (wall_start_s_ < 0) {
    wall_start_s_ = now;
    sim_start_s_ = sim_->simTime();
  }
  advanceTo(sim_start_s_ + (now - wall_start_s_) * config_.rate);
}

void SimService::advanceTo(double target_time_s) {
  const double dt = config_.physics_dt_s;
  while (!finished_) {
    const double t = sim_->simTime();
    if (t + kEps >= next_odom_s_) {
      odom_writer_->publish(toMsg(sim_->odometry(), kOdomFrame, kBaseFrame));
      pose_writer_->publish(toMsg(sim_->estimatedPose(), kMapFrame));
      truth_writer_->publish(toMsg(sim_->truePose(), kMapFrame));
      next_odom_s_ += 1.0 / config_.odom_rate_hz;
    }
    if (t + kEps >= next_imu_s_) {
      imu_writer_->publish(toMsg(sim_->imu(), kBaseFrame));
      next_imu_s_ += 1.0 / config_.imu_rate_hz;
    }
    if (config_.ground_truth_rate_hz > 0 && t + kEps >= next_truth_s_) {
      publishGroundTruth();
      next_truth_s_ += 1.0 / config_.ground_truth_rate_hz;
    }
    if (t + kEps >= next_frame_s_) {
      publishFrames();
      next_frame_s_ += 1.0 / config_.camera_rate_hz;
      if (config_.stepped) {
        msg::SimStep tick{};
        tick.step = frame_step_;
        tick.sim_time_s = t;
        tick_writer_->publish(tick);
        step_granted_ = false;
      }
      ++frame_step_;
    }
    if (config_.duration_s > 0 && t + kEps >= config_.duration_s) {
      finished_ = true;
      spdlog::info("reached the configured duration of {} s sim time", config_.duration_s);
      context_->requestShutdown(0);
      return;
    }
    if (config_.stepped && !step_granted_) return;  // the consumer answers the tick first
    if (t + dt > target_time_s + kEps) return;
    stepPhysics();
  }
}

void SimService::stepPhysics() {
  const bool fresh = config_.stepped || sim_->simTime() - last_cmd_time_s_ <= config_.cmd_timeout_s;
  // Like a real base controller: no recent command, no motion.
  sim_->step(config_.physics_dt_s, fresh ? cmd_ : DriveCommand{});
  for (const BumperEvent& event : sim_->takeBumperEvents()) {
    spdlog::info("bumper hit at ({:.2f}, {:.2f}) in map", event.contact_map.x(), event.contact_map.y());
    bumper_writer_->publish(toMsg(event, sim_->odometry(), kBaseFrame));
  }
}

void SimService::publishFrames() {
  const double stamp = sim_->simTime();
  for (int i = 0; i < static_cast<int>(heads_.size()); ++i) {
    HeadWriters& head = heads_[static_cast<std::size_t>(i)];
    sim_->renderHeadInto(i, head.frame);
    const std::string left_frame = topics::opticalFrame(head.name, "left");
    const std::string right_frame = topics::opticalFrame(head.name, "right");
    auto left = convert::OutgoingImage::create(head.frame.left, "rgb8", left_frame, runtime::toTime(stamp));
    auto right = convert::OutgoingImage::create(head.frame.right, "rgb8", right_frame, runtime::toTime(stamp));
    if (!left || !right) {
      spdlog::error("rendered frame cannot be published: {}", (!left ? left.error() : right.error()).message);
      continue;
    }
    std::vector<double> d_left, d_right;
    head.left_info->publish(toCameraInfo(head.frame.camera, false, left_frame, stamp, d_left));
    head.right_info->publish(toCameraInfo(head.frame.camera, true, left_frame, stamp, d_right));
    head.left_image->publish(left->message());
    head.right_image->publish(right->message());
  }
}

void SimService::publishGroundTruth() {
  const double res = config_.ground_truth_resolution_m;
  const auto& T = sim_->truePose().T_map_base;
  // Centre on a cell corner so the tile's origin falls on the grid.
  const Eigen::Vector2d center(std::round(T.translation().x() / res) * res, std::round(T.translation().y() / res) * res);
  const CostGrid grid = sim_->groundTruthCostGrid(center, config_.ground_truth_extent_m, res);
  TruthGridStorage storage;
  ground_truth_writer_->publish(toMsg(grid, sim_->simTime(), storage));
}

void SimService::publishTfStatic() {
  std::vector<std::string> children;
  std::vector<msg::TransformStamped> transforms;
  children.reserve(2 * heads_.size());
  const std::string base = kBaseFrame;
  for (int i = 0; i < static_cast<int>(heads_.size()); ++i) {
    const CameraModel& camera = sim_->camera(i);
    const auto& name = heads_[static_cast<std::size_t>(i)].name;
    children.push_back(topics::opticalFrame(name, "left"));
    transforms.push_back(convert::toTransformMsg(camera.T_base_camera, base, children.back(), msg::Time{}));
    children.push_back(topics::opticalFrame(name, "right"));
    transforms.push_back(convert::toTransformMsg(camera.T_base_right_camera, base, children.back(), msg::Time{}));
  }
  msg::TFMessage message{};
  bus::borrow(message.transforms, transforms);
  tf_static_writer_->publish(message);
}

}  // namespace farsight::sim
