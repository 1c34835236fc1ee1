// Footlines, levelling and band layout of N's pyramid against closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "services/appearance/core/pyramid/distance_pyramid.hpp"
#include "services/appearance/core/pyramid/pyramid_geometry.hpp"
#include "tests/unit/appearance_pyramid/synthetic_scene.hpp"

namespace farsight::appearance::pyramid {
namespace {

using test::SceneCamera;

PyramidGeometry makeGeometry(const SceneCamera& sc) {
  auto g = PyramidGeometry::create(sc.pinhole(), sc.plane());
  EXPECT_TRUE(g.ok()) << (g.ok() ? "" : g.error().message);
  return *g;
}

TEST(PyramidGeometry, LevelCameraFootlineRowIsCyPlusFHOverD) {
  SceneCamera sc;
  sc.pitch_deg = 0.0;
  sc.height_m = 1.2;
  sc.f = 300.0;
  const PyramidGeometry g = makeGeometry(sc);
  for (double d : {1.5, 3.0, 10.0, 40.0}) {
    EXPECT_NEAR(g.footlineRowAtColumn(d, 0.0), sc.pinhole().cy + 300.0 * 1.2 / d, 1e-9) << d;
    EXPECT_NEAR(g.footlineRowAtColumn(d, 300.0), sc.pinhole().cy + 300.0 * 1.2 / d, 1e-9) << d;
    EXPECT_NEAR(g.depthOfDistance(d), d, 1e-12);
  }
  EXPECT_NEAR(g.rollRad(), 0.0, 1e-12);
  EXPECT_NEAR(g.horizonLevelledRow(), 0.0, 1e-12);
}

TEST(PyramidGeometry, PitchedCameraFootlineRowMatchesAngleBelowHorizon) {
  SceneCamera sc;  // 15 deg down, 1 m high, f = 261
  const PyramidGeometry g = makeGeometry(sc);
  const double a = 15.0 * M_PI / 180.0;
  for (double d : {1.25, 2.0, 5.0, 12.0, 30.0, 70.0}) {
    const double expected = sc.pinhole().cy + sc.f * std::tan(std::atan(1.0 / d) - a);
    EXPECT_NEAR(g.footlineRowAtColumn(d, 100.0), expected, 1e-9) << d;
    // Z = D cos(a) + h sin(a) and back.
    EXPECT_NEAR(g.depthOfDistance(d), d * std::cos(a) + std::sin(a), 1e-12);
    EXPECT_NEAR(g.distanceOfDepth(g.depthOfDistance(d)), d, 1e-12);
    double back = 0.0;
    ASSERT_TRUE(g.distanceAtLevelledRow(g.footlineLevelledRow(d), back));
    EXPECT_NEAR(back, d, 1e-9);
  }
  EXPECT_NEAR(g.horizonLevelledRow(), -sc.f * std::tan(a), 1e-9);
  double d = 0.0;
  EXPECT_FALSE(g.distanceAtLevelledRow(g.horizonLevelledRow() - 1.0, d));
}

TEST(PyramidGeometry, RolledCameraLevelsTheHorizonAndFootlinesSeeTheirDistance) {
  SceneCamera sc;
  sc.roll_deg = 8.0;
  const PyramidGeometry g = makeGeometry(sc);
  // Rolling the camera by +8 deg about its optical axis turns the world's
  // horizon by -8 deg in the image.
  EXPECT_NEAR(g.rollRad(), -8.0 * M_PI / 180.0, 1e-9);
  // Every point of a band's footline back-projects to the ground at forward
  // distance D (world x, the camera looks along +x).
  const Eigen::Isometry3d T = sc.T_world_camera();
  PyramidConfig config;
  const auto bands = layoutBands(g, config);
  ASSERT_GT(bands.size(), 20u);
  for (const BandGeometry& band : bands) {
    for (double bx : {0.0, 0.5 * band.width, band.width - 1.0}) {
      const Eigen::Vector2d p = band.imagePoint(bx, config.footline_row);
      Eigen::Vector3d ground;
      ASSERT_TRUE(g.groundPointOfPixel(p, ground));
      const Eigen::Vector3d w = T * ground;
      EXPECT_NEAR(w.z(), 0.0, 1e-9);
      EXPECT_NEAR(w.x(), band.distance_m, 1e-6 * band.distance_m) << band.index;
    }
  }
}

TEST(PyramidGeometry, BandLayoutSizes) {
  SceneCamera sc;
  sc.pitch_deg = 0.0;
  sc.height_m = 1.0;
  sc.f = 200.0;
  const PyramidGeometry g = makeGeometry(sc);
  PyramidConfig config;
  config.min_distance_m = 1.0;
  const double pad = 7.0;
  const auto bands = layoutBands(g, config, pad);
  // Level camera: footline row = cy + f h / D inside [-0.5, 239.5] <=> D >= 200 / 120 = 1.667 m;
  // scales 1 * 2^(k/6) from k = 5 (1.78 m) to k = 35 (57 m).
  ASSERT_EQ(bands.size(), 31u);
  EXPECT_EQ(bands.front().index, 5);
  EXPECT_EQ(bands.back().index, 35);
  for (const BandGeometry& b : bands) {
    EXPECT_NEAR(b.distance_m, std::pow(2.0, b.index / 6.0), 1e-9);
    // Distance normalisation: band_rows rows cover band_height_m at depth Z.
    EXPECT_NEAR(b.scale, 20.0 * b.distance_m / (200.0 * 1.5), 1e-12);
    EXPECT_EQ(b.width, static_cast<int>(std::ceil(320.0 * b.scale + 2 * pad)));
    // Band column pad sits on the image's left edge (-0.5), the footline row on the footline.
    const Eigen::Vector2d left = b.imagePoint(pad - 0.5, config.footline_row);
    EXPECT_NEAR(left.x(), -0.5, 1e-9);
    EXPECT_NEAR(left.y(), g.footlineRowAtColumn(b.distance_m, -0.5), 1e-9);
    EXPECT_NEAR(b.bandColumn(g.toLevelled(left).x()), pad - 0.5, 1e-9);
  }
}

TEST(PyramidBuilder, BandsAreBandRowsHighAndSampleTheirFootline) {
  SceneCamera sc;
  sc.pitch_deg = 0.0;
  // Image whose value is its row: a linear ramp survives pyramid blurring.
  cv::Mat image(240, 320, CV_8UC3);
  for (int r = 0; r < 240; ++r) image.row(r).setTo(cv::Scalar::all(r));
  const PyramidGeometry g = makeGeometry(sc);
  PyramidConfig config;
  PyramidBuilder builder;
  Pyramid p;
  WindowLayout layout;  // 15 x 15, stride 4
  ASSERT_TRUE(builder.build(image, g, config, layout, p).ok());
  ASSERT_EQ(p.images.size(), p.bands.size());
  ASSERT_GT(p.valid_windows, 100);
  EXPECT_EQ(p.row0, 3);
  for (std::size_t b = 0; b < p.bands.size(); ++b) {
    const BandGeometry& band = p.bands[b];
    EXPECT_EQ(p.images[b].rows, 20);
    EXPECT_EQ(p.images[b].cols, band.width);
    EXPECT_EQ(p.images[b].type(), CV_32FC3);
    const double v = g.footlineRowAtColumn(band.distance_m, sc.pinhole().cx);
    if (v < 4.0 || v > 235.0) continue;  // ramp clipped by the border
    const float value = p.images[b].at<cv::Vec3f>(config.footline_row, band.width / 2)[0] * 255.0f;
    EXPECT_NEAR(value, v, 1.0) << "band " << band.index;
    // Windows: count, stride, footline centre and ground point.
    const int begin = p.band_window_begin[b], end = p.band_window_begin[b + 1];
    EXPECT_EQ(end - begin, (band.width - layout.cols) / layout.stride + 1);
    for (int i = begin; i < end; ++i) {
      const PyramidWindow& w = p.windows[static_cast<std::size_t>(i)];
      EXPECT_EQ(w.col0, (i - begin) * layout.stride);
      if (!w.valid) continue;
      EXPECT_NEAR(w.pixel.y(), v, 1e-3);
      EXPECT_NEAR(w.ground_camera.z(), band.distance_m, 1e-4 * band.distance_m);
    }
  }
}

TEST(PyramidGeometry, RejectsBadPlanes) {
  SceneCamera sc;
  CameraGroundPlane plane = sc.plane();
  plane.valid = false;
  EXPECT_FALSE(PyramidGeometry::create(sc.pinhole(), plane).ok());
  plane = sc.plane();
  plane.offset_m = -1.0;  // camera below the ground
  EXPECT_FALSE(PyramidGeometry::create(sc.pinhole(), plane).ok());
  plane = sc.plane();
  plane.normal.x() = std::nan("");
  EXPECT_FALSE(PyramidGeometry::create(sc.pinhole(), plane).ok());
  plane = sc.plane();
  plane.normal *= 2.0;
  EXPECT_FALSE(PyramidGeometry::create(sc.pinhole(), plane).ok());
  plane = sc.plane();
  plane.normal = -Eigen::Vector3d::UnitZ();  // looking straight down
  EXPECT_FALSE(PyramidGeometry::create(sc.pinhole(), plane).ok());
  PinholeCamera cam = sc.pinhole();
  cam.fx = 0.0;
  EXPECT_FALSE(PyramidGeometry::create(cam, sc.plane()).ok());
}

TEST(PyramidConfig, ValidateNamesTheField) {
  PyramidConfig c;
  EXPECT_TRUE(c.validate().ok());
  c.band_rows = 2;
  ASSERT_FALSE(c.validate().ok());
  EXPECT_NE(c.validate().error().message.find("pyramid.band_rows"), std::string::npos);
  c = PyramidConfig{};
  c.footline_row = 20;
  EXPECT_NE(c.validate().error().message.find("pyramid.footline_row"), std::string::npos);
}

}  // namespace
}  // namespace farsight::appearance::pyramid

