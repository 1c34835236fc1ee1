#include "common/convert/point_cloud.hpp"

#include <cmath>
#include <cstring>
#include <optional>

#include "common/bus/sequence.hpp"

namespace farsight::convert {

OutgoingCloud::OutgoingCloud(const std::vector<ColoredPoint>& points, std::string frame_id, msg::Time stamp)
    : data_(points.size() * 16), frame_id_(std::move(frame_id)), stamp_(stamp), count_(points.size()) {
  initFields();
  for (std::size_t i = 0; i < points.size(); ++i) put(i, points[i].position, points[i].r, points[i].g, points[i].b);
}

OutgoingCloud::OutgoingCloud(std::size_t n, const Eigen::Vector3f* positions, const std::uint8_t* rgb_triplets,
                             std::string frame_id, msg::Time stamp) {
  initFields();
  assign(n, positions, rgb_triplets, frame_id, stamp);
}

void OutgoingCloud::assign(std::size_t n, const Eigen::Vector3f* positions, const std::uint8_t* rgb_triplets,
                           const std::string& frame_id, msg::Time stamp) {
  data_.resize(n * 16);  // keeps capacity: no reallocation once the largest cloud was seen
  frame_id_ = frame_id;
  stamp_ = stamp;
  count_ = n;
  for (std::size_t i = 0; i < n; ++i) {
    put(i, positions[i], rgb_triplets[3 * i], rgb_triplets[3 * i + 1], rgb_triplets[3 * i + 2]);
  }
}

void OutgoingCloud::initFields() {
  for (std::size_t i = 0; i < 4; ++i) {
    fields_[i].name = bus::borrow(names_[i]);
    fields_[i].offset = static_cast<std::uint32_t>(4 * i);
    fields_[i].datatype = msg::point_field::kFloat32;
    fields_[i].count = 1;
  }
}

void OutgoingCloud::put(std::size_t i, const Eigen::Vector3f& p, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  std::uint8_t* out = data_.data() + 16 * i;
  std::memcpy(out, p.data(), 12);
  const std::uint32_t rgb = (std::uint32_t{r} << 16) | (std::uint32_t{g} << 8) | b;
  std::memcpy(out + 12, &rgb, 4);  // the float's bits are the packed colour, as in PCL
}

const msg::PointCloud2& OutgoingCloud::message() {
  initFields();  // field names borrow names_, whose storage may have moved with this object
  message_ = msg::PointCloud2{};
  message_.header.stamp = stamp_;
  message_.header.frame_id = bus::borrow(frame_id_);
  message_.height = 1;
  message_.width = static_cast<std::uint32_t>(count_);
  bus::borrow(message_.fields, fields_);
  message_.is_bigendian = false;
  message_.point_step = 16;
  message_.row_step = static_cast<std::uint32_t>(16 * count_);
  bus::borrow(message_.data, data_);
  message_.is_dense = true;
  return message_;
}

Result<std::vector<ColoredPoint>> readCloud(const msg::PointCloud2& cloud, std::size_t* skipped) {
  if (cloud.is_bigendian) return makeError("big-endian point clouds are not supported");
  std::optional<std::uint32_t> x, y, z, rgb;
  for (const auto& f : bus::view(cloud.fields)) {
    const std::string_view name = bus::view(f.name);
    const bool is_float = f.datatype == msg::point_field::kFloat32;
    if (name == "x" || name == "y" || name == "z") {
      if (!is_float) return makeError("point field '" + std::string(name) + "' must be float32");
      (name == "x" ? x : name == "y" ? y : z) = f.offset;
    } else if ((name == "rgb" || name == "rgba") &&
               (is_float || f.datatype == msg::point_field::kUint32)) {
      rgb = f.offset;
    }
  }
  if (!x || !y || !z) return makeError("point cloud lacks an x, y or z field");
  const std::size_t n = std::size_t{cloud.width} * cloud.height;
  if (cloud.data._length < (cloud.height == 0 ? 0 : std::size_t{cloud.row_step} * (cloud.height - 1) + std::size_t{cloud.point_step} * cloud.width)) {
    return makeError("point cloud data is shorter than its size says");
  }
  std::vector<ColoredPoint> points;
  points.reserve(n);
  std::size_t bad = 0;
  for (std::uint32_t row = 0; row < cloud.height; ++row) {
    const std::uint8_t* base = cloud.data._buffer + std::size_t{row} * cloud.row_step;
    for (std::uint32_t col = 0; col < cloud.width; ++col) {
      const std::uint8_t* p = base + std::size_t{col} * cloud.point_step;
      ColoredPoint out;
      std::memcpy(&out.position.x(), p + *x, 4);
      std::memcpy(&out.position.y(), p + *y, 4);
      std::memcpy(&out.position.z(), p + *z, 4);
      if (!out.position.allFinite()) {
        ++bad;
        continue;
      }
      if (rgb) {
        std::uint32_t packed = 0;
        std::memcpy(&packed, p + *rgb, 4);
        out.r = static_cast<std::uint8_t>(packed >> 16);
        out.g = static_cast<std::uint8_t>(packed >> 8);
        out.b = static_cast<std::uint8_t>(packed);
      }
      points.push_back(out);
    }
  }
  if (skipped != nullptr) *skipped = bad;
  return points;
}

}  // namespace farsight::convert
