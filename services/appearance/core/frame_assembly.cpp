#include "services/appearance/core/frame_assembly.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "common/disparity/disparity_points.hpp"

namespace farsight::appearance {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

Status validateInput(const StereoFrameInput& in) {
  if (in.image_bgr.empty() || in.image_bgr.type() != CV_8UC3) return makeError("frame: the image must be CV_8UC3 (BGR)");
  if (in.disparity_px.type() != CV_32FC1) return makeError("frame: the disparity must be CV_32FC1");
  if (in.disparity_px.size() != in.image_bgr.size()) {
    return makeError("frame: disparity " + std::to_string(in.disparity_px.cols) + "x" +
                     std::to_string(in.disparity_px.rows) + " and image " + std::to_string(in.image_bgr.cols) + "x" +
                     std::to_string(in.image_bgr.rows) + " sizes differ");
  }
  if (in.camera.width != in.image_bgr.cols || in.camera.height != in.image_bgr.rows) {
    return makeError("frame: camera_info is " + std::to_string(in.camera.width) + "x" + std::to_string(in.camera.height) +
                     ", the image " + std::to_string(in.image_bgr.cols) + "x" + std::to_string(in.image_bgr.rows));
  }
  if (!std::isfinite(in.stamp_s)) return makeError("frame: stamp is not finite");
  if (!in.T_odom_base.matrix().allFinite()) return makeError("frame: the pose is not finite");
  if (!in.T_base_camera.matrix().allFinite()) return makeError("frame: the camera transform is not finite");
  if (!(in.cell_resolution_m > 0.0) || !std::isfinite(in.cell_resolution_m)) {
    return makeError("frame: cell resolution must be finite and > 0");
  }
  return okStatus();
}

// label_cost and cell_features of every point within the near range whose
// odom cell the geometry classifier reported.
void labelFromCells(const StereoFrameInput& in, double near_range_m, AppearanceFrame& frame) {
  std::unordered_map<grid::CellIndex, const SupervisionCell*, grid::CellIndexHash> by_index;
  for (const SupervisionCell& c : in.cells) by_index.emplace(c.index, &c);
  frame.label_cost = cv::Mat::zeros(frame.image_bgr.size(), CV_8U);
  frame.cell_features.create(frame.image_bgr.size(), CV_32FC(8));  // continuous; cv::Scalar has only 4 channels for setTo
  std::fill_n(frame.cell_features.ptr<float>(), frame.cell_features.total() * 8, kNaN);
  const double near_sq = near_range_m * near_range_m;
  for (int v = 0; v < frame.points_camera.rows; ++v) {
    const auto* p_row = frame.points_camera.ptr<cv::Vec3f>(v);
    auto* l_row = frame.label_cost.ptr<std::uint8_t>(v);
    auto* f_row = frame.cell_features.ptr<float>(v);
    for (int u = 0; u < frame.points_camera.cols; ++u) {
      if (!std::isfinite(p_row[u][2])) continue;
      const Eigen::Vector3d p(p_row[u][0], p_row[u][1], p_row[u][2]);
      if (p.squaredNorm() > near_sq) continue;
      const Eigen::Vector3d p_odom = frame.T_odom_camera * p;
      const auto it = by_index.find(grid::cellOf(p_odom.x(), p_odom.y(), in.cell_resolution_m));
      if (it == by_index.end()) continue;
      l_row[u] = std::max<std::uint8_t>(1, it->second->cost);
      std::copy(it->second->features.begin(), it->second->features.end(), f_row + 8 * u);
    }
  }
}

}  // namespace

// n_b . (R p_c + t) + d = (R^T n_b) . p_c + (n_b . t + d)
CameraGroundPlane groundPlaneInCamera(const BaseGroundPlane& ground_base, const Eigen::Isometry3d& T_base_camera) {
  CameraGroundPlane ground;
  ground.normal = T_base_camera.linear().transpose() * ground_base.normal;
  ground.offset_m = ground_base.offset_m + ground_base.normal.dot(T_base_camera.translation());
  ground.valid = ground.normal.allFinite() && std::isfinite(ground.offset_m);
  return ground;
}

Result<AppearanceFrame> assembleStereoFrame(const StereoFrameInput& in, double near_range_m) {
  if (Status s = validateInput(in); !s) return s.error();
  disparity::DisparityCamera camera{in.camera.fx, in.camera.fy, in.camera.cx, in.camera.cy, in.baseline_m};
  camera.depth_focal_px = in.focal_px;
  auto points = disparity::disparityToOpticalPoints(in.disparity_px, camera);
  if (!points) return makeError("frame: " + points.error().message);
  AppearanceFrame frame;
  frame.stamp_s = in.stamp_s;
  frame.image_bgr = in.image_bgr;
  frame.camera = in.camera;
  frame.T_odom_camera = in.T_odom_base * in.T_base_camera;
  frame.stereo_baseline_m = in.baseline_m;
  if (in.ground_base) frame.ground = groundPlaneInCamera(*in.ground_base, in.T_base_camera);
  frame.points_camera = std::move(*points);
  labelFromCells(in, near_range_m, frame);
  return frame;
}

// ---- files ------------------------------------------------------------------

namespace {

cv::Mat toMat(const Eigen::Isometry3d& T) {
  cv::Mat m(4, 4, CV_64F);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m.at<double>(r, c) = T.matrix()(r, c);
  }
  return m;
}

