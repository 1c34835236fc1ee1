#pragma once
// Bus messages <-> stereo core types, for the farsight-stereo adapter.
// Pure functions, tested without a participant.

#include <string>
#include <vector>

#include "common/bus/messages.hpp"
#include "common/convert/camera_info.hpp"
#include "common/convert/point_cloud.hpp"
#include "services/stereo/core/ground_plane.hpp"
#include "services/stereo/core/point_cloud.hpp"
#include "services/stereo/core/stereo_pipeline.hpp"

namespace farsight::stereo {

// Rectified calibration from the left and right cameras' CameraInfo
// projections: baseline = -tx_right / fx_right, doffs = cx_right - cx_left.
// The disparity range covers depths from min_depth_m out. Errors: sizes that
// differ, a zero or negative baseline, non-positive focal length.
Result<StereoCalibration> calibrationFromCameras(const convert::RectifiedCamera& left,
                                                 const convert::RectifiedCamera& right, double min_depth_m);

// stereo_msgs/DisparityImage borrowing `disparity_px` (CV_32FC1, continuous).
msg::DisparityImage toMsg(const cv::Mat& disparity_px, const StereoCalibration& calibration,
                          const msg::Header& header);

// Fills `out` (reusing its buffer) with `cloud` as x, y, z, rgb.
void toCloud(const ColoredPointCloud& cloud, const std::string& frame_id, msg::Time stamp, convert::OutgoingCloud& out);

msg::GroundPlane toMsg(const GroundPlaneResult& result, GroundPlaneMethod method, const msg::Header& header);

}  // namespace farsight::stereo
