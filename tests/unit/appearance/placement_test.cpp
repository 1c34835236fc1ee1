// Ray / ground intersection in closed form, H §II.B shadow trimming, and
// rasterisation into odom cells.

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "services/appearance/core/placement.hpp"
#include "tests/unit/appearance/synthetic_scene.hpp"

namespace farsight::appearance {
namespace {

// The small test camera 1 m above level ground, a black image and, with
// points, a point image with no stereo point yet (NaN everywhere).
AppearanceFrame levelFrame(bool with_points) {
  AppearanceFrame f;
  f.camera = test::smallCamera();
  f.ground = test::levelGround(1.0);
  f.image_bgr = cv::Mat(f.camera.height, f.camera.width, CV_8UC3, cv::Scalar::all(0));
  if (with_points) f.points_camera = cv::Mat(f.camera.height, f.camera.width, CV_32FC3, cv::Scalar::all(std::nan("")));
  return f;
}

// The point at depth z (along the optical axis) on pixel (r, c)'s ray.
cv::Vec3f onRay(const PinholeCamera& camera, int r, int c, double z) {
  return cv::Vec3f(static_cast<float>((c - camera.cx) / camera.fx * z), static_cast<float>((r - camera.cy) / camera.fy * z),
                   static_cast<float>(z));
}

// Camera optical frame (x right, y down, z forward) -> odom (x forward, y left, z up), the camera at `at`.
Eigen::Isometry3d odomFromOptical(const Eigen::Vector3d& at) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = at;
  return T;
}

TEST(IntersectGround, LevelCameraClosedForm) {
  const PinholeCamera cam = test::smallCamera();
  const CameraGroundPlane g = test::levelGround(1.5);
  // Row v below the centre: z = h * fy / (v - cy), x = (u - cx) / fx * z, y = h.
  for (double v : {70.0, 90.0, 119.0}) {
    const auto p = intersectGround(cam, g, 20.0, v);
    ASSERT_TRUE(p.has_value()) << v;
    const double z = 1.5 * cam.fy / (v - cam.cy);
    EXPECT_NEAR(p->z(), z, 1e-9);
    EXPECT_NEAR(p->x(), (20.0 - cam.cx) / cam.fx * z, 1e-9);
    EXPECT_NEAR(p->y(), 1.5, 1e-9);
    EXPECT_NEAR(g.heightOf(*p), 0.0, 1e-9);
  }
  EXPECT_FALSE(intersectGround(cam, g, 20.0, cam.cy).has_value());  // on the horizon
  EXPECT_FALSE(intersectGround(cam, g, 20.0, 10.0).has_value());   // above it
  // Just below the horizon but less than the minimum depression angle.
  EXPECT_FALSE(intersectGround(cam, g, cam.cx, cam.cy + 0.1, 1.0).has_value());
  CameraGroundPlane none;
  EXPECT_FALSE(intersectGround(cam, none, 20.0, 100.0).has_value());
}

TEST(IntersectGround, PitchedCameraSeesTheHorizonHigher) {
  const PinholeCamera cam = test::smallCamera();
  const double pitch = 10.0 * std::numbers::pi / 180.0;
  CameraGroundPlane g = test::levelGround(1.0);
  g.normal = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) * -Eigen::Vector3d::UnitY();
  // The horizon is fy * tan(pitch) rows above the centre; the centre ray meets the ground at h / sin(pitch).
  const double horizon_v = cam.cy - cam.fy * std::tan(pitch);
  EXPECT_FALSE(intersectGround(cam, g, cam.cx, horizon_v - 0.5).has_value());
  const auto p = intersectGround(cam, g, cam.cx, cam.cy);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->norm(), 1.0 / std::sin(pitch), 1e-9);
}

cv::Mat column(std::initializer_list<int> bottom_up) {
  cv::Mat c(static_cast<int>(bottom_up.size()), 1, CV_8UC1);
  int r = c.rows - 1;
  for (int v : bottom_up) c.at<std::uint8_t>(r--, 0) = static_cast<std::uint8_t>(v);
  return c;
}

