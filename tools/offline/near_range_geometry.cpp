#include "tools/offline/near_range_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/learn/model_io.hpp"
#include "services/geometry/core/cell_classifier.hpp"

namespace farsight::offline {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// Ground distance of the farthest near-range point over its depth, for a
// field of view up to ~95 deg (horizontal distance <= depth / cos(fov / 2)).
constexpr double kGridExtentPerNearRange = 1.5;

geometry::GeometryConfig coveringGrid(const NearRangeGeometryConfig& c) {
  geometry::GeometryConfig g = c.geometry;
  g.grid_extent_m = kGridExtentPerNearRange * c.near_range_m;
  g.max_point_range_m = 2.0 * kGridExtentPerNearRange * c.near_range_m;  // never clips a near point
  return g;
}

// Rotation and origin of the ground-aligned frame G in the camera frame
// (see the header): rows of R_ground_camera are G's axes in camera coordinates.
struct GroundFrame {
  Eigen::Matrix3f R_ground_camera;
  Eigen::Vector3f foot_camera;  // G's origin
  float camera_height_m = 0.0f;
};

bool groundFrame(const appearance::CameraGroundPlane& plane, GroundFrame& out) {
  if (!plane.valid || !plane.normal.allFinite() || !std::isfinite(plane.offset_m)) return false;
  const double norm = plane.normal.norm();
  if (!(norm > 1e-9)) return false;
  const Eigen::Vector3d up = plane.normal / norm;
  const double height = plane.offset_m / norm;  // the camera's height above the plane
  Eigen::Vector3d forward = Eigen::Vector3d::UnitZ() - up * up.z();  // optical axis on the plane
  if (!(height > 0.0) || !(forward.norm() > 1e-3)) return false;  // below the ground, or looking straight down
  forward.normalize();
  const Eigen::Vector3d left = up.cross(forward);
  Eigen::Matrix3d R;
  R.row(0) = forward.transpose();
  R.row(1) = left.transpose();
  R.row(2) = up.transpose();
  out.R_ground_camera = R.cast<float>();
  out.foot_camera = (-up * height).cast<float>();
  out.camera_height_m = static_cast<float>(height);
  return true;
}

}  // namespace

Status NearRangeGeometryConfig::validate() const {
  if (!(std::isfinite(near_range_m) && near_range_m > 0.0)) return makeError("near_range_m: must be > 0");
  if (min_points_per_cell < 1) return makeError("min_points_per_cell: must be >= 1");
  if (!(reference_focal_px >= 0.0 && std::isfinite(reference_focal_px))) return makeError("reference_focal_px: must be >= 0");
  if (Status s = coveringGrid(*this).validate(); !s) {
    return makeError("geometry." + s.error().message + " (grid_extent_m = 1.5 near_range_m)");
  }
  return okStatus();
}

Result<NearRangeGeometry> NearRangeGeometry::create(const NearRangeGeometryConfig& config) {
  if (Status s = config.validate(); !s) return s.error();
  const std::string path = config.model_path.empty() ? geometry::defaultGeometryModelPath() : config.model_path;
  auto loaded = learn::loadMlpModel(path);
  if (!loaded) return makeError("model_path: " + loaded.error().message);
  return create(config, std::make_shared<const learn::MlpModel>(std::move(*loaded)));
}

Result<NearRangeGeometry> NearRangeGeometry::create(const NearRangeGeometryConfig& config,
                                                    std::shared_ptr<const learn::MlpModel> model) {
  if (Status s = config.validate(); !s) return s.error();
  if (!model) return makeError("model_path: no geometry model");
  if (model->input_names.size() != geometry::kCellFeatureCount || model->class_costs.size() != 4) {
    return makeError("model_path: the geometry model must take H's 8 features and give 4 classes");
  }
  auto processor = geometry::GeometryFrameProcessor::create(coveringGrid(config));
  if (!processor) return makeError("geometry." + processor.error().message);
  return NearRangeGeometry(config, std::move(model), std::move(*processor));
}

NearRangeGeometry::NearRangeGeometry(const NearRangeGeometryConfig& config,
                                     std::shared_ptr<const learn::MlpModel> model,
                                     geometry::GeometryFrameProcessor processor)
    : config_(config), model_(std::move(model)), processor_(std::move(processor)) {}

