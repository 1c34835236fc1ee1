#pragma once
// farsight-appearance: near-to-far learning. For every frame (both heads of
// one stamp, in head order, so runs repeat exactly) it builds the learner's
// supervision from the geometry classifier's cells under the stereo points
// within near_range_m, lets the learner learn, predicts a cost for every
// pixel, and publishes the cost image and an appearance CostGrid in odom out
// to placement.max_range_m (H §II.B placement with shadow trimming).
//
// Config (YAML, every key optional):
//   heads: [left, right]
//   learner: h+n-cnn              h | h-direct | j-kmeans | j-mog | n-rbf | n-cnn, or names
//                                 joined by '+' (CombinedLearner: high where all that predict say so)
//   <learner name>: {...}         that learner's own keys; a combination's members' keys nest
//                                 under it: h+n-cnn: {combine: min, h: {...}, n-cnn: {...}}
//                                 (combine: min | mean | refine, refine_radius_fraction: 0.04);
//                                 the N learners learn the height rule on the frame's points
//                                 (`supervision: stereo`; near_range_labeler.hpp), not these cells,
//                                 unless `supervision: cells`; superpixels: {enabled: true} averages
//                                 the learner's costs over the image's superpixels (off by default;
//                                 size_fraction: 0.03, ruler: 10, iterations: 4; superpixel_smoothing.hpp)
//   near_range_m: 12              stereo labels only this close (the cells', and the N learners'
//                                 unless their stereo_labels.near_range_m says otherwise)
//   placement: {max_range_m: 40, max_point_range_m: 0, obstacle_depth_m: 0, aggregate: max, ...}
//                                 (PlacementConfig; aggregate: max | mean of the pixels in a cell)
//   fusion: {enabled: false, reference_range_m: 10, max_weight: 10, forget_after_s: 60}
//                                 enabled: each published cell's cost is the range-weighted vote of its
//                                 views (CellFusion), not the latest view's alone
//   max_pending_frames: 8
//   lethal_from_geometry: false   flag cells lethal at farsight-geometry's lethal threshold (H)
//   lethal_from_cost: 255         the threshold otherwise, and until geometry publishes one;
//                                 0: never lethal (costs top out at 254)
//   max_near_false_alarm_pct: 35  withhold a frame's CostGrid when its predictions call this share
//                                 of its own traversable near-range labels not traversable (100: never)
//   near_min_pixels: 1000         traversable labelled pixels a frame needs for that test
//   horizon_prior: {enabled: true, min_elevation_deg: 1}
//                                 the cost image calls every pixel whose ray rises this far above the
//                                 ground plane's horizon not traversable (horizon_prior.hpp; the
//                                 CostGrid takes the learner's own costs)
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/bus/reader.hpp"
#include "common/bus/writer.hpp"
#include "common/convert/cost_grid.hpp"
#include "common/grid/cost.hpp"
#include "common/robot_frames/robot_frames.hpp"
#include "common/runtime/service.hpp"
#include "services/appearance/core/appearance_learner.hpp"
#include "services/appearance/core/cell_fusion.hpp"
#include "services/appearance/core/horizon_prior.hpp"
#include "services/appearance/core/learner_factory.hpp"
#include "services/appearance/core/placement.hpp"