std::vector<int> bottomUp(const cv::Mat& c) {
  std::vector<int> out;
  for (int r = c.rows - 1; r >= 0; --r) out.push_back(c.at<std::uint8_t>(r, 0));
  return out;
}

TEST(ShadowTrimming, KeepsOnlyTheFirstGroupOfHighCosts) {
  const cv::Mat cost = column({25, 30, 200, 255, 25, 200, 40, 255, 0});
  const cv::Mat trimmed = trimCostShadows(cost, cv::Mat(), 128, 0);
  EXPECT_EQ(bottomUp(trimmed), (std::vector<int>{25, 30, 200, 255, 25, 0, 40, 0, 0}));
}

TEST(ShadowTrimming, GapsUpToTheLimitStayInTheGroupAndRangedPixelsStay) {
  const cv::Mat cost = column({200, 25, 200, 25, 25, 200, 255});
  EXPECT_EQ(bottomUp(trimCostShadows(cost, cv::Mat(), 128, 1)), (std::vector<int>{200, 25, 200, 25, 25, 0, 0}));
  cv::Mat ranged = cv::Mat::zeros(cost.size(), CV_8UC1);
  ranged.at<std::uint8_t>(0, 0) = 255;  // the top pixel has its own 3-D point
  EXPECT_EQ(bottomUp(trimCostShadows(cost, ranged, 128, 1)), (std::vector<int>{200, 25, 200, 25, 25, 0, 255}));
  // No high cost at all: nothing changes.
  const cv::Mat low = column({25, 25, 100});
  EXPECT_EQ(bottomUp(trimCostShadows(low, cv::Mat(), 128, 1)), (std::vector<int>{25, 25, 100}));
}

TEST(Placement, AHighGroupStandsUprightOnItsFoot) {
  // A bush taller than the level camera (1 m up), beyond stereo: column 40
  // is ground (25) below row 80 and high (255) from row 80 up to row 30,
  // through the horizon at row 59.5. Its foot, row 80, is 1 * 200 / 20.5 =
  // 9.76 m ahead.
  const AppearanceFrame f = levelFrame(false);
  cv::Mat cost(f.camera.height, f.camera.width, CV_8UC1, cv::Scalar(0));
  for (int r = 30; r < f.camera.height; ++r) cost.at<std::uint8_t>(r, 40) = r <= 80 ? 255 : 25;
  const double foot_z = 1.0 * 200.0 / (80.0 - 59.5);
  const auto horizontal = [](const cv::Vec3f& p) { return std::hypot(p[0], p[2]); };
  PlacementConfig config;
  config.overhead_clearance_m = 0.0;  // every row of the face, however high (OverheadPixelsAreDropped)
  const cv::Mat upright = placePixels(f, cost, config);
  const double foot_h = horizontal(upright.at<cv::Vec3f>(80, 40));
  EXPECT_NEAR(upright.at<cv::Vec3f>(80, 40)[2], foot_z, 1e-4);
  for (int r = 30; r <= 80; ++r) {
    const cv::Vec3f p = upright.at<cv::Vec3f>(r, 40);
    ASSERT_TRUE(std::isfinite(p[0])) << "row " << r;
    EXPECT_NEAR(horizontal(p), foot_h, 1e-4) << "row " << r;
    EXPECT_NEAR(p[1], (r - 59.5) / 200.0 * p[2], 1e-4) << "row " << r << " stays on its own ray";
  }
  // Its top stands 1 + 29.5 / 200 * 9.76 = 2.44 m above the ground, at the foot's depth.
  EXPECT_NEAR(upright.at<cv::Vec3f>(30, 40)[2], foot_z, 1e-4);
  // Ground pixels below the foot still meet the ground.
  EXPECT_NEAR(upright.at<cv::Vec3f>(100, 40)[1], 1.0, 1e-5);
  // Along the ground instead, the face smears out behind the foot, to 20 m at row 69.5, and is lost above the horizon.
  config.upright_obstacles = false;
  const cv::Mat flat = placePixels(f, cost, config);
  EXPECT_NEAR(flat.at<cv::Vec3f>(70, 40)[2], 200.0 / 10.5, 1e-3);
  EXPECT_FALSE(std::isfinite(flat.at<cv::Vec3f>(50, 40)[2]));
  // A gap longer than max_gap_px ends the group: a second high run stands on its own foot.
  config.upright_obstacles = true;
  cost.at<std::uint8_t>(75, 40) = 25;
  cost.at<std::uint8_t>(74, 40) = 25;
  const cv::Mat two = placePixels(f, cost, config);
  EXPECT_NEAR(two.at<cv::Vec3f>(76, 40)[2], foot_z, 1e-4);
  EXPECT_NEAR(two.at<cv::Vec3f>(73, 40)[2], 200.0 / (73.0 - 59.5), 1e-3);
  EXPECT_NEAR(horizontal(two.at<cv::Vec3f>(40, 40)), horizontal(two.at<cv::Vec3f>(73, 40)), 1e-4);
}

