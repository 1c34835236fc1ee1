#pragma once
// RobotFrames: the robot's pose estimate (rt/pose, in map) over the last
// seconds and the fixed sensor transforms (tf_static), kept up to date from
// the bus. What every service that places sensor data in `map` needs before
// it can use a frame (farsight-geometry, -appearance, -map).
//
// It subscribes on construction: construct it before subscribing to the
// sensor data, so that within one wake-up poses and transforms are drained
// first (the dispatcher drains in subscription order). A pose out of order
// or non-finite, and a bad transform, are rejected by the dispatcher's
// counted, rate-limited handler errors. Not thread safe: use it from the
// dispatcher thread only.
#include <functional>
#include <memory>

#include <Eigen/Geometry>

#include "common/bus/dispatcher.hpp"
#include "common/bus/participant.hpp"
#include "common/bus/reader.hpp"
#include "common/convert/transforms.hpp"
#include "common/spatial/pose_history.hpp"

namespace farsight::frames {

class RobotFrames {
 public:
  // Called after each accepted pose (e.g. to track the robot's position).
  using PoseCallback = std::function<void(double stamp_s, const Eigen::Isometry3d& T_map_base)>;

  RobotFrames(bus::Participant& participant, bus::Dispatcher& dispatcher, spatial::PoseHistory poses,
              PoseCallback on_pose = {});
  RobotFrames(const RobotFrames&) = delete;  // the subscriptions hold `this`
  RobotFrames& operator=(const RobotFrames&) = delete;

  const spatial::PoseHistory& poses() const { return poses_; }
  const convert::StaticTransforms& transforms() const { return transforms_; }

 private:
  spatial::PoseHistory poses_;
  convert::StaticTransforms transforms_;
  PoseCallback on_pose_;
  bus::Reader<msg::TFMessage> tf_reader_;
  bus::Reader<msg::PoseStamped> pose_reader_;
};

}  // namespace farsight::frames
