// farsight-bench-stereo: per-frame cost of the stereo stages at 320x240 and
// 640x480 next to bare cv::StereoSGBM::compute on the same frames.
// Frames: the Middlebury scenes of shared/data resized to each size.
// Output: key=value lines; times are medians over frames x repetitions [ms].
//   farsight-bench-stereo [--data DIR] [--reps N] [--threads T]
// --threads 1 (default) measures on one core (cv::setNumThreads(1)).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "services/stereo/core/ground_plane.hpp"
#include "services/stereo/core/middlebury_eval.hpp"
#include "services/stereo/core/point_cloud.hpp"
#include "services/stereo/core/stereo_pipeline.hpp"

namespace {

using namespace farsight::stereo;
using Clock = std::chrono::steady_clock;

struct Frame {
  cv::Mat left, right;
  StereoCalibration calibration;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double timeMs(const std::function<void()>& fn) {
  const auto t0 = Clock::now();
  fn();
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Named {
  std::string name;
  StereoPipelineConfig config;
};

StereoPipelineConfig bareConfig() {
  StereoPipelineConfig c;
  c.hole_fill.method = HoleFillMethod::kNone;
  c.median.method = MedianMethod::kNone;
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data_dir = defaultDataDir();
  int reps = 5;
  bool quick = false;  // --quick 1: only default, raw and the cheap refinements
  int threads = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--data") {
      data_dir = argv[i + 1];
    } else if (key == "--reps") {
      reps = std::max(1, std::atoi(argv[i + 1]));
    } else if (key == "--quick") {
      quick = std::atoi(argv[i + 1]) != 0;
    } else if (key == "--threads") {
      threads = std::atoi(argv[i + 1]);
    } else {
      std::cerr << "unknown option " << key << "\n";
      return 2;
    }
  }
  cv::setNumThreads(threads);
  auto scenes = loadMiddleburyScenes(data_dir);
  if (!scenes) {
    std::cerr << "error: " << scenes.error().message << "\n";
    return 1;
  }
  std::cout << std::fixed << std::setprecision(2);
  std::cout << "threads=" << threads << " reps=" << reps << " scenes=" << scenes->size() << "\n";

  // Each refinement on its own on top of the raw matcher, to isolate its cost.
  std::vector<Named> variants;
  variants.push_back({"default", StereoPipelineConfig{}});
  variants.push_back({"accurate", StereoPipelineConfig::accurate()});
  variants.push_back({"quality", StereoPipelineConfig::quality()});
  variants.push_back({"raw", bareConfig()});
  {
    auto c = bareConfig();
    c.lr_check.enabled = true;
    variants.push_back({"lr_check", c});
    c = bareConfig();
    c.speckle.enabled = true;
    variants.push_back({"speckle", c});
    c = bareConfig();
    c.hole_fill.method = HoleFillMethod::kBackground;
    variants.push_back({"fill_background", c});
    c = bareConfig();
    c.hole_fill.method = HoleFillMethod::kDirectional;
    variants.push_back({"fill_directional", c});
    c = bareConfig();
    c.hole_fill.method = HoleFillMethod::kWls;
    variants.push_back({"fill_wls", c});
    c = bareConfig();
    c.median.method = MedianMethod::kMedian;
    c.median.radius_px = 1;
    variants.push_back({"median3", c});
    c.median.radius_px = 2;
    variants.push_back({"median5", c});
    c = bareConfig();
    c.median.method = MedianMethod::kWeighted;
    c.median.radius_px = 4;
    variants.push_back({"weighted_median_r4", c});
    c.median.method = MedianMethod::kSparseWeighted;
    variants.push_back({"sparse_weighted_median_r4", c});
    c = StereoPipelineConfig{};
    c.median.method = MedianMethod::kMedian;
    c.median.radius_px = 1;
    variants.push_back({"default_with_median3", c});
  }

  if (quick) {
    std::erase_if(variants, [](const Named& v) {
      return v.name == "quality" || v.name == "weighted_median_r4" || v.name == "fill_wls" || v.name == "lr_check";
    });
  }