TEST(Placement, RangedHighPixelsFarFromWhereTheirGroupStandsStandWithIt) {
  // A rock's face in columns 38-42, rows 60-75, measured at 8 m; stereo gave
  // the top two rows the depth of the ground behind it (14 m) and the whole
  // edge column 42 that depth too, as SGBM does at a depth edge.
  AppearanceFrame f = levelFrame(true);
  cv::Mat cost(f.camera.height, f.camera.width, CV_8UC1, cv::Scalar(0));
  const auto on_ray = [&f](int r, int c, double z) { return onRay(f.camera, r, c, z); };
  for (int c = 38; c <= 42; ++c) {
    for (int r = 60; r <= 75; ++r) {
      cost.at<std::uint8_t>(r, c) = 255;
      const bool background = r <= 61 || c == 42;
      f.points_camera.at<cv::Vec3f>(r, c) = on_ray(r, c, background ? 14.0 : 8.0 + 0.02 * (r - 60));
    }
  }
  const auto horizontal = [](const cv::Vec3f& p) { return std::hypot(p[0], p[2]); };
  PlacementConfig config;
  // With no pixel's own point counting (max_point_range_m 0, the default)
  // and the foot not checked against the points, the face stands upright on
  // its foot, row 75, 1 * 200 / 15.5 = 12.9 m ahead.
  config.max_foot_beyond_points_px = 0.0;
  const cv::Mat by_foot = placePixels(f, cost, config);
  const double foot_h = horizontal(by_foot.at<cv::Vec3f>(75, 40));
  EXPECT_NEAR(by_foot.at<cv::Vec3f>(75, 40)[2], 200.0 / 15.5, 1e-3);
  for (int r = 60; r <= 75; ++r) EXPECT_NEAR(horizontal(by_foot.at<cv::Vec3f>(r, 40)), foot_h, 1e-4) << "row " << r;
  // Checked (the default), that foot lies more than max_face_spread_m
  // beyond the rock's points (depth not from stereo: no range error), so
  // the face stands at their median instead (AFootBeyondItsOwnPoints...).
  config.max_foot_beyond_points_px = PlacementConfig{}.max_foot_beyond_points_px;
  EXPECT_NEAR(horizontal(placePixels(f, cost, config).at<cv::Vec3f>(75, 40)), horizontal(on_ray(68, 40, 8.16)), 0.1);
  config.max_point_range_m = 20.0;  // the rest: the rock's points count
  const cv::Mat placed = placePixels(f, cost, config);
  // Points within max_face_spread_m of the group's median stay where they are.
  EXPECT_NEAR(placed.at<cv::Vec3f>(70, 40)[2], on_ray(70, 40, 8.2)[2], 1e-5);
  // The top rows stand upright at the median's distance, on their own rays.
  const double median_h = horizontal(placed.at<cv::Vec3f>(61, 40));
  EXPECT_NEAR(median_h, horizontal(on_ray(68, 40, 8.16)), 0.1);
  EXPECT_NEAR(placed.at<cv::Vec3f>(61, 40)[1], (61 - 59.5) / 200.0 * placed.at<cv::Vec3f>(61, 40)[2], 1e-5);
  // The edge column's own points are all 14 m; its neighbours within
  // face_window_px put its group at 8 m.
  EXPECT_NEAR(horizontal(placed.at<cv::Vec3f>(70, 42)), median_h, 0.2);
  // A window of 0: the edge column is on its own and stays at 14 m.
  config.face_window_px = 0;
  EXPECT_NEAR(placePixels(f, cost, config).at<cv::Vec3f>(70, 42)[2], 14.0, 1e-4);
  // Every point kept, as before the rule: the top rows at 14 m.
  config.face_window_px = 3;
  config.max_face_spread_m = 1000.0;
  EXPECT_NEAR(placePixels(f, cost, config).at<cv::Vec3f>(61, 40)[2], 14.0, 1e-4);
  // Without upright obstacles every point is kept too.
  config.max_face_spread_m = 1.0;
  config.upright_obstacles = false;
  EXPECT_NEAR(placePixels(f, cost, config).at<cv::Vec3f>(61, 40)[2], 14.0, 1e-4);
  // A low-cost pixel keeps its point wherever it is.
  config.upright_obstacles = true;
  cost.at<std::uint8_t>(61, 40) = 25;
  EXPECT_NEAR(placePixels(f, cost, config).at<cv::Vec3f>(61, 40)[2], 14.0, 1e-4);
  // Bad values are named.
  config.face_window_px = -1;
  EXPECT_NE(config.validate().error().message.find("face_window_px"), std::string::npos);
  config.face_window_px = 3;
  config.max_face_spread_m = -1.0;
  EXPECT_NE(config.validate().error().message.find("max_face_spread_m"), std::string::npos);
}

