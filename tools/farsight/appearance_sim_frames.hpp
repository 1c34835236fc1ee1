#pragma once
// Simulator frames for `farsight eval appearance --sim` and `eval
// stereo-sim`: the simulator core driven offline in-process towards the
// scenario's goal, the left camera of one stereo head (head 0 unless
// Options::head says) through the stereo core, and per-pixel ground truth by
// ray casting into the world. Two kinds of frame (Options::frames):
//   - kAsAppearanceService: what farsight-appearance receives, assembled by
//     its own code (assembleStereoFrame): every pixel of farsight-stereo's
//     published disparity becomes a point, and the ground plane is stereo's
//     current one or none;
//   - kMeasuredCloud: stereo's measured point cloud (what farsight-geometry
//     receives) back in the optical frame, stereo's plane of this frame or
//     one fitted to the near points.
// Both carry the near-range height rule's labels.

#include <memory>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "common/core/result.hpp"
#include "services/appearance/core/appearance_learner.hpp"
#include "services/appearance/core/frame_assembly.hpp"
#include "services/appearance/core/ground_fit.hpp"
#include "services/appearance/core/near_range_labeler.hpp"
#include "services/sim/core/simulator.hpp"
#include "services/stereo/core/stereo_head.hpp"

namespace farsight::cli {

struct SimFrame {
  appearance::AppearanceFrame frame;  // points from stereo, label_cost from the near-range labeler
  cv::Mat truth;                      // CV_8U HeightClass from the world's ground truth
  cv::Mat truth_depth_m;              // CV_32F depth of the true surface hit by each pixel's ray
  // The true map pose of the frame's odom (frame.T_odom_camera drifts with
  // odometry), and the robot's true position: to score placed cells without drift.
  Eigen::Isometry3d T_map_odom = Eigen::Isometry3d::Identity();
  Eigen::Vector2d robot_map = Eigen::Vector2d::Zero();
};

class SimFrameSource {
 public:
  struct Options {
    int width = 640;
    int height = 480;
    double rate_hz = 2.0;   // frames per simulated second
    double speed_mps = 1.0;
    double near_range_m = 12.0;
    int head = 0;           // which of the robot's stereo heads (0 .. headCount() - 1)
    enum class Frames { kAsAppearanceService, kMeasuredCloud } frames = Frames::kAsAppearanceService;
    stereo::StereoPipelineConfig disparity;  // the stereo service's defaults unless changed
  };
  static Result<std::unique_ptr<SimFrameSource>> create(const sim::Scenario& scenario, const Options& options);

  // Renders, labels and scores the current instant, then drives 1 / rate_hz
  // seconds towards the goal.
  Result<SimFrame> next();
  double simTime() const { return simulator_.simTime(); }
  const sim::World& world() const { return simulator_.world(); }

 private:
  SimFrameSource(sim::Simulator simulator, stereo::StereoHead head, appearance::GroundPlaneFitter fitter,
                 appearance::NearRangeLabeler labeler, const Options& options);
  void drive();
  // The frame from the stereo head's result, as Options::frames says.
  Result<appearance::AppearanceFrame> serviceFrame(const appearance::StereoFrameInput& input) const;
  appearance::AppearanceFrame cloudFrame(const appearance::StereoFrameInput& input, const stereo::StereoFrameResult& result,
                                         const sim::CameraModel& camera) const;

  sim::Simulator simulator_;
  stereo::StereoHead head_;
  Options options_;
  appearance::GroundPlaneFitter fitter_;
  appearance::NearRangeLabeler labeler_;
};

}  // namespace farsight::cli