namespace farsight::appearance::pyramid {
namespace {

TEST(PyramidBuilder, GroundMeanNormalisationCancelsExposure) {
  SceneCamera sc;
  const test::Rect2 rock{6.0, 8.0, -1.0, 1.0};
  const AppearanceFrame f = test::renderScene(sc, {rock}, 10.0);
  cv::Mat dark;
  f.image_bgr.convertTo(dark, CV_8UC3, 0.5);
  const PyramidGeometry g = makeGeometry(sc);
  PyramidConfig config;
  config.ground_mean_target = 110.0;
  PyramidBuilder builder;
  Pyramid bright_p, dark_p;
  ASSERT_TRUE(builder.build(f.image_bgr, g, config, WindowLayout{}, bright_p).ok());
  ASSERT_TRUE(builder.build(dark, g, config, WindowLayout{}, dark_p).ok());
  ASSERT_EQ(bright_p.images.size(), dark_p.images.size());
  double worst = 0.0, mean_b = 0.0;
  for (std::size_t b = 0; b < bright_p.images.size(); ++b) {
    cv::Mat diff;
    cv::absdiff(bright_p.images[b], dark_p.images[b], diff);
    double mx = 0.0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &mx);
    worst = std::max(worst, mx);
    mean_b += cv::mean(bright_p.images[b])[1];
  }
  // Halving the exposure changes the normalised bands by the 8-bit rounding
  // only (half a count, doubled back, plus the gain's own rounding).
  EXPECT_LE(worst, 4.0 / 255.0 + 1e-6);
  PyramidConfig raw;
  Pyramid raw_bright, raw_dark;
  ASSERT_TRUE(builder.build(f.image_bgr, g, raw, WindowLayout{}, raw_bright).ok());
  ASSERT_TRUE(builder.build(dark, g, raw, WindowLayout{}, raw_dark).ok());
  cv::Mat raw_diff;
  cv::absdiff(raw_bright.images.back(), raw_dark.images.back(), raw_diff);
  EXPECT_GT(cv::mean(raw_diff)[1], 20.0 / 255.0);  // without it the bands follow the exposure
  // The green channel's ground mean is ~target (sky is excluded from the gain).
  EXPECT_GT(mean_b / bright_p.images.size(), 0.3);
  config.ground_mean_target = 300.0;
  EXPECT_FALSE(config.validate().ok());
}

}  // namespace
}  // namespace farsight::appearance::pyramid
