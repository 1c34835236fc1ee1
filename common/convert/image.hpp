#pragma once
// sensor_msgs/Image <-> cv::Mat.
//
// Incoming: imageView() wraps a received Image's bytes as a cv::Mat without
// copying; the Mat is valid only while the sample is (inside the handler).
// Outgoing: OutgoingImage owns a Mat and the strings, and fills an Image that
// borrows them, ready for Writer::write().

#include <opencv2/core.hpp>

#include <string>

#include "common/bus/messages.hpp"
#include "common/core/result.hpp"

namespace farsight::convert {

// OpenCV type of an encoding (mono8, rgb8, bgr8, rgba8, bgra8, mono16, 16UC1, 32FC1), or -1.
int cvTypeOf(const std::string& encoding);

// A view of `image` (no copy). Errors: unsupported encoding, big-endian
// multi-byte data, sizes that disagree, an empty image.
Result<cv::Mat> imageView(const msg::Image& image);

class OutgoingImage {
 public:
  // `pixels` must match the encoding's type (CV_8UC3 for rgb8, ...); it is
  // made continuous if it is not. Errors name the mismatch.
  static Result<OutgoingImage> create(cv::Mat pixels, std::string encoding, std::string frame_id, msg::Time stamp);

  // Valid while this object lives and is not moved.
  const msg::Image& message();

 private:
  OutgoingImage() = default;
  cv::Mat pixels_;
  std::string encoding_;
  std::string frame_id_;
  msg::Time stamp_{};
  msg::Image message_{};
};

}  // namespace farsight::convert