TEST(Placement, AFootBeyondItsOwnPointsIsNotTheFoot) {
  // A face 9.76 m ahead of the level camera (1 m up): its foot is row 80,
  // and stereo measured it there (points at z = 9.76 m, baseline 0.11 m,
  // fx 200). The learner called only rows 60-72 high, missing the face's
  // lowest rows, so the group's lowest high pixel, row 72, meets the ground
  // 200 / 12.5 = 16 m ahead: 6 m behind the face.
  AppearanceFrame f = levelFrame(true);
  f.stereo_baseline_m = 0.11;
  cv::Mat cost(f.camera.height, f.camera.width, CV_8UC1, cv::Scalar(0));
  const double face_z = 200.0 / (80.0 - 59.5);
  const auto set_face_points = [&](double z) {
    for (int r = 60; r <= 80; ++r) f.points_camera.at<cv::Vec3f>(r, 40) = onRay(f.camera, r, 40, z);
  };
  set_face_points(face_z);
  for (int r = 60; r <= 72; ++r) cost.at<std::uint8_t>(r, 40) = 255;
  for (int r = 73; r < f.camera.height; ++r) cost.at<std::uint8_t>(r, 40) = 25;
  const auto depth_at = [&](const PlacementConfig& config, int r) { return placePixels(f, cost, config).at<cv::Vec3f>(r, 40)[2]; };
  PlacementConfig config;
  ASSERT_DOUBLE_EQ(config.max_foot_beyond_points_px, 0.5);
  // 16 m is beyond the points' 9.76 m plus their range error for half a
  // pixel, 9.76^2 * 0.5 / 22 = 2.2 m: the face stands at its points.
  EXPECT_NEAR(depth_at(config, 72), face_z, 1e-3);
  EXPECT_NEAR(depth_at(config, 60), face_z, 1e-3) << "the whole group";
  EXPECT_NEAR(depth_at(config, 90), 200.0 / 30.5, 1e-3) << "ground below it still meets the ground";
  // Unchecked, the group stands on the pixel it thinks is its foot.
  config.max_foot_beyond_points_px = 0.0;
  EXPECT_NEAR(depth_at(config, 72), 16.0, 1e-3);
  // Points at 15 m: their error, 15^2 * 0.5 / 22 = 5.1 m, covers the
  // foot's 16 m, which stays.
  config.max_foot_beyond_points_px = 0.5;
  set_face_points(15.0);
  EXPECT_NEAR(depth_at(config, 72), 16.0, 1e-3);
  // A foot nearer than its points stays too (points at 20 m).
  set_face_points(20.0);
  EXPECT_NEAR(depth_at(config, 72), 16.0, 1e-3);
  // Depth not from stereo (no baseline): the allowance is max_face_spread_m.
  f.stereo_baseline_m = 0.0;
  set_face_points(14.5);
  EXPECT_NEAR(depth_at(config, 72), 14.5, 1e-3);
  set_face_points(15.5);
  EXPECT_NEAR(depth_at(config, 72), 16.0, 1e-3);
  // Without any point the foot is all there is.
  set_face_points(std::nan(""));
  EXPECT_NEAR(depth_at(config, 72), 16.0, 1e-3);
  config.max_foot_beyond_points_px = -0.1;
  EXPECT_NE(config.validate().error().message.find("max_foot_beyond_points_px"), std::string::npos);
}

