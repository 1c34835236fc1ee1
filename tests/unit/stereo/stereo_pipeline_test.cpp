// StereoPipeline: config / calibration validation, bad input rejected with a
// reason, and a synthetic constant-disparity pair recovered. Reading the
// config from YAML: stereo_config_test.cpp.

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "services/stereo/core/stereo_pipeline.hpp"

namespace farsight::stereo {
namespace {

StereoCalibration calib(int max_disparity = 31) {
  StereoCalibration c;
  c.fx_px = 300.0;
  c.fy_px = 300.0;
  c.cx_px = 160.0;
  c.cy_px = 120.0;
  c.baseline_m = 0.11;
  c.max_disparity_px = max_disparity;
  return c;
}

// Random texture; the right image is the left shifted by `disparity` px
// (x_right = x_left - d).
void makePair(int disparity, int channels, cv::Mat& left, cv::Mat& right) {
  cv::Mat base(240, 320 + disparity, channels == 3 ? CV_8UC3 : CV_8UC1);
  cv::RNG rng(5);
  rng.fill(base, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(base, base, cv::Size(3, 3), 0.8);  // realistic spectrum
  left = base(cv::Rect(0, 0, 320, 240)).clone();
  right = base(cv::Rect(disparity, 0, 320, 240)).clone();  // right(x) = left(x + d)
}

std::string errorOf(const Result<DisparityImage>& r) { return r.ok() ? std::string("<ok>") : r.error().message; }

TEST(StereoPipelineTest, RecoversConstantDisparityColourAndGrey) {
  for (int channels : {1, 3}) {
    cv::Mat left, right;
    makePair(12, channels, left, right);
    auto pipeline = StereoPipeline::create({});
    ASSERT_TRUE(pipeline.ok());
    auto out = pipeline->compute(left, right, calib());
    ASSERT_TRUE(out.ok()) << out.error().message;
    ASSERT_EQ(out->disparity_px.type(), CV_32FC1);
    ASSERT_EQ(out->disparity_px.size(), left.size());
    int good = 0, scored = 0;
    // Columns < max disparity have no match in the right image; skip them.
    for (int y = 5; y < 235; ++y) {
      for (int x = 40; x < 315; ++x) {
        ++scored;
        const float d = out->disparity_px.at<float>(y, x);
        good += isValidDisparity(d) && std::abs(d - 12.0f) <= 0.5f;
      }
    }
    EXPECT_GT(good, scored * 95 / 100) << "channels " << channels;
    EXPECT_GT(out->timings.sgbm_ms, 0.0);
    ASSERT_EQ(out->measured_mask.type(), CV_8UC1);
    EXPECT_EQ(out->measured_mask.at<std::uint8_t>(120, 5), 0);    // no match left of the search range: filled
    EXPECT_EQ(out->measured_mask.at<std::uint8_t>(120, 200), 255);
    EXPECT_TRUE(isValidDisparity(out->disparity_px.at<float>(120, 5)));
  }
}

TEST(StereoPipelineTest, EveryRefinementRuns) {
  cv::Mat left, right;
  makePair(8, 3, left, right);
  StereoPipelineConfig config;
  config.lr_check.enabled = true;
  config.speckle.enabled = true;
  for (HoleFillMethod fill :
       {HoleFillMethod::kNone, HoleFillMethod::kBackground, HoleFillMethod::kDirectional, HoleFillMethod::kWls}) {
    for (MedianMethod median :
         {MedianMethod::kNone, MedianMethod::kMedian, MedianMethod::kWeighted, MedianMethod::kSparseWeighted}) {
      config.hole_fill.method = fill;
      config.median.method = median;
      config.median.radius_px = median == MedianMethod::kMedian ? 1 : 4;
      auto pipeline = StereoPipeline::create(config);
      ASSERT_TRUE(pipeline.ok()) << pipeline.error().message;
      auto out = pipeline->compute(left, right, calib(15));
      ASSERT_TRUE(out.ok()) << out.error().message;
      EXPECT_NEAR(out->disparity_px.at<float>(120, 200), 8.0f, 1.0f);
    }
  }
}

TEST(StereoPipelineTest, RejectsBadInputWithReason) {
  auto pipeline = StereoPipeline::create({});
  ASSERT_TRUE(pipeline.ok());
  const cv::Mat a(240, 320, CV_8UC3, cv::Scalar::all(100));
  const cv::Mat small(200, 320, CV_8UC3, cv::Scalar::all(100));
  const cv::Mat grey(240, 320, CV_8UC1, cv::Scalar::all(100));
  const cv::Mat u16(240, 320, CV_16UC1, cv::Scalar::all(100));
  const cv::Mat f32(240, 320, CV_32FC1, cv::Scalar::all(100));
  EXPECT_NE(errorOf(pipeline->compute(a, small, calib())).find("differ in size"), std::string::npos);
  EXPECT_NE(errorOf(pipeline->compute(a, grey, calib())).find("pixel type"), std::string::npos);
  EXPECT_NE(errorOf(pipeline->compute(u16, u16, calib())).find("unsupported pixel type"), std::string::npos);
  EXPECT_NE(errorOf(pipeline->compute(f32, f32, calib())).find("unsupported pixel type"), std::string::npos);
  EXPECT_NE(errorOf(pipeline->compute(cv::Mat(), a, calib())).find("empty"), std::string::npos);
  StereoCalibration c = calib();
  c.baseline_m = 0.0;
  EXPECT_NE(errorOf(pipeline->compute(a, a, c)).find("baseline"), std::string::npos);
  c.baseline_m = -0.1;
  EXPECT_NE(errorOf(pipeline->compute(a, a, c)).find("baseline"), std::string::npos);
  c = calib();
  c.fx_px = std::nan("");
  EXPECT_NE(errorOf(pipeline->compute(a, a, c)).find("fx"), std::string::npos);
  c = calib();
  c.cy_px = std::numeric_limits<double>::infinity();
  EXPECT_NE(errorOf(pipeline->compute(a, a, c)).find("cy"), std::string::npos);
  c = calib();
  c.max_disparity_px = c.min_disparity_px;
  EXPECT_NE(errorOf(pipeline->compute(a, a, c)).find("max_disparity"), std::string::npos);
  // Narrower than the disparity range.
  const cv::Mat narrow(240, 30, CV_8UC3, cv::Scalar::all(100));
  EXPECT_NE(errorOf(pipeline->compute(narrow, narrow, calib())).find("width"), std::string::npos);
  // 4-channel input is accepted (alpha dropped).
  const cv::Mat bgra(240, 320, CV_8UC4, cv::Scalar::all(100));
  EXPECT_TRUE(pipeline->compute(bgra, bgra, calib()).ok());
}

TEST(StereoPipelineConfigTest, ValidateNamesField) {
  StereoPipelineConfig c;
  EXPECT_TRUE(c.validate().ok());
  EXPECT_TRUE(StereoPipelineConfig::quality().validate().ok());
  c.sgbm.block_size = 4;
  ASSERT_FALSE(c.validate().ok());
  EXPECT_NE(c.validate().error().message.find("sgbm.block_size"), std::string::npos);
  c = {};
  c.sgbm.p2_per_pixel = c.sgbm.p1_per_pixel;
  EXPECT_NE(c.validate().error().message.find("sgbm.p2_per_pixel"), std::string::npos);
  c = {};
  c.median.method = MedianMethod::kMedian;
  c.median.radius_px = 3;
  EXPECT_NE(c.validate().error().message.find("median.radius_px"), std::string::npos);
  c = {};
  c.median.window_step_px = 0;
  EXPECT_NE(c.validate().error().message.find("median.window_step_px"), std::string::npos);
  c = {};
  c.hole_fill.rank = 8;
  EXPECT_NE(c.validate().error().message.find("hole_fill.rank"), std::string::npos);
  EXPECT_FALSE(StereoPipeline::create(c).ok());
}

TEST(PlainSgbmTest, RunsOnTheSamePair) {
  cv::Mat left, right;
  makePair(10, 3, left, right);
  auto d = computePlainSgbm(left, right, calib());
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_NEAR(d->at<float>(120, 200), 10.0f, 0.5f);
  EXPECT_FALSE(computePlainSgbm(left, cv::Mat(), calib()).ok());
}

}  // namespace
}  // namespace farsight::stereo
