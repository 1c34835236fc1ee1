// Disparity -> points (common/disparity) and the service's frame assembly
// (frame_assembly.hpp) against a level camera over flat ground with a closed
// form: a pixel v rows below the centre sees the ground at depth f h / (v - cy).

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/disparity/disparity_points.hpp"
#include "common/grid/cell_index.hpp"
#include "services/appearance/core/frame_assembly.hpp"
#include "tests/unit/appearance/flat_ground_frame.hpp"

namespace farsight::appearance {
namespace {

using test::flatGround;
using test::kBaselineM;
using test::kCy;
using test::kFocalPx;
using test::kHeight;
using test::kHeightM;
using test::kWidth;

TEST(DisparityPoints, DepthIsFocalTimesBaselineOverDisparity) {
  cv::Mat d(2, 3, CV_32F);
  d.at<float>(0, 0) = 10.0F;
  d.at<float>(0, 1) = 0.0F;
  d.at<float>(0, 2) = -1.0F;
  d.at<float>(1, 0) = std::numeric_limits<float>::quiet_NaN();
  d.at<float>(1, 1) = std::numeric_limits<float>::infinity();
  d.at<float>(1, 2) = 4.0F;
  disparity::DisparityCamera cam{100.0, 80.0, 1.0, 0.5, 0.5};
  auto points = disparity::disparityToOpticalPoints(d, cam);
  ASSERT_TRUE(points.ok()) << points.error().message;
  const cv::Vec3f p00 = points->at<cv::Vec3f>(0, 0);
  EXPECT_FLOAT_EQ(p00[2], 5.0F);                       // 100 * 0.5 / 10
  EXPECT_FLOAT_EQ(p00[0], (0.0 - 1.0) * 5.0 / 100.0);  // (u - cx) z / fx
  EXPECT_FLOAT_EQ(p00[1], (0.0 - 0.5) * 5.0 / 80.0);   // (v - cy) z / fy
  for (const auto& [r, c] : {std::pair{0, 1}, {0, 2}, {1, 0}, {1, 1}}) {
    EXPECT_TRUE(std::isnan(points->at<cv::Vec3f>(r, c)[2])) << r << "," << c;
  }
  EXPECT_FLOAT_EQ(points->at<cv::Vec3f>(1, 2)[2], 12.5F);

  // doffs shifts the disparity, min_disparity_px drops the far point, depth_focal_px replaces fx in z only.
  cam.doffs_px = 10.0;
  cam.min_disparity_px = 15.0;
  cam.depth_focal_px = 200.0;
  auto shifted = disparity::disparityToOpticalPoints(d, cam);
  ASSERT_TRUE(shifted.ok());
  EXPECT_FLOAT_EQ(shifted->at<cv::Vec3f>(0, 0)[2], 5.0F);  // 200 * 0.5 / (10 + 10)
  EXPECT_FLOAT_EQ(shifted->at<cv::Vec3f>(0, 0)[0], (0.0 - 1.0) * 5.0 / 100.0);
  EXPECT_TRUE(std::isnan(shifted->at<cv::Vec3f>(1, 2)[2]));  // 4 + 10 <= 15

  float z = 0.0F;
  EXPECT_TRUE(disparity::depthFromDisparity(8.0F, 0.0F, 0.0F, 16.0F, z));
  EXPECT_FLOAT_EQ(z, 2.0F);
  EXPECT_FALSE(disparity::depthFromDisparity(0.0F, 0.0F, 0.0F, 16.0F, z));
}

TEST(DisparityPoints, BadInputIsNamed) {
  const disparity::DisparityCamera good{100.0, 100.0, 1.0, 1.0, 0.5};
  EXPECT_FALSE(disparity::disparityToOpticalPoints(cv::Mat(), good).ok());
  auto wrong_type = disparity::disparityToOpticalPoints(cv::Mat(2, 2, CV_8U, cv::Scalar(1)), good);
  ASSERT_FALSE(wrong_type.ok());
  EXPECT_NE(wrong_type.error().message.find("CV_32FC1"), std::string::npos) << wrong_type.error().message;
  disparity::DisparityCamera no_baseline = good;
  no_baseline.baseline_m = 0.0;
  auto r = disparity::disparityToOpticalPoints(cv::Mat(2, 2, CV_32F, cv::Scalar(1.0F)), no_baseline);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("baseline_m"), std::string::npos) << r.error().message;
}

TEST(FrameAssembly, PointsPlaneAndLabelsOfFlatGround) {
  const StereoFrameInput in = flatGround();
  auto frame = assembleStereoFrame(in, 12.0);
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  EXPECT_EQ(frame->stamp_s, 3.5);
  EXPECT_DOUBLE_EQ(frame->stereo_baseline_m, kBaselineM);
  // The ground plane in the camera frame: normal up (-y), the camera kHeightM above it.
  ASSERT_TRUE(frame->ground.valid);
  EXPECT_NEAR(frame->ground.normal.y(), -1.0, 1e-12);
  EXPECT_NEAR(frame->ground.offset_m, kHeightM, 1e-12);
  // Row v sees the ground at depth f h / (v - cy); every ground point lies on the plane.
  for (int v = static_cast<int>(kCy) + 1; v < kHeight; ++v) {
    const cv::Vec3f p = frame->points_camera.at<cv::Vec3f>(v, 7);
    EXPECT_NEAR(p[2], kFocalPx * kHeightM / (v - kCy), 1e-4) << v;
    EXPECT_NEAR(frame->ground.heightOf(Eigen::Vector3d(p[0], p[1], p[2])), 0.0, 1e-5) << v;
  }
  EXPECT_TRUE(std::isnan(frame->points_camera.at<cv::Vec3f>(10, 7)[2]));  // sky: no disparity
  // Labels: exactly the pixels whose ground point falls in the 5 m cell (within the
  // near range), with its cost and features; the 20 m cell is beyond 12 m.
  int labelled = 0;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const cv::Vec3f p = frame->points_camera.at<cv::Vec3f>(v, u);
      const std::uint8_t label = frame->label_cost.at<std::uint8_t>(v, u);
      const float* f = frame->cell_features.ptr<float>(v) + 8 * u;
      bool in_near_cell = false;
      if (std::isfinite(p[2]) && Eigen::Vector3d(p[0], p[1], p[2]).norm() <= 12.0) {
        const Eigen::Vector3d odom = frame->T_odom_camera * Eigen::Vector3d(p[0], p[1], p[2]);
        in_near_cell = grid::cellOf(odom.x(), odom.y(), 0.5) == in.cells[0].index;
      }
      EXPECT_EQ(label, in_near_cell ? 200 : 0) << v << "," << u;
      if (in_near_cell) {
        ++labelled;
        EXPECT_FLOAT_EQ(f[3], 1.5F);
      } else {
        EXPECT_TRUE(std::isnan(f[3]));
      }
    }
  }
  EXPECT_GT(labelled, 0);
}

