// farsight-train-pyramid: builds the N learner's model file reproducibly from
// simulator data. For seeded random robot poses in each scenario it renders
// the head, builds the distance-normalised pyramid with the learner's
// geometry, and labels every window by the ground truth of what its footline
// centre pixel sees (H cost >= 128: not traversable), at all ranges - offline
// training sees far windows too. Per frame at most --per-class windows of
// each class are kept (seeded), so both classes and all scales are present.
// Then: the CNN of N Table I (trainPyramidCnn), K-means RBF centres over the
// 12 x 3 windows, and logistic default weights for each feature extractor on
// the same windows (N §V: "initialized with default trained weights").
// Each pose is rendered under a seeded random sun and exposure (--lighting
// varied, the default): features learnt under one light made the online
// classifier start from scratch when the light changed (README, "Lighting").
//   farsight-train-pyramid --out model.pb [--scenarios a,b,...] [--frames 40]
//       [--per-class 150] [--epochs 10] [--seed 7] [--lighting varied|scenario]
//       [--set pyramid.key=value]...
// Prints key=value: sample counts, held-out errors (N Table I's "offline"
// column), seconds.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "common/core/cli11.hpp"
#include <opencv2/core/utility.hpp>

#include "services/appearance/core/pyramid/distance_pyramid.hpp"
#include "services/appearance/core/pyramid/online_logistic.hpp"
#include "services/appearance/core/pyramid/pyramid_cnn.hpp"
#include "services/appearance/core/pyramid/pyramid_model.hpp"
#include "services/appearance/core/pyramid/rbf_features.hpp"
#include "tools/train/training_frames.hpp"
#include "tools/train/pyramid_tool_options.hpp"

