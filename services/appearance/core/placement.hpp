#pragma once
// Placing per-pixel appearance costs into the odom-aligned cost grid
// (issue #7 "Into the map"; H §II.B, J §4):
//   1. pixels with range keep their 3-D position (frame.points_camera)
//      within max_point_range_m (0 by default: none; see there);
//   2. the others are placed where the pixel's ray meets the ground plane,
//      only for rays pointing below the horizon;
//   3. cost shadows are trimmed (H §II.B): each image column is scanned
//      bottom-up, and only the first group of high costs is kept; later high
//      costs of ground-projected pixels are the tops of vertical objects
//      projected far behind them, so they are dropped;
//   3a. a group of high costs is an obstacle standing where its ranged
//      pixels say (their median), or else on its lowest pixel (its foot,
//      unless its stereo points put it much nearer: then there), so
//      its ground-projected pixels, and ranged ones far from that distance,
//      are placed upright there, not along the ground behind it. Without
//      this a bush taller than the camera, seen beyond stereo range, smears
//      its face from its foot out to max_range_m (in the closed loop: 79 %
//      of the traversable cells at 25-40 m flagged, culdesac);
//   3b. the low pixels just below a group are not placed (foot_margin_px):
//      the learner's verdict blurs at an obstacle's foot;
//   4. the placed costs are rasterised into cells (common/grid) within
//      max_range_m (horizontal distance from the camera, in odom), a high
//      cost also into the cells behind it to obstacle_depth_m (0 by default).
// Stateless; thread safe.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "common/config/config_reader.hpp"
#include "common/core/result.hpp"
#include "common/grid/cell_index.hpp"
#include "services/appearance/core/appearance_learner.hpp"

namespace farsight::appearance {

struct PlacementConfig {
  double max_range_m = 40.0;   // cells beyond this horizontal distance are not produced (<= 100 m)
  double cell_size_m = 0.2;    // grid resolution [m] (H, J: 0.2 m cells)
  // A ray counts as below the horizon when its angle below the ground plane's
  // horizon is at least this [deg]: grazing rays would land arbitrarily far.
  double min_depression_deg = 0.05;
  // Shadow trimming: costs >= high_cost are "high"; a group of high costs in
  // a column tolerates runs of at most max_gap_px other pixels.
  std::uint8_t high_cost = kTraversableBelow;
  int max_gap_px = 1;
  bool trim_shadows = true;
  bool upright_obstacles = true;  // step 3a; false: every unranged pixel meets the ground plane
  // Step 1 uses a pixel's own point only this far (distance from the camera)
  // [m]; beyond it the pixel is placed as if it had none: a high pixel with
  // its group (upright on its foot), a low one where its ray meets the
  // ground. 0 (the default): no pixel's own point is used, and every face
  // stands on its foot. Stereo's range error grows with the square of range
  // (320x240 sim heads: about +-1 m at 15 m and +-4 m at 30 m for a quarter
  // pixel), and a face placed by its points lands on the ground in front of
  // and behind the obstacle, where its foot on the ground plane does not.
  // Within the stereo layer's own 5.5 m the map mostly takes stereo's cells
  // anyway (H §II.C). Measured with `farsight sim-test --layers all`, one run each,
  // obstacle_depth_m 0: forest_path 98.2 s at 0 m, 95.2 s at 6 m, 107.2 s
  // at 10 m (stereo alone: 156.5 s, 3 runs); open_field 123.4 s at 0 m,
  // 142.4 s at 6 m; culdesac (3 runs) 0 of 3 entered at both, but 6 m
  // marked the walls later (13.5 / 14.5 / 2.8 m against 14.6 / 15.2 /
  // 15.7 m) and hit a bale once. With a perfect classifier
  // (`farsight eval appearance --sim forest_path --width 320 --height 240
  // --rate 5 --seconds 20 --place-truth`) the placed 12-25 m cells' false
  // alarms are 47 % with points to 20 m and a 1 m depth, 32 % at 20 m
  // without the depth, 7 % at 0 m without it.
  double max_point_range_m = 0.0;
  // A camera sees an obstacle's face, not how deep it is: each high-cost
  // pixel can also mark the cells behind its point, away from the camera,
  // to this depth [m] (0: its own cell only). Off: the depth lengthens every
  // far obstacle along its ray, and a winding track between bushes closes
  // (forest_path: 181.2 s with 1 m and points to 0 m, against 98.2 s
  // without). It was on (1 m) while far faces stood on stereo's points,
  // scattered metres along their rays, whose one-cell arcs a cost-weighted
  // planner crossed (culdesac: 2 of 3 runs into the cul-de-sac without it);
  // on their feet they are continuous arcs, and culdesac's walls hold with
  // none (sim-test --runs 3: 0 of 3 entered, walls fully marked at 14.6 m
  // or more; 15.2 m with 1 m in one run).
  double obstacle_depth_m = 0.0;
  // With upright_obstacles, a high pixel's own point counts only within this
  // horizontal distance [m] of where its column's group stands: the median
  // distance of the group's ranged high pixels, over its rows and
  // face_window_px columns either side. Farther, the pixel stands upright
  // there like an unranged one. SGBM gives an obstacle's edge pixels the
  // depth of the ground beside or behind it, which placed obstacles as
  // streaks metres long along the ray. Measured with a perfect classifier
  // (`farsight eval appearance --sim open_field --width 320 --height 240
  // --rate 5 --seconds 20 --place-truth`, placed 12-25 m false alarm / miss):
  // every point kept 36.1 / 4.2 %; 1 m spread, one column 27.9 / 6.9 %;
  // +-2 columns 25.9 / 8.3 %; +-3 25.7 / 8.4 %; +-5 columns 25.8 / 8.6 %.
  double max_face_spread_m = 1.0;
  int face_window_px = 3;
  // A group's foot is its lowest high pixel only if the learner called the
  // face's lowest rows high. When it missed them (a lying bale's shaded
  // underside), the foot is a pixel up the face, and its ray meets the
  // ground far behind the obstacle: D * h / (h - z) for a camera h above the
  // ground and a pixel z up a face at D (culdesac: back-wall faces 15-18 m
  // off placed 1-7 m behind the wall, which later views then overwrote
  // with the ground they saw there). So a foot farther than the median
  // horizontal distance of the group's own stereo points (any range, same
  // rows and columns as above) plus their range error for this many pixels
  // of disparity (Z^2 px / (f B); at least max_face_spread_m, and only that
  // for depth not from stereo) is not taken: the group stands at the
  // points' median. A foot nearer than its points stays. 0: the foot always.
  // Half a pixel is 4 m at 15 m for the simulator's 320x240 heads: only
  // gross errors move a face onto its points, which scatter by a metre or
  // two at that range (culdesac, 10 runs: none entered at 0.25 or 0.5 px,
  // walls fully marked at >= 15 m in 8 and 9 runs, 61.0 and 58.6 s).
  double max_foot_beyond_points_px = 0.5;
  // The learner's verdict blurs across an obstacle's foot: N's windows and
  // H's bins mix the face with the ground in front of it. So the low pixels
  // this many rows below a group of high costs are not placed: each says
  // "ground" where the face may stand (a row is ~0.9 m of ground at 17 m for
  // the simulator's 320x240 heads), and with the appearance grid's latest-wins
  // rule it would clear the obstacle that earlier views marked there.
  // culdesac, 10 runs with h+n-cnn: entered 1 at 0, 2 at 1, none at 2 or 3
  // (docs/decisions.md, "The low pixels just under a foot are not placed"). 0: every pixel is placed.
  int foot_margin_px = 2;
  // Pixels placed more than this above the ground plane [m] are dropped:
  // the robot (1.0 m tall) passes under them. Canopies overhang
  // forest_path's track from 2.2 m up, and their pixels, placed where their
  // points or their group stand, marked the track under them as high cost.
  // 2.0 m: farsight-geometry's voxel columns end there too. 0: keep all.
  double overhead_clearance_m = 2.0;
  enum class Aggregate { kMean, kMax };
  Aggregate aggregate = Aggregate::kMax;  // how pixels in one cell combine (max: obstacles are not averaged away)

