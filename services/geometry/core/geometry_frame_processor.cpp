#include "services/geometry/core/geometry_frame_processor.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>

#include "services/geometry/core/confidence.hpp"
#include "services/geometry/core/ray_trace.hpp"

namespace farsight::geometry {
namespace {

using Clock = std::chrono::steady_clock;

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

bool finite(const Eigen::Vector3f& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }

// Seed of a cell's RANSAC generator: the configured seed mixed with the
// cell's global index, so a cell's slope does not depend on which other
// cells the frame has or the order they are processed in.
std::uint32_t cellSeed(std::uint32_t seed, grid::CellIndex c) {
  std::uint64_t h = grid::CellIndexHash{}(c) ^ (static_cast<std::uint64_t>(seed) * 0xD1B54A32D192ED03ull);
  h ^= h >> 31;
  return static_cast<std::uint32_t>(h) | 1u;  // minstd_rand needs a non-zero state
}

}  // namespace

Result<GeometryFrameProcessor> GeometryFrameProcessor::create(const GeometryConfig& config) {
  if (Status st = config.validate(); !st) return st.error();
  return GeometryFrameProcessor(config);
}

GeometryFrameProcessor::GeometryFrameProcessor(const GeometryConfig& config) : config_(config) {
  // The control point lies anywhere in its cell, so a cell whose centre is
  // within the extent can be up to extent / resolution + 1/2 cells away.
  const int half = static_cast<int>(std::ceil(config_.grid_extent_m / config_.resolution_m + 0.5));
  window_ = 2 * half + 1;
  ground_layer_ = static_cast<int>(std::lround(config_.voxel.below_ground_m / config_.voxel.height_m));
  layers_ = ground_layer_ + static_cast<int>(std::lround(config_.voxel.above_ground_m / config_.voxel.height_m)) + 1;
  const std::size_t cells = static_cast<std::size_t>(window_) * static_cast<std::size_t>(window_);
  count_.resize(cells);
  offset_.resize(cells + 1);
  passes_.resize(cells);
  top_layer_.resize(cells);
  in_grid_.resize(cells);
  hits_.resize(cells * static_cast<std::size_t>(layers_));
  pass_diff_.resize(cells * static_cast<std::size_t>(layers_ + 1));
  column_passes_.resize(static_cast<std::size_t>(layers_));
  sample_.reserve(static_cast<std::size_t>(config_.slope.max_points));
  floor_.resize(cells);
  record_of_.resize(cells);
  hole_.resize(cells);
  // (0.6 / 0.2 is 2.9999999999999996 in doubles: the epsilon keeps the third ring.)
  const int reach = static_cast<int>(std::floor(config_.negative_obstacle.step_radius_m / config_.resolution_m + 1e-9));
  const double radius2 = config_.negative_obstacle.step_radius_m * config_.negative_obstacle.step_radius_m;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const double d2 = (dx * dx + dy * dy) * config_.resolution_m * config_.resolution_m;
      if ((dx != 0 || dy != 0) && d2 <= radius2 + 1e-9) step_offsets_.emplace_back(dx, dy);
    }
  }
}

GroundPlane GeometryFrameProcessor::resolvePlane(const GeometryFrameInput& input, GeometryFrameOutput& out) {
  if (input.ground_plane_odom) {
    GroundPlane plane = *input.ground_plane_odom;
    const float norm = plane.normal_odom.norm();
    bool ok = finite(plane.normal_odom) && std::isfinite(plane.offset_m) && norm > 1e-6f;
    if (ok) {
      const float sign = plane.normal_odom.z() < 0.0f ? -1.0f : 1.0f;  // keep the normal pointing up
      plane.normal_odom *= sign / norm;
      plane.offset_m *= sign / norm;
      ok = plane.normal_odom.z() >= std::cos(config_.max_plane_tilt_deg * std::numbers::pi / 180.0);
    }
    if (ok) {
      last_plane_ = plane;
      last_plane_stamp_s_ = input.stamp_s;
      out.plane_source = PlaneSource::kGiven;
      return plane;
    }
    out.counters.rejected_plane = 1;
  } else {
    out.counters.missing_plane = 1;
  }
  const double age_s = input.stamp_s - last_plane_stamp_s_;
  if (last_plane_ && age_s >= 0.0 && age_s <= config_.plane_max_age_s) {
    out.plane_source = PlaneSource::kLast;
    return *last_plane_;
  }
  // The control point is on the ground (H: centre of the front wheels on the ground).
  out.plane_source = PlaneSource::kFlat;
  return GroundPlane{Eigen::Vector3f::UnitZ(), -input.T_odom_base.translation().z()};
}

