#pragma once
// The fixed frames a service test feeds a real service before any frame: a
// camera kCameraHeightM above base_link looking along x (optical z forward,
// x to the right, not tilted) on tf_static, and flat ground (z = 0 in
// base_link) as the head's ground plane. Both are state topics, so a
// service that subscribes later still gets them.
#include <string>

#include <Eigen/Geometry>

#include "common/bus/messages.hpp"
#include "common/bus/sequence.hpp"
#include "common/bus/writer.hpp"
#include "common/convert/pose.hpp"
#include "common/runtime/clock.hpp"

namespace farsight::test {

// The camera height_m above base_link, optical z along base x.
inline Eigen::Isometry3d levelCameraPose(double height_m) {
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
  T_base_camera.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T_base_camera.translation() = Eigen::Vector3d(0.0, 0.0, height_m);
  return T_base_camera;
}

// True when both samples were written.
inline bool publishLevelCamera(bus::Writer<msg::TFMessage>& tf_static, bus::Writer<msg::GroundPlane>& ground_plane,
                               double height_m, std::string base_frame, std::string optical_frame) {
  msg::TransformStamped transform =
      convert::toTransformMsg(levelCameraPose(height_m), base_frame, optical_frame, runtime::toTime(0.0));
  msg::TFMessage tf{};
  bus::borrow(tf.transforms, &transform, 1);
  msg::GroundPlane plane{};
  plane.header.frame_id = bus::borrow(base_frame);
  plane.normal[2] = 1.0;
  plane.valid = true;
  plane.inlier_ratio = 1.0F;
  return tf_static.write(tf).ok() && ground_plane.write(plane).ok();
}

}  // namespace farsight::test
