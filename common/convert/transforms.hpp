#pragma once
// StaticTransforms: the tree of fixed frames received on tf_static
// (tf2_msgs/TFMessage), enough to look up a sensor's pose on the robot
// without a TF library. Not thread safe (use from the dispatcher thread).

#include <Eigen/Geometry>

#include <map>
#include <optional>
#include <string>

#include "common/bus/messages.hpp"
#include "common/core/result.hpp"

namespace farsight::convert {

class StaticTransforms {
 public:
  // Adds or replaces every transform in the message. Error: a non-finite or
  // non-rotation transform (the others are still taken).
  Status update(const msg::TFMessage& message);

  // Pose of `child` in `parent` (T_parent_child), following child -> parent
  // links; nullopt if `child` is not (yet) connected to `parent`.
  std::optional<Eigen::Isometry3d> lookup(const std::string& parent, const std::string& child) const;

  std::size_t size() const { return parent_of_.size(); }

 private:
  struct Link {
    std::string parent;
    Eigen::Isometry3d T_parent_child;
  };
  std::map<std::string, Link> parent_of_;
};

}  // namespace farsight::convert