Status GeometryFrameProcessor::process(const GeometryFrameInput& input, GeometryFrameOutput& out) {
  const auto wall_start = Clock::now();
  const double t_start = threadCpuMs();
  if (!input.T_odom_camera.matrix().allFinite()) return makeError("T_odom_camera: not finite");
  if (!input.T_odom_base.matrix().allFinite()) return makeError("T_odom_base: not finite");
  out.cells.clear();
  out.counters = FrameCounters{};
  out.timings = GeometryStageTimings{};
  out.plane_odom = resolvePlane(input, out);
  const GroundPlane& plane = out.plane_odom;
  const FrameWindow window = frameWindow(input, plane);
  clearWindow(window, input.T_odom_base.translation());

  // 1. Range checks and binning.
  CellBox occupied;
  binPoints(input, window, occupied, out.counters);
  groupPointsByCell(input, out.counters);
  const double t_binned = threadCpuMs();
  // 2. Ray traces.
  if (offset_.back() > 0) traceRays(window, occupied, input.T_odom_camera.translation());
  const double t_traced = threadCpuMs();
  // 3. Features of every cell with points.
  addCellRecords(input, window, plane, out.cells);
  const double t_features = threadCpuMs();
  addVoxelFeatures(out.cells);
  const double t_voxel = threadCpuMs();
  if (config_.negative_obstacle.enabled) {
    findNegativeObstacles(plane, input.T_odom_camera.translation().head<2>(), out.cells, out.counters);
  }
  const double t_end = threadCpuMs();

  out.timings.bin_ms = t_binned - t_start;
  out.timings.trace_ms = t_traced - t_binned;
  out.timings.cell_features_ms = t_features - t_traced;
  out.timings.voxel_features_ms = t_voxel - t_features;
  out.timings.negative_obstacles_ms = t_end - t_voxel;
  out.timings.total_ms = t_end - t_start;
  out.timings.total_wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - wall_start).count();
  return okStatus();
}

GeometryFrameProcessor::FrameWindow GeometryFrameProcessor::frameWindow(const GeometryFrameInput& input,
                                                                        const GroundPlane& plane) const {
  const double res = config_.resolution_m;
  const Eigen::Vector3f cp = input.T_odom_base.translation();
  const grid::CellIndex cp_cell = grid::cellOf(cp.x(), cp.y(), res);
  FrameWindow w;
  w.origin = {cp_cell.ix - window_ / 2, cp_cell.iy - window_ / 2};
  w.x0 = w.origin.ix * res;
  w.y0 = w.origin.iy * res;
  w.inv_res = static_cast<float>(1.0 / res);
  w.inv_layer = static_cast<float>(1.0 / config_.voxel.height_m);
  // Layer ground_layer_ is centred on the plane's height under the control point.
  w.z_bottom = plane.heightAt(cp.x(), cp.y()) - static_cast<float>((ground_layer_ + 0.5) * config_.voxel.height_m);
  return w;
}

