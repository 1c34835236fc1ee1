#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "services/stereo/core/middlebury_eval.hpp"
#include "services/stereo/core/pfm_io.hpp"

namespace farsight::stereo {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("farsight_stereo_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(PfmIoTest, RoundTripKeepsValuesInfAndNan) {
  cv::Mat image(7, 13, CV_32FC1);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) image.at<float>(y, x) = static_cast<float>(y * 100 + x) * 0.25f - 3.0f;
  }
  image.at<float>(0, 0) = std::numeric_limits<float>::infinity();
  image.at<float>(6, 12) = std::numeric_limits<float>::quiet_NaN();
  const std::string path = tempPath("roundtrip.pfm");
  ASSERT_TRUE(writePfm(path, image).ok());
  auto back = readPfm(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->size(), image.size());
  EXPECT_TRUE(std::isinf(back->at<float>(0, 0)));
  EXPECT_TRUE(std::isnan(back->at<float>(6, 12)));
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      if (std::isfinite(image.at<float>(y, x))) {
        EXPECT_EQ(back->at<float>(y, x), image.at<float>(y, x));
      }
    }
  }
  std::filesystem::remove(path);
}

TEST(PfmIoTest, RejectsBadFilesAndImages) {
  EXPECT_FALSE(writePfm(tempPath("x.pfm"), cv::Mat()).ok());
  EXPECT_FALSE(writePfm(tempPath("x.pfm"), cv::Mat(3, 3, CV_8UC1)).ok());
  EXPECT_FALSE(readPfm("/nonexistent.pfm").ok());
  const std::string path = tempPath("bad.pfm");
  {
    std::ofstream(path) << "P5\n3 3\n255\n";
  }
  EXPECT_FALSE(readPfm(path).ok());
  {
    std::ofstream(path) << "Pf\n3 3\n-1.0\nabc";
  }
  auto truncated = readPfm(path);
  ASSERT_FALSE(truncated.ok());
  EXPECT_NE(truncated.error().message.find("truncated"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(PfmIoTest, ReadsMiddlebury2014GroundTruth) {
  const auto path = std::filesystem::path(defaultDataDir()) / "middlebury2014/teddyH/disp0GT.pfm";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "Middlebury data absent: " << path << " (set FARSIGHT_DATA_DIR)";
  auto gt = readPfm(path.string());
  ASSERT_TRUE(gt.ok()) << gt.error().message;
  EXPECT_EQ(gt->cols, 900);
  EXPECT_EQ(gt->rows, 750);
  int finite = 0;
  for (int y = 0; y < gt->rows; ++y) {
    for (int x = 0; x < gt->cols; ++x) {
      const float v = gt->at<float>(y, x);
      if (std::isfinite(v)) {
        ++finite;
        EXPECT_GE(v, 0.0f);
        EXPECT_LT(v, 128.0f);
      }
    }
  }
  EXPECT_GT(finite, gt->rows * gt->cols / 2);
}

}  // namespace
}  // namespace farsight::stereo
