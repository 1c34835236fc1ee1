// Balanced ring buffers and the online logistic regression.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "services/appearance/core/pyramid/balanced_ring_buffers.hpp"
#include "services/appearance/core/pyramid/online_logistic.hpp"

namespace farsight::appearance::pyramid {
namespace {

TEST(BalancedRingBuffers, KeepsTheNewestPerClassAndBalancesEpochs) {
  BalancedRingBuffers buffers(1, 5);
  for (int i = 0; i < 3; ++i) {
    const float f = 100.0f + static_cast<float>(i);
    buffers.push(true, &f);
  }
  for (int i = 0; i < 20; ++i) {
    const float f = static_cast<float>(i);
    buffers.push(false, &f);
  }
  EXPECT_EQ(buffers.size(true), 3);
  EXPECT_EQ(buffers.size(false), 5);
  EXPECT_EQ(buffers.pushed(false), 20u);
  // Oldest kept traversable sample is the 16th pushed (15), newest 19.
  EXPECT_EQ(*buffers.sample(false, 0), 15.0f);
  EXPECT_EQ(*buffers.sample(false, 4), 19.0f);
  EXPECT_EQ(*buffers.sample(true, 0), 100.0f);

  std::mt19937 rng(1);
  std::vector<BalancedRingBuffers::Ref> order;
  buffers.epochOrder(rng, 0, order);
  ASSERT_EQ(order.size(), 10u);  // 5 of each class: the 3 obstacles cycled
  std::map<int, int> trav, obst;
  for (const auto& r : order) (r.obstacle ? obst : trav)[r.index]++;
  EXPECT_EQ(trav.size(), 5u);
  for (const auto& [i, n] : trav) EXPECT_EQ(n, 1) << i;
  EXPECT_EQ(obst.size(), 3u);
  int total_obstacle = 0;
  for (const auto& [i, n] : obst) {
    EXPECT_GE(n, 1);
    EXPECT_LE(n, 2);
    total_obstacle += n;
  }
  EXPECT_EQ(total_obstacle, 5);

  buffers.epochOrder(rng, 4, order);  // capped: still 1:1
  ASSERT_EQ(order.size(), 4u);
  EXPECT_EQ(std::count_if(order.begin(), order.end(), [](const auto& r) { return r.obstacle; }), 2);

  BalancedRingBuffers one_class(1, 5);
  const float f = 1.0f;
  one_class.push(false, &f);
  one_class.epochOrder(rng, 0, order);
  EXPECT_TRUE(order.empty());
}

TEST(OnlineLogistic, SgdSeparatesTwoClustersAndResetRestoresDefaults) {
  Eigen::VectorXf defaults(3);
  defaults << 0.1f, -0.2f, 0.05f;
  OnlineLogistic clf(defaults);
  std::mt19937 rng(5);
  std::normal_distribution<float> n(0.0f, 0.3f);
  for (int i = 0; i < 4000; ++i) {
    const bool obstacle = (i % 2) == 0;
    const float x[2] = {(obstacle ? 1.0f : -1.0f) + n(rng), 0.5f + n(rng)};
    clf.sgdStep(x, obstacle, 0.05f, 1e-4f);
  }
  const float a[2] = {1.0f, 0.5f}, b[2] = {-1.0f, 0.5f};
  EXPECT_GT(clf.probability(a), 0.95f);
  EXPECT_LT(clf.probability(b), 0.05f);
  FeatureMatrix X(2, 2);
  X << 1.0f, 0.5f, -1.0f, 0.5f;
  Eigen::VectorXf p;
  clf.predict(X, p);
  EXPECT_NEAR(p[0], clf.probability(a), 1e-6f);
  EXPECT_NEAR(p[1], clf.probability(b), 1e-6f);
  clf.reset();
  EXPECT_EQ(clf.weights(), defaults);
}

TEST(OnlineLogistic, WeightDecayPullsTowardsTheDefaults) {
  Eigen::VectorXf defaults(2);
  defaults << 2.0f, 0.0f;
  OnlineLogistic clf(defaults);
  // Samples with x = 0 carry no gradient for the weight, only decay:
  // w - w0 shrinks by (1 - eta lambda) per step.
  const float one = 1.0f, zero = 0.0f;
  clf.sgdStep(&one, false, 0.5f, 0.0f);  // move the weight away from its default
  const float moved = clf.weights()[0] - 2.0f;
  ASSERT_LT(moved, -0.1f);
  for (int i = 0; i < 100; ++i) clf.sgdStep(&zero, i % 2 == 0, 0.1f, 0.5f);
  EXPECT_NEAR(clf.weights()[0] - 2.0f, moved * std::pow(1.0f - 0.05f, 100.0f), 1e-5f);
}

}  // namespace
}  // namespace farsight::appearance::pyramid
