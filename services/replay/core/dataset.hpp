#pragma once
// Real recorded data as replayable frames (shared/data/README.md):
//  - Middlebury 2003 (imL.png, imR.png) and 2014 (im0.png, im1.png) scenes:
//    one rectified stereo pair each;
//  - ORFD RGB-D sequences (image_data/<t>.png, dense_depth/<t>.png,
//    calib/<t>.txt): an image, its metric depth and intrinsics per frame.
// scanDataset() lists the frames of any of these layouts under a folder;
// loadFrame() reads one, and a missing or malformed file is an error naming
// the path and the reason, so replay can report it and go on. Pure: no DDS.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

#include "common/core/result.hpp"

namespace farsight::replay {

enum class FrameKind { kStereoPair, kRgbd };

// Where one frame's files are.
struct FrameSource {
  FrameKind kind = FrameKind::kStereoPair;
  std::string name;        // scene name or ORFD timestamp
  std::string left_path;   // stereo: left image; RGB-D: the RGB image
  std::string right_path;  // stereo: right image
  std::string depth_path;  // RGB-D: uint16 depth, metres * 256, 0 = none
  std::string calib_path;  // RGB-D: cam_K ...; stereo 2014: calib.txt (optional)
  double stamp_s = 0.0;    // ORFD: from the file name [ms -> s]; stereo: 0
};

struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

struct StereoPairFrame {
  cv::Mat left_bgr, right_bgr;
  Intrinsics intrinsics;
  double baseline_m = 0;
  double doffs_px = 0;
  bool nominal_calibration = true;  // the dataset carries none: fx = width, baseline 0.16 m
};

struct RgbdFrame {
  cv::Mat image_bgr;
  cv::Mat depth_m;  // CV_32FC1, 0 where none
  Intrinsics intrinsics;
};

// Frames in replay order (scenes by name, ORFD by time). Error: the folder is
// missing or holds none of the known layouts.
Result<std::vector<FrameSource>> scanDataset(const std::string& dir);

Result<StereoPairFrame> loadStereoPair(const FrameSource& source);
Result<RgbdFrame> loadRgbd(const FrameSource& source);

// ORFD calib file: "cam_K: 9 numbers", other keys ignored.
Result<Intrinsics> parseOrfdCalib(const std::string& text, const std::string& path);

// Back-projects every pixel with depth in (0, max_depth_m] to the camera
// optical frame (x right, y down, z forward), with its colour, every
// `stride` pixels.
struct ColouredPoints {
  std::vector<Eigen::Vector3f> points_camera;
  std::vector<std::uint8_t> rgb;  // 3 per point
};
ColouredPoints depthToPoints(const RgbdFrame& frame, double max_depth_m, int stride);

}  // namespace farsight::replay
