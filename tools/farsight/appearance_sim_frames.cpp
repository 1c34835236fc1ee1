#include "tools/farsight/appearance_sim_frames.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "tools/farsight/pixel_truth.hpp"
#include "tools/offline/sim_stereo_run.hpp"

namespace farsight::cli {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

appearance::NearRangeLabelerConfig labelerConfig(double near_range_m) {
  appearance::NearRangeLabelerConfig c;
  c.near_range_m = near_range_m;
  return c;
}

appearance::GroundFitConfig fitConfig(double near_range_m) {
  appearance::GroundFitConfig c;
  c.max_depth_m = near_range_m;
  return c;
}

// Stereo's plane in the optical frame; a plane that does not have the camera
// above it, facing up, counts as none (the ground fit may then find one).
appearance::CameraGroundPlane planeInCamera(const stereo::Plane& plane_base, const Eigen::Isometry3d& T_base_camera) {
  appearance::CameraGroundPlane g = appearance::groundPlaneInCamera(
      appearance::BaseGroundPlane{plane_base.normal_base.cast<double>(), plane_base.offset_m}, T_base_camera);
  g.valid = g.valid && g.offset_m > 0.0 && g.normal.y() < 0.0;
  return g;
}

}  // namespace

Result<std::unique_ptr<SimFrameSource>> SimFrameSource::create(const sim::Scenario& scenario, const Options& options) {
  if (!(options.rate_hz > 0.0)) return makeError("--rate: must be > 0");
  sim::SimConfig config;
  config.cameras.width = options.width;
  config.cameras.height = options.height;
  auto simulator = sim::Simulator::create(scenario, config);
  if (!simulator) return simulator.error();
  if (options.head < 0 || options.head >= simulator->headCount()) {
    return makeError("--head: " + std::to_string(options.head) + " is not one of the robot's " +
                     std::to_string(simulator->headCount()) + " stereo heads (0 .. " +
                     std::to_string(simulator->headCount() - 1) + ")");
  }
  stereo::StereoCoreConfig stereo_config;
  stereo_config.disparity = options.disparity;
  stereo_config.point_cloud_measured_only = true;  // as farsight-stereo
  auto head = stereo::StereoHead::create(stereo_config);
  if (!head) return head.error();
  auto fitter = appearance::GroundPlaneFitter::create(fitConfig(options.near_range_m));
  if (!fitter) return fitter.error();
  auto labeler = appearance::NearRangeLabeler::create(labelerConfig(options.near_range_m));
  if (!labeler) return labeler.error();
  return std::unique_ptr<SimFrameSource>(
      new SimFrameSource(std::move(*simulator), std::move(*head), *fitter, *labeler, options));
}

SimFrameSource::SimFrameSource(sim::Simulator simulator, stereo::StereoHead head, appearance::GroundPlaneFitter fitter,
                               appearance::NearRangeLabeler labeler, const Options& options)
    : simulator_(std::move(simulator)),
      head_(std::move(head)),
      options_(options),
      fitter_(std::move(fitter)),
      labeler_(std::move(labeler)) {}

void SimFrameSource::drive() {
  // Proportional heading control towards the goal at constant speed.
  // Physics steps of at most 20 ms that add up to exactly one frame interval
  // (a fixed 20 ms would round --rate 4 to 13 steps, 3.85 Hz).
  constexpr double kMaxDt = 0.02;
  const double interval_s = 1.0 / options_.rate_hz;
  const int steps = std::max(1, static_cast<int>(std::ceil(interval_s / kMaxDt - 1e-9)));
  const double dt_s = interval_s / steps;
  for (int i = 0; i < steps; ++i) {
    const Eigen::Isometry3d& T = simulator_.truePose().T_map_base;
    const Eigen::Vector2d to_goal = simulator_.scenario().goal_map - T.translation().head<2>();
    const Eigen::Vector3d heading = T.linear().col(0);
    double err = std::atan2(to_goal.y(), to_goal.x()) - std::atan2(heading.y(), heading.x());
    err = std::remainder(err, 2.0 * std::numbers::pi);
    const double speed = to_goal.norm() > 2.0 ? options_.speed_mps : 0.0;
    simulator_.step(dt_s, sim::DriveCommand{speed, std::clamp(1.5 * err, -0.8, 0.8)});
  }
}

