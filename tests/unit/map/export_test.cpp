// exportMap: costmap.yaml / costmap.png read the way ROS map_server reads
// them (nav2_map_server map_io: p = (255 - v) / 255 for negate 0, trinary
// thresholds, image rows top-down), and map.bt read by octomap-tools.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "services/map/core/map_export.hpp"
#include "tests/unit/map/map_test_util.hpp"

namespace farsight::map {
namespace {
namespace fs = std::filesystem;

using test::geometryCell;

class ExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto layers = LayeredMap::create({});
    ASSERT_TRUE(layers.ok());
    layers_ = std::make_unique<LayeredMap>(std::move(*layers));
    // Every cost 0..255 along a strip, a lethal-flagged cell, and gaps of
    // unknown cells between rows.
    GeometryFrame frame{1.0, {}};
    for (int c = 0; c < 256; ++c) frame.cells.push_back(geometryCell(c % 32 - 7, 2 * (c / 32) - 3, static_cast<std::uint8_t>(c), 0.5f));
    frame.cells.push_back(geometryCell(30, 20, 40, 0.5f, 0.0f, /*lethal=*/true));
    ASSERT_TRUE(layers_->addGeometry(frame).ok());
    layers_->update(1.0);
    auto octree = GlobalMap::create({});
    ASSERT_TRUE(octree.ok());
    octree_ = std::make_unique<GlobalMap>(std::move(*octree));
    std::vector<Eigen::Vector3f> pts;
    for (int i = 0; i < 50; ++i) pts.emplace_back(1.0f + 0.1f * i, 0.3f, 0.0f);
    ASSERT_TRUE(octree_->insertCloud(pts, Eigen::Vector3f(0.0f, 0.0f, 1.0f)).ok());
    dir_ = test::scratchDir();
  }
  std::unique_ptr<LayeredMap> layers_;
  std::unique_ptr<GlobalMap> octree_;
  fs::path dir_;
};

