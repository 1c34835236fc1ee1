#include "services/replay/core/dataset.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace farsight::replay {
namespace fs = std::filesystem;
namespace {

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

Result<cv::Mat> readImage(const std::string& path, int flags) {
  if (!isFile(path)) return makeError(path + ": file not found");
  cv::Mat image = cv::imread(path, flags);
  if (image.empty()) return makeError(path + ": not a readable image");
  return image;
}

// Middlebury scene folders (2003 imL/imR, 2014 im0/im1) directly in `dir` or `dir` itself.
void addStereoScene(const fs::path& scene, std::vector<FrameSource>& out) {
  FrameSource s;
  s.kind = FrameKind::kStereoPair;
  s.name = scene.filename().string();
  if (isFile(scene / "imL.png") || isFile(scene / "imR.png")) {
    s.left_path = (scene / "imL.png").string();
    s.right_path = (scene / "imR.png").string();
  } else if (isFile(scene / "im0.png") || isFile(scene / "im1.png")) {
    s.left_path = (scene / "im0.png").string();
    s.right_path = (scene / "im1.png").string();
    if (isFile(scene / "calib.txt")) s.calib_path = (scene / "calib.txt").string();
  } else {
    return;
  }
  out.push_back(s);
}

// An ORFD sequence folder: image_data/, dense_depth/, calib/ with <t>.png / <t>.txt.
void addOrfdSequence(const fs::path& seq, std::vector<FrameSource>& out) {
  const fs::path images = seq / "image_data";
  std::error_code ec;
  if (!fs::is_directory(images, ec)) return;
  std::vector<FrameSource> frames;
  for (const auto& entry : fs::directory_iterator(images, ec)) {
    if (entry.path().extension() != ".png") continue;
    FrameSource s;
    s.kind = FrameKind::kRgbd;
    s.name = entry.path().stem().string();
    s.left_path = entry.path().string();
    s.depth_path = (seq / "dense_depth" / (s.name + ".png")).string();
    s.calib_path = (seq / "calib" / (s.name + ".txt")).string();
    try {
      s.stamp_s = std::stod(s.name) / 1000.0;
    } catch (const std::exception&) {
      s.stamp_s = 0.0;
    }
    frames.push_back(s);
  }
  std::sort(frames.begin(), frames.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  out.insert(out.end(), frames.begin(), frames.end());
}

// Middlebury 2014 calib.txt: "cam0=[f 0 cx; 0 f cy; 0 0 1]", "doffs=", "baseline=" [mm].
bool parseMiddlebury2014Calib(const std::string& path, StereoPairFrame& frame) {
  std::ifstream in(path);
  std::string line;
  double f = 0, cx = 0, cy = 0, doffs = 0, baseline_mm = 0;
  while (std::getline(in, line)) {
    if (line.rfind("cam0=[", 0) == 0) {
      std::string body = line.substr(6);
      std::replace(body.begin(), body.end(), ';', ' ');
      std::istringstream s(body);
      double zero = 0;
      s >> f >> zero >> cx >> zero >> f >> cy;
    } else if (line.rfind("doffs=", 0) == 0) {
      doffs = std::stod(line.substr(6));
    } else if (line.rfind("baseline=", 0) == 0) {
      baseline_mm = std::stod(line.substr(9));
    }
  }
  if (!(f > 0 && baseline_mm > 0)) return false;
  frame.intrinsics = {f, f, cx, cy};
  frame.doffs_px = doffs;
  frame.baseline_m = baseline_mm / 1000.0;
  frame.nominal_calibration = false;
  return true;
}

}  // namespace

Result<std::vector<FrameSource>> scanDataset(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return makeError(dir + ": not a folder");
  std::vector<FrameSource> out;
  addStereoScene(dir, out);
  addOrfdSequence(dir, out);
  std::vector<fs::path> children;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_directory()) children.push_back(entry.path());
  }
  std::sort(children.begin(), children.end());
  for (const auto& child : children) {
    addStereoScene(child, out);
    addOrfdSequence(child, out);
  }
  if (out.empty()) {
    return makeError(dir + ": no Middlebury scene (imL/imR.png, im0/im1.png) or ORFD sequence (image_data/) found");
  }
  return out;
}

