#include "common/convert/pose.hpp"

#include <cmath>

namespace farsight::convert {

msg::Pose toMsg(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.rotation());
  msg::Pose pose{};
  pose.position = toPointMsg(T.translation());
  pose.orientation.x = q.x();
  pose.orientation.y = q.y();
  pose.orientation.z = q.z();
  pose.orientation.w = q.w();
  return pose;
}

msg::Point toPointMsg(const Eigen::Vector3d& p) { return msg::Point{p.x(), p.y(), p.z()}; }
msg::Vector3 toVectorMsg(const Eigen::Vector3d& v) { return msg::Vector3{v.x(), v.y(), v.z()}; }

msg::TransformStamped toTransformMsg(const Eigen::Isometry3d& T_parent_child, const std::string& parent,
                                     const std::string& child, msg::Time stamp) {
  msg::TransformStamped t{};
  t.header.stamp = stamp;
  t.header.frame_id = const_cast<char*>(parent.c_str());  // borrowed for the write (bus/sequence.hpp)
  t.child_frame_id = const_cast<char*>(child.c_str());
  const msg::Pose pose = toMsg(T_parent_child);
  t.transform.translation = toVectorMsg(T_parent_child.translation());
  t.transform.rotation = pose.orientation;
  return t;
}

Result<Eigen::Isometry3d> fromMsg(const msg::Pose& pose) {
  const Eigen::Vector3d t = fromMsg(pose.position);
  Eigen::Quaterniond q(pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z);
  if (!t.allFinite() || !q.coeffs().allFinite()) return makeError("pose holds a non-finite value");
  const double norm = q.norm();
  // Tolerate float rounding from other stacks, refuse what is not a rotation at all.
  if (std::abs(norm - 1.0) > 1e-3) return makeError("pose orientation is not a unit quaternion (norm " + std::to_string(norm) + ")");
  q.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = t;
  return T;
}

Eigen::Vector3d fromMsg(const msg::Point& p) { return {p.x, p.y, p.z}; }
Eigen::Vector3d fromMsg(const msg::Vector3& v) { return {v.x, v.y, v.z}; }

}  // namespace farsight::convert
