#pragma once
// The geometry the H learners ("h", "h-direct") learn from, for frames that
// come without the geometry service (`farsight eval/predict appearance`):
// the cells of the frame's near-range points, H's eight features of each
// (H §II.A) and the geometry MLP's cost of the cell, per pixel. The live
// service takes the same from the geometry service's cells on the bus
// (services/appearance/dds); here the geometry core computes them in-process.
//
// Per frame: the points with depth 0 < z < near_range_m (the "stereo" range;
// the same pixels the NearRangeLabeler labels) are moved into a
// ground-aligned frame G (REP-103 like base_link: origin at the camera's foot
// on the frame's ground plane, z along the plane's normal, x the optical axis
// projected onto the plane, y = z x x), where the plane is z = 0 and the
// control point is G's origin. GeometryFrameProcessor bins them into cells of
// `geometry.resolution_m` (H: 0.2 m), traces their rays, computes the eight
// features, and the MLP turns each cell's features into a cost (the same
// standardised-features -> cost path as farsight-geometry). The grid is made
// to cover the whole near range (grid_extent_m = 1.5 near_range_m, enough for
// fields of view up to ~95 deg; max_point_range_m does not clip), so the
// pass-through counts of the farthest cells see only rays that end in them:
// their densities lean towards 1 (H traces beyond its grid for this reason,
// but beyond the near range there is no "stereo" here).
//
// A pixel gets its cell's features and cost when its point is in the near
// range and the cell holds at least min_points_per_cell points (fewer make
// noise features, which the MLP's training cells exclude too). Bad input (no
// or mistyped points, an invalid ground plane, NaN points) gives empty
// supervision with a reason, never an error. Deterministic. Not thread safe
// (the processor reuses its buffers); one instance per thread.

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "common/core/result.hpp"
#include "common/grid/cell_index.hpp"
#include "common/learn/mlp_model.hpp"
#include "services/appearance/core/appearance_learner.hpp"
#include "services/geometry/core/geometry_config.hpp"
#include "services/geometry/core/geometry_frame_processor.hpp"

namespace farsight::offline {

struct NearRangeGeometryConfig {
  double near_range_m = 12.0;    // depth [m] below which points act as stereo range
  int min_points_per_cell = 3;   // as the geometry MLP's training cells (tools/offline sim_cell_labeler)
  std::string model_path;        // geometry MLP; empty: the shipped models/geometry_mlp.pb
  // Focal length [px] of the cameras the geometry MLP was trained on (the
  // simulator's heads at 320x240: 4 mm / 15.3 um). Points per cell grow with
  // the focal length squared, and three of H's features count points, so a
  // frame with fx well above this gives the geometry only every k-th pixel in
  // each direction, k = round(fx / reference_focal_px): the cells see the
  // point density the MLP knows. Every near pixel still gets its cell's
  // features and cost. 0: all points.
  double reference_focal_px = 261.4;
  // Cells, ray traces and features (H §II.A). grid_extent_m and
  // max_point_range_m are replaced from near_range_m (see above).
  geometry::GeometryConfig geometry;
  Status validate() const;  // names the bad field
};

struct NearRangeGeometryResult {
  // Per pixel of the frame's image: CV_32FC(8) features of the pixel's cell
  // (NaN where none) and CV_8U geometric cost 1-255 (0 = none).
  cv::Mat cell_features;
  cv::Mat cost;
  int near_points = 0;     // near-range points given to the geometry core (after subsampling)
  int subsample = 1;       // k of reference_focal_px
  int cells = 0;           // cells with at least min_points_per_cell points
  int pixels = 0;          // pixels that got features and a cost
  std::string skip_reason;  // "" unless the frame had no usable points or plane
};

class NearRangeGeometry {
 public:
  // Errors: a bad config (named by field), a model file that cannot be read
  // or is not H's shape (8 inputs, 4 classes).
  static Result<NearRangeGeometry> create(const NearRangeGeometryConfig& config);
  // With an already loaded model (shared with the H learner, say).
  static Result<NearRangeGeometry> create(const NearRangeGeometryConfig& config,
                                          std::shared_ptr<const learn::MlpModel> model);

  // The frame's near-range cells; never fails (see skip_reason).
  NearRangeGeometryResult compute(const appearance::AppearanceFrame& frame);
  // frame.cell_features and frame.label_cost from compute() (the live
  // service's supervision: the cell's geometric cost); returns its result
  // (with the Mats shared with the frame).
  NearRangeGeometryResult apply(appearance::AppearanceFrame& frame);

  const NearRangeGeometryConfig& config() const { return config_; }
  const learn::MlpModel& model() const { return *model_; }

 private:
  NearRangeGeometry(const NearRangeGeometryConfig& config, std::shared_ptr<const learn::MlpModel> model,
                    geometry::GeometryFrameProcessor processor);

  NearRangeGeometryConfig config_;
  std::shared_ptr<const learn::MlpModel> model_;
  geometry::GeometryFrameProcessor processor_;
  geometry::GeometryFrameOutput output_;  // reused between frames
  std::vector<Eigen::Vector3f> points_ground_;
  std::vector<Eigen::Vector3f> sampled_ground_;  // the points the geometry core sees (subsampled)
  std::vector<int> point_pixel_;          // pixel index of each point
  std::unordered_map<grid::CellIndex, int, grid::CellIndexHash> cell_slot_;
};

}  // namespace farsight::offline
