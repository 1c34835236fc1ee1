// Message <-> core type conversions round-trip without a participant.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/convert/camera_info.hpp"
#include "common/convert/image.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/convert/pose.hpp"

namespace farsight::convert {
namespace {

TEST(ImageConversion, RoundTripsWithoutCopying) {
  cv::Mat rgb(4, 6, CV_8UC3);
  cv::randu(rgb, 0, 255);
  auto out = OutgoingImage::create(rgb, "rgb8", "left_optical", msg::Time{3, 4});
  ASSERT_TRUE(out.ok());
  const msg::Image& m = out->message();
  EXPECT_EQ(m.width, 6u);
  EXPECT_EQ(m.height, 4u);
  EXPECT_EQ(m.step, 18u);
  EXPECT_STREQ(m.encoding, "rgb8");
  auto view = imageView(m);
  ASSERT_TRUE(view.ok());
  EXPECT_EQ(view->data, m.data._buffer);  // a view, not a copy
  EXPECT_EQ(cv::norm(*view, rgb, cv::NORM_INF), 0.0);
}

TEST(ImageConversion, RejectsWhatItCannotRepresent) {
  cv::Mat grey(2, 2, CV_8UC1, cv::Scalar(1));
  EXPECT_FALSE(OutgoingImage::create(grey, "rgb8", "f", {}).ok());
  EXPECT_FALSE(OutgoingImage::create(grey, "yuv422", "f", {}).ok());
  EXPECT_FALSE(OutgoingImage::create(cv::Mat(), "mono8", "f", {}).ok());

  auto out = OutgoingImage::create(grey, "mono8", "f", {});
  ASSERT_TRUE(out.ok());
  msg::Image m = out->message();
  m.width = 3;  // step 2 < 3
  auto bad = imageView(m);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("step"), std::string::npos);
  m = out->message();
  std::string enc = "bayer_rggb8";
  m.encoding = enc.data();
  EXPECT_NE(imageView(m).error().message.find("unsupported image encoding 'bayer_rggb8'"), std::string::npos);
}

TEST(PoseConversion, RoundTripsAndRejectsNonRotations) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, -0.5, 1.0).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1, -2, 0.5);
  auto back = fromMsg(toMsg(T));
  ASSERT_TRUE(back.ok());
  EXPECT_TRUE(back->isApprox(T, 1e-12));

  msg::Pose zero{};
  EXPECT_FALSE(fromMsg(zero).ok());  // all-zero quaternion
  msg::Pose nan = toMsg(T);
  nan.position.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fromMsg(nan).ok());
}

TEST(PointCloudConversion, RoundTripsXyzRgbAndSkipsNonFinitePoints) {
  std::vector<ColoredPoint> points{{Eigen::Vector3f(1, 2, 3), 10, 20, 30},
                                   {Eigen::Vector3f(-1, 0.5F, 0), 255, 0, 128},
                                   {Eigen::Vector3f(std::numeric_limits<float>::quiet_NaN(), 0, 0), 1, 1, 1}};
  OutgoingCloud out(points, "base_link", msg::Time{1, 0});
  const msg::PointCloud2& m = out.message();
  EXPECT_EQ(m.point_step, 16u);
  EXPECT_EQ(m.width, 3u);
  std::size_t skipped = 0;
  auto back = readCloud(m, &skipped);
  ASSERT_TRUE(back.ok());
  ASSERT_EQ(back->size(), 2u);
  EXPECT_EQ(skipped, 1u);
  EXPECT_TRUE((*back)[1].position.isApprox(points[1].position));
  EXPECT_EQ((*back)[1].r, 255);
  EXPECT_EQ((*back)[1].g, 0);
  EXPECT_EQ((*back)[1].b, 128);
}

TEST(PointCloudConversion, NeedsCoordinates) {
  std::vector<ColoredPoint> points{{Eigen::Vector3f(1, 2, 3), 0, 0, 0}};
  OutgoingCloud out(points, "base_link", {});
  msg::PointCloud2 m = out.message();
  m.fields._length = 2;  // only x and y remain
  auto r = readCloud(m);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("lacks an x, y or z"), std::string::npos);
}

TEST(CameraInfoConversion, RectifiedProjectionRoundTrips) {
  const RectifiedCamera right{320, 240, 261.4, 261.4, 159.5, 119.5, -261.4 * 0.11};
  std::vector<double> d;
  const msg::CameraInfo info = toCameraInfoMsg(right, "optical", msg::Time{1, 2}, d);
  EXPECT_EQ(info.k[0], 261.4);
  EXPECT_EQ(info.r[4], 1.0);
  EXPECT_EQ(info.p[3], -261.4 * 0.11);
  EXPECT_EQ(info.d._length, 5u);
  EXPECT_STREQ(info.distortion_model, "plumb_bob");
  const RectifiedCamera back = fromCameraInfoMsg(info);
  EXPECT_EQ(back.width, 320u);
  EXPECT_EQ(back.cx, 159.5);
  EXPECT_EQ(back.cy, 119.5);
  EXPECT_EQ(back.tx, right.tx);
}

}  // namespace
}  // namespace farsight::convert
