#pragma once
// Structural checks a reader applies to every sample before a handler sees
// it: sizes that must agree (data length = step * height, ...) and numbers
// that must be finite. A sample that fails is rejected and counted, never
// passed on. Checks of meaning (an empty image, a zero baseline) belong to
// the service that knows what it needs.

#include <cstddef>

#include "common/bus/messages.hpp"
#include "common/core/result.hpp"

namespace farsight::bus {

// Types without specific rules are always structurally valid.
template <typename T>
Status validateMessage(const T&) {
  return okStatus();
}

Status validateMessage(const msg::Image& image);
Status validateMessage(const msg::CameraInfo& info);
Status validateMessage(const msg::PointCloud2& cloud);
Status validateMessage(const msg::OccupancyGrid& grid);
Status validateMessage(const msg::Costmap& costmap);
Status validateMessage(const msg::DisparityImage& disparity);
Status validateMessage(const msg::GroundPlane& plane);
Status validateMessage(const msg::CostGrid& grid);
Status validateMessage(const msg::CellFeatures& cells);
Status validateMessage(const msg::Odometry& odometry);
Status validateMessage(const msg::PoseStamped& pose);
Status validateMessage(const msg::Twist& twist);
Status validateMessage(const msg::Imu& imu);

// Bytes of bulk payload a sample carries (its largest sequences); readers
// refuse samples above their configured limit.
template <typename T>
std::size_t payloadBytes(const T&) {
  return sizeof(T);
}
std::size_t payloadBytes(const msg::Image& image);
std::size_t payloadBytes(const msg::PointCloud2& cloud);
std::size_t payloadBytes(const msg::OccupancyGrid& grid);
std::size_t payloadBytes(const msg::Costmap& costmap);
std::size_t payloadBytes(const msg::Octomap& octomap);
std::size_t payloadBytes(const msg::DisparityImage& disparity);
std::size_t payloadBytes(const msg::CostGrid& grid);
std::size_t payloadBytes(const msg::CellFeatures& cells);

// Bytes per pixel of a sensor_msgs/Image encoding (REP image_encodings), or 0 if unknown.
std::size_t bytesPerPixel(const char* encoding);

}  // namespace farsight::bus
