#include "services/stereo/core/pfm_io.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace farsight::stereo {

Status writePfm(const std::string& path, const cv::Mat& image) {
  if (image.empty()) return makeError("writePfm: empty image");
  if (image.type() != CV_32FC1) return makeError("writePfm: image must be CV_32FC1");
  std::ofstream out(path, std::ios::binary);
  if (!out) return makeError("writePfm: cannot open '" + path + "' for writing");
  // A negative scale marks little-endian data (the PFM convention).
  out << "Pf\n" << image.cols << ' ' << image.rows << "\n-1.0\n";
  std::vector<float> row(static_cast<size_t>(image.cols));
  for (int y = image.rows - 1; y >= 0; --y) {  // PFM stores the bottom row first
    std::memcpy(row.data(), image.ptr<float>(y), row.size() * sizeof(float));
    if constexpr (std::endian::native == std::endian::big) {
      for (float& v : row) {
        auto bits = std::bit_cast<std::uint32_t>(v);
        bits = __builtin_bswap32(bits);
        v = std::bit_cast<float>(bits);
      }
    }
    out.write(reinterpret_cast<const char*>(row.data()),
              static_cast<std::streamsize>(row.size() * sizeof(float)));
  }
  if (!out) return makeError("writePfm: write to '" + path + "' failed");
  return okStatus();
}

Result<cv::Mat> readPfm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError("readPfm: cannot open '" + path + "'");
  std::string magic;
  in >> magic;
  if (magic == "PF") return makeError("readPfm: '" + path + "' is a colour PFM; only 'Pf' is supported");
  if (magic != "Pf") return makeError("readPfm: '" + path + "' is not a PFM file");
  int width = 0;
  int height = 0;
  double scale = 0.0;
  in >> width >> height >> scale;
  if (!in || width <= 0 || height <= 0 || scale == 0.0 || !std::isfinite(scale)) {
    return makeError("readPfm: '" + path + "' has a bad header");
  }
  in.get();  // the single whitespace character after the scale
  const bool little_endian = scale < 0.0;
  const bool swap = little_endian != (std::endian::native == std::endian::little);
  cv::Mat image(height, width, CV_32FC1);
  for (int y = height - 1; y >= 0; --y) {
    auto* row = image.ptr<float>(y);
    in.read(reinterpret_cast<char*>(row), static_cast<std::streamsize>(width * sizeof(float)));
    if (!in) return makeError("readPfm: '" + path + "' is truncated");
    if (swap) {
      for (int x = 0; x < width; ++x) {
        row[x] = std::bit_cast<float>(__builtin_bswap32(std::bit_cast<std::uint32_t>(row[x])));
      }
    }
  }
  return image;
}

}  // namespace farsight::stereo