TEST(FrameAssembly, WithoutAPlaneTheFrameHasNone) {
  StereoFrameInput in = flatGround();
  in.ground_base.reset();
  auto frame = assembleStereoFrame(in, 12.0);
  ASSERT_TRUE(frame.ok());
  EXPECT_FALSE(frame->ground.valid);
}

TEST(FrameAssembly, BadInputIsNamed) {
  const auto error = [](StereoFrameInput in) {
    auto frame = assembleStereoFrame(in, 12.0);
    return frame.ok() ? std::string() : frame.error().message;
  };
  StereoFrameInput small = flatGround();
  small.disparity_px = cv::Mat(10, 10, CV_32F, cv::Scalar(1.0F));
  EXPECT_NE(error(small).find("sizes differ"), std::string::npos) << error(small);
  StereoFrameInput camera = flatGround();
  camera.camera.width = 320;
  EXPECT_NE(error(camera).find("camera_info"), std::string::npos) << error(camera);
  StereoFrameInput pose = flatGround();
  pose.T_odom_base.translation().x() = std::nan("");
  EXPECT_NE(error(pose).find("pose"), std::string::npos) << error(pose);
  StereoFrameInput baseline = flatGround();
  baseline.baseline_m = 0.0;
  EXPECT_NE(error(baseline).find("baseline_m"), std::string::npos) << error(baseline);
  StereoFrameInput grey = flatGround();
  grey.image_bgr = cv::Mat(kHeight, kWidth, CV_8UC1, cv::Scalar(90));
  EXPECT_NE(error(grey).find("CV_8UC3"), std::string::npos) << error(grey);
}

TEST(FrameAssembly, AFrameFileGivesTheSameFrameBack) {
  const StereoFrameInput in = flatGround();
  const std::string path = (std::filesystem::path(::testing::TempDir()) / "frame_assembly_round_trip.yml.gz").string();
  ASSERT_TRUE(saveStereoFrameInput(in, path).ok());
  auto back = loadStereoFrameInput(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->stamp_s, in.stamp_s);
  EXPECT_EQ(cv::norm(back->image_bgr, in.image_bgr, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(back->disparity_px, in.disparity_px, cv::NORM_INF), 0.0);
  EXPECT_TRUE(back->T_odom_base.isApprox(in.T_odom_base, 0.0));
  ASSERT_EQ(back->cells.size(), in.cells.size());
  EXPECT_EQ(back->cells[1].index, in.cells[1].index);
  EXPECT_EQ(back->cells[1].features, in.cells[1].features);
  auto a = assembleStereoFrame(in, 12.0), b = assembleStereoFrame(*back, 12.0);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(cv::norm(a->label_cost, b->label_cost, cv::NORM_INF), 0.0);
  EXPECT_EQ(std::memcmp(a->points_camera.data, b->points_camera.data, a->points_camera.total() * a->points_camera.elemSize()), 0);

  auto missing = loadStereoFrameInput(path + ".none");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find(".none"), std::string::npos);
  const std::string partial = (std::filesystem::path(::testing::TempDir()) / "frame_assembly_partial.yml").string();
  std::ofstream(partial) << "%YAML:1.0\n---\nstamp_s: 1.0\n";
  auto incomplete = loadStereoFrameInput(partial);
  ASSERT_FALSE(incomplete.ok());
  EXPECT_NE(incomplete.error().message.find("image_bgr"), std::string::npos) << incomplete.error().message;
}

}  // namespace
}  // namespace farsight::appearance
