// Two real processes over loopback DDS: this test and farsight-echo, which it
// starts. They discover each other, a 1 MiB Image and a PointCloud2 make the
// round trip through the echo byte for byte, a malformed sample is rejected
// and counted in the echo's health report while it keeps serving, and
// SIGTERM ends it cleanly.

#include <gtest/gtest.h>

#include <csignal>
#include <cstring>
#include <fstream>
#include <numeric>
#include <vector>

#include "common/bus/messages.hpp"
#include "common/bus/reader.hpp"
#include "common/bus/sequence.hpp"
#include "common/bus/writer.hpp"
#include "common/runtime/health.hpp"
#include "tests/support/binary_path.hpp"
#include "tests/unit/bus/bus_test_util.hpp"

namespace farsight {
namespace {

using std::chrono::seconds;

std::vector<std::uint8_t> pattern(std::size_t n, std::uint32_t seed) {
  std::vector<std::uint8_t> v(n);
  std::uint32_t x = seed;
  for (auto& b : v) {
    x = x * 1664525u + 1013904223u;  // LCG: every byte differs from a shifted copy
    b = static_cast<std::uint8_t>(x >> 24);
  }
  return v;
}

class EchoProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    echo_ = std::make_unique<test::ChildProcess>(
        test::binaryPath("farsight-echo"),
        std::vector<std::string>{"--domain", std::to_string(domain_.id()), "--instance", "itest"});
  }
  void TearDown() override {
    if (HasFailure()) std::cerr << "farsight-echo log:\n" << echo_->log();
  }

  test::TestDomain domain_;
  bus::Participant participant_{bus::ParticipantOptions{domain_.id(), "echo_process_test"}};
  std::unique_ptr<test::ChildProcess> echo_;
};