void GeometryFrameProcessor::clearWindow(const FrameWindow& w, const Eigen::Vector3f& cp) {
  const int n = window_;
  std::fill(count_.begin(), count_.end(), 0u);
  std::fill(passes_.begin(), passes_.end(), 0u);
  std::fill(top_layer_.begin(), top_layer_.end(), -std::numeric_limits<float>::infinity());
  std::fill(hits_.begin(), hits_.end(), 0u);
  std::fill(pass_diff_.begin(), pass_diff_.end(), 0);
  const double extent2 = config_.grid_extent_m * config_.grid_extent_m;
  for (int iy = 0; iy < n; ++iy) {
    for (int ix = 0; ix < n; ++ix) {
      const Eigen::Vector2d c = grid::cellCenter({w.origin.ix + ix, w.origin.iy + iy}, config_.resolution_m);
      const double dx = c.x() - cp.x();
      const double dy = c.y() - cp.y();
      in_grid_[static_cast<std::size_t>(iy * n + ix)] = dx * dx + dy * dy <= extent2 ? 1 : 0;
    }
  }
}

void GeometryFrameProcessor::binPoints(const GeometryFrameInput& input, const FrameWindow& w, CellBox& occupied,
                                       FrameCounters& counters) {
  const int n = window_;
  const Eigen::Vector3f cam = input.T_odom_camera.translation();
  counters.points_in = static_cast<std::uint32_t>(input.points_odom.size());
  const float max_range2 = static_cast<float>(config_.max_point_range_m * config_.max_point_range_m);
  const float size = static_cast<float>(n);
  trace_.clear();
  // Box of the cells that got points: only their columns are reported, so
  // rays are clipped to it (the empty stretch in front of the camera and
  // beyond the grid's edge is not walked).
  occupied = CellBox{n, n, 0, 0};
  for (std::size_t i = 0; i < input.points_odom.size(); ++i) {
    const Eigen::Vector3f& p = input.points_odom[i];
    if (!finite(p)) {
      ++counters.non_finite;
      continue;
    }
    const float range2 = (p - cam).squaredNorm();
    if (!(range2 <= max_range2)) {
      ++counters.beyond_range;
      continue;
    }
    TracePoint tp{w.u(p.x()), w.v(p.y()), w.layer(p.z()), std::sqrt(range2), -1, static_cast<std::uint32_t>(i)};
    if (tp.u >= 0.0f && tp.u < size && tp.v >= 0.0f && tp.v < size) {
      const int ix = static_cast<int>(tp.u);
      const int iy = static_cast<int>(tp.v);
      const int c = iy * n + ix;
      if (in_grid_[static_cast<std::size_t>(c)]) {
        tp.cell = c;
        occupied.x0 = std::min(occupied.x0, ix);
        occupied.y0 = std::min(occupied.y0, iy);
        occupied.x1 = std::max(occupied.x1, ix + 1);
        occupied.y1 = std::max(occupied.y1, iy + 1);
        ++count_[static_cast<std::size_t>(c)];
        top_layer_[static_cast<std::size_t>(c)] = std::max(top_layer_[static_cast<std::size_t>(c)], tp.layer);
      }
    }
    if (tp.cell < 0) ++counters.outside_grid;
    trace_.push_back(tp);
  }
  // A ray must pass this far below a cell's top to count (kBelowCellTop).
  const float margin_layers = static_cast<float>(config_.pass_margin_m) * w.inv_layer;
  for (float& t : top_layer_) t -= margin_layers;
}

void GeometryFrameProcessor::groupPointsByCell(const GeometryFrameInput& input, FrameCounters& counters) {
  // Counting sort: each cell's points contiguous, in input order.
  offset_[0] = 0;
  for (std::size_t c = 0; c < count_.size(); ++c) offset_[c + 1] = offset_[c] + count_[c];
  counters.points_binned = offset_.back();
  binned_.resize(offset_.back());
  std::uint32_t* cursor = passes_.data();  // zero here; reused as the scatter cursor, then cleared
  for (const TracePoint& tp : trace_) {
    if (tp.cell < 0) continue;
    const auto c = static_cast<std::size_t>(tp.cell);
    binned_[offset_[c] + cursor[c]++] = BinnedPoint{input.points_odom[tp.index], tp.range_m};
  }
  std::fill(passes_.begin(), passes_.end(), 0u);
}

