#pragma once
// Portable Float Map (PFM) reading and writing for single-channel float
// images, the format of Middlebury ground truth (rows stored bottom-up,
// `inf` marks pixels without a value). Stateless; thread safe.

#include <string>

#include <opencv2/core.hpp>

#include "common/core/result.hpp"

namespace farsight::stereo {

// Writes a CV_32FC1 image as little-endian "Pf". Errors: wrong type, empty
// image, file not writable.
Status writePfm(const std::string& path, const cv::Mat& image);

// Reads a "Pf" (one channel) file of either endianness into CV_32FC1, top row
// first. Errors: missing file, "PF" (colour) files, truncated data.
Result<cv::Mat> readPfm(const std::string& path);

}  // namespace farsight::stereo
