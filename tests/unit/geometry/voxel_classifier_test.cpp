// J's RBF-SVM on the voxel features and its look-up table: the table agrees
// with the SVM it was compiled from on held-out points, survives a save/load
// round trip, and bad training input is an error.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "services/geometry/core/voxel_classifier.hpp"

namespace farsight::geometry {
namespace {

// Voxel features of a random column: rho** <= rho*, heights within 1.5 m,
// passes log-uniform in [1, 1000].
VoxelFeatures randomColumn(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const float rho = u(rng);
  return {rho, rho * u(rng), 1.5f * u(rng), 1.5f * u(rng), std::exp(u(rng) * std::log(1000.0f))};
}

// Ground truth of the synthetic world: dense voxels well above the ground
// stop the robot, and the denser they are the lower they may sit; thinly
// observed columns (few passes) need more density to count.
bool blocks(const VoxelFeatures& f) {
  const float needed = 0.35f + 0.25f * std::exp(-f[kPassesRhoMax] / 30.0f);
  return f[kRhoMax] > needed && f[kHeightRhoMax] > 0.6f - 0.4f * f[kRhoMax];
}

struct Samples {
  std::vector<VoxelFeatures> features;
  std::vector<std::uint8_t> labels;
};

Samples makeSamples(int n, std::uint32_t seed, double label_noise) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Samples s;
  for (int i = 0; i < n; ++i) {
    s.features.push_back(randomColumn(rng));
    const bool label = blocks(s.features.back()) != (u(rng) < label_noise);
    s.labels.push_back(label ? 1 : 0);
  }
  return s;
}

TEST(VoxelLut, AgreesWithTheSvmOnHeldOutPoints) {
  const Samples train = makeSamples(1500, 11, 0.03);
  auto svm = VoxelSvm::train(train.features, train.labels);
  ASSERT_TRUE(svm.ok()) << svm.error().message;
  auto lut = VoxelLut::compile(*svm);
  ASSERT_TRUE(lut.ok()) << lut.error().message;
  EXPECT_EQ(lut->size(), 12u * 12u * 12u * 12u * 8u);

  const Samples held_out = makeSamples(4000, 12, 0.0);
  int agree = 0, svm_right = 0, lut_right = 0;
  for (std::size_t i = 0; i < held_out.features.size(); ++i) {
    const bool by_svm = svm->margin(held_out.features[i]) > 0.0f;
    const bool by_lut = lut->nonTraversable(held_out.features[i]);
    agree += by_svm == by_lut;
    svm_right += by_svm == (held_out.labels[i] == 1);
    lut_right += by_lut == (held_out.labels[i] == 1);
  }
  const double n = static_cast<double>(held_out.features.size());
  const double agreement_pct = 100.0 * agree / n;
  std::printf("voxel_lut_agreement_pct=%.2f svm_accuracy_pct=%.2f lut_accuracy_pct=%.2f support_vectors=%d\n",
              agreement_pct, 100.0 * svm_right / n, 100.0 * lut_right / n, svm->supportVectorCount());
  RecordProperty("voxel_lut_agreement_pct", std::to_string(agreement_pct));
  EXPECT_GE(agreement_pct, 98.0);
  EXPECT_GE(100.0 * svm_right / n, 90.0);  // the SVM learned the world at all
  EXPECT_GE(100.0 * lut_right / n, 90.0);
}

TEST(VoxelLut, MarginIsExactAtTheNodes) {
  const Samples train = makeSamples(400, 5, 0.0);
  auto svm = VoxelSvm::train(train.features, train.labels);
  ASSERT_TRUE(svm.ok());
  VoxelLutConfig config;
  config.nodes = {5, 5, 5, 5, 3};
  auto lut = VoxelLut::compile(*svm, config);
  ASSERT_TRUE(lut.ok());
  // rho = 0.5 and 0.25, h* = 0.75 * 2 m, h** = 0, passes = max: all on nodes.
  const VoxelFeatures on_node{0.5f, 0.25f, 1.5f, 0.0f, 2000.0f};
  EXPECT_NEAR(lut->margin(on_node), svm->margin(on_node), 1e-4);
}

TEST(VoxelLut, SaveAndLoadGiveTheSameTable) {
  const Samples train = makeSamples(400, 6, 0.0);
  auto svm = VoxelSvm::train(train.features, train.labels);
  ASSERT_TRUE(svm.ok());
  VoxelLutConfig config;
  config.nodes = {6, 6, 6, 6, 4};
  auto lut = VoxelLut::compile(*svm, config);
  ASSERT_TRUE(lut.ok());
  const auto path = std::filesystem::temp_directory_path() / ("farsight_voxel_lut_" + std::to_string(::getpid()) + ".yml.gz");
  ASSERT_TRUE(lut->save(path.string()).ok());
  auto loaded = VoxelLut::load(path.string());
  std::filesystem::remove(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const Samples probe = makeSamples(200, 7, 0.0);
  for (const auto& f : probe.features) EXPECT_EQ(loaded->margin(f), lut->margin(f));

  EXPECT_FALSE(VoxelLut::load("/nonexistent/lut.yml").ok());
}

TEST(VoxelSvm, RejectsBadTrainingInput) {
  const Samples s = makeSamples(50, 8, 0.0);
  std::vector<std::uint8_t> short_labels(s.labels.begin(), s.labels.end() - 1);
  EXPECT_FALSE(VoxelSvm::train(s.features, short_labels).ok());
  const std::vector<std::uint8_t> one_class(s.features.size(), 0);
  auto r = VoxelSvm::train(s.features, one_class);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("both classes"), std::string::npos);
  auto with_nan = s.features;
  with_nan[3][kHeightRhoMax] = NAN;
  r = VoxelSvm::train(with_nan, s.labels);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("h_rho_max_m"), std::string::npos);
  VoxelSvmConfig bad;
  bad.gamma = 0.0;
  EXPECT_FALSE(VoxelSvm::train(s.features, s.labels, bad).ok());
  auto svm = VoxelSvm::train(s.features, s.labels);
  ASSERT_TRUE(svm.ok());
  VoxelLutConfig one_node;
  one_node.nodes[2] = 1;
  EXPECT_FALSE(VoxelLut::compile(*svm, one_node).ok());
}

TEST(VoxelFeatureScale, ClampsIntoTheUnitCube) {
  const VoxelFeatureScale scale;
  const auto s = scale.scale({1.5f, -0.2f, 1.0f, 9.0f, 2000.0f});
  EXPECT_EQ(s[0], 1.0f);
  EXPECT_EQ(s[1], 0.0f);
  EXPECT_FLOAT_EQ(s[2], 0.5f);
  EXPECT_EQ(s[3], 1.0f);
  EXPECT_FLOAT_EQ(s[4], 1.0f);
  EXPECT_EQ(scale.scale({NAN, 0, 0, 0, INFINITY})[0], 0.0f);
}

}  // namespace
}  // namespace farsight::geometry