void GeometryFrameProcessor::traceRays(const FrameWindow& w, const CellBox& occupied, const Eigen::Vector3f& cam) {
  // One 2-D traversal per point gives both the cells' pass-throughs and the
  // voxel columns' passes (the ray's height range within each column).
  const int n = window_;
  const int layers = layers_;
  const float cam_u = w.u(cam.x());
  const float cam_v = w.v(cam.y());
  const float cam_layer = w.layer(cam.z());
  const float layers_f = static_cast<float>(layers);
  const bool infinite_columns = config_.pass_through == PassThroughRule::kInfiniteColumn;
  const std::size_t diff_stride = static_cast<std::size_t>(layers + 1);
  const std::uint32_t* count = count_.data();
  std::uint32_t* passes = passes_.data();
  const float* top = top_layer_.data();
  std::uint32_t* hits = hits_.data();
  std::int32_t* diff = pass_diff_.data();
  for (const TracePoint& tp : trace_) {
    const float dz = tp.layer - cam_layer;
    traverseCells(cam_u, cam_v, tp.u, tp.v, occupied, [&](int ix, int iy, float t_in, float t_out, bool at_point) {
      const std::size_t c = static_cast<std::size_t>(iy * n + ix);
      if (count[c] == 0) return;  // no record for this column
      const float za = cam_layer + dz * t_in;
      const float zb = at_point ? tp.layer : cam_layer + dz * t_out;  // exact at the point: hit within its passes
      const float lo = std::min(za, zb);
      const float hi = std::max(za, zb);
      if (!at_point && (infinite_columns || lo < top[c])) ++passes[c];
      if (hi >= 0.0f && lo < layers_f) {
        const int k_lo = lo <= 0.0f ? 0 : static_cast<int>(lo);
        const int k_hi = hi >= layers_f ? layers - 1 : static_cast<int>(hi);
        std::int32_t* column = diff + c * diff_stride;
        ++column[k_lo];
        --column[k_hi + 1];
      }
      if (at_point && tp.layer >= 0.0f && tp.layer < layers_f) {
        ++hits[c * static_cast<std::size_t>(layers) + static_cast<std::size_t>(tp.layer)];
      }
    });
  }
}

void GeometryFrameProcessor::addCellRecords(const GeometryFrameInput& input, const FrameWindow& w,
                                            const GroundPlane& plane, std::vector<CellRecord>& cells) {
  const int n = window_;
  for (int c = 0; c < n * n; ++c) {
    if (count_[static_cast<std::size_t>(c)] == 0) continue;
    CellRecord& record = cells.emplace_back();
    record.cell = {w.origin.ix + c % n, w.origin.iy + c / n};
    computeCellFeatures(c, plane, record);
    record.confidence = static_cast<float>(
        cellConfidence(grid::cellCenter(record.cell, config_.resolution_m), input.T_odom_camera, config_.confidence));
  }
}

void GeometryFrameProcessor::addVoxelFeatures(std::vector<CellRecord>& cells) {
  // The records are in window order, one per cell with points.
  std::size_t r = 0;
  for (int c = 0; c < window_ * window_; ++c) {
    if (count_[static_cast<std::size_t>(c)] != 0) computeVoxelFeatures(c, cells[r++]);
  }
}

