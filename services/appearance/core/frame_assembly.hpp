#pragma once
// One head's frame as the live service receives it - the left image, its
// disparity, the camera, the pose, the ground plane stereo fitted and the
// geometry classifier's cells - turned into the AppearanceFrame the
// pipeline learns from (appearance_pipeline.hpp): per-pixel points from the
// disparity (common/disparity), and for every point within the near range
// the cost and H features of the geometry cell under it (H §II.B: the
// near range's cells teach the far field).
//
// A StereoFrameInput can be saved to and loaded from a file (OpenCV
// FileStorage: .yml, .yml.gz, .json), so a frame the service saw can be run
// again through `farsight predict appearance --frame FILE` and give the same
// cost image. Stateless; thread safe.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "common/core/result.hpp"
#include "common/grid/cell_index.hpp"
#include "services/appearance/core/appearance_learner.hpp"

namespace farsight::appearance {

// One cell of the geometry classifier's grid as the appearance learners'
// supervision (odom-aligned; farsight-geometry's CellFeatures): its cost on
// H's scale and H's eight features (order as geometry::kFeatureNames: height
// variation, slope, ...).
struct SupervisionCell {
  grid::CellIndex index;
  std::uint8_t cost = 0;
  std::array<float, 8> features{};
};

// A plane in base_link: n . p + d is a point's height above it [m].
struct BaseGroundPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset_m = 0.0;
};

struct StereoFrameInput {
  double stamp_s = 0.0;
  cv::Mat image_bgr;     // CV_8UC3, the head's left rectified image
  cv::Mat disparity_px;  // CV_32FC1, same size; non-finite or <= 0 = none
  double baseline_m = 0.0;  // of the stereo pair
  double focal_px = 0.0;    // f in the disparity's z = f b / d (DisparityImage.f); 0: camera.fx
  PinholeCamera camera;     // the left camera (from camera_info)
  Eigen::Isometry3d T_odom_base = Eigen::Isometry3d::Identity();    // the pose estimate at stamp_s
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();  // tf_static: base_link -> left optical
  std::optional<BaseGroundPlane> ground_base;  // none until stereo fitted one
  std::vector<SupervisionCell> cells;          // the geometry classifier's cells of this frame
  double cell_resolution_m = 0.2;
};

// A base_link plane in the camera's optical frame (valid when finite).
CameraGroundPlane groundPlaneInCamera(const BaseGroundPlane& ground_base, const Eigen::Isometry3d& T_base_camera);

// The input checked (sizes, types, finite numbers) and assembled: image,
// camera, T_odom_camera, the ground plane in the camera frame (invalid when
// none or not finite), points_camera, and label_cost / cell_features from
// the cells under the points within near_range_m of the camera. Errors name
// what is wrong.
Result<AppearanceFrame> assembleStereoFrame(const StereoFrameInput& input, double near_range_m);

// Files: every field of the input (write errors and missing or mistyped
// fields on reading are reported with the path).
Status saveStereoFrameInput(const StereoFrameInput& input, const std::string& path);
Result<StereoFrameInput> loadStereoFrameInput(const std::string& path);

}  // namespace farsight::appearance