NearRangeGeometryResult NearRangeGeometry::compute(const appearance::AppearanceFrame& frame) {
  NearRangeGeometryResult out;
  const cv::Size size = frame.image_bgr.empty() ? frame.points_camera.size() : frame.image_bgr.size();
  out.cell_features.create(size, CV_32FC(geometry::kCellFeatureCount));
  std::fill_n(out.cell_features.ptr<float>(), out.cell_features.total() * geometry::kCellFeatureCount, kNaN);
  out.cost = cv::Mat::zeros(size, CV_8U);
  if (frame.points_camera.empty() || frame.points_camera.type() != CV_32FC3 || frame.points_camera.size() != size) {
    out.skip_reason = "no points of the image's size";
    return out;
  }
  GroundFrame g;
  if (!groundFrame(frame.ground, g)) {
    out.skip_reason = "no valid ground plane below the camera";
    return out;
  }

  points_ground_.clear();
  point_pixel_.clear();
  sampled_ground_.clear();
  out.subsample = config_.reference_focal_px > 0.0
                      ? std::max(1, static_cast<int>(std::lround(frame.camera.fx / config_.reference_focal_px)))
                      : 1;
  const float near = static_cast<float>(config_.near_range_m);
  for (int v = 0; v < size.height; ++v) {
    const auto* p = frame.points_camera.ptr<cv::Vec3f>(v);
    for (int u = 0; u < size.width; ++u) {
      const Eigen::Vector3f q(p[u][0], p[u][1], p[u][2]);
      if (!(q.z() > 0.0f && q.z() < near) || !q.allFinite()) continue;  // also rejects NaN
      points_ground_.push_back(g.R_ground_camera * (q - g.foot_camera));
      point_pixel_.push_back(v * size.width + u);
      if (u % out.subsample == 0 && v % out.subsample == 0) sampled_ground_.push_back(points_ground_.back());
    }
  }
  out.near_points = static_cast<int>(sampled_ground_.size());
  if (sampled_ground_.empty()) {
    out.skip_reason = "no points in the near range";
    return out;
  }

  geometry::GeometryFrameInput input;
  input.points_odom = sampled_ground_;
  Eigen::Isometry3f T_ground_camera = Eigen::Isometry3f::Identity();
  T_ground_camera.linear() = g.R_ground_camera;
  T_ground_camera.translation() = -g.R_ground_camera * g.foot_camera;
  input.T_odom_camera = T_ground_camera;
  input.T_odom_base = Eigen::Isometry3f::Identity();  // the control point: the camera's foot
  input.ground_plane_odom = geometry::GroundPlane{Eigen::Vector3f::UnitZ(), 0.0f};
  input.stamp_s = frame.stamp_s;
  if (Status s = processor_.process(input, output_); !s) {  // only a non-finite pose, which G never is
    out.skip_reason = "geometry: " + s.error().message;
    return out;
  }

  // H §II.A: standardised features -> MLP -> cost, for every cell with enough points.
  std::vector<int> kept;
  for (int i = 0; i < static_cast<int>(output_.cells.size()); ++i) {
    if (output_.cells[static_cast<std::size_t>(i)].point_count >= static_cast<std::uint32_t>(config_.min_points_per_cell)) {
      kept.push_back(i);
    }
  }
  Eigen::MatrixXf features(static_cast<Eigen::Index>(kept.size()), geometry::kCellFeatureCount);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const geometry::CellFeatures& f = output_.cells[static_cast<std::size_t>(kept[k])].features;
    for (int j = 0; j < geometry::kCellFeatureCount; ++j) features(static_cast<Eigen::Index>(k), j) = f[static_cast<std::size_t>(j)];
  }
  Eigen::VectorXf costs;
  if (!kept.empty()) {
    auto c = model_->costs(features);
    if (!c) {
      out.skip_reason = "geometry model: " + c.error().message;
      return out;
    }
    costs = std::move(*c);
  }
  cell_slot_.clear();
  for (std::size_t k = 0; k < kept.size(); ++k) {
    cell_slot_.emplace(output_.cells[static_cast<std::size_t>(kept[k])].cell, static_cast<int>(k));
  }
  out.cells = static_cast<int>(kept.size());

  const double res = processor_.config().resolution_m;
  auto* feature_px = out.cell_features.ptr<float>();
  auto* cost_px = out.cost.ptr<std::uint8_t>();
  for (std::size_t i = 0; i < points_ground_.size(); ++i) {
    const Eigen::Vector3f& p = points_ground_[i];
    const auto it = cell_slot_.find(grid::cellOf(p.x(), p.y(), res));
    if (it == cell_slot_.end()) continue;
    const auto k = static_cast<Eigen::Index>(it->second);
    const auto pixel = static_cast<std::size_t>(point_pixel_[i]);
    for (int j = 0; j < geometry::kCellFeatureCount; ++j) {
      feature_px[pixel * geometry::kCellFeatureCount + static_cast<std::size_t>(j)] = features(k, j);
    }
    cost_px[pixel] = static_cast<std::uint8_t>(std::clamp(std::lround(costs(k)), 1L, 255L));
    ++out.pixels;
  }
  return out;
}

NearRangeGeometryResult NearRangeGeometry::apply(appearance::AppearanceFrame& frame) {
  NearRangeGeometryResult r = compute(frame);
  frame.cell_features = r.cell_features;
  frame.label_cost = r.cost;
  return r;
}

}  // namespace farsight::offline
