#pragma once
// geometry_msgs Pose / Point / Quaternion / Vector3 <-> Eigen.

#include <Eigen/Geometry>

#include <string>

#include "common/bus/messages.hpp"
#include "common/core/result.hpp"

namespace farsight::convert {

msg::Pose toMsg(const Eigen::Isometry3d& T);
msg::Point toPointMsg(const Eigen::Vector3d& p);
msg::Vector3 toVectorMsg(const Eigen::Vector3d& v);

// T_parent_child as a TransformStamped; borrows `parent` and `child`.
msg::TransformStamped toTransformMsg(const Eigen::Isometry3d& T_parent_child, const std::string& parent,
                                     const std::string& child, msg::Time stamp);

// Errors: non-finite values, or a quaternion too far from unit length to be a rotation.
Result<Eigen::Isometry3d> fromMsg(const msg::Pose& pose);
Eigen::Vector3d fromMsg(const msg::Point& p);
Eigen::Vector3d fromMsg(const msg::Vector3& v);

}  // namespace farsight::convert
