// RBF layer, CNN feature extractor, its offline training and the model file.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "services/appearance/core/pyramid/pyramid_cnn.hpp"
#include "services/appearance/core/pyramid/pyramid_model.hpp"
#include "services/appearance/core/pyramid/rbf_features.hpp"

namespace farsight::appearance::pyramid {
namespace {

TEST(RbfFeatures, FeatureIsExpOfMinusBetaSquaredDistance) {
  FeatureMatrix centres(2, 3);
  centres << 0.0f, 0.0f, 0.0f, 1.0f, 1.0f, 1.0f;
  auto rbf = RbfFeatures::create(1, 1, centres, {2.0f, 0.5f});
  ASSERT_TRUE(rbf.ok());
  FeatureMatrix x(1, 3), f;
  x << 0.5f, 0.0f, 1.0f;
  rbf->computePatches(x, f);
  EXPECT_NEAR(f(0, 0), std::exp(-2.0f * 1.25f), 1e-6f);
  EXPECT_NEAR(f(0, 1), std::exp(-0.5f * 1.25f), 1e-6f);
  EXPECT_FALSE(RbfFeatures::create(1, 1, centres, {2.0f}).ok());
  EXPECT_FALSE(RbfFeatures::create(1, 1, centres, {2.0f, -1.0f}).ok());
  EXPECT_FALSE(RbfFeatures::create(1, 2, centres, {2.0f, 1.0f}).ok());
}

TEST(RbfFeatures, KMeansFindsTheClustersDeterministically) {
  std::mt19937 rng(2);
  std::normal_distribution<float> n(0.0f, 0.02f);
  FeatureMatrix patches(600, 3);
  for (int i = 0; i < 600; ++i) {
    const float base = static_cast<float>(i % 3) * 0.4f + 0.1f;  // 0.1, 0.5, 0.9
    for (int c = 0; c < 3; ++c) patches(i, c) = base + n(rng);
  }
  RbfConfig config;
  config.centre_count = 3;
  config.window_cols = 1;
  config.window_rows = 1;
  config.max_training_patches = 600;
  auto a = RbfFeatures::train(patches, config);
  auto b = RbfFeatures::train(patches, config);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->centres(), b->centres());
  std::vector<float> firsts;
  for (int k = 0; k < 3; ++k) firsts.push_back(a->centres()(k, 0));
  std::sort(firsts.begin(), firsts.end());
  EXPECT_NEAR(firsts[0], 0.1f, 0.01f);
  EXPECT_NEAR(firsts[1], 0.5f, 0.01f);
  EXPECT_NEAR(firsts[2], 0.9f, 0.01f);
  // beta = 1 / mean squared distance = 1 / (3 * 0.02^2) ~ 833.
  for (float beta : a->betas()) EXPECT_NEAR(beta, 833.0f, 150.0f);
  EXPECT_FALSE(RbfFeatures::train(patches.topRows(2), config).ok());
}

// Two textures: class 1 vertical stripes (period 4 px) of red, class 0 noisy green.
PatchDataset stripesAndNoise(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  PatchDataset d;
  d.rows = 15;
  d.cols = 15;
  d.patches.resize(n, 15 * 15 * 3);
  d.obstacle.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const bool obstacle = (i % 2) == 0;
    d.obstacle[static_cast<std::size_t>(i)] = obstacle ? 1 : 0;
    const int phase = static_cast<int>(u(rng) * 4.0f);
    for (int r = 0; r < 15; ++r) {
      for (int c = 0; c < 15; ++c) {
        float* px = d.patches.row(i).data() + (r * 15 + c) * 3;
        if (obstacle) {
          const float s = ((c + phase) / 2) % 2 ? 0.8f : 0.3f;
          px[0] = 0.2f * s;
          px[1] = 0.3f * s;
          px[2] = s;
        } else {
          px[0] = 0.2f + 0.1f * u(rng);
          px[1] = 0.5f + 0.2f * u(rng);
          px[2] = 0.25f + 0.1f * u(rng);
        }
      }
    }
  }
  return d;
}

TEST(PyramidCnn, TrainingLearnsTwoTexturesDeterministically) {
  const PatchDataset data = stripesAndNoise(400, 11);
  CnnTrainingConfig config;
  config.epochs = 3;
  auto a = trainPyramidCnn(data, config);
  ASSERT_TRUE(a.ok()) << a.error().message;
  EXPECT_EQ(a->report.test_samples, 40);
  EXPECT_EQ(a->report.train_samples, 360);
  EXPECT_LT(a->report.test_error, 0.05);
  const CnnEvaluation fresh = evaluatePyramidCnn(a->weights, stripesAndNoise(200, 99));
  EXPECT_LT(fresh.balanced_error, 0.05);
  auto b = trainPyramidCnn(data, config);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a->weights.c0_weights, b->weights.c0_weights);
  EXPECT_EQ(a->weights.output_weights, b->weights.output_weights);

  PatchDataset one_class = data;
  std::fill(one_class.obstacle.begin(), one_class.obstacle.end(), 0);
  EXPECT_FALSE(trainPyramidCnn(one_class, config).ok());
  PatchDataset wrong = data;
  wrong.rows = 12;
  EXPECT_FALSE(trainPyramidCnn(wrong, config).ok());
}

