#include "common/robot_frames/robot_frames.hpp"

#include <stdexcept>

#include "common/bus/topics.hpp"
#include "common/convert/pose.hpp"
#include "common/runtime/clock.hpp"

namespace farsight::frames {

RobotFrames::RobotFrames(bus::Participant& participant, bus::Dispatcher& dispatcher, spatial::PoseHistory poses,
                         PoseCallback on_pose)
    : poses_(poses),
      on_pose_(std::move(on_pose)),
      tf_reader_(participant, topics::kTfStatic, bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kState, 16}}),
      pose_reader_(participant, topics::kPose, bus::ReaderOptions{bus::QosOptions{bus::QosProfile::kSensor, 64}}) {
  dispatcher.subscribe(tf_reader_, [this](const msg::TFMessage& m) {
    if (Status s = transforms_.update(m); !s) throw std::runtime_error(s.error().message);
  });
  dispatcher.subscribe(pose_reader_, [this](const msg::PoseStamped& m) {
    auto T = convert::fromMsg(m.pose);
    if (!T) throw std::runtime_error("pose: " + T.error().message);
    const double stamp_s = runtime::toSeconds(m.header.stamp);
    if (!poses_.add(stamp_s, *T)) throw std::runtime_error("pose: out of order or non-finite");
    if (on_pose_) on_pose_(stamp_s, *T);
  });
}

}  // namespace farsight::frames
