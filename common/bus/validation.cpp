#include "common/bus/validation.hpp"

#include <cmath>
#include <cstring>
#include <string>
#include <string_view>

#include "common/bus/sequence.hpp"

namespace farsight::bus {
namespace {

std::string str(std::uint64_t v) { return std::to_string(v); }

template <typename Array>
bool allFinite(const Array& values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

bool finitePose(const msg::Pose& pose) {
  const double v[] = {pose.position.x,    pose.position.y,    pose.position.z,   pose.orientation.x,
                      pose.orientation.y, pose.orientation.z, pose.orientation.w};
  return allFinite(v);
}

Status checkGridSize(const char* what, std::size_t length, std::uint64_t width, std::uint64_t height) {
  if (length != width * height) {
    return makeError(std::string(what) + " has " + str(length) + " cells, expected width*height = " +
                     str(width) + "*" + str(height));
  }
  return okStatus();
}

std::size_t pointFieldSize(std::uint8_t datatype) {
  switch (datatype) {
    case msg::point_field::kInt8:
    case msg::point_field::kUint8: return 1;
    case msg::point_field::kInt16:
    case msg::point_field::kUint16: return 2;
    case msg::point_field::kInt32:
    case msg::point_field::kUint32:
    case msg::point_field::kFloat32: return 4;
    case msg::point_field::kFloat64: return 8;
    default: return 0;
  }
}

}  // namespace

std::size_t bytesPerPixel(const char* encoding) {
  const std::string_view e = view(encoding);
  if (e == "mono8" || e == "8UC1") return 1;
  if (e == "mono16" || e == "16UC1" || e == "16SC1") return 2;
  if (e == "rgb8" || e == "bgr8" || e == "8UC3") return 3;
  if (e == "rgba8" || e == "bgra8" || e == "8UC4") return 4;
  if (e == "32FC1" || e == "32SC1") return 4;
  if (e == "64FC1") return 8;
  if (e == "rgb16" || e == "bgr16" || e == "16UC3") return 6;
  if (e == "32FC3") return 12;
  return 0;
}

Status validateMessage(const msg::Image& image) {
  const std::uint64_t expected = std::uint64_t{image.step} * image.height;
  if (image.data._length != expected) {
    return makeError("image data has " + str(image.data._length) + " bytes, expected step*height = " +
                     str(image.step) + "*" + str(image.height));
  }
  const std::size_t bpp = bytesPerPixel(image.encoding);
  if (bpp != 0 && image.step < std::uint64_t{image.width} * bpp) {
    return makeError("image step " + str(image.step) + " is shorter than width*" + str(bpp) + " for encoding '" +
                     std::string(view(image.encoding)) + "'");
  }
  return okStatus();
}

Status validateMessage(const msg::CameraInfo& info) {
  if (!allFinite(info.k) || !allFinite(info.p) || !allFinite(info.r)) {
    return makeError("camera_info K, R or P holds a non-finite value");
  }
  for (double d : view(info.d)) {
    if (!std::isfinite(d)) return makeError("camera_info distortion holds a non-finite value");
  }
  return okStatus();
}

Status validateMessage(const msg::PointCloud2& cloud) {
  const std::uint64_t expected = std::uint64_t{cloud.row_step} * cloud.height;
  if (cloud.data._length != expected) {
    return makeError("point cloud data has " + str(cloud.data._length) + " bytes, expected row_step*height = " +
                     str(cloud.row_step) + "*" + str(cloud.height));
  }
  if (cloud.row_step < std::uint64_t{cloud.point_step} * cloud.width) {
    return makeError("point cloud row_step " + str(cloud.row_step) + " < point_step*width");
  }
  for (const auto& field : view(cloud.fields)) {
    const std::size_t size = pointFieldSize(field.datatype);
    if (size == 0) {
      return makeError("point field '" + std::string(view(field.name)) + "' has unknown datatype " +
                       str(field.datatype));
    }
    if (std::uint64_t{field.offset} + size * std::max<std::uint32_t>(field.count, 1) > cloud.point_step) {
      return makeError("point field '" + std::string(view(field.name)) + "' extends beyond point_step " +
                       str(cloud.point_step));
    }
  }
  return okStatus();
}

Status validateMessage(const msg::OccupancyGrid& grid) {
  if (!(grid.info.resolution > 0.0F) || !std::isfinite(grid.info.resolution)) {
    return makeError("occupancy grid resolution must be a positive number");
  }
  return checkGridSize("occupancy grid", grid.data._length, grid.info.width, grid.info.height);
}

Status validateMessage(const msg::Costmap& costmap) {
  if (!(costmap.metadata.resolution > 0.0F) || !std::isfinite(costmap.metadata.resolution)) {
    return makeError("costmap resolution must be a positive number");
  }
  return checkGridSize("costmap", costmap.data._length, costmap.metadata.size_x, costmap.metadata.size_y);
}

Status validateMessage(const msg::DisparityImage& disparity) {
  if (view(disparity.image.encoding) != "32FC1") {
    return makeError("disparity image encoding must be 32FC1, got '" +
                     std::string(view(disparity.image.encoding)) + "'");
  }
  return validateMessage(disparity.image);
}

Status validateMessage(const msg::GroundPlane& plane) {
  const double v[] = {plane.normal[0], plane.normal[1], plane.normal[2], plane.offset_m};
  if (!allFinite(v)) return makeError("ground plane holds a non-finite value");
  if (plane.valid) {
    const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (std::abs(norm - 1.0) > 1e-3) return makeError("ground plane normal is not a unit vector");
  }
  return okStatus();
}

Status validateMessage(const msg::CostGrid& grid) {
  if (!(grid.resolution_m > 0.0F) || !std::isfinite(grid.resolution_m)) {
    return makeError("cost grid resolution must be a positive number");
  }
  if (Status s = checkGridSize("cost grid cost", grid.cost._length, grid.width, grid.height); !s) return s;
  if (grid.confidence._length != 0) {
    if (Status s = checkGridSize("cost grid confidence", grid.confidence._length, grid.width, grid.height); !s) {
      return s;
    }
  }
  if (grid.flags._length != 0) {
    if (Status s = checkGridSize("cost grid flags", grid.flags._length, grid.width, grid.height); !s) return s;
  }
  return okStatus();
}

Status validateMessage(const msg::CellFeatures& cells) {
  if (!(cells.resolution_m > 0.0F) || !std::isfinite(cells.resolution_m)) {
    return makeError("cell batch resolution must be a positive number");
  }
  if (!finitePose(cells.robot_pose)) return makeError("cell batch robot pose holds a non-finite value");
  return okStatus();
}

Status validateMessage(const msg::Odometry& odometry) {
  if (!finitePose(odometry.pose.pose)) return makeError("odometry pose holds a non-finite value");
  const auto& t = odometry.twist.twist;
  const double v[] = {t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z};
  if (!allFinite(v)) return makeError("odometry twist holds a non-finite value");
  return okStatus();
}

Status validateMessage(const msg::PoseStamped& pose) {
  if (!finitePose(pose.pose)) return makeError("pose holds a non-finite value");
  return okStatus();
}

Status validateMessage(const msg::Twist& twist) {
  const double v[] = {twist.linear.x,  twist.linear.y,  twist.linear.z,
                      twist.angular.x, twist.angular.y, twist.angular.z};
  if (!allFinite(v)) return makeError("twist holds a non-finite value");
  return okStatus();
}

Status validateMessage(const msg::Imu& imu) {
  const double v[] = {imu.orientation.x,         imu.orientation.y,         imu.orientation.z,
                      imu.orientation.w,         imu.angular_velocity.x,    imu.angular_velocity.y,
                      imu.angular_velocity.z,    imu.linear_acceleration.x, imu.linear_acceleration.y,
                      imu.linear_acceleration.z};
  if (!allFinite(v)) return makeError("imu sample holds a non-finite value");
  return okStatus();
}

std::size_t payloadBytes(const msg::Image& image) { return image.data._length; }
std::size_t payloadBytes(const msg::PointCloud2& cloud) { return cloud.data._length; }
std::size_t payloadBytes(const msg::OccupancyGrid& grid) { return grid.data._length; }
std::size_t payloadBytes(const msg::Costmap& costmap) { return costmap.data._length; }
std::size_t payloadBytes(const msg::Octomap& octomap) { return octomap.data._length; }
std::size_t payloadBytes(const msg::DisparityImage& disparity) { return disparity.image.data._length; }
std::size_t payloadBytes(const msg::CostGrid& grid) {
  return grid.cost._length + grid.confidence._length + grid.flags._length;
}
std::size_t payloadBytes(const msg::CellFeatures& cells) { return cells.cells._length * sizeof(msg::Cell); }

}  // namespace farsight::bus