TEST(Placement, OverheadPixelsAreDropped) {
  // forest_path's canopies overhang its track from 2.2 m up. Level camera
  // 1 m up; 10 m ahead, column 60 sees the canopy (rows 16-35: 3.2 m down
  // to 2.2 m above the ground) over the track, the sky, then the ground;
  // column 100 sees a trunk from its foot (row 79) up into the same canopy.
  // Every high pixel has its stereo point at 10 m.
  AppearanceFrame f = levelFrame(true);
  f.T_odom_camera = odomFromOptical(Eigen::Vector3d(0, 0, 1));
  cv::Mat cost(f.camera.height, f.camera.width, CV_8UC1, cv::Scalar(0));
  const auto at_10m = [&f](int r, int c) { return onRay(f.camera, r, c, 10.0); };
  for (int r = 16; r <= 35; ++r) {
    cost.at<std::uint8_t>(r, 60) = 255;
    f.points_camera.at<cv::Vec3f>(r, 60) = at_10m(r, 60);
  }
  for (int r = 60; r < f.camera.height; ++r) cost.at<std::uint8_t>(r, 60) = 25;
  for (int r = 16; r <= 79; ++r) {
    cost.at<std::uint8_t>(r, 100) = 255;
    f.points_camera.at<cv::Vec3f>(r, 100) = at_10m(r, 100);
  }
  const auto height = [&f](const cv::Vec3f& p) { return f.ground.heightOf(Eigen::Vector3d(p[0], p[1], p[2])); };
  PlacementConfig config;  // overhead_clearance_m 2 by default
  config.max_point_range_m = 20.0;  // the 10 m points count
  const cv::Mat placed = placePixels(f, cost, config);
  for (int r = 16; r <= 35; ++r) EXPECT_FALSE(std::isfinite(placed.at<cv::Vec3f>(r, 60)[2])) << "canopy row " << r;
  EXPECT_NEAR(placed.at<cv::Vec3f>(100, 60)[1], 1.0, 1e-5) << "the ground under it stays";
  // The trunk up to 2 m above the ground (rows 40-79) stays where stereo put it; above that it is dropped.
  for (int r = 16; r <= 79; ++r) {
    const cv::Vec3f p = placed.at<cv::Vec3f>(r, 100);
    const double h = height(at_10m(r, 100));
    if (h <= 2.0) {
      ASSERT_TRUE(std::isfinite(p[2])) << "trunk row " << r;
      EXPECT_NEAR(p[2], 10.0, 1e-5);
    } else {
      EXPECT_FALSE(std::isfinite(p[2])) << "row " << r << " at " << h << " m";
    }
  }
  // In the grid: the track under the canopy has only its ground's low cost;
  // the trunk's cell is high.
  config.cell_size_m = 0.5;
  const auto high_cells_near = [&](double y_odom) {
    auto cells = rasteriseCosts(f, cost, config);
    EXPECT_TRUE(cells.ok());
    int high = 0;
    for (const RasterCell& c : *cells) {
      const double y = (c.index.iy + 0.5) * config.cell_size_m;
      if (c.cost >= config.high_cost && std::abs(y - y_odom) < 0.5) ++high;
    }
    return high;
  };
  const double canopy_y = -(60 - 79.5) / 200.0 * 10.0, trunk_y = -(100 - 79.5) / 200.0 * 10.0;
  EXPECT_EQ(high_cells_near(canopy_y), 0);
  EXPECT_GT(high_cells_near(trunk_y), 0);
  // 0 keeps every pixel: the canopy marks the track.
  config.overhead_clearance_m = 0.0;
  EXPECT_NEAR(placePixels(f, cost, config).at<cv::Vec3f>(20, 60)[2], 10.0, 1e-5);
  EXPECT_GT(high_cells_near(canopy_y), 0);
  config.overhead_clearance_m = -1.0;
  EXPECT_NE(config.validate().error().message.find("overhead_clearance_m"), std::string::npos);
}

