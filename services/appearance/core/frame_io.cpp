#include "services/appearance/core/frame_io.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

namespace farsight::appearance {

namespace fs = std::filesystem;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

Result<std::string> readText(const std::string& path) {
  std::ifstream in(path);
  if (!in) return makeError(path + ": cannot open");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

template <typename T>
Status readRequired(const YAML::Node& root, const char* key, const std::string& origin, T& out) {
  const YAML::Node node = root[key];
  if (!node) return makeError(origin + ": " + key + ": missing");
  try {
    out = node.as<T>();
  } catch (const YAML::Exception&) {
    return makeError(origin + ": " + key + ": expected a number, got '" + (node.IsScalar() ? node.Scalar() : "a list") +
                     "'");
  }
  return okStatus();
}

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

Status validateCamera(const PinholeCamera& c) {
  if (!(std::isfinite(c.fx) && c.fx > 0.0)) return makeError("fx: must be > 0");
  if (!(std::isfinite(c.fy) && c.fy > 0.0)) return makeError("fy: must be > 0");
  if (!std::isfinite(c.cx)) return makeError("cx: must be finite");
  if (!std::isfinite(c.cy)) return makeError("cy: must be finite");
  if (c.width <= 0 || c.width > 16384) return makeError("width: must be within 1..16384");
  if (c.height <= 0 || c.height > 16384) return makeError("height: must be within 1..16384");
  return okStatus();
}

Result<CameraCalibration> parseCalibrationYaml(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return makeError(origin + ": invalid YAML: " + e.what());
  }
  if (!root.IsMap()) return makeError(origin + ": the top level must be a mapping");
  CameraCalibration calib;
  PinholeCamera& c = calib.camera;
  for (auto [key, field] : {std::pair{"fx", &c.fx}, {"fy", &c.fy}, {"cx", &c.cx}, {"cy", &c.cy}}) {
    if (Status s = readRequired(root, key, origin, *field); !s) return s.error();
  }
  if (Status s = readRequired(root, "width", origin, c.width); !s) return s.error();
  if (Status s = readRequired(root, "height", origin, c.height); !s) return s.error();
  if (Status s = validateCamera(c); !s) return makeError(origin + ": " + s.error().message);

  if (const YAML::Node plane = root["ground_plane"]; plane && !plane.IsNull()) {
    std::vector<double> v;
    try {
      v = plane.as<std::vector<double>>();
    } catch (const YAML::Exception&) {
      return makeError(origin + ": ground_plane: expected a list [nx, ny, nz, d]");
    }
    if (v.size() != 4) return makeError(origin + ": ground_plane: expected 4 numbers [nx, ny, nz, d]");
    const Eigen::Vector3d n(v[0], v[1], v[2]);
    const double norm = n.norm();
    if (!std::isfinite(norm) || norm < 1e-9 || !std::isfinite(v[3])) {
      return makeError(origin + ": ground_plane: the normal must be finite and non-zero");
    }
    if (n.y() / norm >= 0.0) {
      return makeError(origin + ": ground_plane: the normal must point up (ny < 0 in the optical frame)");
    }
    calib.ground.normal = n / norm;
    calib.ground.offset_m = v[3] / norm;
    calib.ground.valid = true;
  }
  return calib;
}

Result<CameraCalibration> loadCalibrationYaml(const std::string& path) {
  auto text = readText(path);
  if (!text) return text.error();
  return parseCalibrationYaml(*text, path);
}

Result<CameraCalibration> parseOrfdCalibration(const std::string& text, const std::string& origin, int width,
                                               int height) {
  // Lines may be run together without newlines: find the key, then read 9 numbers.
  const auto at = text.find("cam_K:");
  if (at == std::string::npos) return makeError(origin + ": cam_K: missing");
  std::istringstream in(text.substr(at + 6));
  double k[9];
  for (double& value : k) {
    if (!(in >> value)) return makeError(origin + ": cam_K: expected 9 numbers (3x3 row-major)");
  }
  CameraCalibration calib;
  calib.camera = PinholeCamera{k[0], k[4], k[2], k[5], width, height};
  if (Status s = validateCamera(calib.camera); !s) return makeError(origin + ": cam_K/image size: " + s.error().message);
  return calib;
}

Result<CameraCalibration> loadOrfdCalibration(const std::string& path, int width, int height) {
  auto text = readText(path);
  if (!text) return text.error();
  return parseOrfdCalibration(*text, path, width, height);
}

Result<CameraCalibration> loadCalibration(const std::string& path, int width, int height) {
  const std::string ext = lowerExtension(path);
  if (ext == ".yaml" || ext == ".yml") return loadCalibrationYaml(path);
  if (ext == ".txt") return loadOrfdCalibration(path, width, height);
  return makeError(path + ": unknown calibration format (expected .yaml/.yml or ORFD .txt)");
}

Result<cv::Mat> depthFromUint16(const cv::Mat& depth_u16) {
  if (depth_u16.empty()) return makeError("depth: empty image");
  if (depth_u16.type() != CV_16UC1) return makeError("depth: expected a single-channel uint16 PNG (metres * 256)");
  cv::Mat depth(depth_u16.size(), CV_32FC1);
  for (int r = 0; r < depth.rows; ++r) {
    const auto* in = depth_u16.ptr<std::uint16_t>(r);
    auto* out = depth.ptr<float>(r);
    for (int c = 0; c < depth.cols; ++c) out[c] = in[c] == 0 ? kNaN : static_cast<float>(in[c]) / 256.0f;
  }
  return depth;
}

Result<cv::Mat> readDepthPng(const std::string& path) {
  const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (raw.empty()) return makeError(path + ": cannot read depth image");
  auto depth = depthFromUint16(raw);
  if (!depth) return makeError(path + ": " + depth.error().message);
  return depth;
}

Result<cv::Mat> pointsFromDepth(const cv::Mat& depth_m, const PinholeCamera& camera) {
  if (Status s = validateCamera(camera); !s) return s.error();
  if (depth_m.type() != CV_32FC1) return makeError("depth: expected CV_32FC1 metres");
  if (depth_m.cols != camera.width || depth_m.rows != camera.height) {
    return makeError("depth: size " + std::to_string(depth_m.cols) + "x" + std::to_string(depth_m.rows) +
                     " differs from the calibration's " + std::to_string(camera.width) + "x" +
                     std::to_string(camera.height));
  }
  cv::Mat points(depth_m.size(), CV_32FC3);
  const double inv_fx = 1.0 / camera.fx, inv_fy = 1.0 / camera.fy;
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* z = depth_m.ptr<float>(v);
    auto* p = points.ptr<cv::Vec3f>(v);
    const float y_per_z = static_cast<float>((v - camera.cy) * inv_fy);
    for (int u = 0; u < depth_m.cols; ++u) {
      if (std::isfinite(z[u]) && z[u] > 0.0f) {
        p[u] = cv::Vec3f(static_cast<float>((u - camera.cx) * inv_fx) * z[u], y_per_z * z[u], z[u]);
      } else {
        p[u] = cv::Vec3f(kNaN, kNaN, kNaN);
      }
    }
  }
  return points;
}

