#pragma once
// The simulator and the stereo core run together in one process, without the
// bus: what training-data generators, offline evaluations and benchmarks use
// to get realistic stereo clouds with closed-form ground truth beside them
// (farsight label, eval appearance --sim, the geometry benchmark). Frames and
// results are the same as farsight-sim -> farsight-stereo would produce for
// the same scenario and seeds. Not thread safe.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/core/result.hpp"
#include "services/sim/core/scenario.hpp"
#include "services/sim/core/simulator.hpp"
#include "services/stereo/core/stereo_head.hpp"

namespace farsight::offline {

struct SimStereoConfig {
  sim::SimConfig sim;                  // image size, noise seed, ...
  stereo::StereoCoreConfig stereo = defaultStereoConfig();
  double min_depth_m = 0.8;            // nearest depth the disparity search covers (as farsight-stereo)

  // farsight-stereo's defaults: clouds of measured pixels only.
  static stereo::StereoCoreConfig defaultStereoConfig();
  Status validate() const;
};

// One head's frame at one instant with its stereo result.
struct HeadObservation {
  sim::StereoFrame frame;                   // RGB pair and camera model
  stereo::StereoCalibration calibration;
  stereo::StereoFrameResult stereo;         // clouds valid until this head is observed again
  Eigen::Isometry3d T_map_base_true = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_odom_base = Eigen::Isometry3d::Identity();  // the robot's own (drifting) estimate
};

// Rectified calibration of a simulated head, as farsight-stereo derives it
// from the simulator's CameraInfo pair.
stereo::StereoCalibration calibrationOf(const sim::CameraModel& camera, double min_depth_m);

class SimStereoRun {
 public:
  // Errors: an invalid config or a scenario the simulator rejects.
  static Result<SimStereoRun> create(const sim::Scenario& scenario, const SimStereoConfig& config = {});

  // Renders head `head_index` now and runs its stereo. Errors: a bad index or
  // a frame the stereo core rejects.
  Result<const HeadObservation*> observe(int head_index);
  // Advances the simulator by `seconds` under `cmd` in steps of dt_s.
  void drive(double seconds, const sim::DriveCommand& cmd, double dt_s = 0.01);

  sim::Simulator& simulator() { return simulator_; }
  const sim::Simulator& simulator() const { return simulator_; }
  int headCount() const { return simulator_.headCount(); }

 private:
  SimStereoRun(sim::Simulator simulator, SimStereoConfig config, std::vector<stereo::StereoHead> heads);

  sim::Simulator simulator_;
  SimStereoConfig config_;
  std::vector<stereo::StereoHead> heads_;
  std::vector<HeadObservation> last_;  // one per head
};

}  // namespace farsight::offline
