#include "common/convert/camera_info.hpp"

#include "common/bus/sequence.hpp"

namespace farsight::convert {

msg::CameraInfo toCameraInfoMsg(const RectifiedCamera& c, const std::string& frame_id, msg::Time stamp,
                                std::vector<double>& distortion_storage) {
  static const std::string kPlumbBob = "plumb_bob";
  msg::CameraInfo info{};
  info.header.stamp = stamp;
  info.header.frame_id = bus::borrow(frame_id);
  info.width = c.width;
  info.height = c.height;
  info.distortion_model = bus::borrow(kPlumbBob);
  distortion_storage.assign(5, 0.0);  // rectified: no distortion
  bus::borrow(info.d, distortion_storage);
  const double K[9] = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
  const double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double P[12] = {c.fx, 0, c.cx, c.tx, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
  std::copy(std::begin(K), std::end(K), info.k);
  std::copy(std::begin(R), std::end(R), info.r);
  std::copy(std::begin(P), std::end(P), info.p);
  return info;
}

RectifiedCamera fromCameraInfoMsg(const msg::CameraInfo& info) {
  return RectifiedCamera{info.width, info.height, info.p[0], info.p[5], info.p[2], info.p[6], info.p[3]};
}

}  // namespace farsight::convert
