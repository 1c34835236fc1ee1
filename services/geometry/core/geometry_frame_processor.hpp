#pragma once
// GeometryFrameProcessor: one head's frame of stereo points in odom -> the
// cell records of H §II.A (ray traces, eight features) and J §3 (voxel
// density columns, five features), with H eq. 5-8 confidence. The single
// call the geometry service makes per point cloud; a classifier turns the
// records' features into costs.
//
// Per frame: points that are not finite or farther than max_point_range_m
// from the camera are dropped (counted). The rest are binned into the
// odom-aligned cells (common/grid cellOf) whose centre lies within
// grid_extent_m of the control point, and each one's ray from the camera is
// traced across the cells (H: through cells of infinite height, in XY) and
// their voxel columns (J: hits and passes). Points in range but outside the
// grid (counted) still contribute their rays' pass-throughs, so densities at
// the grid's edge are not automatically 1 (H §II.A).
//
// Buffers are owned and reused: after the largest frame has been seen,
// process() does not allocate. Not thread safe: one instance per head and thread.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "common/core/result.hpp"
#include "services/geometry/core/cell_record.hpp"
#include "services/geometry/core/geometry_config.hpp"

namespace farsight::geometry {

struct CellBox;  // ray_trace.hpp

struct GeometryFrameInput {
  std::span<const Eigen::Vector3f> points_odom;  // [m]; colour is not needed
  // The head's (left) optical frame in odom at the frame's time: its origin
  // starts every ray, its z axis is the centre line for the confidence.
  Eigen::Isometry3f T_odom_camera = Eigen::Isometry3f::Identity();
  Eigen::Isometry3f T_odom_base = Eigen::Isometry3f::Identity();  // base_link = control point
  std::optional<GroundPlane> ground_plane_odom;                   // absent: fall back (counted)
  double stamp_s = 0.0;                                           // frame time, for the plane's age
};

// Where the frame's ground plane came from.
enum class PlaneSource {
  kGiven,  // the input's
  kLast,   // the input had none (or a rejected one): the last given plane, at most plane_max_age_s old
  kFlat,   // no usable plane at all: the horizontal plane through the control point
};

// Per-frame counts of input that was not used as given.
struct FrameCounters {
  std::uint32_t points_in = 0;
  std::uint32_t points_binned = 0;  // counted in a cell of the grid
  std::uint32_t non_finite = 0;     // NaN / inf coordinate: dropped
  std::uint32_t beyond_range = 0;   // farther than max_point_range_m from the camera: dropped
  std::uint32_t outside_grid = 0;   // in range, no cell within grid_extent_m: ray traced, not binned
  std::uint32_t missing_plane = 0;  // 1 when the input had no plane
  std::uint32_t rejected_plane = 0;  // 1 when the input's plane was non-finite or too tilted
  std::uint32_t negative_obstacles = 0;  // cells flagged as a ditch or hole
};

// Stage costs in CPU time of the calling thread [ms] (comparable on a busy
// machine), and the whole call's wall time (its latency).
struct GeometryStageTimings {
  double bin_ms = 0.0;             // range checks, binning, per-cell point lists
  double trace_ms = 0.0;           // 2-D cell and 3-D voxel ray traces
  double cell_features_ms = 0.0;   // the eight H features (RANSAC slope included) and confidence
  double voxel_features_ms = 0.0;  // J's column features
  double negative_obstacles_ms = 0.0;  // floors and step downs (NegativeObstacleConfig)
  double total_ms = 0.0;           // CPU, all stages
  double total_wall_ms = 0.0;
};

struct GeometryFrameOutput {
  // Cells with at least one point, in row-major order of the window around
  // the control point (deterministic).
  std::vector<CellRecord> cells;
  FrameCounters counters;
  PlaneSource plane_source = PlaneSource::kGiven;
  GroundPlane plane_odom;  // the plane the features used
  GeometryStageTimings timings;
};

class GeometryFrameProcessor {
 public:
  // Errors: the config's validate() message.
  static Result<GeometryFrameProcessor> create(const GeometryConfig& config);

  // Processes one frame into `out` (its buffers are reused; previous content
  // is replaced). Bad points and a missing or bad plane are counted, never
  // an error; an empty cloud gives no cells. Errors: a non-finite camera or
  // base pose (the frame should be counted as rejected).
  Status process(const GeometryFrameInput& input, GeometryFrameOutput& out);

  const GeometryConfig& config() const { return config_; }
  // Cells across the square window traced around the control point.
  int windowCells() const { return window_; }

 private:
  explicit GeometryFrameProcessor(const GeometryConfig& config);