namespace {

using namespace farsight;
using namespace farsight::appearance;
using namespace farsight::appearance::pyramid;
using Clock = std::chrono::steady_clock;

// Windows of one frame labelled by ground truth: appends up to per_class of
// each class to `data` (copyWindow layout).
void collect(const Pyramid& p, const train::TrainingFrameTruth& truth, const WindowLayout& layout, int per_class,
             std::mt19937& rng, PatchDataset& data, std::vector<FeatureMatrix::Scalar>& buffer) {
  std::vector<int> cls[2];
  for (std::size_t i = 0; i < p.windows.size(); ++i) {
    const PyramidWindow& w = p.windows[i];
    if (!w.valid) continue;
    const int u = std::clamp(static_cast<int>(std::lround(w.pixel.x())), 0, truth.cost.cols - 1);
    const int v = std::clamp(static_cast<int>(std::lround(w.pixel.y())), 0, truth.cost.rows - 1);
    const std::uint8_t cost = truth.cost.at<std::uint8_t>(v, u);
    if (cost == 0) continue;
    cls[cost >= kTraversableBelow ? 1 : 0].push_back(static_cast<int>(i));
  }
  const int dim = layout.rows * layout.cols * 3;
  for (int c = 0; c < 2; ++c) {
    std::shuffle(cls[c].begin(), cls[c].end(), rng);
    const int n = std::min<int>(per_class, static_cast<int>(cls[c].size()));
    for (int k = 0; k < n; ++k) {
      const PyramidWindow& w = p.windows[static_cast<std::size_t>(cls[c][static_cast<std::size_t>(k)])];
      buffer.resize(buffer.size() + static_cast<std::size_t>(dim));
      copyWindow(p.images[static_cast<std::size_t>(w.band)], p.row0, w.col0, layout.rows, layout.cols,
                 buffer.data() + buffer.size() - static_cast<std::size_t>(dim));
      data.obstacle.push_back(static_cast<std::uint8_t>(c));
    }
  }
}

void finish(PatchDataset& data, const std::vector<float>& buffer, int rows, int cols) {
  data.rows = rows;
  data.cols = cols;
  const int dim = rows * cols * 3;
  data.patches = Eigen::Map<const FeatureMatrix>(buffer.data(), static_cast<Eigen::Index>(data.obstacle.size()), dim);
}

double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A light the robot may meet: sun from low (long shadows, warm) to high,
// from any side, and a camera exposure from under to over.
sim::LightingKey randomLighting(std::mt19937& rng) {
  sim::LightingKey light;
  light.sun_elevation_deg = std::uniform_real_distribution<double>(10.0, 65.0)(rng);
  light.sun_azimuth_deg = std::uniform_real_distribution<double>(0.0, 360.0)(rng);
  light.exposure = std::exp(std::uniform_real_distribution<double>(std::log(0.55), std::log(1.35))(rng));
  return light;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Train the N pyramid learner's model (CNN, RBF centres, default weights) from simulator data"};
  std::string out_path;
  std::string scenarios = "open_field,forest_path,culdesac,tall_grass,slopes";
  int frames = 40;
  int per_class = 150;
  int seed = 7;
  std::string lighting = "varied";
  CnnTrainingConfig cnn_config;
  std::vector<std::string> overrides;
  app.add_option("--out", out_path, "model file to write")->required();
  app.add_option("--scenarios", scenarios, "comma-separated bundled scenario names or YAML paths");
  app.add_option("--frames", frames, "random poses per scenario")->check(CLI::PositiveNumber);
  app.add_option("--per-class", per_class, "windows of each class kept per frame")->check(CLI::PositiveNumber);
  app.add_option("--epochs", cnn_config.epochs, "CNN training epochs")->check(CLI::PositiveNumber);
  app.add_option("--learning-rate", cnn_config.learning_rate, "CNN SGD learning rate");
  app.add_option("--seed", seed, "seed of poses, sampling and training");
  app.add_option("--lighting", lighting,
                 "scenario (each scenario's own light at the pose's time) or varied (a seeded random sun and "
                 "exposure per pose, so the features do not learn one light)")
      ->check(CLI::IsMember({"scenario", "varied"}));
  app.add_option("--set", overrides, "learner config override (pyramid.*, rbf.*, window_stride_px)");
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(0);
  cnn_config.seed = static_cast<std::uint32_t>(seed);

  PyramidLearnerConfig config;
  if (Status s = train::applyPyramidOverrides(overrides, config); !s) {
    std::cerr << s.error().message << "\n";
    return 2;
  }
  const auto t0 = Clock::now();
  std::mt19937 rng(static_cast<std::uint32_t>(seed));
  PatchDataset cnn_data, rbf_data;
  std::vector<float> cnn_buffer, rbf_buffer;
  const WindowLayout cnn_layout{cnn_config.arch.input_cols, cnn_config.arch.input_rows, config.window_stride_px};
  const WindowLayout rbf_layout{config.rbf.window_cols, config.rbf.window_rows, config.window_stride_px};
  PyramidBuilder builder;
  Pyramid pyramid;
  int frame_count = 0;
  // Its own generator, so the poses and samples do not depend on --lighting.
  std::mt19937 light_rng(static_cast<std::uint32_t>(seed) ^ 0x9e3779b9u);
  for (const std::string& name : train::splitList(scenarios)) {
    auto scenario = sim::loadScenarioByNameOrPath(name);
    if (!scenario) {
      std::cerr << scenario.error().message << "\n";
      return 2;
    }
    train::TrainingFrameConfig fc;
    fc.noise_seed = static_cast<std::uint64_t>(seed);
    auto source = train::TrainingFrameRenderer::create(*scenario, fc);
    if (!source) {
      std::cerr << name << ": " << source.error().message << "\n";
      return 2;
    }
    for (const auto& pose : train::randomPoses(source->world(), frames, static_cast<std::uint32_t>(seed) + 17u * frame_count)) {
      train::TrainingFrameTruth truth;
      const sim::LightingKey light = lighting == "varied" ? randomLighting(light_rng)
                                                           : scenario->lightingAt(pose.stamp_s);
      const AppearanceFrame f = source->render(pose.x_m, pose.y_m, pose.yaw_rad, pose.stamp_s, light, &truth);
      auto geometry = PyramidGeometry::create(f.camera, f.ground);
      if (!geometry) continue;
      if (builder.build(f.image_bgr, *geometry, config.pyramid, cnn_layout, pyramid).ok()) {
        collect(pyramid, truth, cnn_layout, per_class, rng, cnn_data, cnn_buffer);
      }
      if (builder.build(f.image_bgr, *geometry, config.pyramid, rbf_layout, pyramid).ok()) {
        collect(pyramid, truth, rbf_layout, per_class, rng, rbf_data, rbf_buffer);
      }
      ++frame_count;
    }
  }
  finish(cnn_data, cnn_buffer, cnn_layout.rows, cnn_layout.cols);
  finish(rbf_data, rbf_buffer, rbf_layout.rows, rbf_layout.cols);
  const auto count_obstacles = [](const PatchDataset& d) {
    return std::count(d.obstacle.begin(), d.obstacle.end(), std::uint8_t{1});
  };
  std::cout << "frames=" << frame_count << "\ncnn_samples=" << cnn_data.size()
            << "\ncnn_obstacle_samples=" << count_obstacles(cnn_data) << "\nrbf_samples=" << rbf_data.size()
            << "\ndata_seconds=" << seconds(t0) << "\n";

  PyramidModel model;
  model.pyramid = config.pyramid;
  const auto t_cnn = Clock::now();
  auto cnn = trainPyramidCnn(cnn_data, cnn_config);
  if (!cnn) {
    std::cerr << "cnn: " << cnn.error().message << "\n";
    return 1;
  }
  model.cnn = cnn->weights;
  std::cout << "cnn_train_samples=" << cnn->report.train_samples << "\ncnn_test_samples=" << cnn->report.test_samples
            << "\ncnn_train_loss=" << cnn->report.train_loss << "\ncnn_test_error=" << cnn->report.test_error
            << "\ncnn_test_balanced_error=" << cnn->report.test_balanced_error
            << "\ncnn_seconds=" << seconds(t_cnn) << "\n";

  // RBF: K-means centres, then logistic default weights by balanced SGD on
  // their features (held-out split as for the CNN).
  const auto t_rbf = Clock::now();
  RbfConfig rbf_config = config.rbf;
  rbf_config.seed = static_cast<std::uint32_t>(seed);
  rbf_config.max_training_patches = std::max(rbf_config.max_training_patches, 20000);
  auto rbf = RbfFeatures::train(rbf_data.patches, rbf_config);
  if (!rbf) {
    std::cerr << "rbf: " << rbf.error().message << "\n";
    return 1;
  }
  FeatureMatrix features;
  rbf->computePatches(rbf_data.patches, features);
  std::vector<Eigen::Index> order(static_cast<std::size_t>(rbf_data.size()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::shuffle(order.begin(), order.end(), rng);
  const std::size_t n_test = order.size() / 10;
  std::vector<Eigen::Index> pos, neg;
  for (std::size_t i = n_test; i < order.size(); ++i) (rbf_data.obstacle[static_cast<std::size_t>(order[i])] ? pos : neg).push_back(order[i]);
  OnlineLogistic logistic(Eigen::VectorXf::Zero(rbf->dim() + 1));
  for (int epoch = 0; epoch < 20 && !pos.empty() && !neg.empty(); ++epoch) {
    const std::size_t n = std::max(pos.size(), neg.size());
    std::vector<Eigen::Index> e;
    for (std::size_t i = 0; i < n; ++i) {
      e.push_back(pos[i % pos.size()]);
      e.push_back(neg[i % neg.size()]);
    }
    std::shuffle(e.begin(), e.end(), rng);
    for (Eigen::Index i : e) logistic.sgdStep(features.row(i).data(), rbf_data.obstacle[static_cast<std::size_t>(i)] != 0, 0.01f, 0.0f);
  }
  std::int64_t wrong[2] = {0, 0}, total[2] = {0, 0};
  for (std::size_t k = 0; k < n_test; ++k) {
    const Eigen::Index i = order[k];
    const int c = rbf_data.obstacle[static_cast<std::size_t>(i)];
    ++total[c];
    wrong[c] += (logistic.probability(features.row(i).data()) >= 0.5f) != (c == 1);
  }
  const double rbf_balanced = total[0] && total[1] ? 0.5 * (static_cast<double>(wrong[0]) / total[0] + static_cast<double>(wrong[1]) / total[1]) : -1.0;
  RbfModel rbf_model;
  rbf_model.window_rows = rbf_config.window_rows;
  rbf_model.window_cols = rbf_config.window_cols;
  rbf_model.centres = rbf->centres();
  rbf_model.betas = rbf->betas();
  rbf_model.default_weights = logistic.weights();
  model.rbf = rbf_model;
  std::cout << "rbf_test_error=" << static_cast<double>(wrong[0] + wrong[1]) / std::max<std::int64_t>(1, total[0] + total[1])
            << "\nrbf_test_balanced_error=" << rbf_balanced << "\nrbf_seconds=" << seconds(t_rbf) << "\n";

  std::ostringstream desc;
  desc << "farsight-train-pyramid scenarios=" << scenarios << " lighting=" << lighting << " frames=" << frames << " per_class=" << per_class
       << " epochs=" << cnn_config.epochs << " seed=" << seed << " cnn_test_balanced_error=" << cnn->report.test_balanced_error
       << " rbf_test_balanced_error=" << rbf_balanced;
  model.description = desc.str();
  if (Status s = savePyramidModel(model, out_path); !s) {
    std::cerr << s.error().message << "\n";
    return 1;
  }
  std::cout << "model=" << out_path << "\ntotal_seconds=" << seconds(t0) << "\n";
  return 0;
}
