#pragma once
// sensor_msgs/PointCloud2 with x, y, z (float32) and rgb (float32 holding
// packed 0x00RRGGBB, as ROS / PCL lay it out), 16 bytes a point.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "common/bus/messages.hpp"
#include "common/core/result.hpp"

namespace farsight::convert {

struct ColoredPoint {
  Eigen::Vector3f position;  // in the cloud's frame [m]
  std::uint8_t r = 0, g = 0, b = 0;
};

// An unorganised cloud (height 1). A publisher that keeps one OutgoingCloud
// and assign()s every frame reuses its buffer: no allocation or page faults
// per frame once the largest cloud has been seen.
class OutgoingCloud {
 public:
  OutgoingCloud() { initFields(); }
  // `points` in `frame_id`.
  OutgoingCloud(const std::vector<ColoredPoint>& points, std::string frame_id, msg::Time stamp);
  // From parallel arrays: n positions and n packed r, g, b byte triplets.
  OutgoingCloud(std::size_t n, const Eigen::Vector3f* positions, const std::uint8_t* rgb_triplets,
                std::string frame_id, msg::Time stamp);
  // As the array constructor, reusing this cloud's storage.
  void assign(std::size_t n, const Eigen::Vector3f* positions, const std::uint8_t* rgb_triplets,
              const std::string& frame_id, msg::Time stamp);
  OutgoingCloud(const OutgoingCloud&) = delete;  // message() borrows members
  OutgoingCloud& operator=(const OutgoingCloud&) = delete;
  OutgoingCloud(OutgoingCloud&&) = default;
  OutgoingCloud& operator=(OutgoingCloud&&) = default;
  // Valid while this object lives and is not moved.
  const msg::PointCloud2& message();
  std::size_t size() const { return count_; }

 private:
  void initFields();
  void put(std::size_t i, const Eigen::Vector3f& p, std::uint8_t r, std::uint8_t g, std::uint8_t b);
  std::vector<std::uint8_t> data_;
  std::vector<std::string> names_{"x", "y", "z", "rgb"};
  std::vector<msg::PointField> fields_ = std::vector<msg::PointField>(4);
  std::string frame_id_;
  msg::Time stamp_{};
  std::size_t count_ = 0;
  msg::PointCloud2 message_{};
};

// Reads x, y, z and, when present, rgb (float32 or uint32 packed) from any
// field layout. Points with a non-finite coordinate are skipped and counted
// in `skipped` when given. Errors: missing x/y/z, non-float32 coordinates,
// big-endian data.
Result<std::vector<ColoredPoint>> readCloud(const msg::PointCloud2& cloud, std::size_t* skipped = nullptr);

}  // namespace farsight::convert