Result<appearance::AppearanceFrame> SimFrameSource::serviceFrame(const appearance::StereoFrameInput& input) const {
  auto frame = appearance::assembleStereoFrame(input, options_.near_range_m);
  if (!frame) return makeError("frame: " + frame.error().message);
  return frame;
}

appearance::AppearanceFrame SimFrameSource::cloudFrame(const appearance::StereoFrameInput& input,
                                                       const stereo::StereoFrameResult& result,
                                                       const sim::CameraModel& cam) const {
  appearance::AppearanceFrame f;
  f.stamp_s = input.stamp_s;
  f.image_bgr = input.image_bgr;
  f.camera = input.camera;
  f.T_odom_camera = input.T_odom_base * input.T_base_camera;
  f.stereo_baseline_m = cam.baseline_m;
  // Stereo points back into the optical frame, one per matched pixel.
  f.points_camera = cv::Mat(cam.height, cam.width, CV_32FC3, cv::Scalar(kNaN, kNaN, kNaN));
  const Eigen::Isometry3f T_camera_base = cam.T_base_camera.inverse().cast<float>();
  const stereo::ColoredPointCloud& cloud = result.clouds->full_base;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f p = T_camera_base * cloud.points_base[i];
    const auto idx = static_cast<int>(cloud.pixel_index[i]);
    f.points_camera.at<cv::Vec3f>(idx / cam.width, idx % cam.width) = cv::Vec3f(p.x(), p.y(), p.z());
  }
  if (result.ground_plane.valid) f.ground = planeInCamera(result.ground_plane.plane, cam.T_base_camera);
  fitter_.fitIfMissing(f);
  return f;
}

Result<SimFrame> SimFrameSource::next() {
  sim::StereoFrame stereo_frame = simulator_.renderHead(options_.head);
  const sim::CameraModel& cam = stereo_frame.camera;
  // What farsight-appearance receives for this head and stamp: the left
  // image, farsight-stereo's disparity (f and t as floats, as DisparityImage
  // carries them) and its current ground plane, the camera, the odometry
  // pose and tf_static.
  appearance::StereoFrameInput input;
  input.stamp_s = stereo_frame.stamp_s;
  cv::cvtColor(stereo_frame.left, input.image_bgr, cv::COLOR_RGB2BGR);
  cv::Mat right_bgr;
  cv::cvtColor(stereo_frame.right, right_bgr, cv::COLOR_RGB2BGR);
  input.camera = appearance::PinholeCamera{cam.fx, cam.fy, cam.cx, cam.cy, cam.width, cam.height};
  input.focal_px = static_cast<float>(cam.fx);
  input.baseline_m = static_cast<float>(cam.baseline_m);
  input.T_odom_base = simulator_.odometry().T_odom_base;
  input.T_base_camera = cam.T_base_camera;

  const stereo::StereoCalibration calib = offline::calibrationOf(cam, 0.8);  // nearest depth 0.8 m
  auto result = head_.process(input.image_bgr, right_bgr, calib, cam.T_base_camera.cast<float>(), input.stamp_s);
  if (!result) return makeError("stereo: " + result.error().message);
  input.disparity_px = result->disparity.disparity_px;
  if (const auto plane = stereo::currentPlane(result->ground_plane)) {
    input.ground_base = appearance::BaseGroundPlane{plane->normal_base.cast<double>(), plane->offset_m};
  }

  SimFrame out;
  if (options_.frames == Options::Frames::kAsAppearanceService) {
    auto frame = serviceFrame(input);
    if (!frame) return frame.error();
    out.frame = std::move(*frame);
  } else {
    out.frame = cloudFrame(input, *result, cam);
  }
  appearance::AppearanceFrame& f = out.frame;
  labeler_.apply(f);

  const Eigen::Isometry3d T_map_camera = simulator_.truePose().T_map_base * cam.T_base_camera;
  PixelTruth truth = pixelTruth(simulator_.world(), cam, T_map_camera);
  out.truth = std::move(truth.cls);
  out.truth_depth_m = std::move(truth.depth_m);
  out.T_map_odom = T_map_camera * f.T_odom_camera.inverse();
  out.robot_map = simulator_.truePose().T_map_base.translation().head<2>();
  drive();
  return out;
}

}  // namespace farsight::cli
