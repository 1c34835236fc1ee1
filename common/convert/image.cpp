#include "common/convert/image.hpp"

#include "common/bus/sequence.hpp"

namespace farsight::convert {

int cvTypeOf(const std::string& e) {
  if (e == "mono8" || e == "8UC1") return CV_8UC1;
  if (e == "rgb8" || e == "bgr8" || e == "8UC3") return CV_8UC3;
  if (e == "rgba8" || e == "bgra8" || e == "8UC4") return CV_8UC4;
  if (e == "mono16" || e == "16UC1") return CV_16UC1;
  if (e == "32FC1") return CV_32FC1;
  return -1;
}

Result<cv::Mat> imageView(const msg::Image& image) {
  const std::string encoding(bus::view(image.encoding));
  const int type = cvTypeOf(encoding);
  if (type < 0) return makeError("unsupported image encoding '" + encoding + "'");
  if (image.width == 0 || image.height == 0) return makeError("empty image (" + std::to_string(image.width) + "x" + std::to_string(image.height) + ")");
  const std::size_t row_bytes = std::size_t{image.width} * CV_ELEM_SIZE(type);
  if (image.step < row_bytes) return makeError("image step " + std::to_string(image.step) + " < width * pixel size " + std::to_string(row_bytes));
  if (image.data._length != std::size_t{image.step} * image.height) {
    return makeError("image data has " + std::to_string(image.data._length) + " bytes, expected step*height");
  }
  if (image.is_bigendian && CV_ELEM_SIZE1(type) > 1) return makeError("big-endian " + encoding + " images are not supported");
  // cv::Mat wants a non-const pointer; callers only read through the view.
  return cv::Mat(static_cast<int>(image.height), static_cast<int>(image.width), type, image.data._buffer, image.step);
}

Result<OutgoingImage> OutgoingImage::create(cv::Mat pixels, std::string encoding, std::string frame_id, msg::Time stamp) {
  const int type = cvTypeOf(encoding);
  if (type < 0) return makeError("unsupported image encoding '" + encoding + "'");
  if (pixels.empty()) return makeError("cannot publish an empty image");
  if (pixels.type() != type) {
    return makeError("image of OpenCV type " + std::to_string(pixels.type()) + " does not match encoding '" + encoding + "'");
  }
  OutgoingImage out;
  out.pixels_ = pixels.isContinuous() ? std::move(pixels) : pixels.clone();
  out.encoding_ = std::move(encoding);
  out.frame_id_ = std::move(frame_id);
  out.stamp_ = stamp;
  return out;
}

const msg::Image& OutgoingImage::message() {
  message_ = msg::Image{};
  message_.header.stamp = stamp_;
  message_.header.frame_id = bus::borrow(frame_id_);
  message_.height = static_cast<std::uint32_t>(pixels_.rows);
  message_.width = static_cast<std::uint32_t>(pixels_.cols);
  message_.encoding = bus::borrow(encoding_);
  message_.is_bigendian = 0;
  message_.step = static_cast<std::uint32_t>(pixels_.step[0]);
  bus::borrow(message_.data, pixels_.data, pixels_.total() * pixels_.elemSize());
  return message_;
}

}  // namespace farsight::convert
