// PixelScore and pixelTruth: cost images of the simulator's heads judged per
// pixel against the culdesac world's truth, per band of depth.

#include <gtest/gtest.h>

#include "services/appearance/core/near_range_labeler.hpp"
#include "tests/unit/sim_test/culdesac_world_fixture.hpp"
#include "tools/farsight/pixel_score.hpp"
#include "tools/farsight/pixel_truth.hpp"

namespace farsight::cli {
namespace {

using appearance::HeightClass;

class PixelScoreTest : public test::CuldesacCamerasTest {
 protected:
  PixelTruth truth(int head, int stride = 1) const {
    return pixelTruth(*world_, heads_.at(static_cast<std::size_t>(head)), T_start_ * heads_.at(static_cast<std::size_t>(head)).T_base_camera, stride);
  }
  // A cost image that says what the truth says: 255 on obstacles, 25 on
  // traversable ground, no prediction elsewhere.
  static cv::Mat perfectCost(const PixelTruth& t) {
    cv::Mat cost(t.cls.size(), CV_8UC1, cv::Scalar(0));
    cost.setTo(255, t.cls == static_cast<std::uint8_t>(HeightClass::kObstacle));
    cost.setTo(25, t.cls == static_cast<std::uint8_t>(HeightClass::kTraversable));
    return cost;
  }
  const std::vector<appearance::RangeBand> bands_{{0.0, 12.0}, {12.0, 25.0}, {25.0, 40.0}};
};

TEST_F(PixelScoreTest, TruthSeesTheGroundNearAndTheBalesAtTheBackWall) {
  long ground_near = 0, bale_far = 0, labelled = 0;
  for (int head = 0; head < 2; ++head) {
    const PixelTruth t = truth(head);
    for (int v = 0; v < t.cls.rows; ++v) {
      for (int u = 0; u < t.cls.cols; ++u) {
        const auto cls = static_cast<HeightClass>(t.cls.at<std::uint8_t>(v, u));
        const float depth = t.depth_m.at<float>(v, u);
        if (cls == HeightClass::kNone) {
          EXPECT_TRUE(std::isnan(depth));
          continue;
        }
        ++labelled;
        EXPECT_GT(depth, 0.0f);
        if (cls == HeightClass::kTraversable && depth < 12.0f) ++ground_near;
        if (cls == HeightClass::kObstacle && depth > 25.0f && depth < 40.0f) ++bale_far;
      }
    }
  }
  EXPECT_GT(ground_near, 10'000);
  EXPECT_GT(bale_far, 20);             // the U of bales 25-31 m ahead
  EXPECT_LT(labelled, 2L * 320 * 240);  // the sky above the horizon is not labelled
}

TEST_F(PixelScoreTest, StrideCastsEveryNthPixelOnly) {
  const PixelTruth all = truth(0), strided = truth(0, 4);
  for (int v = 0; v < all.cls.rows; ++v) {
    for (int u = 0; u < all.cls.cols; ++u) {
      const auto expected = (u % 4 == 0 && v % 4 == 0) ? all.cls.at<std::uint8_t>(v, u) : std::uint8_t{0};
      ASSERT_EQ(strided.cls.at<std::uint8_t>(v, u), expected) << u << "," << v;
    }
  }
}

TEST_F(PixelScoreTest, APerfectImageScoresNoErrorAndAllHighIsAllFalseAlarm) {
  PixelScore perfect(*world_, heads_, bands_, 1), all_high(*world_, heads_, bands_, 1);
  perfect.addTruthPose(1.0, T_start_);
  all_high.addTruthPose(1.0, T_start_);
  for (int head = 0; head < 2; ++head) {
    perfect.add(head, 1.0, perfectCost(truth(head)));
    all_high.add(head, 1.0, cv::Mat(240, 320, CV_8UC1, cv::Scalar(200)));
  }
  EXPECT_EQ(perfect.scored(), 2);
  EXPECT_EQ(perfect.skipped(), 0);
  EXPECT_DOUBLE_EQ(perfect.bands()[0].balancedError(), 0.0);
  EXPECT_DOUBLE_EQ(perfect.bands()[2].balancedError(), 0.0);
  EXPECT_NEAR(perfect.bands()[0].coverage(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(all_high.bands()[0].traversableError(), 1.0);
  EXPECT_DOUBLE_EQ(all_high.bands()[2].obstacleError(), 0.0);
  EXPECT_DOUBLE_EQ(all_high.bands()[2].balancedError(), 0.5);

  const std::string lines = pixelBandKeyValues("px", all_high.bands());
  EXPECT_NE(lines.find("px_false_alarm_pct_0_12=100.0\n"), std::string::npos) << lines;
  EXPECT_NE(lines.find("px_balanced_error_pct_25_40=50.0\n"), std::string::npos) << lines;
  EXPECT_NE(lines.find("px_miss_pct_0_12=0.0\n"), std::string::npos) << lines;  // the bale 5 m from the start
  EXPECT_NE(lines.find("px_coverage_pct_12_25=100.0\n"), std::string::npos) << lines;

  const PixelScore empty(*world_, heads_, bands_, 1);
  EXPECT_NE(pixelBandKeyValues("px", empty.bands()).find("px_balanced_error_pct_12_25=-1.0\n"), std::string::npos);
}

TEST_F(PixelScoreTest, ImagesWithoutTheirTruePoseOrOfTheWrongSizeAreSkipped) {
  PixelScore score(*world_, heads_, bands_, 4);
  score.addTruthPose(1.0, T_start_);
  score.add(0, 1.2, cv::Mat(240, 320, CV_8UC1, cv::Scalar(25)));  // no truth at 1.2 s
  score.add(0, 1.0, cv::Mat(120, 160, CV_8UC1, cv::Scalar(25)));  // wrong size
  score.add(0, 1.0, cv::Mat(240, 320, CV_16UC1, cv::Scalar(25)));  // wrong type
  score.add(2, 1.0, cv::Mat(240, 320, CV_8UC1, cv::Scalar(25)));  // no such head
  EXPECT_EQ(score.skipped(), 4);
  EXPECT_EQ(score.scored(), 0);
  score.add(1, 1.0005, cv::Mat(240, 320, CV_8UC1, cv::Scalar(25)));  // within the stamp tolerance
  EXPECT_EQ(score.scored(), 1);
  EXPECT_GT(score.bands()[0].traversable_predicted, 0);
  // Poses older than 30 s before the newest are forgotten.
  score.addTruthPose(40.0, T_start_);
  score.add(0, 1.0, cv::Mat(240, 320, CV_8UC1, cv::Scalar(25)));
  EXPECT_EQ(score.skipped(), 5);
}

}  // namespace
}  // namespace farsight::cli
