// Accuracy of the default pipeline on the Middlebury scenes in shared/data:
// mean bad-2 over the four 2003 scenes <= 3.5 % and better than plain SGBM on
// every scene (teddyH included). Skips when the data folder is absent.

#include <filesystem>
#include <iostream>

#include <gtest/gtest.h>

#include "services/stereo/core/middlebury_eval.hpp"

namespace farsight::stereo {
namespace {

TEST(MiddleburyAccuracyTest, DefaultPipelineBeatsPlainSgbm) {
  const std::string dir = defaultDataDir();
  if (!std::filesystem::exists(std::filesystem::path(dir) / "middlebury2003") ||
      !std::filesystem::exists(std::filesystem::path(dir) / "middlebury2014")) {
    GTEST_SKIP() << "Middlebury data absent under '" << dir << "' (set FARSIGHT_DATA_DIR)";
  }
  auto scenes = loadMiddleburyScenes(dir);
  ASSERT_TRUE(scenes.ok()) << scenes.error().message;
  ASSERT_EQ(scenes->size(), 5u);
  auto evaluation = evaluateMiddlebury(*scenes, StereoPipelineConfig{});
  ASSERT_TRUE(evaluation.ok()) << evaluation.error().message;
  printEvaluation(*evaluation, std::cout);
  EXPECT_LE(evaluation->mean_bad2_pct_pipeline, 3.5);
  for (const SceneEvaluation& e : evaluation->scenes) {
    EXPECT_LT(e.pipeline.bad2_pct, e.sgbm.bad2_pct) << e.scene;
    EXPECT_LT(e.pipeline.bad1_pct, e.sgbm.bad1_pct) << e.scene;
    EXPECT_GT(e.pipeline.density_pct, 99.0) << e.scene;
  }
  EXPECT_TRUE(evaluation->pipeline_better_everywhere);
}

TEST(MiddleburyAccuracyTest, MissingSceneIsAnErrorNamingTheFile) {
  auto scene = loadMiddlebury2003Scene("/nonexistent/tsukuba", "tsukuba");
  ASSERT_FALSE(scene.ok());
  EXPECT_NE(scene.error().message.find("imL.png"), std::string::npos);
}

TEST(MiddleburyScoreTest, CountsMissingAsBad) {
  MiddleburyScene scene;
  scene.name = "synthetic";
  scene.gt_disparity_px = cv::Mat(2, 2, CV_32FC1, cv::Scalar(10.0));
  scene.eval_mask = cv::Mat(2, 2, CV_8UC1, cv::Scalar(255));
  cv::Mat d(2, 2, CV_32FC1);
  d.at<float>(0, 0) = 10.5f;                // good
  d.at<float>(0, 1) = 11.5f;                // bad-1 only
  d.at<float>(1, 0) = 13.0f;                // bad-1, bad-2
  d.at<float>(1, 1) = kInvalidDisparity;    // missing: bad everywhere
  auto s = scoreDisparity(d, scene);
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(s->bad1_pct, 75.0);
  EXPECT_DOUBLE_EQ(s->bad2_pct, 50.0);
  EXPECT_DOUBLE_EQ(s->bad4_pct, 25.0);
  EXPECT_DOUBLE_EQ(s->density_pct, 75.0);
  EXPECT_NEAR(s->avg_abs_err_px, (0.5 + 1.5 + 3.0) / 3.0, 1e-6);
}

}  // namespace
}  // namespace farsight::stereo