TEST(Placement, LowPixelsJustBelowAnObstacleAreNotPlaced) {
  // Column 40: ground (25) below row 80, a face (255) from row 80 up to row
  // 60. With foot_margin_px 2 (the default) the two ground pixels under the
  // foot (rows 81, 82) get no position: their verdict is the blurred one at
  // the foot, and placed they would call the face's own cells ground. Row 83
  // and below meet the ground; the face still stands on its foot.
  const AppearanceFrame f = levelFrame(false);
  cv::Mat cost(f.camera.height, f.camera.width, CV_8UC1, cv::Scalar(0));
  for (int r = 60; r < f.camera.height; ++r) cost.at<std::uint8_t>(r, 40) = r <= 80 ? 255 : 25;
  PlacementConfig config;
  EXPECT_EQ(config.foot_margin_px, 2);
  config.foot_margin_px = 0;
  EXPECT_TRUE(std::isfinite(placePixels(f, cost, config).at<cv::Vec3f>(81, 40)[2])) << "0 places every pixel";
  config.foot_margin_px = 2;
  const cv::Mat placed = placePixels(f, cost, config);
  EXPECT_FALSE(std::isfinite(placed.at<cv::Vec3f>(81, 40)[2]));
  EXPECT_FALSE(std::isfinite(placed.at<cv::Vec3f>(82, 40)[2]));
  EXPECT_NEAR(placed.at<cv::Vec3f>(83, 40)[1], 1.0, 1e-5);
  EXPECT_NEAR(placed.at<cv::Vec3f>(80, 40)[2], 1.0 * 200.0 / (80.0 - 59.5), 1e-4);
  EXPECT_NEAR(placed.at<cv::Vec3f>(60, 40)[2], 1.0 * 200.0 / (80.0 - 59.5), 1e-4);
  // A column without an obstacle keeps all its ground.
  for (int r = 60; r < f.camera.height; ++r) cost.at<std::uint8_t>(r, 41) = 25;
  EXPECT_TRUE(std::isfinite(placePixels(f, cost, config).at<cv::Vec3f>(81, 41)[2]));
  config.foot_margin_px = -1;
  EXPECT_NE(config.validate().error().message.find("foot_margin_px"), std::string::npos);
}

