#include "services/map/core/map_export.hpp"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/grid/cost.hpp"
#include "services/map/core/snapshot_store.hpp"

namespace farsight::map {
namespace fs = std::filesystem;

namespace {

double pixelProbability(int v) { return (255.0 - v) / 255.0; }

Result<std::string> encodePng(const cv::Mat& image, const std::string& what) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png)) return makeError("export: cannot encode " + what);
  return std::string(png.begin(), png.end());
}

const char* trinaryName(std::int8_t v) { return v == 100 ? "occupied" : (v == 0 ? "free" : "unknown"); }

cv::Mat makeLegend(const ExportConfig& config, double resolution_m) {
  struct Entry {
    const char* label;
    bool known;
    std::uint8_t cost;
  };
  const Entry entries[] = {
      {"unknown", false, 0},
      {"cost 0", true, 0},
      {"H low (25)", true, grid::kCostLow},
      {"H intermediate (100)", true, grid::kCostIntermediate},
      {"H high (150)", true, grid::kCostHigh},
      {"cost 200", true, 200},
      {"H lethal (255)", true, grid::kCostLethal},
  };
  const int row_h = 34, top = 44, width = 560;
  const int n = static_cast<int>(std::size(entries));
  cv::Mat legend(top + n * row_h + 10, width, CV_8UC3, cv::Scalar(255, 255, 255));
  std::ostringstream title;
  title << "costmap.png: 1 px = " << std::setprecision(3) << resolution_m << " m, darker = costlier";
  cv::putText(legend, title.str(), {10, 26}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  for (int i = 0; i < n; ++i) {
    const Entry& e = entries[i];
    const std::int8_t occupancy = grid::toOccupancy(e.cost, e.known, false);
    const std::uint8_t v = exportPixel(occupancy, config);
    const int y = top + i * row_h;
    cv::rectangle(legend, cv::Rect(10, y, 48, row_h - 8), cv::Scalar(v, v, v), cv::FILLED);
    cv::rectangle(legend, cv::Rect(10, y, 48, row_h - 8), cv::Scalar(0, 0, 0), 1);
    std::ostringstream text;
    text << e.label << ": grey " << int{v};
    if (e.known) text << ", occupancy " << int{occupancy};
    text << ", map_server " << trinaryName(mapServerTrinary(pixelProbability(v), config));
    cv::putText(legend, text.str(), {70, y + row_h / 2 + 2}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  return legend;
}

}  // namespace

Status ExportConfig::validate() const {
  if (!(occupied_thresh > 0.0 && occupied_thresh < 1.0)) return makeError("export.occupied_thresh: must be within (0, 1)");
  if (!(free_thresh > 0.0 && free_thresh < occupied_thresh)) {
    return makeError("export.free_thresh: must be within (0, occupied_thresh)");
  }
  if (window && window->empty()) return makeError("export.window: must not be empty");
  return okStatus();
}

std::int8_t mapServerTrinary(double p, const ExportConfig& config) {
  // nav2_map_server map_io.cpp, MapMode::Trinary.
  if (config.occupied_thresh < p) return 100;
  if (p < config.free_thresh) return 0;
  return -1;
}

std::uint8_t exportPixel(std::int8_t occupancy, const ExportConfig& config) {
  if (occupancy < 0) {
    if (mapServerTrinary(pixelProbability(205), config) == -1) return 205;
    const double mid = 0.5 * (config.free_thresh + config.occupied_thresh);
    return static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - mid)));
  }
  const double p = std::min(100, int{occupancy}) / 100.0;
  const std::int8_t want = mapServerTrinary(p, config);
  const int v = static_cast<int>(std::lround(255.0 * (1.0 - p)));
  // Rounding to a grey level may cross a threshold; the neighbour on the
  // right side of it reads correctly.
  for (const int candidate : {v, v - 1, v + 1}) {
    if (candidate >= 0 && candidate <= 255 && mapServerTrinary(pixelProbability(candidate), config) == want) {
      return static_cast<std::uint8_t>(candidate);
    }
  }
  return static_cast<std::uint8_t>(v);
}

Result<ExportInfo> exportMap(const std::string& dir, const LayeredMap& layers, const GlobalMap& octree,
                             const ExportConfig& config) {
  if (auto st = config.validate(); !st) return st.error();
  ExportInfo info;
  info.window = config.window ? *config.window : layers.knownBounds();
  if (info.window.empty()) return makeError("export: the map knows no cell yet and no window was given");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return makeError("export: cannot create " + dir + ": " + ec.message());
  const fs::path out(dir);
  info.octree_path = (out / "map.bt").string();
  info.image_path = (out / "costmap.png").string();
  info.yaml_path = (out / "costmap.yaml").string();
  info.legend_path = (out / "costmap_legend.png").string();

  if (auto st = writeFileAtomic(info.octree_path, octree.toBtBytes()); !st) return st.error();

  const CellBounds& w = info.window;
  const std::vector<std::int8_t> occupancy = layers.occupancyGrid(w);
  cv::Mat image(w.height(), w.width(), CV_8UC1);
  for (int row = 0; row < image.rows; ++row) {
    // Image rows run down, map rows up (map_server flips on load).
    const std::size_t map_row = static_cast<std::size_t>(w.height() - 1 - row);
    for (int col = 0; col < image.cols; ++col) {
      image.at<std::uint8_t>(row, col) =
          exportPixel(occupancy[map_row * static_cast<std::size_t>(w.width()) + static_cast<std::size_t>(col)], config);
    }
  }
  auto png = encodePng(image, "costmap.png");
  if (!png) return png.error();
  if (auto st = writeFileAtomic(info.image_path, *png); !st) return st.error();
  auto legend = encodePng(makeLegend(config, layers.resolution()), "costmap_legend.png");
  if (!legend) return legend.error();
  if (auto st = writeFileAtomic(info.legend_path, *legend); !st) return st.error();

  const Eigen::Vector2d origin = layers.windowOrigin(w);
  std::ostringstream yaml;
  yaml << std::setprecision(12);
  yaml << "image: costmap.png\n"
       << "mode: trinary\n"
       << "resolution: " << layers.resolution() << "\n"
       << "origin: [" << origin.x() << ", " << origin.y() << ", 0.0]\n"
       << "negate: 0\n"
       << "occupied_thresh: " << config.occupied_thresh << "\n"
       << "free_thresh: " << config.free_thresh << "\n";
  if (auto st = writeFileAtomic(info.yaml_path, yaml.str()); !st) return st.error();
  return info;
}

}  // namespace farsight::map