Result<StereoPairFrame> loadStereoPair(const FrameSource& source) {
  auto left = readImage(source.left_path, cv::IMREAD_COLOR);
  if (!left) return left.error();
  auto right = readImage(source.right_path, cv::IMREAD_COLOR);
  if (!right) return right.error();
  if (left->size() != right->size()) {
    return makeError(source.right_path + ": size differs from " + source.left_path);
  }
  StereoPairFrame frame;
  frame.left_bgr = *left;
  frame.right_bgr = *right;
  if (source.calib_path.empty() || !parseMiddlebury2014Calib(source.calib_path, frame)) {
    // Middlebury 2003 ships no calibration: a nominal one keeps the pair
    // usable for disparity (depth is then only relative).
    frame.intrinsics = {static_cast<double>(left->cols), static_cast<double>(left->cols), (left->cols - 1) / 2.0,
                        (left->rows - 1) / 2.0};
    frame.baseline_m = 0.16;
    frame.nominal_calibration = true;
  }
  return frame;
}

Result<Intrinsics> parseOrfdCalib(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string token;
  while (in >> token) {
    if (token != "cam_K:") continue;
    double k[9];
    for (double& v : k) {
      if (!(in >> v)) return makeError(path + ": cam_K needs 9 numbers");
    }
    if (!(k[0] > 0 && k[4] > 0)) return makeError(path + ": cam_K has a non-positive focal length");
    return Intrinsics{k[0], k[4], k[2], k[5]};
  }
  return makeError(path + ": no cam_K");
}

Result<RgbdFrame> loadRgbd(const FrameSource& source) {
  auto image = readImage(source.left_path, cv::IMREAD_COLOR);
  if (!image) return image.error();
  auto depth = readImage(source.depth_path, cv::IMREAD_UNCHANGED);
  if (!depth) return depth.error();
  if (depth->type() != CV_16UC1) return makeError(source.depth_path + ": depth must be a 16-bit single-channel PNG");
  if (depth->size() != image->size()) return makeError(source.depth_path + ": size differs from " + source.left_path);
  std::ifstream calib(source.calib_path);
  if (!calib) return makeError(source.calib_path + ": file not found");
  std::stringstream text;
  text << calib.rdbuf();
  auto intrinsics = parseOrfdCalib(text.str(), source.calib_path);
  if (!intrinsics) return intrinsics.error();
  RgbdFrame frame;
  frame.image_bgr = *image;
  depth->convertTo(frame.depth_m, CV_32F, 1.0 / 256.0);
  frame.intrinsics = *intrinsics;
  return frame;
}

ColouredPoints depthToPoints(const RgbdFrame& frame, double max_depth_m, int stride) {
  ColouredPoints out;
  const auto& k = frame.intrinsics;
  stride = std::max(1, stride);
  for (int v = 0; v < frame.depth_m.rows; v += stride) {
    const float* depth = frame.depth_m.ptr<float>(v);
    const cv::Vec3b* bgr = frame.image_bgr.ptr<cv::Vec3b>(v);
    for (int u = 0; u < frame.depth_m.cols; u += stride) {
      const float z = depth[u];
      if (!(z > 0.0F) || z > max_depth_m) continue;
      out.points_camera.emplace_back(static_cast<float>((u - k.cx) / k.fx) * z, static_cast<float>((v - k.cy) / k.fy) * z, z);
      out.rgb.insert(out.rgb.end(), {bgr[u][2], bgr[u][1], bgr[u][0]});
    }
  }
  return out;
}

}  // namespace farsight::replay
