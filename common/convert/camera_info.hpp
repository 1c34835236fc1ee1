#pragma once
// sensor_msgs/CameraInfo of a rectified camera, both ways: K, R = I, P with
// Tx = -fx * baseline for the right camera of a pair, no distortion.

#include <cstdint>
#include <string>
#include <vector>

#include "common/bus/messages.hpp"

namespace farsight::convert {

struct RectifiedCamera {
  std::uint32_t width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // [px]
  double tx = 0;                           // P[3]: 0 for a left camera, -fx * baseline_m for a right one
};

// The message borrows `frame_id` and `distortion_storage` (five zeros).
msg::CameraInfo toCameraInfoMsg(const RectifiedCamera& camera, const std::string& frame_id, msg::Time stamp,
                                std::vector<double>& distortion_storage);

// The rectified projection a CameraInfo carries in P (a plain copy, kept after the sample).
RectifiedCamera fromCameraInfoMsg(const msg::CameraInfo& info);

}  // namespace farsight::convert
