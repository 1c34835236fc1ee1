// Structural validation of samples, without a participant.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "common/bus/sequence.hpp"
#include "common/bus/validation.hpp"

namespace farsight::bus {
namespace {

TEST(Validation, ImageSizesMustAgree) {
  std::string enc = "rgb8";
  std::vector<std::uint8_t> data(4 * 3 * 2);
  msg::Image image{};
  image.encoding = borrow(enc);
  image.width = 4;
  image.height = 2;
  image.step = 12;
  borrow(image.data, data);
  EXPECT_TRUE(validateMessage(image).ok());
  image.step = 8;  // shorter than 4 px * 3 bytes
  image.data._length = 16;
  const Status s = validateMessage(image);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("step"), std::string::npos);
}

TEST(Validation, PointCloudFieldsMustFitThePoint) {
  std::string x = "x";
  std::vector<msg::PointField> fields(1);
  fields[0].name = borrow(x);
  fields[0].offset = 12;
  fields[0].datatype = msg::point_field::kFloat32;
  fields[0].count = 1;
  std::vector<std::uint8_t> data(16 * 3);
  msg::PointCloud2 cloud{};
  cloud.height = 1;
  cloud.width = 3;
  cloud.point_step = 16;
  cloud.row_step = 48;
  borrow(cloud.fields, fields);
  borrow(cloud.data, data);
  EXPECT_TRUE(validateMessage(cloud).ok());
  fields[0].offset = 14;
  EXPECT_FALSE(validateMessage(cloud).ok());
  fields[0].offset = 0;
  fields[0].datatype = 9;
  EXPECT_FALSE(validateMessage(cloud).ok());
}

TEST(Validation, NonFiniteCalibrationIsRejected) {
  msg::CameraInfo info{};
  EXPECT_TRUE(validateMessage(info).ok());
  info.k[0] = std::numeric_limits<double>::quiet_NaN();
  const Status s = validateMessage(info);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("non-finite"), std::string::npos);
}

TEST(Validation, GridSizesAndPlaneNormals) {
  std::vector<std::uint8_t> cost(6);
  msg::CostGrid grid{};
  grid.resolution_m = 0.2F;
  grid.width = 3;
  grid.height = 2;
  borrow(grid.cost, cost);
  EXPECT_TRUE(validateMessage(grid).ok());
  grid.width = 4;
  EXPECT_FALSE(validateMessage(grid).ok());

  msg::GroundPlane plane{};
  plane.valid = true;
  plane.normal[2] = 1.0;
  EXPECT_TRUE(validateMessage(plane).ok());
  plane.normal[2] = 0.5;
  EXPECT_FALSE(validateMessage(plane).ok());
  plane.normal[2] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(validateMessage(plane).ok());
}

}  // namespace
}  // namespace farsight::bus