void GeometryFrameProcessor::computeCellFeatures(int cell, const GroundPlane& plane, CellRecord& record) {
  const auto c = static_cast<std::size_t>(cell);
  const std::uint32_t begin = offset_[c];
  const std::uint32_t end = offset_[c + 1];
  const std::uint32_t count = end - begin;
  const double inv_ref = 1.0 / config_.range_reference_m;
  const float above_m = static_cast<float>(config_.above_ground_m);
  float z_min = std::numeric_limits<float>::infinity();
  float z_max = -std::numeric_limits<float>::infinity();
  double count_adj = 0.0, above_adj = 0.0, sum_z = 0.0, sum_z2 = 0.0;
  std::uint32_t above = 0;
  for (std::uint32_t i = begin; i < end; ++i) {
    const BinnedPoint& b = binned_[i];
    z_min = std::min(z_min, b.p_odom.z());
    z_max = std::max(z_max, b.p_odom.z());
    const double weight = b.range_m * inv_ref;  // H: compensate the lateral spread at range
    count_adj += weight;
    const float h = plane.heightAbove(b.p_odom);
    if (h >= above_m) {
      ++above;
      above_adj += weight;
      sum_z += h;
      sum_z2 += static_cast<double>(h) * h;
    }
  }
  const std::uint32_t passes = passes_[c];
  CellFeatures& f = record.features;
  f[kHeightVariation] = z_max - z_min;
  f[kSlope] = fitSlopeDeg(cell, record.cell);
  f[kPointCount] = static_cast<float>(count_adj);
  f[kPointCountAboveGround] = static_cast<float>(above_adj);
  f[kDensity] = static_cast<float>(static_cast<double>(count) / (static_cast<double>(count) + passes));
  if (above > 0) {
    const double mean = sum_z / above;
    f[kMeanZ] = static_cast<float>(mean);
    f[kStdZ] = static_cast<float>(std::sqrt(std::max(0.0, sum_z2 / above - mean * mean)));
  } else {
    f[kMeanZ] = 0.0f;
    f[kStdZ] = 0.0f;
  }
  f[kNgp] = static_cast<float>(100.0 * above / count);
  record.point_count = count;
  record.pass_count = passes;
}