TEST(Rasterise, GroundProjectedPixelsLandInTheirOdomCells) {
  AppearanceFrame f = levelFrame(false);
  f.T_odom_camera = odomFromOptical(Eigen::Vector3d(10, 5, 1));
  cv::Mat cost(f.camera.height, f.camera.width, CV_8UC1, cv::Scalar(0));
  // Rows 98, 99 are 38.5, 39.5 rows below the centre: z = 1 * 200 / 38.5 = 5.19 m and
  // 5.06 m ahead of x = 10; column 79 is 0.5 px left of cx: y = 5 + 0.0025 z.
  cost.at<std::uint8_t>(98, 79) = 60;
  cost.at<std::uint8_t>(99, 79) = 90;
  PlacementConfig config;
  config.cell_size_m = 1.0;
  auto cells = rasteriseCosts(f, cost, config);
  ASSERT_TRUE(cells.ok()) << cells.error().message;
  ASSERT_EQ(cells->size(), 1u);
  EXPECT_EQ(cells->front().index, (grid::CellIndex{15, 5}));
  EXPECT_EQ(cells->front().count, 2);
  EXPECT_EQ(cells->front().cost, 90);  // max by default
  // The pixel just left of it lands 0.026 m further left, same cell; one row down is 4.94 m ahead: x cell 14.
  cost.at<std::uint8_t>(100, 79) = 30;
  cells = rasteriseCosts(f, cost, config);
  ASSERT_EQ(cells->size(), 2u);
  EXPECT_EQ(cells->front().index, (grid::CellIndex{14, 5}));
  cost.at<std::uint8_t>(100, 79) = 0;
  // Range limit: 3 m keeps nothing.
  config.max_range_m = 3.0;
  auto none = rasteriseCosts(f, cost, config);
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
  // Mean vs max in one cell.
  cost = cv::Scalar(0);
  cost.at<std::uint8_t>(99, 79) = 60;
  cost.at<std::uint8_t>(99, 78) = 90;
  config.max_range_m = 40.0;
  config.aggregate = PlacementConfig::Aggregate::kMean;
  auto mean = rasteriseCosts(f, cost, config);
  ASSERT_TRUE(mean.ok());
  ASSERT_EQ(mean->size(), 1u);
  EXPECT_EQ(mean->front().cost, 75);
  EXPECT_EQ(mean->front().count, 2);
  config.aggregate = PlacementConfig::Aggregate::kMax;
  EXPECT_EQ(rasteriseCosts(f, cost, config)->front().cost, 90);
}

TEST(Rasterise, RangedPixelsKeepTheirPointAndBadInputIsAnError) {
  AppearanceFrame f;
  f.camera = test::smallCamera();
  f.image_bgr = cv::Mat(f.camera.height, f.camera.width, CV_8UC3, cv::Scalar::all(0));
  f.points_camera = cv::Mat(f.camera.height, f.camera.width, CV_32FC3, cv::Scalar::all(std::nanf("")));
  f.points_camera.at<cv::Vec3f>(10, 10) = cv::Vec3f(2.0f, 0.0f, 7.0f);  // above the horizon, but ranged
  cv::Mat cost(f.camera.height, f.camera.width, CV_8UC1, cv::Scalar(0));
  cost.at<std::uint8_t>(10, 10) = 255;
  cost.at<std::uint8_t>(100, 10) = 255;  // no range, no plane: not placed
  PlacementConfig config;
  config.cell_size_m = 0.5;
  config.max_point_range_m = 20.0;  // the 7.3 m point counts
  auto cells = rasteriseCosts(f, cost, config);  // identity pose: odom = optical frame (no depth by default)
  ASSERT_TRUE(cells.ok());
  ASSERT_EQ(cells->size(), 1u);
  EXPECT_EQ(cells->front().index, (grid::CellIndex{4, 0}));
  // With a depth, the high pixel also marks the cells behind it, away from the camera (x 2.0 -> 3.0 m) ...
  config.obstacle_depth_m = 1.0;
  cells = rasteriseCosts(f, cost, config);
  ASSERT_TRUE(cells.ok());
  ASSERT_EQ(cells->size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ((*cells)[static_cast<std::size_t>(i)].index, (grid::CellIndex{4 + i, 0}));
    EXPECT_EQ((*cells)[static_cast<std::size_t>(i)].cost, 255);
  }
  // ... and a low one only its own.
  cost.at<std::uint8_t>(10, 10) = 60;
  cells = rasteriseCosts(f, cost, config);
  ASSERT_TRUE(cells.ok());
  ASSERT_EQ(cells->size(), 1u);
  cost.at<std::uint8_t>(10, 10) = 255;
  config.obstacle_depth_m = -1.0;
  EXPECT_NE(rasteriseCosts(f, cost, config).error().message.find("obstacle_depth_m"), std::string::npos);
  config.obstacle_depth_m = 1.0;
  EXPECT_FALSE(rasteriseCosts(f, cv::Mat(3, 3, CV_8UC1), config).ok());
  config.max_range_m = 150.0;
  EXPECT_FALSE(rasteriseCosts(f, cost, config).ok());
}

}  // namespace
}  // namespace farsight::appearance