  Status validate() const;  // names the bad field
  // The `placement:` section's keys (max_range_m, cell_size_m, trim_shadows,
  // upright_obstacles, max_point_range_m, obstacle_depth_m, max_face_spread_m,
  // face_window_px, max_foot_beyond_points_px, foot_margin_px, overhead_clearance_m, max_gap_px, aggregate: max | mean);
  // out-of-range values are recorded in the reader.
  void read(const config::ConfigReader& section);
};

// Where the ray through pixel (u, v) meets the ground plane, in the camera
// frame; nullopt for an invalid plane or a ray not at least
// min_depression_deg below the horizon. Closed form: t = -d / (n . r).
std::optional<Eigen::Vector3d> intersectGround(const PinholeCamera& camera, const CameraGroundPlane& ground, double u,
                                               double v, double min_depression_deg = 0.0);

// H §II.B shadow trimming. cost: CV_8U (0 = no prediction); has_range:
// CV_8U mask (non-zero = the pixel has its own 3-D point; never dropped) or
// empty (no pixel has range). Returns the trimmed copy.
cv::Mat trimCostShadows(const cv::Mat& cost, const cv::Mat& has_range, std::uint8_t high_cost, int max_gap_px);

// Non-zero where frame.points_camera is finite and within max_point_range_m
// (CV_8U): the pixels step 1 places by their own point; zeros if there are no points.
cv::Mat rangeMask(const AppearanceFrame& frame, double max_point_range_m);

// Camera-frame position of every predicted pixel (CV_32FC3, NaN where none):
// its point when it has range (rangeMask), unless it is a high pixel whose
// point lies more than max_face_spread_m from where its group stands (step
// 3a, same grouping as the trimming, with upright_obstacles); for such a
// pixel and for an unranged one of a group, the point on its ray at the
// group's horizontal distance; else the ground intersection.
cv::Mat placePixels(const AppearanceFrame& frame, const cv::Mat& cost, const PlacementConfig& config);

struct RasterCell {
  grid::CellIndex index;  // odom-aligned, resolution config.cell_size_m
  std::uint8_t cost = 0;  // H scale, 1-255
  int count = 0;          // samples in the cell: pixels, and the depth behind high ones (obstacle_depth_m)
};

// Steps 1-4 for one frame. Cells are sorted by (iy, ix). Errors: a cost image
// that is not CV_8U of the frame's size, or an invalid config; a frame
// without a ground plane places only its ranged pixels.
Result<std::vector<RasterCell>> rasteriseCosts(const AppearanceFrame& frame, const cv::Mat& cost,
                                             const PlacementConfig& config);

}  // namespace farsight::appearance