namespace farsight::appearance {

struct AppearanceServiceConfig {
  std::vector<std::string> heads{"left", "right"};
  std::string learner{kDefaultAppearanceLearner};
  double near_range_m = 12.0;
  PlacementConfig placement;
  CellFusionConfig fusion;
  int max_pending_frames = 8;
  // The map and a Nav2 planner only refuse to cross lethal cells: anything
  // cheaper is a price, and a thin wall of cost-230 cells is cheaper than a
  // detour. lethal_from_geometry applies H's rule: a predicted cost is lethal
  // at the geometry classifier's lethal threshold (geometry/lethal_threshold,
  // which bumper hits lower), as for the cells stereo sees. Off by default:
  // measured on culdesac (sim-test, learner h), the far field's false alarms
  // then wall the robot in at the start ("no path"), while without it the
  // robot reaches the goal.
  bool lethal_from_geometry = false;
  int lethal_from_cost = grid::kCostLethal;
  // The far field is trusted only while the near field agrees. After the
  // learner has learnt a frame, its predictions on that frame's near-range
  // pixels that stereo labelled traversable are checked: when more than
  // this share [%] of them is called not traversable, the frame's CostGrid
  // is not published, and the map keeps what it had. A learner that cannot
  // tell its own labelled surroundings apart - untrained at the start, or
  // poisoned by a colour that is both (grass over open_field's ditch) -
  // calls the whole image not traversable, and shadow trimming then places
  // that as a disk of high cost out to the ranged points' 20 m round the
  // robot (sim-test, session 6). Missed near obstacles do not count: a few
  // hundred pixels of a bale at the image's edge are missed in normal
  // running, and they do not wall the robot in.
  double max_near_false_alarm_pct = 35.0;
  int near_min_pixels = 1000;
  // The cost image (not the CostGrid) calls every pixel above the ground
  // plane's horizon not traversable (horizon_prior.hpp).
  HorizonPriorConfig horizon_prior;

  void read(const runtime::ConfigReader& reader);
};

class AppearanceService final : public runtime::Service {
 public:
  void configure(const runtime::ConfigReader& config) override;
  Status activate(runtime::ServiceContext& context) override;

 private:
  struct HeadInput {
    std::optional<cv::Mat> bgr;
    std::optional<cv::Mat> disparity;  // CV_32F
    double focal_px = 0.0, baseline_m = 0.0;
    std::optional<std::vector<msg::Cell>> cells;
    float cell_resolution_m = 0.2f;
    bool complete() const { return bgr && disparity && cells; }
  };
  struct Head {
    std::string name;
    std::unique_ptr<bus::Reader<msg::Image>> image;
    std::unique_ptr<bus::Reader<msg::CameraInfo>> info;
    std::unique_ptr<bus::Reader<msg::DisparityImage>> disparity;
    std::unique_ptr<bus::Reader<msg::GroundPlane>> plane;
    std::unique_ptr<bus::Writer<msg::Image>> cost_image;
    bool withholding = false;  // this head's last CostGrid was withheld (logged on change)
    std::optional<PinholeCamera> camera;
    std::optional<msg::GroundPlane> ground_base;
  };
  HeadInput& input(double stamp_s, const std::string& head);
  void tryProcess();
  void processHead(Head& head, HeadInput& in, double stamp_s);
  // Whether this frame's predictions agree enough with its near-range labels
  // to publish them (max_near_error_pct); counts and logs changes.
  bool farFieldTrusted(Head& head, const AppearanceFrame& frame, const cv::Mat& cost);

  AppearanceServiceConfig config_;
  std::unique_ptr<AppearanceLearner> learner_;
  CellFusion fusion_;  // every head's cells, in the service's one grid
  std::vector<std::unique_ptr<Head>> heads_;
  std::map<double, std::map<std::string, HeadInput>> pending_;  // stamp -> head -> input
  std::unique_ptr<bus::Reader<msg::CellFeatures>> cells_reader_;
  std::unique_ptr<bus::Reader<msg::LethalThreshold>> threshold_reader_;
  double lethal_threshold_ = grid::kCostLethal;  // grid cells at or above it are flagged lethal
  std::uint64_t frames_withheld_ = 0, frames_published_ = 0;  // all heads' CostGrids, for the log
  std::unique_ptr<frames::RobotFrames> frames_;  // the robot's pose estimate (map), tf_static
  std::unique_ptr<bus::Writer<msg::CostGrid>> grid_writer_;
  convert::CostGridStorage grid_storage_;  // reused per frame
  std::string instance_;
};

}  // namespace farsight::appearance