float GeometryFrameProcessor::fitSlopeDeg(int cell, grid::CellIndex index) {
  const auto c = static_cast<std::size_t>(cell);
  const std::uint32_t begin = offset_[c];
  const std::uint32_t count = offset_[c + 1] - begin;
  if (count < 3) return 0.0f;
  // Evenly spaced subsample, relative to the first point (float precision).
  const Eigen::Vector3f ref = binned_[begin].p_odom;
  const auto max_points = static_cast<std::uint32_t>(config_.slope.max_points);
  const std::uint32_t m = std::min(count, max_points);
  sample_.clear();
  for (std::uint32_t i = 0; i < m; ++i) {
    const std::uint32_t k = count <= max_points ? i : static_cast<std::uint32_t>(std::uint64_t{i} * count / m);
    sample_.push_back(binned_[begin + k].p_odom - ref);
  }

  std::minstd_rand rng(cellSeed(config_.slope.seed, index));
  const float threshold = static_cast<float>(config_.slope.inlier_threshold_m);
  Eigen::Vector3f best_normal = Eigen::Vector3f::UnitZ();
  Eigen::Vector3f best_point = Eigen::Vector3f::Zero();
  std::uint32_t best_inliers = 0;
  for (int it = 0; it < config_.slope.iterations; ++it) {
    const std::uint32_t a = static_cast<std::uint32_t>(rng() % m);
    const std::uint32_t b = static_cast<std::uint32_t>(rng() % m);
    const std::uint32_t d = static_cast<std::uint32_t>(rng() % m);
    if (a == b || b == d || a == d) continue;
    Eigen::Vector3f normal = (sample_[b] - sample_[a]).cross(sample_[d] - sample_[a]);
    const float length = normal.norm();
    if (!(length > 1e-9f)) continue;  // collinear sample
    normal /= length;
    std::uint32_t inliers = 0;
    for (const Eigen::Vector3f& p : sample_) inliers += std::fabs(normal.dot(p - sample_[a])) < threshold ? 1u : 0u;
    if (inliers > best_inliers) {
      best_inliers = inliers;
      best_normal = normal;
      best_point = sample_[a];
    }
  }
  if (best_inliers < 3) return 0.0f;  // no plane: every sample was collinear

  // Least-squares refinement on the inliers (total least squares: the
  // covariance's smallest eigenvector).
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  std::uint32_t k = 0;
  for (const Eigen::Vector3f& p : sample_) {
    if (std::fabs(best_normal.dot(p - best_point)) < threshold) {
      mean += p;
      ++k;
    }
  }
  mean /= static_cast<float>(k);
  Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
  for (const Eigen::Vector3f& p : sample_) {
    if (std::fabs(best_normal.dot(p - best_point)) < threshold) {
      const Eigen::Vector3f q = p - mean;
      cov += q * q.transpose();
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig;
  eig.computeDirect(cov);
  Eigen::Vector3f normal = best_normal;
  // Collinear inliers leave the normal undetermined: keep RANSAC's.
  if (eig.eigenvalues()(1) > 1e-6f * std::max(eig.eigenvalues()(2), 1e-12f)) normal = eig.eigenvectors().col(0);
  const float cos_tilt = std::min(1.0f, std::fabs(normal.z()));
  return static_cast<float>(std::acos(cos_tilt) * 180.0 / std::numbers::pi);
}

void GeometryFrameProcessor::findNegativeObstacles(const GroundPlane& plane, const Eigen::Vector2f& camera_xy,
                                                   std::vector<CellRecord>& cells, FrameCounters& counters) {
  const NegativeObstacleConfig& config = config_.negative_obstacle;
  const int n = window_;
  std::fill(floor_.begin(), floor_.end(), std::numeric_limits<float>::quiet_NaN());
  std::fill(record_of_.begin(), record_of_.end(), -1);
  std::fill(hole_.begin(), hole_.end(), std::uint8_t{0});
  // 1. Floors. Records are in row-major window order: the record of a
  // window cell is found by counting the cells with points.
  std::int32_t r = 0;
  for (int c = 0; c < n * n; ++c) {
    const auto cu = static_cast<std::size_t>(c);
    if (count_[cu] == 0) continue;
    record_of_[cu] = r;
    CellRecord& record = cells[static_cast<std::size_t>(r++)];  // new this frame: floor_m, step_down_m are 0
    if (count_[cu] < static_cast<std::uint32_t>(config.min_points)) continue;
    heights_.clear();
    for (std::uint32_t i = offset_[cu]; i < offset_[cu + 1]; ++i) heights_.push_back(plane.heightAbove(binned_[i].p_odom));
    const auto k = static_cast<std::size_t>(std::floor(config.floor_quantile * static_cast<double>(heights_.size() - 1)));
    std::nth_element(heights_.begin(), heights_.begin() + static_cast<std::ptrdiff_t>(k), heights_.end());
    floor_[cu] = heights_[k];
    record.floor_m = heights_[k];
  }
  // 2. Step downs, and the candidates: deep, stepped into, near enough.
  const float min_depth = static_cast<float>(config.min_depth_m);
  const float min_step = static_cast<float>(config.min_step_m);
  const double max_range2 = config.max_range_m * config.max_range_m;
  for (int c = 0; c < n * n; ++c) {
    const auto cu = static_cast<std::size_t>(c);
    const float own = floor_[cu];
    if (std::isnan(own)) continue;
    const int ix = c % n;
    const int iy = c / n;
    float step = 0.0f;
    for (const auto& [dx, dy] : step_offsets_) {
      const int jx = ix + dx;
      const int jy = iy + dy;
      if (jx < 0 || jy < 0 || jx >= n || jy >= n) continue;
      const float neighbour = floor_[static_cast<std::size_t>(jy * n + jx)];
      if (!std::isnan(neighbour)) step = std::max(step, std::min(neighbour, 0.0f) - own);
    }
    CellRecord& record = cells[static_cast<std::size_t>(record_of_[cu])];
    record.step_down_m = step;
    if (own > -min_depth || step < min_step) continue;
    const Eigen::Vector2d centre = grid::cellCenter(record.cell, config_.resolution_m);
    if ((centre - camera_xy.cast<double>()).squaredNorm() <= max_range2) hole_[cu] = 1;
  }
  // 3. Groups of fewer than min_cells 8-connected candidates are dropped
  // (a breadth-first fill in the window's own buffers: process() does not
  // allocate once warm, which cv::connectedComponents would).
  for (int c = 0; c < n * n; ++c) {
    if (hole_[static_cast<std::size_t>(c)] != 1) continue;
    group_.clear();
    group_.push_back(c);
    hole_[static_cast<std::size_t>(c)] = 2;  // visited
    for (std::size_t g = 0; g < group_.size(); ++g) {
      const int ix = group_[g] % n;
      const int iy = group_[g] / n;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int jx = ix + dx;
          const int jy = iy + dy;
          if (jx < 0 || jy < 0 || jx >= n || jy >= n) continue;
          const auto j = static_cast<std::size_t>(jy * n + jx);
          if (hole_[j] != 1) continue;
          hole_[j] = 2;
          group_.push_back(jy * n + jx);
        }
      }
    }
    if (static_cast<int>(group_.size()) < config.min_cells) continue;
    for (int member : group_) {
      cells[static_cast<std::size_t>(record_of_[static_cast<std::size_t>(member)])].negative_obstacle = true;
    }
    counters.negative_obstacles += static_cast<std::uint32_t>(group_.size());
  }
}