Result<AppearanceFrame> makeAppearanceFrame(const cv::Mat& image_bgr, const cv::Mat& depth_m,
                                            const CameraCalibration& calibration, double stamp_s) {
  if (image_bgr.empty() || image_bgr.type() != CV_8UC3) return makeError("image: expected 8-bit BGR");
  if (image_bgr.cols != calibration.camera.width || image_bgr.rows != calibration.camera.height) {
    return makeError("image: size " + std::to_string(image_bgr.cols) + "x" + std::to_string(image_bgr.rows) +
                     " differs from the calibration's " + std::to_string(calibration.camera.width) + "x" +
                     std::to_string(calibration.camera.height));
  }
  auto points = pointsFromDepth(depth_m, calibration.camera);
  if (!points) return points.error();
  AppearanceFrame frame;
  frame.stamp_s = stamp_s;
  frame.image_bgr = image_bgr;
  frame.camera = calibration.camera;
  frame.ground = calibration.ground;
  frame.points_camera = std::move(*points);
  return frame;
}

Result<AppearanceFrame> loadAppearanceFrame(const std::string& image_path, const std::string& depth_path,
                                            const CameraCalibration& calibration, double stamp_s) {
  const cv::Mat image = cv::imread(image_path, cv::IMREAD_COLOR);
  if (image.empty()) return makeError(image_path + ": cannot read image");
  auto depth = readDepthPng(depth_path);
  if (!depth) return depth.error();
  auto frame = makeAppearanceFrame(image, *depth, calibration, stamp_s);
  if (!frame) return makeError(image_path + " + " + depth_path + ": " + frame.error().message);
  return frame;
}

Result<std::vector<SequenceEntry>> listSequence(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return makeError(dir + ": not a folder");
  std::vector<SequenceEntry> entries;
  const fs::path root(dir);
  if (fs::is_directory(root / "image_data", ec) && fs::is_directory(root / "dense_depth", ec)) {
    for (const auto& item : fs::directory_iterator(root / "image_data", ec)) {
      if (item.path().extension() != ".png") continue;
      const std::string stem = item.path().stem().string();
      const fs::path depth = root / "dense_depth" / (stem + ".png");
      if (!fs::exists(depth, ec)) continue;  // an image without depth cannot be learned from or scored
      const fs::path calib = root / "calib" / (stem + ".txt");
      entries.push_back({item.path().string(), depth.string(), fs::exists(calib, ec) ? calib.string() : "", stem});
    }
  } else {
    for (const auto& item : fs::directory_iterator(root, ec)) {
      const std::string stem = item.path().stem().string();
      if (item.path().extension() != ".png" || stem.ends_with("_depth")) continue;
      const fs::path depth = root / (stem + "_depth.png");
      if (!fs::exists(depth, ec)) continue;
      entries.push_back({item.path().string(), depth.string(), "", stem});
    }
  }
  if (ec) return makeError(dir + ": " + ec.message());
  if (entries.empty()) {
    return makeError(dir + ": no frames (expected image_data/ + dense_depth/, or <t>.png + <t>_depth.png)");
  }
  std::sort(entries.begin(), entries.end(), [](const SequenceEntry& a, const SequenceEntry& b) { return a.stem < b.stem; });
  return entries;
}

}  // namespace farsight::appearance
