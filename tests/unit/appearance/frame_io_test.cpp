// Calibration parsing, depth decoding and depth -> points in closed form.

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "services/appearance/core/frame_io.hpp"
#include "tests/unit/appearance/synthetic_scene.hpp"

namespace farsight::appearance {
namespace {

TEST(CalibrationYaml, ReadsIntrinsicsIgnoresOtherKeysAndNormalisesThePlane) {
  auto c = parseCalibrationYaml(
      "fx: 700\nfy: 710\ncx: 320.5\ncy: 240.5\nwidth: 640\nheight: 480\nbaseline: 0.1\n"
      "ground_plane: [0, -2, 0, 3]\n",
      "t.yaml");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_DOUBLE_EQ(c->camera.fx, 700);
  EXPECT_DOUBLE_EQ(c->camera.fy, 710);
  EXPECT_DOUBLE_EQ(c->camera.cx, 320.5);
  EXPECT_EQ(c->camera.height, 480);
  ASSERT_TRUE(c->ground.valid);
  EXPECT_NEAR(c->ground.normal.y(), -1.0, 1e-12);
  EXPECT_NEAR(c->ground.offset_m, 1.5, 1e-12);  // scaled with the normal
}

TEST(CalibrationYaml, WithoutPlaneTheGroundIsInvalid) {
  auto c = parseCalibrationYaml("fx: 1\nfy: 1\ncx: 0\ncy: 0\nwidth: 2\nheight: 2\n", "t.yaml");
  ASSERT_TRUE(c.ok());
  EXPECT_FALSE(c->ground.valid);
}

TEST(CalibrationYaml, ErrorsNameTheKey) {
  auto missing = parseCalibrationYaml("fx: 1\nfy: 1\ncx: 0\nwidth: 2\nheight: 2\n", "t.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("cy: missing"), std::string::npos) << missing.error().message;
  auto bad = parseCalibrationYaml("fx: -1\nfy: 1\ncx: 0\ncy: 0\nwidth: 2\nheight: 2\n", "t.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("fx"), std::string::npos);
  auto down = parseCalibrationYaml("fx: 1\nfy: 1\ncx: 0\ncy: 0\nwidth: 2\nheight: 2\nground_plane: [0, 1, 0, 1]\n", "t");
  ASSERT_FALSE(down.ok());
  EXPECT_NE(down.error().message.find("ground_plane"), std::string::npos);
  auto short_plane = parseCalibrationYaml("fx: 1\nfy: 1\ncx: 0\ncy: 0\nwidth: 2\nheight: 2\nground_plane: [0, 1]\n", "t");
  ASSERT_FALSE(short_plane.ok());
}

TEST(OrfdCalibration, ReadsCamKFromRunTogetherLines) {
  const std::string text =
      "cam_K: 1487.75 0.0 625.01 0.0 1471.06 376.48 0.0 0.0 1.0 \ncam_RT: 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 \nlidar_T: 0 0 0";
  auto c = parseOrfdCalibration(text, "x.txt", 1280, 720);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_DOUBLE_EQ(c->camera.fx, 1487.75);
  EXPECT_DOUBLE_EQ(c->camera.fy, 1471.06);
  EXPECT_DOUBLE_EQ(c->camera.cx, 625.01);
  EXPECT_DOUBLE_EQ(c->camera.cy, 376.48);
  EXPECT_EQ(c->camera.width, 1280);
  EXPECT_FALSE(c->ground.valid);
  EXPECT_FALSE(parseOrfdCalibration("cam_RT: 1 2 3", "x.txt", 1280, 720).ok());
  EXPECT_FALSE(parseOrfdCalibration("cam_K: 1 2 3", "x.txt", 1280, 720).ok());
}

TEST(Depth, Uint16IsMetresTimes256AndZeroIsNone) {
  cv::Mat raw(1, 3, CV_16UC1);
  raw.at<std::uint16_t>(0, 0) = 0;
  raw.at<std::uint16_t>(0, 1) = 512;
  raw.at<std::uint16_t>(0, 2) = 65535;
  auto d = depthFromUint16(raw);
  ASSERT_TRUE(d.ok());
  EXPECT_TRUE(std::isnan(d->at<float>(0, 0)));
  EXPECT_FLOAT_EQ(d->at<float>(0, 1), 2.0f);
  EXPECT_NEAR(d->at<float>(0, 2), 255.996, 1e-3);
  EXPECT_FALSE(depthFromUint16(cv::Mat(2, 2, CV_8UC1)).ok());
  EXPECT_FALSE(depthFromUint16(cv::Mat()).ok());
}

TEST(Depth, PointsFromDepthBackProjectThroughThePinhole) {
  const PinholeCamera cam = test::smallCamera();
  cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(4.0f));
  depth.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  auto pts = pointsFromDepth(depth, cam);
  ASSERT_TRUE(pts.ok());
  const cv::Vec3f p = pts->at<cv::Vec3f>(100, 30);  // v = 100, u = 30
  EXPECT_NEAR(p[0], (30 - cam.cx) / cam.fx * 4.0, 1e-5);
  EXPECT_NEAR(p[1], (100 - cam.cy) / cam.fy * 4.0, 1e-5);
  EXPECT_FLOAT_EQ(p[2], 4.0f);
  EXPECT_TRUE(std::isnan(pts->at<cv::Vec3f>(0, 0)[2]));
  EXPECT_FALSE(pointsFromDepth(cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0f)), cam).ok());  // wrong size
}

TEST(Files, OrfdSequenceFolderLoadsInTimeOrder) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(::testing::TempDir()) / "appearance_orfd_seq";
  fs::remove_all(root);
  for (const char* sub : {"image_data", "dense_depth", "calib"}) fs::create_directories(root / sub);
  const PinholeCamera cam = test::smallCamera();
  for (const char* stem : {"200", "100"}) {
    cv::imwrite((root / "image_data" / (std::string(stem) + ".png")).string(),
                cv::Mat(cam.height, cam.width, CV_8UC3, cv::Scalar(10, 20, 30)));
    cv::imwrite((root / "dense_depth" / (std::string(stem) + ".png")).string(),
                cv::Mat(cam.height, cam.width, CV_16UC1, cv::Scalar(256 * 3)));
    std::ofstream(root / "calib" / (std::string(stem) + ".txt")) << "cam_K: 200 0 79.5 0 200 59.5 0 0 1";
  }
  auto entries = listSequence(root.string());
  ASSERT_TRUE(entries.ok()) << entries.error().message;
  ASSERT_EQ(entries->size(), 2u);
  EXPECT_EQ((*entries)[0].stem, "100");
  EXPECT_FALSE((*entries)[0].calib_path.empty());
  auto calib = loadCalibration((*entries)[0].calib_path, cam.width, cam.height);
  ASSERT_TRUE(calib.ok()) << calib.error().message;
  auto frame = loadAppearanceFrame((*entries)[0].image_path, (*entries)[0].depth_path, *calib, 0.1);
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  EXPECT_FLOAT_EQ(frame->points_camera.at<cv::Vec3f>(5, 5)[2], 3.0f);
  EXPECT_EQ(frame->image_bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(10, 20, 30));
  // A calibration of another size is an error naming both sizes.
  CameraCalibration other = *calib;
  other.camera.width = 80;
  auto bad = loadAppearanceFrame((*entries)[0].image_path, (*entries)[0].depth_path, other);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("80x120"), std::string::npos) << bad.error().message;
  fs::remove_all(root);
}

TEST(Files, MissingFilesAreErrorsNotCrashes) {
  EXPECT_FALSE(readDepthPng("/nonexistent/depth.png").ok());
  EXPECT_FALSE(loadCalibration("/nonexistent/c.yaml", 1, 1).ok());
  EXPECT_FALSE(loadCalibration("/nonexistent/c.json", 1, 1).ok());
  EXPECT_FALSE(loadAppearanceFrame("/nonexistent/i.png", "/nonexistent/d.png", CameraCalibration{}).ok());
  EXPECT_FALSE(listSequence("/nonexistent").ok());
}

}  // namespace
}  // namespace farsight::appearance