TEST_F(ExportTest, CostmapLoadsAsAMapServerMapWithTheGridsOccupancy) {
  auto info = exportMap(dir_.string(), *layers_, *octree_);
  ASSERT_TRUE(info.ok()) << info.error().message;

  // costmap.yaml as map_server parses it.
  const YAML::Node yaml = YAML::LoadFile((dir_ / "costmap.yaml").string());
  ASSERT_EQ(yaml["image"].as<std::string>(), "costmap.png");
  ASSERT_EQ(yaml["mode"].as<std::string>(), "trinary");
  const double resolution = yaml["resolution"].as<double>();
  ASSERT_DOUBLE_EQ(resolution, 0.2);
  const auto origin = yaml["origin"].as<std::vector<double>>();
  ASSERT_EQ(origin.size(), 3u);
  ASSERT_EQ(yaml["negate"].as<int>(), 0);
  const double occupied_thresh = yaml["occupied_thresh"].as<double>();
  const double free_thresh = yaml["free_thresh"].as<double>();
  EXPECT_DOUBLE_EQ(origin[2], 0.0);

  const cv::Mat image = cv::imread((dir_ / yaml["image"].as<std::string>()).string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(image.empty());
  ASSERT_EQ(image.type(), CV_8UC1);
  const CellBounds window = layers_->knownBounds();
  ASSERT_EQ(info->window, window);
  ASSERT_EQ(image.cols, window.width());
  ASSERT_EQ(image.rows, window.height());
  EXPECT_NEAR(origin[0], window.min_ix * resolution, 1e-9);
  EXPECT_NEAR(origin[1], window.min_iy * resolution, 1e-9);

  // map_server's trinary reading of every pixel against the grid.
  const std::vector<std::int8_t> occupancy = layers_->occupancyGrid(window);
  int occupied = 0, free = 0, unknown = 0;
  for (int row = 0; row < image.rows; ++row) {
    for (int col = 0; col < image.cols; ++col) {
      const double shade = image.at<std::uint8_t>(row, col) / 255.0;
      const double p = 1.0 - shade;  // negate: 0
      const int read = occupied_thresh < p ? 100 : (p < free_thresh ? 0 : -1);
      // map_server flips rows: image row 0 is the map's top row.
      const int o = occupancy[static_cast<std::size_t>((image.rows - row - 1) * image.cols + col)];
      const int expected = o < 0 ? -1 : (o / 100.0 > occupied_thresh ? 100 : (o / 100.0 < free_thresh ? 0 : -1));
      ASSERT_EQ(read, expected) << "pixel row " << row << " col " << col << " occupancy " << o;
      (read == 100 ? occupied : (read == 0 ? free : unknown))++;
    }
  }
  EXPECT_GT(occupied, 50);
  EXPECT_GT(free, 30);
  EXPECT_GT(unknown, 100);

  // The lethal-flagged cell (30, 20) is where the yaml origin puts it.
  const double x = (30 + 0.5) * resolution, y = (20 + 0.5) * resolution;
  const int col = static_cast<int>(std::floor((x - origin[0]) / resolution));
  const int row = image.rows - 1 - static_cast<int>(std::floor((y - origin[1]) / resolution));
  EXPECT_EQ(image.at<std::uint8_t>(row, col), 0);

  const cv::Mat legend = cv::imread(info->legend_path, cv::IMREAD_UNCHANGED);
  EXPECT_FALSE(legend.empty());
  EXPECT_TRUE(fs::exists(info->octree_path));
}

TEST_F(ExportTest, ConvertOctreeReadsTheExportedBt) {
  if (!fs::exists(FARSIGHT_CONVERT_OCTREE)) GTEST_SKIP() << FARSIGHT_CONVERT_OCTREE << " not installed (octomap-tools)";
  auto info = exportMap(dir_.string(), *layers_, *octree_);
  ASSERT_TRUE(info.ok()) << info.error().message;
  const fs::path out = dir_ / "out.ot";
  const std::string cmd = std::string(FARSIGHT_CONVERT_OCTREE) + " '" + info->octree_path + "' '" + out.string() +
                          "' > '" + (dir_ / "convert.log").string() + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  ASSERT_TRUE(fs::exists(out));
  EXPECT_GT(fs::file_size(out), 100u);
}

TEST(ExportPixelTest, PixelsReadBackInTheirOccupancysClassForAnyThresholds) {
  for (const auto& [occ_t, free_t] : {std::pair{0.65, 0.196}, std::pair{0.5, 0.25}, std::pair{0.9, 0.1}}) {
    ExportConfig c;
    c.occupied_thresh = occ_t;
    c.free_thresh = free_t;
    for (int o = 0; o <= 100; ++o) {
      const int v = exportPixel(static_cast<std::int8_t>(o), c);
      EXPECT_EQ(mapServerTrinary((255.0 - v) / 255.0, c), mapServerTrinary(o / 100.0, c)) << o;
      EXPECT_LE(std::abs(v - 255.0 * (1.0 - o / 100.0)), 1.5);
    }
    EXPECT_EQ(mapServerTrinary((255.0 - exportPixel(-1, c)) / 255.0, c), -1);
  }
  ExportConfig c;
  EXPECT_EQ(exportPixel(-1, c), 205);  // map_saver's unknown grey
  EXPECT_EQ(exportPixel(100, c), 0);
  EXPECT_EQ(exportPixel(0, c), 255);
}

TEST(ExportConfigTest, BadThresholdsAndEmptyMapsAreErrors) {
  ExportConfig c;
  c.free_thresh = 0.7;
  auto st = c.validate();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message.rfind("export.free_thresh", 0), 0u);
  auto layers = LayeredMap::create({});
  auto octree = GlobalMap::create({});
  ASSERT_TRUE(layers.ok() && octree.ok());
  auto r = exportMap(test::scratchDir().string(), *layers, *octree);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("knows no cell"), std::string::npos);
}

}  // namespace
}  // namespace farsight::map