TEST(PyramidCnn, BandConvolutionEqualsPerWindowForward) {
  auto cnn = PyramidCnn::create(initialCnnWeights(CnnArchitecture{}, 4));
  ASSERT_TRUE(cnn.ok());
  cv::Mat band(20, 61, CV_32FC3);
  cv::randu(band, 0.0, 1.0);
  std::vector<int> col0{0, 4, 8, 20, 44, 46, 13};  // 13: off the S0 grid
  FeatureMatrix dense(static_cast<Eigen::Index>(col0.size()) + 2, cnn->dim());
  dense.setZero();
  cnn->computeBand(band, 3, col0.data(), static_cast<int>(col0.size()), dense, 2);
  FeatureMatrix patches(static_cast<Eigen::Index>(col0.size()), 15 * 15 * 3), single;
  for (std::size_t i = 0; i < col0.size(); ++i) {
    copyWindow(band, 3, col0[i], 15, 15, patches.row(static_cast<Eigen::Index>(i)).data());
  }
  cnn->computePatches(patches, single);
  EXPECT_TRUE(dense.row(0).isZero());
  for (std::size_t i = 0; i < col0.size(); ++i) {
    EXPECT_LT((dense.row(static_cast<Eigen::Index>(i) + 2) - single.row(static_cast<Eigen::Index>(i))).cwiseAbs().maxCoeff(),
              1e-5f)
        << "window " << i;
  }
}

TEST(PyramidCnn, ArchitectureMustReduceToOneByOne) {
  CnnArchitecture a;
  EXPECT_TRUE(a.validate().ok());
  EXPECT_EQ(a.featureDim(), 64);
  a.c1_kernel = 4;
  ASSERT_FALSE(a.validate().ok());
  EXPECT_NE(a.validate().error().message.find("cnn.c1_kernel"), std::string::npos);
}

class PyramidModelFile : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (std::filesystem::temp_directory_path() /
             ("pyramid_model_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".pb"))
                .string();
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::string path_;
};

TEST_F(PyramidModelFile, RoundTripsAndRejectsBadFiles) {
  PyramidModel model;
  model.pyramid.band_height_m = 1.7;
  model.cnn = initialCnnWeights(CnnArchitecture{}, 9);
  RbfModel rbf;
  rbf.window_rows = 3;
  rbf.window_cols = 12;
  rbf.centres = FeatureMatrix::Constant(5, 108, 0.25f);
  rbf.betas = {1, 2, 3, 4, 5};
  rbf.default_weights = Eigen::VectorXf::LinSpaced(6, -1.0f, 1.0f);
  model.rbf = rbf;
  model.description = "test";
  ASSERT_TRUE(savePyramidModel(model, path_).ok());
  auto loaded = loadPyramidModel(path_);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded->pyramid.band_height_m, 1.7);
  ASSERT_TRUE(loaded->cnn && loaded->rbf);
  EXPECT_EQ(loaded->cnn->c1_weights, model.cnn->c1_weights);
  EXPECT_EQ(loaded->cnn->output_weights, model.cnn->output_weights);
  EXPECT_EQ(loaded->rbf->centres, rbf.centres);
  EXPECT_EQ(loaded->rbf->betas, rbf.betas);
  EXPECT_EQ(loaded->description, "test");
  EXPECT_FALSE(checkModelGeometry(loaded->pyramid, PyramidConfig{}).ok());

  // Truncated, garbage and missing files are errors naming the file.
  std::string bytes(static_cast<std::size_t>(std::filesystem::file_size(path_)), '\0');
  {
    std::ifstream in(path_, std::ios::binary);
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  auto truncated = loadPyramidModel(path_);
  ASSERT_FALSE(truncated.ok());
  EXPECT_NE(truncated.error().message.find(path_), std::string::npos);
  {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out << "not a model";
  }
  EXPECT_FALSE(loadPyramidModel(path_).ok());
  EXPECT_FALSE(loadPyramidModel(path_ + ".missing").ok());
  // Non-finite weights are refused on save.
  model.cnn->c0_bias[0] = std::nanf("");
  EXPECT_FALSE(savePyramidModel(model, path_).ok());
}

}  // namespace
}  // namespace farsight::appearance::pyramid