bool fromMat(const cv::Mat& m, Eigen::Isometry3d& T) {
  if (m.rows != 4 || m.cols != 4 || m.type() != CV_64F) return false;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = m.at<double>(r, c);
  }
  return true;
}

}  // namespace

Status saveStereoFrameInput(const StereoFrameInput& in, const std::string& path) {
  try {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    if (!fs.isOpened()) return makeError(path + ": cannot write");
    fs << "stamp_s" << in.stamp_s << "image_bgr" << in.image_bgr << "disparity_px" << in.disparity_px
       << "baseline_m" << in.baseline_m << "focal_px" << in.focal_px;
    fs << "camera" << "{" << "fx" << in.camera.fx << "fy" << in.camera.fy << "cx" << in.camera.cx << "cy" << in.camera.cy
       << "width" << in.camera.width << "height" << in.camera.height << "}";
    fs << "T_odom_base" << toMat(in.T_odom_base) << "T_base_camera" << toMat(in.T_base_camera);
    fs << "has_ground" << static_cast<int>(in.ground_base.has_value());
    if (in.ground_base) {
      fs << "ground_normal" << std::vector<double>{in.ground_base->normal.x(), in.ground_base->normal.y(), in.ground_base->normal.z()}
         << "ground_offset_m" << in.ground_base->offset_m;
    }
    fs << "cell_resolution_m" << in.cell_resolution_m;
    // The cells as one matrix, a row per cell: ix, iy, cost, features[8].
    cv::Mat cells(static_cast<int>(in.cells.size()), 11, CV_64F);
    for (int i = 0; i < cells.rows; ++i) {
      const SupervisionCell& c = in.cells[static_cast<std::size_t>(i)];
      auto* row = cells.ptr<double>(i);
      row[0] = c.index.ix;
      row[1] = c.index.iy;
      row[2] = c.cost;
      for (int j = 0; j < 8; ++j) row[3 + j] = c.features[static_cast<std::size_t>(j)];
    }
    fs << "cells" << cells;
  } catch (const cv::Exception& e) {
    return makeError(path + ": " + e.what());
  }
  return okStatus();
}

Result<StereoFrameInput> loadStereoFrameInput(const std::string& path) {
  StereoFrameInput in;
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) return makeError(path + ": cannot read a frame file");
    const auto need = [&](const char* key) -> Result<cv::FileNode> {
      cv::FileNode n = fs[key];
      if (n.empty()) return makeError(path + ": no '" + key + "'");
      return n;
    };
    for (const char* key : {"stamp_s", "image_bgr", "disparity_px", "baseline_m", "focal_px", "camera", "T_odom_base", "T_base_camera",
                            "has_ground", "cell_resolution_m", "cells"}) {
      if (auto n = need(key); !n) return n.error();
    }
    fs["stamp_s"] >> in.stamp_s;
    fs["image_bgr"] >> in.image_bgr;
    fs["disparity_px"] >> in.disparity_px;
    fs["baseline_m"] >> in.baseline_m;
    fs["focal_px"] >> in.focal_px;
    const cv::FileNode cam = fs["camera"];
    cam["fx"] >> in.camera.fx;
    cam["fy"] >> in.camera.fy;
    cam["cx"] >> in.camera.cx;
    cam["cy"] >> in.camera.cy;
    cam["width"] >> in.camera.width;
    cam["height"] >> in.camera.height;
    cv::Mat T;
    fs["T_odom_base"] >> T;
    if (!fromMat(T, in.T_odom_base)) return makeError(path + ": T_odom_base must be a 4x4 double matrix");
    fs["T_base_camera"] >> T;
    if (!fromMat(T, in.T_base_camera)) return makeError(path + ": T_base_camera must be a 4x4 double matrix");
    int has_ground = 0;
    fs["has_ground"] >> has_ground;
    if (has_ground != 0) {
      std::vector<double> n;
      fs["ground_normal"] >> n;
      if (n.size() != 3) return makeError(path + ": ground_normal must have 3 values");
      in.ground_base = BaseGroundPlane{Eigen::Vector3d(n[0], n[1], n[2]), 0.0};
      if (auto off = need("ground_offset_m"); !off) return off.error();
      fs["ground_offset_m"] >> in.ground_base->offset_m;
    }
    fs["cell_resolution_m"] >> in.cell_resolution_m;
    cv::Mat cells;
    fs["cells"] >> cells;
    if (!cells.empty() && (cells.cols != 11 || cells.type() != CV_64F)) {
      return makeError(path + ": cells must be an N x 11 double matrix (ix, iy, cost, 8 features)");
    }
    for (int i = 0; i < cells.rows; ++i) {
      const auto* row = cells.ptr<double>(i);
      SupervisionCell c;
      c.index = {static_cast<int>(row[0]), static_cast<int>(row[1])};
      c.cost = static_cast<std::uint8_t>(std::clamp(row[2], 0.0, 255.0));
      for (int j = 0; j < 8; ++j) c.features[static_cast<std::size_t>(j)] = static_cast<float>(row[3 + j]);
      in.cells.push_back(c);
    }
  } catch (const cv::Exception& e) {
    return makeError(path + ": " + e.what());
  }
  return in;
}

}  // namespace farsight::appearance
