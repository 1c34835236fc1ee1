// The bus speaks what a ROS 2 node on rmw_cyclonedds speaks: DDS type names
// "<pkg>::msg::dds_::<Name>_" and XCDR1 little-endian data behind the
// encapsulation header 00 01 00 00. The expected bytes are computed here
// independently of Cyclone, by a plain CDR encoder.

#include <dds/dds.h>
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "common/bus/messages.hpp"
#include "common/bus/raw_reader.hpp"
#include "common/bus/sequence.hpp"
#include "common/bus/writer.hpp"
#include "tests/unit/bus/bus_test_util.hpp"

namespace farsight::bus {
namespace {

// Classic CDR (XCDR1), little-endian: primitives aligned to their size
// (relative to the start of the payload, after the 4-byte header), strings
// as uint32 length incl. NUL + bytes + NUL, sequences as uint32 count + elements.
class CdrEncoder {
 public:
  CdrEncoder() : bytes_{0x00, 0x01, 0x00, 0x00} {}
  template <typename T>
  void put(T value) {
    align(sizeof(T));
    const auto* p = reinterpret_cast<const std::uint8_t*>(&value);  // the test host is little-endian
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void putString(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
  }
  void putOctets(const std::vector<std::uint8_t>& v) {
    put<std::uint32_t>(static_cast<std::uint32_t>(v.size()));
    bytes_.insert(bytes_.end(), v.begin(), v.end());
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  void align(std::size_t n) {
    while ((bytes_.size() - 4) % n != 0) bytes_.push_back(0);
  }
  std::vector<std::uint8_t> bytes_;
};

std::string hex(const std::vector<std::uint8_t>& v) {
  std::string s;
  char buf[4];
  for (auto b : v) {
    std::snprintf(buf, sizeof buf, "%02x ", b);
    s += buf;
  }
  return s;
}

class WireFormatTest : public ::testing::Test {
 protected:
  // Writes `sample` on `topic` and returns its serialized form as received.
  template <typename T>
  std::vector<std::uint8_t> serialized(const std::string& topic, const T& sample) {
    Writer<T> writer(participant_, topic);
    RawReader raw(participant_, topic, MessageTraits<T>::descriptor());
    EXPECT_TRUE(writer.waitForReaders(1, std::chrono::seconds(5)));
    EXPECT_TRUE(writer.write(sample).ok());
    std::vector<std::uint8_t> out;
    test::waitUntil([&] {
      raw.take([&](const RawSample& s) { out.assign(s.cdr.begin(), s.cdr.end()); });
      return !out.empty();
    });
    return out;
  }

  test::TestDomain domain_;
  Participant participant_{ParticipantOptions{domain_.id(), "wire_format_test"}};
};

TEST(TypeNames, MatchWhatRmwCyclonedds2Registers) {
  EXPECT_STREQ(typeName<msg::Image>(), "sensor_msgs::msg::dds_::Image_");
  EXPECT_STREQ(typeName<msg::CameraInfo>(), "sensor_msgs::msg::dds_::CameraInfo_");
  EXPECT_STREQ(typeName<msg::PointCloud2>(), "sensor_msgs::msg::dds_::PointCloud2_");
  EXPECT_STREQ(typeName<msg::Imu>(), "sensor_msgs::msg::dds_::Imu_");
  EXPECT_STREQ(typeName<msg::OccupancyGrid>(), "nav_msgs::msg::dds_::OccupancyGrid_");
  EXPECT_STREQ(typeName<msg::Odometry>(), "nav_msgs::msg::dds_::Odometry_");
  EXPECT_STREQ(typeName<msg::Path>(), "nav_msgs::msg::dds_::Path_");
  EXPECT_STREQ(typeName<msg::Costmap>(), "nav2_msgs::msg::dds_::Costmap_");
  EXPECT_STREQ(typeName<msg::Octomap>(), "octomap_msgs::msg::dds_::Octomap_");
  EXPECT_STREQ(typeName<msg::DisparityImage>(), "stereo_msgs::msg::dds_::DisparityImage_");
  EXPECT_STREQ(typeName<msg::Twist>(), "geometry_msgs::msg::dds_::Twist_");
  EXPECT_STREQ(typeName<msg::PoseStamped>(), "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_STREQ(typeName<msg::Health>(), "farsight::msg::dds_::Health_");
}

TEST_F(WireFormatTest, TopicOnTheWireCarriesTheRosNameAndType) {
  Writer<msg::OccupancyGrid> writer(participant_, "map", QosOptions{QosProfile::kState});
  const dds_entity_t topic = participant_.topic(MessageTraits<msg::OccupancyGrid>::descriptor(), "rt/map");
  char type_name[128];
  char topic_name[128];
  ASSERT_GT(dds_get_type_name(topic, type_name, sizeof type_name), 0);  // returns the length
  ASSERT_GT(dds_get_name(topic, topic_name, sizeof topic_name), 0);
  EXPECT_STREQ(type_name, "nav_msgs::msg::dds_::OccupancyGrid_");
  EXPECT_STREQ(topic_name, "rt/map");
}

TEST_F(WireFormatTest, ImageSerializesAsXcdr1LittleEndian) {
  const std::string frame = "cam";
  const std::string encoding = "mono8";
  const std::vector<std::uint8_t> pixels{1, 2, 3, 4, 5, 6, 7, 8};
  msg::Image image{};
  image.header.stamp.sec = 1;
  image.header.stamp.nanosec = 2;
  image.header.frame_id = borrow(frame);
  image.height = 2;
  image.width = 4;
  image.encoding = borrow(encoding);
  image.is_bigendian = 0;
  image.step = 4;
  borrow(image.data, pixels);

  CdrEncoder expected;
  expected.put<std::int32_t>(1);
  expected.put<std::uint32_t>(2);
  expected.putString(frame);
  expected.put<std::uint32_t>(2);
  expected.put<std::uint32_t>(4);
  expected.putString(encoding);
  expected.put<std::uint8_t>(0);
  expected.put<std::uint32_t>(4);
  expected.putOctets(pixels);

  const auto actual = serialized("test/cdr_image", image);
  ASSERT_GE(actual.size(), 4u);
  EXPECT_EQ(actual[0], 0x00);
  EXPECT_EQ(actual[1], 0x01);  // CDR_LE
  EXPECT_EQ(hex(actual), hex(expected.bytes()));
}

TEST_F(WireFormatTest, OccupancyGridAlignsDoublesToEight) {
  const std::string frame = "map";
  const std::vector<std::int8_t> cells{0, 100, -1, 50};
  msg::OccupancyGrid grid{};
  grid.header.stamp.sec = 10;
  grid.header.frame_id = borrow(frame);
  grid.info.resolution = 0.2F;
  grid.info.width = 2;
  grid.info.height = 2;
  grid.info.origin.position.x = -1.5;
  grid.info.origin.orientation.w = 1.0;
  borrow(grid.data, cells);

  CdrEncoder expected;
  expected.put<std::int32_t>(10);
  expected.put<std::uint32_t>(0);
  expected.putString(frame);
  expected.put<std::int32_t>(0);  // map_load_time
  expected.put<std::uint32_t>(0);
  expected.put<float>(0.2F);
  expected.put<std::uint32_t>(2);
  expected.put<std::uint32_t>(2);
  for (double v : {-1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0}) expected.put<double>(v);  // pose: 8-byte aligned
  expected.put<std::uint32_t>(4);
  for (auto c : cells) expected.put<std::int8_t>(c);

  EXPECT_EQ(hex(serialized("test/cdr_grid", grid)), hex(expected.bytes()));
}

}  // namespace
}  // namespace farsight::bus
