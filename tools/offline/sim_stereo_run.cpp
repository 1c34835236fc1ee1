#include "tools/offline/sim_stereo_run.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "common/disparity/disparity_points.hpp"

namespace farsight::offline {

stereo::StereoCoreConfig SimStereoConfig::defaultStereoConfig() {
  stereo::StereoCoreConfig c;
  c.point_cloud_measured_only = true;
  return c;
}

Status SimStereoConfig::validate() const {
  if (Status s = sim.validate(); !s) return makeError("sim: " + s.error().message);
  if (!(min_depth_m > 0.0)) return makeError("min_depth_m must be > 0, got " + std::to_string(min_depth_m));
  return okStatus();
}

stereo::StereoCalibration calibrationOf(const sim::CameraModel& camera, double min_depth_m) {
  stereo::StereoCalibration c;
  c.fx_px = camera.fx;
  c.fy_px = camera.fy;
  c.cx_px = camera.cx;
  c.cy_px = camera.cy;
  c.baseline_m = camera.baseline_m;
  c.doffs_px = 0.0;  // the simulator renders a parallel rectified pair
  c.min_disparity_px = 0;
  c.max_disparity_px = static_cast<int>(std::ceil(disparity::disparityAtDepth(c.fx_px, c.baseline_m, min_depth_m)));
  return c;
}

Result<SimStereoRun> SimStereoRun::create(const sim::Scenario& scenario, const SimStereoConfig& config) {
  if (Status s = config.validate(); !s) return s.error();
  auto simulator = sim::Simulator::create(scenario, config.sim);
  if (!simulator) return simulator.error();
  std::vector<stereo::StereoHead> heads;
  for (int i = 0; i < simulator->headCount(); ++i) {
    auto head = stereo::StereoHead::create(config.stereo);
    if (!head) return head.error();
    heads.push_back(std::move(*head));
  }
  return SimStereoRun(std::move(*simulator), config, std::move(heads));
}

SimStereoRun::SimStereoRun(sim::Simulator simulator, SimStereoConfig config, std::vector<stereo::StereoHead> heads)
    : simulator_(std::move(simulator)), config_(std::move(config)), heads_(std::move(heads)), last_(heads_.size()) {}

Result<const HeadObservation*> SimStereoRun::observe(int head_index) {
  if (head_index < 0 || head_index >= headCount()) {
    return makeError("no stereo head " + std::to_string(head_index) + " (the rig has " + std::to_string(headCount()) +
                     ")");
  }
  HeadObservation& o = last_[static_cast<std::size_t>(head_index)];
  simulator_.renderHeadInto(head_index, o.frame);
  o.calibration = calibrationOf(o.frame.camera, config_.min_depth_m);
  // The simulator renders RGB; the stereo core takes BGR as farsight-stereo
  // converts it on decode.
  cv::Mat left_bgr, right_bgr;
  cv::cvtColor(o.frame.left, left_bgr, cv::COLOR_RGB2BGR);
  cv::cvtColor(o.frame.right, right_bgr, cv::COLOR_RGB2BGR);
  auto result = heads_[static_cast<std::size_t>(head_index)].process(
      left_bgr, right_bgr, o.calibration, o.frame.camera.T_base_camera.cast<float>(), o.frame.stamp_s);
  if (!result) return result.error();
  o.stereo = std::move(*result);
  o.T_map_base_true = simulator_.truePose().T_map_base;
  o.T_odom_base = simulator_.estimatedPose().T_map_base;
  return &o;
}

void SimStereoRun::drive(double seconds, const sim::DriveCommand& cmd, double dt_s) {
  for (double t = 0.0; t < seconds - 1e-9; t += dt_s) simulator_.step(dt_s, cmd);
}

}  // namespace farsight::offline
