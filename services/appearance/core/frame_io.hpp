#pragma once
// Reading AppearanceFrames from files (the offline `farsight predict/eval
// appearance` path, issue #7):
//   - calibration: YAML (fx, fy, cx, cy, width, height, optional
//     ground_plane: [nx, ny, nz, d] in the camera optical frame; other keys
//     ignored) or ORFD's calib txt (cam_K: 3x3 row-major intrinsics);
//   - depth PNG: uint16, metres * 256, 0 = no depth (dense or sparse);
//   - the frame: image + depth + calibration -> image_bgr, camera,
//     points_camera (and the calibration's ground plane when it has one).
// Labels are not made here: see NearRangeLabeler. Stateless; thread safe.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/core/result.hpp"
#include "services/appearance/core/appearance_learner.hpp"

namespace farsight::appearance {

struct CameraCalibration {
  PinholeCamera camera;
  CameraGroundPlane ground;  // valid only when the file gives one
};

// Checks fx, fy > 0, width, height > 0 and finite centres; the error names the field.
Status validateCamera(const PinholeCamera& camera);

// YAML calibration. The ground plane's normal is normalised (and d scaled by
// the same factor); a zero or non-finite normal, or one pointing down
// (n.y > 0 in the optical frame), is an error naming ground_plane.
Result<CameraCalibration> loadCalibrationYaml(const std::string& path);
Result<CameraCalibration> parseCalibrationYaml(const std::string& yaml_text, const std::string& origin);

// ORFD calib txt ("cam_K: k00 k01 ... k22", other lines ignored). The txt
// carries no image size: width/height come from the caller (the image).
Result<CameraCalibration> loadOrfdCalibration(const std::string& path, int width, int height);
Result<CameraCalibration> parseOrfdCalibration(const std::string& text, const std::string& origin, int width, int height);

// .yaml/.yml -> YAML, .txt -> ORFD; width/height are used only for ORFD.
Result<CameraCalibration> loadCalibration(const std::string& path, int width, int height);

// Depth PNG -> CV_32F depth along the optical axis [m], NaN where there is none.
Result<cv::Mat> readDepthPng(const std::string& path);
// CV_16U (metres * 256, 0 = none) -> CV_32F metres, NaN where 0.
Result<cv::Mat> depthFromUint16(const cv::Mat& depth_u16);

// CV_32F depth [m] (non-finite or <= 0 = none) -> CV_32FC3 points in the
// optical frame, NaN where there is no depth. The depth must be camera-sized.
Result<cv::Mat> pointsFromDepth(const cv::Mat& depth_m, const PinholeCamera& camera);

// Decoded image (CV_8UC3 BGR) + depth (CV_32F metres, NaN = none) +
// calibration -> frame (image shared, not copied). Errors: wrong types,
// sizes that disagree with each other or the calibration.
Result<AppearanceFrame> makeAppearanceFrame(const cv::Mat& image_bgr, const cv::Mat& depth_m,
                                            const CameraCalibration& calibration, double stamp_s = 0.0);

// Image (any 8-bit colour PNG/JPEG, converted to BGR), depth PNG and
// calibration -> frame with image_bgr, camera, points_camera, the
// calibration's ground plane (possibly invalid) and stamp_s. Errors: missing
// or undecodable files, sizes that disagree with each other or the calibration.
Result<AppearanceFrame> loadAppearanceFrame(const std::string& image_path, const std::string& depth_path,
                                            const CameraCalibration& calibration, double stamp_s = 0.0);

// Frames of a sequence folder, in time order: either ORFD's layout
// (image_data/<t>.png, dense_depth/<t>.png, calib/<t>.txt) or a flat folder
// of <t>.png + <t>_depth.png (calib_path empty: use the caller's). Entries
// are sorted by name (ORFD's names are millisecond timestamps).
struct SequenceEntry {
  std::string image_path;
  std::string depth_path;
  std::string calib_path;  // empty when the folder has none for this frame
  std::string stem;        // file name without extension
};
Result<std::vector<SequenceEntry>> listSequence(const std::string& dir);

}  // namespace farsight::appearance
