#include "services/sim/core/snapshot.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "services/sim/core/simulator.hpp"

namespace farsight::sim {

cv::Mat renderGroundTruthMap(const World& world, double resolution_m, int px_per_cell,
                             const std::vector<Eigen::Vector2d>& route, const std::vector<Eigen::Vector2d>& driven) {
  const Scenario& sc = world.scenario();
  const Eigen::Vector2d size = sc.bounds_max_map - sc.bounds_min_map;
  const int w = static_cast<int>(std::ceil(size.x() / resolution_m));
  const int h = static_cast<int>(std::ceil(size.y() / resolution_m));
  cv::Mat img(h, w, CV_8UC3);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const double x = sc.bounds_min_map.x() + (c + 0.5) * resolution_m;
      const double y = sc.bounds_max_map.y() - (r + 0.5) * resolution_m;  // image row 0 = max y
      const GroundTruth gt = world.groundTruth(x, y);
      // Cost on H's scale as green -> yellow -> orange -> black (lethal),
      // shaded by height so hills and ditches read.
      // Low-cost cells are tinted by terrain so paths and patches read.
      cv::Vec3b bgr;
      switch (gt.cost) {
        case kCostLow:
          switch (gt.terrain) {
            case TerrainType::Gravel: bgr = cv::Vec3b(160, 165, 170); break;
            case TerrainType::Soil: bgr = cv::Vec3b(95, 140, 175); break;
            default: bgr = gt.variant == 0 ? cv::Vec3b(90, 170, 90) : cv::Vec3b(80, 175, 150); break;
          }
          break;
        case kCostIntermediate: bgr = cv::Vec3b(60, 200, 220); break;
        case kCostHigh: bgr = cv::Vec3b(40, 120, 230); break;
        default: bgr = cv::Vec3b(30, 30, 30); break;
      }
      const double shade = std::clamp(1.0 + 0.08 * gt.height_m, 0.6, 1.3);
      for (int k = 0; k < 3; ++k) bgr[k] = cv::saturate_cast<std::uint8_t>(bgr[k] * shade);
      img.at<cv::Vec3b>(r, c) = bgr;
    }
  }
  cv::Mat big;
  cv::resize(img, big, cv::Size(), px_per_cell, px_per_cell, cv::INTER_NEAREST);
  auto toPx = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>((p.x() - sc.bounds_min_map.x()) / resolution_m * px_per_cell),
                     static_cast<int>((sc.bounds_max_map.y() - p.y()) / resolution_m * px_per_cell));
  };
  for (std::size_t i = 1; i < route.size(); ++i) {
    cv::line(big, toPx(route[i - 1]), toPx(route[i]), cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  }
  for (std::size_t i = 1; i < driven.size(); ++i) {
    cv::line(big, toPx(driven[i - 1]), toPx(driven[i]), cv::Scalar(255, 255, 0), 2, cv::LINE_AA);
  }
  const cv::Point start = toPx(sc.start_map);
  const double yaw = sc.start_yaw_deg * 3.14159265358979323846 / 180.0;
  cv::circle(big, start, 8, cv::Scalar(255, 80, 0), cv::FILLED);
  cv::arrowedLine(big, start, toPx(sc.start_map + 4.0 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw))),
                  cv::Scalar(255, 80, 0), 3);
  cv::drawMarker(big, toPx(sc.goal_map), cv::Scalar(255, 0, 255), cv::MARKER_TILTED_CROSS, 24, 4);
  cv::circle(big, toPx(sc.goal_map), 12, cv::Scalar(255, 0, 255), 3);
  return big;
}

Status writeSnapshot(const Scenario& scenario, const std::string& out_dir, const std::vector<Eigen::Vector2d>& route) {
  SimConfig cfg;
  cfg.cameras.width = 640;
  cfg.cameras.height = 480;
  auto sim = Simulator::create(scenario, cfg);
  if (!sim.ok()) return sim.error();
  const StereoFrame f = sim->renderHead(0);
  cv::Mat bgr;
  cv::cvtColor(f.left, bgr, cv::COLOR_RGB2BGR);
  const std::string left_path = out_dir + "/" + scenario.name + "_left.png";
  try {
    if (!cv::imwrite(left_path, bgr)) return makeError(left_path + ": cannot write");
  } catch (const cv::Exception& e) {
    return makeError(left_path + ": " + e.what());
  }
  return writeGroundTruthMap(sim->world(), out_dir + "/" + scenario.name + "_ground_truth.png", route);
}

Status writeGroundTruthMap(const World& world, const std::string& path, const std::vector<Eigen::Vector2d>& route,
                           const std::vector<Eigen::Vector2d>& driven) {
  const Scenario& scenario = world.scenario();
  const Eigen::Vector2d size = scenario.bounds_max_map - scenario.bounds_min_map;
  const double res = std::max(0.2, std::max(size.x(), size.y()) / 600.0);
  const int px_per_cell = std::max(1, static_cast<int>(std::lround(1200.0 / (std::max(size.x(), size.y()) / res))));
  const cv::Mat map = renderGroundTruthMap(world, res, px_per_cell, route, driven);
  try {
    if (!cv::imwrite(path, map)) return makeError(path + ": cannot write");
  } catch (const cv::Exception& e) {
    return makeError(path + ": " + e.what());
  }
  return okStatus();
}

}  // namespace farsight::sim
