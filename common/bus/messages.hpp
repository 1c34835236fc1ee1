#pragma once
// The generated bus types (idl/) and their traits: which topic descriptor
// serialises each C struct. Include this, not the generated headers.
//
// C type names follow idlc: module path joined by '_', so
// sensor_msgs::msg::dds_::Image_ is the C struct sensor_msgs_msg_dds__Image_.

#include <dds/dds.h>

#include <cstdint>

#include "builtin_interfaces.h"
#include "farsight.h"
#include "geometry_msgs.h"
#include "nav2_msgs.h"
#include "nav_msgs.h"
#include "octomap_msgs.h"
#include "sensor_msgs.h"
#include "std_msgs.h"
#include "stereo_msgs.h"
#include "tf2_msgs.h"

namespace farsight::msg {

// Short C++ names for the generated C structs.
using Time = builtin_interfaces_msg_dds__Time_;
using Header = std_msgs_msg_dds__Header_;
using Point = geometry_msgs_msg_dds__Point_;
using Vector3 = geometry_msgs_msg_dds__Vector3_;
using Quaternion = geometry_msgs_msg_dds__Quaternion_;
using Pose = geometry_msgs_msg_dds__Pose_;
using PoseStamped = geometry_msgs_msg_dds__PoseStamped_;
using Twist = geometry_msgs_msg_dds__Twist_;
using TwistStamped = geometry_msgs_msg_dds__TwistStamped_;
using Transform = geometry_msgs_msg_dds__Transform_;
using TransformStamped = geometry_msgs_msg_dds__TransformStamped_;
using TFMessage = tf2_msgs_msg_dds__TFMessage_;
using Image = sensor_msgs_msg_dds__Image_;
using CameraInfo = sensor_msgs_msg_dds__CameraInfo_;
using PointField = sensor_msgs_msg_dds__PointField_;
using PointCloud2 = sensor_msgs_msg_dds__PointCloud2_;
using Imu = sensor_msgs_msg_dds__Imu_;
using Odometry = nav_msgs_msg_dds__Odometry_;
using Path = nav_msgs_msg_dds__Path_;
using MapMetaData = nav_msgs_msg_dds__MapMetaData_;
using OccupancyGrid = nav_msgs_msg_dds__OccupancyGrid_;
using Costmap = nav2_msgs_msg_dds__Costmap_;
using CostmapMetaData = nav2_msgs_msg_dds__CostmapMetaData_;
using Octomap = octomap_msgs_msg_dds__Octomap_;
using DisparityImage = stereo_msgs_msg_dds__DisparityImage_;
using GroundPlane = farsight_msg_dds__GroundPlane_;
using Cell = farsight_msg_dds__Cell_;
using CellFeatures = farsight_msg_dds__CellFeatures_;
using CostGrid = farsight_msg_dds__CostGrid_;
using LethalThreshold = farsight_msg_dds__LethalThreshold_;
using BumperEvent = farsight_msg_dds__BumperEvent_;
using SlipSample = farsight_msg_dds__SlipSample_;
using SimStep = farsight_msg_dds__SimStep_;
using TopicHealth = farsight_msg_dds__TopicHealth_;
using Health = farsight_msg_dds__Health_;

// sensor_msgs/PointField datatype constants (kept out of the IDL: IDL
// keywords are case-insensitive, so a constant named INT8 cannot be declared).
namespace point_field {
inline constexpr std::uint8_t kInt8 = 1;
inline constexpr std::uint8_t kUint8 = 2;
inline constexpr std::uint8_t kInt16 = 3;
inline constexpr std::uint8_t kUint16 = 4;
inline constexpr std::uint8_t kInt32 = 5;
inline constexpr std::uint8_t kUint32 = 6;
inline constexpr std::uint8_t kFloat32 = 7;
inline constexpr std::uint8_t kFloat64 = 8;
}  // namespace point_field

}  // namespace farsight::msg

namespace farsight::bus {

// MessageTraits<T>::descriptor() is the idlc descriptor of bus type T. Only
// types registered below can be used with Topic/Reader/Writer.
template <typename T>
struct MessageTraits;

#define FARSIGHT_BUS_MESSAGE(CType)                                                  \
  template <>                                                                        \
  struct MessageTraits<CType> {                                                      \
    static const dds_topic_descriptor_t* descriptor() { return &CType##_desc; }      \
  }

FARSIGHT_BUS_MESSAGE(builtin_interfaces_msg_dds__Time_);
FARSIGHT_BUS_MESSAGE(std_msgs_msg_dds__Header_);
FARSIGHT_BUS_MESSAGE(geometry_msgs_msg_dds__Point_);
FARSIGHT_BUS_MESSAGE(geometry_msgs_msg_dds__Vector3_);
FARSIGHT_BUS_MESSAGE(geometry_msgs_msg_dds__Quaternion_);
FARSIGHT_BUS_MESSAGE(geometry_msgs_msg_dds__Pose_);
FARSIGHT_BUS_MESSAGE(geometry_msgs_msg_dds__PoseStamped_);
FARSIGHT_BUS_MESSAGE(geometry_msgs_msg_dds__Twist_);
FARSIGHT_BUS_MESSAGE(geometry_msgs_msg_dds__TwistStamped_);
FARSIGHT_BUS_MESSAGE(sensor_msgs_msg_dds__Image_);
FARSIGHT_BUS_MESSAGE(sensor_msgs_msg_dds__CameraInfo_);
FARSIGHT_BUS_MESSAGE(sensor_msgs_msg_dds__PointCloud2_);
FARSIGHT_BUS_MESSAGE(sensor_msgs_msg_dds__Imu_);
FARSIGHT_BUS_MESSAGE(nav_msgs_msg_dds__Odometry_);
FARSIGHT_BUS_MESSAGE(nav_msgs_msg_dds__Path_);
FARSIGHT_BUS_MESSAGE(nav_msgs_msg_dds__OccupancyGrid_);
FARSIGHT_BUS_MESSAGE(nav2_msgs_msg_dds__Costmap_);
FARSIGHT_BUS_MESSAGE(octomap_msgs_msg_dds__Octomap_);
FARSIGHT_BUS_MESSAGE(stereo_msgs_msg_dds__DisparityImage_);
FARSIGHT_BUS_MESSAGE(tf2_msgs_msg_dds__TFMessage_);
FARSIGHT_BUS_MESSAGE(farsight_msg_dds__GroundPlane_);
FARSIGHT_BUS_MESSAGE(farsight_msg_dds__CellFeatures_);
FARSIGHT_BUS_MESSAGE(farsight_msg_dds__CostGrid_);
FARSIGHT_BUS_MESSAGE(farsight_msg_dds__LethalThreshold_);
FARSIGHT_BUS_MESSAGE(farsight_msg_dds__BumperEvent_);
FARSIGHT_BUS_MESSAGE(farsight_msg_dds__SlipSample_);
FARSIGHT_BUS_MESSAGE(farsight_msg_dds__SimStep_);
FARSIGHT_BUS_MESSAGE(farsight_msg_dds__Health_);

#undef FARSIGHT_BUS_MESSAGE

// The DDS type name of T as registered on the wire, e.g. "sensor_msgs::msg::dds_::Image_".
template <typename T>
const char* typeName() {
  return MessageTraits<T>::descriptor()->m_typename;
}

}  // namespace farsight::bus
