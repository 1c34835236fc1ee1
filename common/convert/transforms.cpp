#include "common/convert/transforms.hpp"

#include "common/bus/sequence.hpp"
#include "common/convert/pose.hpp"

namespace farsight::convert {

Status StaticTransforms::update(const msg::TFMessage& message) {
  std::string problems;
  for (const auto& t : bus::view(message.transforms)) {
    msg::Pose pose{};
    pose.position = msg::Point{t.transform.translation.x, t.transform.translation.y, t.transform.translation.z};
    pose.orientation = t.transform.rotation;
    const std::string child(bus::view(t.child_frame_id));
    auto T = fromMsg(pose);
    if (!T) {
      problems += (problems.empty() ? "" : "; ") + child + ": " + T.error().message;
      continue;
    }
    parent_of_[child] = Link{std::string(bus::view(t.header.frame_id)), *T};
  }
  if (!problems.empty()) return makeError("tf_static: " + problems);
  return okStatus();
}

std::optional<Eigen::Isometry3d> StaticTransforms::lookup(const std::string& parent, const std::string& child) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  std::string frame = child;
  for (std::size_t depth = 0; depth <= parent_of_.size(); ++depth) {  // bounded: a loop in the tree ends here
    if (frame == parent) return T;
    const auto it = parent_of_.find(frame);
    if (it == parent_of_.end()) return std::nullopt;
    T = it->second.T_parent_child * T;
    frame = it->second.parent;
  }
  return std::nullopt;
}

}  // namespace farsight::convert
