#pragma once
// farsight-sim: runs the simulator (services/sim/core) and publishes what the
// robot senses, on the topics of common/bus/topics.hpp:
//   per head <h> (left, right): stereo/<h>/{left,right}/image_rect_color (rgb8)
//     and .../camera_info; tf_static with base_link -> each optical frame;
//   odom, imu/data, pose (estimated, map), ground_truth/pose, bumper;
//   farsight/sim/ground_truth (CostGrid around the robot; evaluation only).
// It obeys cmd_vel (stopping when commands stop for `cmd_timeout_s`).
//
// Clock: sim time, in every stamp. Modes: real time scaled by `rate`
// (rate 0 = as fast as possible), or `stepped`: after each camera frame the
// sim publishes farsight/sim/tick and waits for farsight/sim/step with the
// same step number, whose command it holds for the next frame interval —
// lock-step with one consumer, deterministic.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/bus/reader.hpp"
#include "common/bus/writer.hpp"
#include "common/runtime/service.hpp"
#include "services/sim/core/simulator.hpp"
#include "services/sim/dds/sim_messages.hpp"

namespace farsight::sim {

struct SimServiceConfig {
  std::string scenario = "culdesac";  // bundled name or path to a YAML file
  double rate = 1.0;                  // sim seconds per wall second; 0 = as fast as possible
  bool stepped = false;
  double duration_s = 0.0;            // stop after this much sim time; 0 = run until signalled
  double physics_dt_s = 0.01;
  double camera_rate_hz = 10.0;
  double odom_rate_hz = 50.0;
  double imu_rate_hz = 100.0;
  double ground_truth_rate_hz = 1.0;
  double ground_truth_extent_m = 60.0;
  double ground_truth_resolution_m = 0.2;
  double cmd_timeout_s = 0.5;
  int width = 320;
  int height = 240;
  std::vector<std::string> head_names{"left", "right"};
  std::uint64_t noise_seed = 0;

  void read(const runtime::ConfigReader& config);
};

class SimService : public runtime::Service {
 public:
  void addOptions(CLI::App& app) override;
  void configure(const runtime::ConfigReader& config) override;
  Status activate(runtime::ServiceContext& context) override;

 private:
  struct HeadWriters {
    std::string name;
    std::unique_ptr<bus::Writer<msg::Image>> left_image, right_image;
    std::unique_ptr<bus::Writer<msg::CameraInfo>> left_info, right_info;
    StereoFrame frame;  // reused render buffers
  };

  void tick();                  // dispatcher timer: advance and publish what is due
  void advanceTo(double target_time_s);
  void stepPhysics();
  void publishFrames();
  void publishGroundTruth();
  void publishTfStatic();

  SimServiceConfig config_;
  std::optional<std::string> scenario_override_;
  std::optional<double> rate_override_, duration_override_;
  bool stepped_flag_ = false;

  std::unique_ptr<Simulator> sim_;
  runtime::ServiceContext* context_ = nullptr;
  std::vector<HeadWriters> heads_;
  std::unique_ptr<bus::Writer<msg::Odometry>> odom_writer_;
  std::unique_ptr<bus::Writer<msg::Imu>> imu_writer_;
  std::unique_ptr<bus::Writer<msg::PoseStamped>> pose_writer_, truth_writer_;
  std::unique_ptr<bus::Writer<msg::BumperEvent>> bumper_writer_;
  std::unique_ptr<bus::Writer<msg::CostGrid>> ground_truth_writer_;
  std::unique_ptr<bus::Writer<msg::TFMessage>> tf_static_writer_;
  std::unique_ptr<bus::Writer<msg::SimStep>> tick_writer_;
  std::unique_ptr<bus::Reader<msg::Twist>> cmd_reader_;
  std::unique_ptr<bus::Reader<msg::SimStep>> step_reader_;

  DriveCommand cmd_{};
  double last_cmd_time_s_ = -1e9;
  double next_frame_s_ = 0, next_odom_s_ = 0, next_imu_s_ = 0, next_truth_s_ = 0;
  std::uint64_t frame_step_ = 0;
  bool step_granted_ = true;  // stepped mode: frame 0 is published unasked
  double wall_start_s_ = -1;
  double sim_start_s_ = 0;
  bool finished_ = false;
};

}  // namespace farsight::sim