TEST_F(EchoProcessTest, RelaysImageAndPointCloudByteForByteAndExitsCleanly) {
  const bus::QosOptions qos{bus::QosProfile::kSensor, 8};
  bus::Writer<msg::Image> image_out(participant_, "echo/in/image", qos);
  bus::Writer<msg::PointCloud2> points_out(participant_, "echo/in/points", qos);
  bus::Reader<msg::Image> image_in(participant_, "echo/out/image", bus::ReaderOptions{qos});
  bus::Reader<msg::PointCloud2> points_in(participant_, "echo/out/points", bus::ReaderOptions{qos});
  ASSERT_TRUE(image_out.waitForReaders(1, seconds(20))) << "farsight-echo never subscribed";
  ASSERT_TRUE(points_out.waitForReaders(1, seconds(20)));
  ASSERT_TRUE(image_in.waitForWriters(1, seconds(20)));
  ASSERT_TRUE(points_in.waitForWriters(1, seconds(20)));

  // 1 MiB rgb8 image: 512 x 683 px is 1,049,088 bytes.
  const std::string encoding = "rgb8", camera = "left_optical";
  const auto pixels = pattern(512 * 3 * 683, 1);
  msg::Image image{};
  image.header.stamp.sec = 100;
  image.header.stamp.nanosec = 5;
  image.header.frame_id = bus::borrow(camera);
  image.width = 512;
  image.height = 683;
  image.encoding = bus::borrow(encoding);
  image.step = 512 * 3;
  bus::borrow(image.data, pixels);

  // An organised x, y, z, rgb cloud as ROS lays it out (16 bytes a point).
  const std::string base = "base_link";
  std::vector<std::string> names{"x", "y", "z", "rgb"};
  std::vector<msg::PointField> fields(4);
  for (std::uint32_t i = 0; i < 4; ++i) {
    fields[i].name = bus::borrow(names[i]);
    fields[i].offset = 4 * i;
    fields[i].datatype = msg::point_field::kFloat32;
    fields[i].count = 1;
  }
  const std::uint32_t width = 320, height = 240;
  const auto cloud_bytes = pattern(std::size_t{16} * width * height, 2);
  msg::PointCloud2 cloud{};
  cloud.header.frame_id = bus::borrow(base);
  cloud.height = height;
  cloud.width = width;
  bus::borrow(cloud.fields, fields);
  cloud.point_step = 16;
  cloud.row_step = 16 * width;
  bus::borrow(cloud.data, cloud_bytes);
  cloud.is_dense = false;

  ASSERT_TRUE(image_out.write(image).ok());
  ASSERT_TRUE(points_out.write(cloud).ok());

  bool image_ok = false, cloud_ok = false;
  test::takeAtLeast(image_in, 1, [&](const msg::Image& got) {
    EXPECT_EQ(got.header.stamp.sec, 100);
    EXPECT_EQ(got.header.stamp.nanosec, 5u);
    EXPECT_STREQ(got.header.frame_id, "left_optical");
    EXPECT_STREQ(got.encoding, "rgb8");
    EXPECT_EQ(got.width, 512u);
    EXPECT_EQ(got.height, 683u);
    EXPECT_EQ(got.step, 1536u);
    ASSERT_EQ(got.data._length, pixels.size());
    image_ok = std::memcmp(got.data._buffer, pixels.data(), pixels.size()) == 0;
  }, seconds(20));
  test::takeAtLeast(points_in, 1, [&](const msg::PointCloud2& got) {
    EXPECT_STREQ(got.header.frame_id, "base_link");
    ASSERT_EQ(got.fields._length, 4u);
    for (std::uint32_t i = 0; i < 4; ++i) {
      EXPECT_EQ(std::string_view(got.fields._buffer[i].name), names[i]);
      EXPECT_EQ(got.fields._buffer[i].offset, 4 * i);
      EXPECT_EQ(got.fields._buffer[i].datatype, msg::point_field::kFloat32);
    }
    EXPECT_EQ(got.point_step, 16u);
    EXPECT_EQ(got.row_step, 16 * width);
    ASSERT_EQ(got.data._length, cloud_bytes.size());
    cloud_ok = std::memcmp(got.data._buffer, cloud_bytes.data(), cloud_bytes.size()) == 0;
  }, seconds(20));
  EXPECT_TRUE(image_ok) << "image bytes differ after the round trip";
  EXPECT_TRUE(cloud_ok) << "point cloud bytes differ after the round trip";

  // A malformed image (data shorter than step * height) is refused by the
  // echo and counted; the echo keeps relaying.
  image.height = 700;
  ASSERT_TRUE(image_out.write(image).ok());
  image.height = 683;
  ASSERT_TRUE(image_out.write(image).ok());
  EXPECT_EQ(test::takeAtLeast(image_in, 1, [](const msg::Image& got) { EXPECT_EQ(got.height, 683u); }, seconds(20)),
            1u);

  bus::Reader<msg::Health> health(participant_, runtime::kHealthTopic,
                                  bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kState, 16}});
  bool counted = false;
  test::waitUntil([&] {
    health.take([&](const msg::Health& h) {
      if (std::string_view(h.instance) != "itest") return;
      for (const auto& t : bus::view(h.topics)) {
        if (std::string_view(t.topic) == "rt/echo/in/image" && t.samples_in == 3 && t.rejected == 1) counted = true;
      }
    });
    return counted;
  }, seconds(10));
  EXPECT_TRUE(counted) << "echo's health never reported 3 images in, 1 rejected";

  echo_->signal(SIGTERM);
  const auto code = echo_->wait(seconds(10));
  ASSERT_TRUE(code.has_value()) << "farsight-echo did not exit within 10 s of SIGTERM";
  EXPECT_EQ(*code, 0);
  EXPECT_NE(echo_->log().find("stopped cleanly"), std::string::npos);
}

TEST(EchoProcess, BadConfigurationExitsWithTheKeyNamed) {
  const std::string path = ::testing::TempDir() + "/echo_bad.yaml";
  std::ofstream(path) << "depth: 0\nin_prefx: a\n";
  test::ChildProcess echo(test::binaryPath("farsight-echo"), {"--config", path});
  const auto code = echo.wait(seconds(10));
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 2);
  EXPECT_NE(echo.log().find("depth: must be within 1..1000"), std::string::npos) << echo.log();
  EXPECT_NE(echo.log().find("in_prefx: unknown key"), std::string::npos) << echo.log();
}

TEST(EchoProcess, PrintsItsVersion) {
  test::ChildProcess echo(test::binaryPath("farsight-echo"), {"--version"});
  EXPECT_EQ(echo.wait(seconds(10)), 0);
}

}  // namespace
}  // namespace farsight