void GeometryFrameProcessor::computeVoxelFeatures(int cell, CellRecord& record) {
  const auto c = static_cast<std::size_t>(cell);
  const int layers = layers_;
  const std::int32_t* diff = pass_diff_.data() + c * static_cast<std::size_t>(layers + 1);
  const std::uint32_t* hits = hits_.data() + c * static_cast<std::size_t>(layers);
  std::uint32_t* passes = column_passes_.data();
  std::int32_t running = 0;
  for (int k = 0; k < layers; ++k) {
    running += diff[k];
    passes[k] = static_cast<std::uint32_t>(running);
  }
  const double threshold = config_.voxel.ground_density_threshold;
  int ground = -1;
  for (int k = 0; k < layers && ground < 0; ++k) {
    if (passes[k] > 0 && hits[k] > threshold * passes[k]) ground = k;
  }
  for (int k = 0; k < layers && ground < 0; ++k) {
    if (hits[k] > 0) ground = k;
  }
  VoxelFeatures& v = record.voxel_features;
  v.fill(0.0f);
  if (ground < 0) return;

  struct Candidate {
    int layer = -1;
    float density = 0.0f;
    std::uint32_t passes = 0;
  };
  // Higher density first; ties: more passes, then lower (the scan goes up, so strict > keeps the lower).
  const auto better = [](const Candidate& a, const Candidate& b) {
    return b.layer < 0 || a.density > b.density || (a.density == b.density && a.passes > b.passes);
  };
  Candidate first, second;
  for (int k = ground + 1; k < layers; ++k) {
    if (passes[k] == 0) continue;
    const Candidate candidate{k, static_cast<float>(hits[k]) / static_cast<float>(passes[k]), passes[k]};
    if (better(candidate, first)) {
      second = first;
      first = candidate;
    } else if (better(candidate, second)) {
      second = candidate;
    }
  }
  if (first.layer < 0) return;
  const float layer_m = static_cast<float>(config_.voxel.height_m);
  v[kRhoMax] = first.density;
  v[kHeightRhoMax] = first.density > 0.0f ? static_cast<float>(first.layer - ground) * layer_m : 0.0f;
  v[kPassesRhoMax] = static_cast<float>(first.passes);
  if (second.layer >= 0) {
    v[kRhoSecond] = second.density;
    v[kHeightRhoSecond] = second.density > 0.0f ? static_cast<float>(second.layer - ground) * layer_m : 0.0f;
  }
}

}  // namespace farsight::geometry