  struct TracePoint {
    float u, v;           // window-local XY in cell units
    float layer;          // height in voxel-layer units above the voxel grid's bottom
    float range_m;        // from the camera
    std::int32_t cell;    // window cell it is binned in, -1 if outside the grid
    std::uint32_t index;  // into GeometryFrameInput::points_odom
  };
  struct BinnedPoint {
    Eigen::Vector3f p_odom;
    float range_m;
  };

  // Where one frame's window lies: window cell (0, 0)'s global index and
  // lower corner, and the conversions to window-local units (small numbers,
  // so float keeps mm precision far from the odom origin).
  struct FrameWindow {
    grid::CellIndex origin;
    double x0 = 0.0, y0 = 0.0;  // [m] in odom
    float inv_res = 1.0f, inv_layer = 1.0f;
    float z_bottom = 0.0f;  // bottom of the voxel columns [m] in odom
    float u(float x) const { return static_cast<float>((x - x0) * inv_res); }  // [cells]
    float v(float y) const { return static_cast<float>((y - y0) * inv_res); }
    float layer(float z) const { return (z - z_bottom) * inv_layer; }  // [voxel layers]
  };

  // process()'s steps, in order.
  GroundPlane resolvePlane(const GeometryFrameInput& input, GeometryFrameOutput& out);
  FrameWindow frameWindow(const GeometryFrameInput& input, const GroundPlane& plane) const;
  void clearWindow(const FrameWindow& w, const Eigen::Vector3f& cp);  // accumulators, and in_grid_ around cp
  // Range checks and binning into count_, top_layer_ and trace_; occupied:
  // the box of the cells that got points.
  void binPoints(const GeometryFrameInput& input, const FrameWindow& w, CellBox& occupied, FrameCounters& counters);
  void groupPointsByCell(const GeometryFrameInput& input, FrameCounters& counters);  // binned_ through offset_
  void traceRays(const FrameWindow& w, const CellBox& occupied, const Eigen::Vector3f& cam);  // passes_, hits_, pass_diff_
  void addCellRecords(const GeometryFrameInput& input, const FrameWindow& w, const GroundPlane& plane,
                      std::vector<CellRecord>& cells);
  void addVoxelFeatures(std::vector<CellRecord>& cells);
  void computeCellFeatures(int cell, const GroundPlane& plane, CellRecord& record);
  void computeVoxelFeatures(int cell, CellRecord& record);
  // Floors of every cell, then each cell's step down from its neighbours
  // (NegativeObstacleConfig), over the window's records.
  void findNegativeObstacles(const GroundPlane& plane, const Eigen::Vector2f& camera_xy, std::vector<CellRecord>& cells,
                             FrameCounters& counters);
  float fitSlopeDeg(int cell, grid::CellIndex index);

  GeometryConfig config_;
  int window_ = 0;          // cells across the window
  int layers_ = 0;          // voxel layers per column
  int ground_layer_ = 0;    // layer centred on the plane's height under the control point
  std::optional<GroundPlane> last_plane_;
  double last_plane_stamp_s_ = 0.0;

  // Per window cell (window_ x window_, row-major).
  std::vector<std::uint32_t> count_;
  std::vector<std::uint32_t> offset_;  // window_^2 + 1 prefix sums of count_
  std::vector<std::uint32_t> passes_;
  std::vector<float> top_layer_;       // highest binned point less pass_margin_m, in voxel-layer units
  std::vector<std::uint8_t> in_grid_;  // centre within grid_extent_m of the control point
  // Per voxel: hits, and pass counts as a difference array along each column
  // (a ray adds +1 at its lowest layer and -1 above its highest in a column).
  std::vector<std::uint32_t> hits_;
  std::vector<std::int32_t> pass_diff_;
  std::vector<std::uint32_t> column_passes_;  // scratch: one column's prefix sums
  // Per point.
  std::vector<TracePoint> trace_;
  std::vector<BinnedPoint> binned_;  // grouped by cell through offset_
  std::vector<Eigen::Vector3f> sample_;  // RANSAC scratch
  std::vector<float> floor_;             // per window cell: floor height above the plane, NaN if none
  std::vector<std::int32_t> record_of_;  // per window cell: index into the frame's records, -1 if none
  std::vector<std::uint8_t> hole_;       // per window cell: 1 negative-obstacle candidate, 2 visited
  std::vector<int> group_;               // scratch: one 8-connected group of candidates
  std::vector<float> heights_;           // scratch: one cell's point heights
  std::vector<std::pair<int, int>> step_offsets_;  // window offsets of the neighbours within step_radius_m
};

}  // namespace farsight::geometry
