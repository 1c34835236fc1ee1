#include "services/sim/core/simulator.hpp"

#include <cmath>
#include <stdexcept>

namespace farsight::sim {

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}

Status SimConfig::validate() const {
  if (Status s = world.validate(); !s.ok()) return s;
  if (Status s = robot.validate(); !s.ok()) return s;
  if (Status s = cameras.validate(); !s.ok()) return s;
  if (Status s = render.validate(); !s.ok()) return s;
  return sensors.validate();
}

Simulator::Simulator(std::shared_ptr<const World> world, const SimConfig& config)
    : world_(world),
      config_(config),
      cameras_(makeHeadModels(config.cameras)),
      robot_(world, config.robot, world->scenario().start_map.x(), world->scenario().start_map.y(),
             world->scenario().start_yaw_deg * kDegToRad),
      sensors_(config.sensors, hashCombine(world->scenario().seed, config.noise_seed), robot_.state()),
      renderer_(std::make_unique<Renderer>(world, config.render)),
      noise_seed_(hashCombine(world->scenario().seed, config.noise_seed ^ 0xca3e7aULL)) {
  sensors_.update(0.0, robot_.state(), robot_.T_map_base(), 0.0);
}

Result<Simulator> Simulator::create(const Scenario& scenario, const SimConfig& config) {
  if (Status s = config.validate(); !s.ok()) return s.error();
  auto world = World::build(scenario, config.world);
  if (!world.ok()) return world.error();
  return Simulator(*world, config);
}

void Simulator::step(double dt_s, const DriveCommand& cmd) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  robot_.step(dt_s, cmd, time_s_, bumper_events_);
  time_s_ += dt_s;
  ++step_count_;
  sensors_.update(dt_s, robot_.state(), robot_.T_map_base(), time_s_);
}

void Simulator::renderHeadInto(int head_index, StereoFrame& frame) {
  const CameraModel& cam = cameras_.at(static_cast<std::size_t>(head_index));
  const Eigen::Isometry3d T_map_base = robot_.T_map_base();
  const LightingKey light = lighting();
  // Noise depends on (seed, step, head, eye) only: reproducible, and a
  // re-render at the same instant gives the same image.
  const std::uint64_t key = hashCombine(hashCombine(noise_seed_, step_count_), static_cast<std::uint64_t>(head_index) * 2);
  renderer_->render(cam, T_map_base * cam.T_base_camera, light, key, frame.left);
  renderer_->render(cam, T_map_base * cam.T_base_right_camera, light, key + 1, frame.right);
  frame.camera = cam;
  frame.head_index = head_index;
  frame.stamp_s = time_s_;
}

StereoFrame Simulator::renderHead(int head_index) {
  StereoFrame f;
  renderHeadInto(head_index, f);
  return f;
}

std::vector<BumperEvent> Simulator::takeBumperEvents() {
  std::vector<BumperEvent> out;
  out.swap(bumper_events_);
  return out;
}

double Simulator::distanceToGoal() const {
  const RobotState& s = robot_.state();
  return (world_->scenario().goal_map - Eigen::Vector2d(s.x_m, s.y_m)).norm();
}

}  // namespace farsight::sim
