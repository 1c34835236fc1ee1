#include "services/stereo/core/middlebury_eval.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "services/stereo/core/pfm_io.hpp"

namespace farsight::stereo {
namespace {

namespace fs = std::filesystem;

Result<cv::Mat> readImage(const fs::path& path, int flags) {
  if (!fs::exists(path)) return makeError("missing file '" + path.string() + "'");
  cv::Mat image = cv::imread(path.string(), flags);
  if (image.empty()) return makeError("cannot decode '" + path.string() + "'");
  return image;
}

}  // namespace

std::string defaultDataDir() {
  if (const char* env = std::getenv("FARSIGHT_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return FARSIGHT_DEFAULT_DATA_DIR;  // shared/data beside the checkout (CMake)
}

Result<MiddleburyScene> loadMiddlebury2003Scene(const std::string& scene_dir, const std::string& name) {
  const fs::path dir(scene_dir);
  MiddleburyScene scene;
  scene.name = name;
  scene.mask_kind = "nonocc";
  auto left = readImage(dir / "imL.png", cv::IMREAD_COLOR);
  if (!left) return left.error();
  auto right = readImage(dir / "imR.png", cv::IMREAD_COLOR);
  if (!right) return right.error();
  // Palette PNGs (tsukuba) decode to their grey values with IMREAD_GRAYSCALE.
  auto gt = readImage(dir / "groundtruth.png", cv::IMREAD_GRAYSCALE);
  if (!gt) return gt.error();
  auto mask = readImage(dir / "nonocc.png", cv::IMREAD_GRAYSCALE);
  if (!mask) return mask.error();
  std::ifstream info(dir / "info.txt");
  double scale = 0.0;
  int max_disparity = 0;
  if (!(info >> scale >> max_disparity) || scale <= 0.0 || max_disparity <= 0) {
    return makeError("cannot read scale and max disparity from '" + (dir / "info.txt").string() + "'");
  }
  if (left->size() != right->size() || left->size() != gt->size() || left->size() != mask->size()) {
    return makeError("scene '" + scene_dir + "': image, ground truth and mask sizes differ");
  }
  scene.left = *left;
  scene.right = *right;
  scene.gt_disparity_px = cv::Mat(gt->size(), CV_32FC1);
  for (int y = 0; y < gt->rows; ++y) {
    for (int x = 0; x < gt->cols; ++x) {
      const auto v = gt->at<std::uint8_t>(y, x);
      scene.gt_disparity_px.at<float>(y, x) =
          v == 0 ? kInvalidDisparity : static_cast<float>(v / scale);  // 0 = unknown
    }
  }
  scene.eval_mask = (*mask == 255) & (*gt > 0);
  // info.txt: "disparities range in [0, max - 1]".
  scene.calibration = StereoCalibration{1.0, 1.0, 0.5 * left->cols, 0.5 * left->rows, 1.0, 0.0, 0, max_disparity - 1};
  return scene;
}

Result<MiddleburyScene> loadMiddlebury2014Scene(const std::string& scene_dir, const std::string& name) {
  const fs::path dir(scene_dir);
  MiddleburyScene scene;
  scene.name = name;
  scene.mask_kind = "gt_valid";
  auto left = readImage(dir / "im0.png", cv::IMREAD_COLOR);
  if (!left) return left.error();
  auto right = readImage(dir / "im1.png", cv::IMREAD_COLOR);
  if (!right) return right.error();
  if (!fs::exists(dir / "disp0GT.pfm")) return makeError("missing file '" + (dir / "disp0GT.pfm").string() + "'");
  auto gt = readPfm((dir / "disp0GT.pfm").string());
  if (!gt) return gt.error();
  if (left->size() != right->size() || left->size() != gt->size()) {
    return makeError("scene '" + scene_dir + "': image and ground truth sizes differ");
  }
  int ndisp = left->cols <= 1000 ? 128 : 256;
  if (std::ifstream calib(dir / "calib.txt"); calib) {
    std::string line;
    while (std::getline(calib, line)) {
      if (line.rfind("ndisp=", 0) == 0) ndisp = std::atoi(line.c_str() + 6);
    }
  }
  scene.left = *left;
  scene.right = *right;
  scene.gt_disparity_px = *gt;
  scene.eval_mask = cv::Mat::zeros(gt->size(), CV_8UC1);
  for (int y = 0; y < gt->rows; ++y) {
    for (int x = 0; x < gt->cols; ++x) {
      if (std::isfinite(gt->at<float>(y, x))) scene.eval_mask.at<std::uint8_t>(y, x) = 255;
    }
  }
  scene.calibration = StereoCalibration{1.0, 1.0, 0.5 * left->cols, 0.5 * left->rows, 1.0, 0.0, 0, ndisp - 1};
  return scene;
}

Result<std::vector<MiddleburyScene>> loadMiddleburyScenes(const std::string& data_dir) {
  std::vector<MiddleburyScene> scenes;
  const fs::path root(data_dir);
  for (const char* name : {"tsukuba", "venus", "teddy", "cones"}) {
    auto scene = loadMiddlebury2003Scene((root / "middlebury2003" / name).string(), name);
    if (!scene) return scene.error();
    scenes.push_back(std::move(*scene));
  }
  auto teddy_h = loadMiddlebury2014Scene((root / "middlebury2014" / "teddyH").string(), "teddyH");
  if (!teddy_h) return teddy_h.error();
  scenes.push_back(std::move(*teddy_h));
  return scenes;
}

Result<DisparityScores> scoreDisparity(const cv::Mat& disparity_px, const MiddleburyScene& scene) {
  if (disparity_px.type() != CV_32FC1) return makeError("scoreDisparity: disparity must be CV_32FC1");
  if (disparity_px.size() != scene.gt_disparity_px.size()) return makeError("scoreDisparity: size differs from ground truth");
  long scored = 0, valid = 0, bad1 = 0, bad2 = 0, bad4 = 0;
  double abs_sum = 0.0;
  for (int y = 0; y < disparity_px.rows; ++y) {
    const auto* d = disparity_px.ptr<float>(y);
    const auto* g = scene.gt_disparity_px.ptr<float>(y);
    const auto* m = scene.eval_mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < disparity_px.cols; ++x) {
      if (m[x] != 255 || !std::isfinite(g[x])) continue;
      ++scored;
      if (!std::isfinite(d[x])) {  // missing counts as bad
        ++bad1, ++bad2, ++bad4;
        continue;
      }
      ++valid;
      const double err = std::abs(static_cast<double>(d[x]) - g[x]);
      abs_sum += err;
      bad1 += err > 1.0;
      bad2 += err > 2.0;
      bad4 += err > 4.0;
    }
  }
  if (scored == 0) return makeError("scoreDisparity: scene '" + scene.name + "' has no scored pixels");
  DisparityScores s;
  const double n = static_cast<double>(scored);
  s.bad1_pct = 100.0 * static_cast<double>(bad1) / n;
  s.bad2_pct = 100.0 * static_cast<double>(bad2) / n;
  s.bad4_pct = 100.0 * static_cast<double>(bad4) / n;
  s.avg_abs_err_px = valid > 0 ? abs_sum / static_cast<double>(valid) : 0.0;
  s.density_pct = 100.0 * static_cast<double>(valid) / n;
  s.scored_pixels = static_cast<int>(scored);
  return s;
}

Result<MiddleburyEvaluation> evaluateMiddlebury(const std::vector<MiddleburyScene>& scenes,
                                                const StereoPipelineConfig& config) {
  auto pipeline = StereoPipeline::create(config);
  if (!pipeline) return pipeline.error();
  MiddleburyEvaluation evaluation;
  int n2003 = 0;
  evaluation.pipeline_better_everywhere = true;
  for (const MiddleburyScene& scene : scenes) {
    SceneEvaluation e;
    e.scene = scene.name;
    e.mask_kind = scene.mask_kind;
    auto t0 = std::chrono::steady_clock::now();
    auto disparity = pipeline->compute(scene.left, scene.right, scene.calibration);
    if (!disparity) return makeError(scene.name + ": " + disparity.error().message);
    e.pipeline_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    t0 = std::chrono::steady_clock::now();
    auto plain = computePlainSgbm(scene.left, scene.right, scene.calibration);
    if (!plain) return makeError(scene.name + ": " + plain.error().message);
    e.sgbm_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    auto s_pipeline = scoreDisparity(disparity->disparity_px, scene);
    if (!s_pipeline) return s_pipeline.error();
    auto s_sgbm = scoreDisparity(*plain, scene);
    if (!s_sgbm) return s_sgbm.error();
    e.pipeline = *s_pipeline;
    e.sgbm = *s_sgbm;
    if (e.pipeline.bad2_pct >= e.sgbm.bad2_pct) evaluation.pipeline_better_everywhere = false;
    if (scene.mask_kind == "nonocc") {
      evaluation.mean_bad2_pct_pipeline += e.pipeline.bad2_pct;
      evaluation.mean_bad2_pct_sgbm += e.sgbm.bad2_pct;
      ++n2003;
    }
    evaluation.scenes.push_back(e);
  }
  if (n2003 > 0) {
    evaluation.mean_bad2_pct_pipeline /= n2003;
    evaluation.mean_bad2_pct_sgbm /= n2003;
  }
  return evaluation;
}

void printEvaluation(const MiddleburyEvaluation& evaluation, std::ostream& out) {
  const auto flags = out.flags();
  out << std::fixed << std::setprecision(2);
  for (const SceneEvaluation& e : evaluation.scenes) {
    for (int m = 0; m < 2; ++m) {
      const DisparityScores& s = m == 0 ? e.pipeline : e.sgbm;
      out << "scene=" << e.scene << " method=" << (m == 0 ? "pipeline" : "sgbm") << " mask=" << e.mask_kind
          << " bad1_pct=" << s.bad1_pct << " bad2_pct=" << s.bad2_pct << " bad4_pct=" << s.bad4_pct
          << " avg_err_px=" << s.avg_abs_err_px << " density_pct=" << s.density_pct
          << " time_ms=" << (m == 0 ? e.pipeline_ms : e.sgbm_ms) << "\n";
    }
  }
  out << "mean_bad2_pct_pipeline=" << evaluation.mean_bad2_pct_pipeline << "\n";
  out << "mean_bad2_pct_sgbm=" << evaluation.mean_bad2_pct_sgbm << "\n";
  out << "pipeline_better_everywhere=" << (evaluation.pipeline_better_everywhere ? 1 : 0) << "\n";
  out.flags(flags);
}

}  // namespace farsight::stereo