  for (const cv::Size size : {cv::Size(320, 240), cv::Size(640, 480)}) {
    std::vector<Frame> frames;
    for (const auto& scene : *scenes) {
      Frame f;
      cv::resize(scene.left, f.left, size, 0, 0, cv::INTER_AREA);
      cv::resize(scene.right, f.right, size, 0, 0, cv::INTER_AREA);
      const double sx = static_cast<double>(size.width) / scene.left.cols;
      f.calibration = StereoCalibration{0.8 * size.width, 0.8 * size.width, 0.5 * size.width, 0.5 * size.height,
                                        0.11, 0.0, 0,
                                        static_cast<int>(std::ceil(scene.calibration.max_disparity_px * sx))};
      frames.push_back(f);
    }
    const std::string tag = "size=" + std::to_string(size.width) + "x" + std::to_string(size.height);

    // Bare OpenCV matcher with the reference parameters of shared/data/README.md.
    // The machine is shared, so each pipeline run is paired with a bare run on
    // the same frame just before it and the ratio is the median of the pairs.
    std::vector<cv::Ptr<cv::StereoSGBM>> bare_matchers;
    for (const Frame& f : frames) {
      const int cn = f.left.channels();
      bare_matchers.push_back(cv::StereoSGBM::create(0, sgbmNumDisparities(f.calibration), 5, 8 * cn * 25,
                                                     32 * cn * 25, 1, 63, 10, 100, 2, cv::StereoSGBM::MODE_SGBM_3WAY));
    }
    std::vector<double> bare_all;
    std::vector<cv::Mat> default_disparities;
    double default_total_ms = 0.0;
    double default_ratio = 0.0;
    for (const Named& v : variants) {
      auto pipeline = StereoPipeline::create(v.config);
      if (!pipeline) {
        std::cerr << "error: " << pipeline.error().message << "\n";
        return 1;
      }
      std::map<std::string, std::vector<double>> stages;
      std::vector<double> ratios;
      for (std::size_t i = 0; i < frames.size(); ++i) {
        const Frame& f = frames[i];
        auto warm = pipeline->compute(f.left, f.right, f.calibration);
        if (!warm) {
          std::cerr << "error: " << warm.error().message << "\n";
          return 1;
        }
        if (v.name == "default") default_disparities.push_back(warm->disparity_px);
        cv::Mat bare_disparity;
        bare_matchers[i]->compute(f.left, f.right, bare_disparity);  // warm-up
        for (int r = 0; r < reps; ++r) {
          const double bare_ms = timeMs([&] { bare_matchers[i]->compute(f.left, f.right, bare_disparity); });
          bare_all.push_back(bare_ms);
          auto out = pipeline->compute(f.left, f.right, f.calibration);
          const StereoStageTimings& t = out->timings;
          ratios.push_back(t.total_ms / bare_ms);
          stages["total"].push_back(t.total_ms);
          stages["prepare"].push_back(t.prepare_ms);
          stages["sgbm"].push_back(t.sgbm_ms);
          stages["lr_check"].push_back(t.lr_check_ms);
          stages["speckle"].push_back(t.speckle_ms);
          stages["hole_fill"].push_back(t.hole_fill_ms);
          stages["median"].push_back(t.median_ms);
        }
      }
      const double total = median(stages["total"]);
      if (v.name == "default") {
        default_total_ms = total;
        default_ratio = median(ratios);
      }
      std::cout << tag << " pipeline=" << v.name << " total_ms=" << total << " ratio_to_bare=" << median(ratios);
      for (const char* s : {"prepare", "sgbm", "lr_check", "speckle", "hole_fill", "median"}) {
        std::cout << " " << s << "_ms=" << median(stages[s]);
      }
      std::cout << "\n";
    }
    std::cout << tag << " stage=bare_sgbm time_ms=" << median(bare_all) << "\n";

    // Cloud and ground plane on the default disparities (head 1 m up, 15 deg down).
    const Eigen::Isometry3f T_base_camera = headPoseFromRpy(
        Eigen::Vector3f(0.3f, 0.0f, 1.0f), 0.0f, static_cast<float>(15.0 * std::numbers::pi / 180.0), 0.0f);
    std::vector<double> cloud_ms, ransac_ms, hough_ms;
    std::size_t points = 0;
    GroundPlaneConfig ransac_config;
    GroundPlaneConfig hough_config;
    hough_config.method = GroundPlaneMethod::kHough;
    auto ransac = GroundPlaneEstimator::create(ransac_config);
    auto hough = GroundPlaneEstimator::create(hough_config);
    StereoPointClouds clouds;  // reused across frames, as the service does
    for (std::size_t i = 0; i < frames.size(); ++i) {
      for (int r = 0; r < reps; ++r) {
        cloud_ms.push_back(timeMs([&] {
          (void)disparityToPointClouds(default_disparities[i], frames[i].left, frames[i].calibration, T_base_camera,
                                       PointCloudConfig{}, clouds);
        }));
        points = clouds.full_base.size();
        ransac_ms.push_back(timeMs([&] { (void)(*ransac)->estimate(clouds.in_range_base.points_base, 0.0); }));
        hough_ms.push_back(timeMs([&] { (void)(*hough)->estimate(clouds.in_range_base.points_base, 0.0); }));
      }
    }
    const double cloud = median(cloud_ms);
    const double plane = median(ransac_ms);
    std::cout << tag << " stage=cloud time_ms=" << cloud << " points=" << points << "\n";
    std::cout << tag << " stage=plane_ransac_wedge time_ms=" << plane << "\n";
    std::cout << tag << " stage=plane_hough time_ms=" << median(hough_ms) << "\n";
    const double frame_ms = default_total_ms + cloud + plane;
    std::cout << tag << " frame=default_pipeline+cloud+plane_ransac time_ms=" << frame_ms
              << " hz=" << 1000.0 / frame_ms << " pipeline_ratio_to_bare=" << default_ratio << "\n";
  }
  return 0;
}
